"""The learning package imports neither pydrake nor torch (docs/design.md, "Package layers")."""

import pkgutil
import subprocess
import sys

import icub_drake.learning


def test_learning_modules_import_neither_pydrake_nor_torch():
    names = sorted(f"icub_drake.learning.{m.name}" for m in pkgutil.iter_modules(icub_drake.learning.__path__))
    assert {"icub_drake.learning.tp_gmm", "icub_drake.learning.gmr", "icub_drake.learning.fig4_study"} <= set(names)
    code = (
        "import importlib, sys\n"
        f"for name in {names!r}: importlib.import_module(name)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('pydrake', 'torch')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
