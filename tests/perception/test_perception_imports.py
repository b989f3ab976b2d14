"""The perception package imports torch but never pydrake (docs/design.md, "Package layers")."""

import pkgutil
import subprocess
import sys

import icub_drake.perception


def test_perception_modules_import_torch_but_not_pydrake():
    names = sorted(f"icub_drake.perception.{m.name}" for m in pkgutil.iter_modules(icub_drake.perception.__path__))
    assert {"icub_drake.perception.networks", "icub_drake.perception.estimator", "icub_drake.perception.training",
            "icub_drake.perception.evaluation", "icub_drake.perception.checkpoint", "icub_drake.perception.data"} <= set(names)
    code = (
        "import importlib, sys\n"
        f"for name in {names!r}: importlib.import_module(name)\n"
        "print('torch' in sys.modules, sorted(m for m in sys.modules if m.split('.')[0] == 'pydrake'))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True []", out.stdout
