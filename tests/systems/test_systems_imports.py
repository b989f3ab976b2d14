"""The systems are the product's parts, below the tools that made its data: nothing in `systems/` imports
the demonstrations (the teacher, recording, data sets), the campaigns or the command line, even
indirectly; the workspace they share with the teacher lies in `icub_drake.reach`."""

import pkgutil
import subprocess
import sys

import icub_drake.systems

ABOVE = ("icub_drake.demonstrations", "icub_drake.campaign", "icub_drake.commands", "icub_drake.cli")


def test_systems_import_nothing_from_the_layers_above_them():
    names = sorted(f"icub_drake.systems.{m.name}" for m in pkgutil.iter_modules(icub_drake.systems.__path__))
    assert {"icub_drake.systems.tp_gmr_trajectory_source", "icub_drake.systems.diff_ik_controller"} <= set(names)
    code = (
        "import importlib, sys\n"
        f"for name in {names!r}: importlib.import_module(name)\n"
        f"print(sorted(m for m in sys.modules if m.startswith({ABOVE!r})))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
