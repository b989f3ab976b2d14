"""icub_drake: "iCub, clean the table!" re-implemented in Python on Drake."""

import os as _os

# Every matrix here is small (4×4 TP-GMM blocks, 7-joint Jacobians): BLAS threads only contend. With a
# second busy process on this 2-core machine, multi-threaded OpenBLAS made a TP-GMM fit 25× slower
# (22 s against 0.9 s single-threaded). Effective only if numpy is imported after this package.
_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"

# The public entry points, imported on first use so that `import icub_drake.learning` stays free of Drake.
_LAZY = {"run_episode": "icub_drake.api", "EpisodeResult": "icub_drake.api", "CleanTableEnv": "icub_drake.clean_table_env"}
__all__ = sorted(_LAZY)

# `gymnasium.make(ENV_ID, task=...)`: registered on import, as gymnasium's environments are. The entry point is
# a string, so neither Drake nor torch loads until an environment is made (gymnasium: ~75 ms beyond numpy).
ENV_ID = "icub_drake/CleanTable-v0"


def _register_env() -> None:
    import gymnasium

    from icub_drake.tasks import PAPER_PASSES

    if ENV_ID not in gymnasium.registry:  # a reload would otherwise warn that it overrides the entry
        # The TimeLimit truncates where the env does by default; with max_passes=N give max_episode_steps=N too.
        gymnasium.register(ENV_ID, entry_point="icub_drake.clean_table_env:CleanTableEnv", max_episode_steps=PAPER_PASSES)


_register_env()


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'icub_drake' has no attribute {name!r}")
