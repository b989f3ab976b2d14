"""The notebooks run top to bottom with quick parameters, in a kernel of this virtualenv; they are committed
with the outputs of a full run, and their cells match their source, notebooks/make_notebooks.py.

Each notebook runs as papermill would: a cell after the one tagged ``parameters`` sets ``FAST = True``
(the notebook's smoke preset), points its outputs into a temporary folder and takes the code paths a
fresh clone takes (no dataset on disk). The kernel's working directory is a temporary folder too.
"""

from __future__ import annotations

import importlib.util
import json
import re
from pathlib import Path

import nbformat
import pytest
from nbclient.exceptions import CellExecutionError

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
CELL_TIMEOUT_S = 600
ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")

# Per notebook: what the tests inject after its parameters cell ("<tmp>" becomes the test's folder).
FAST_PARAMETERS = {
    "01_episode_diagram": {"FAST": True, "REGENERATE_SVG": True, "OUT": "<tmp>/out"},
    "02_tp_gmm": {"FAST": True, "DATASET": None},
    "03_perception": {"FAST": True, "DATASET": None, "TINY_DIR": "<tmp>"},
    "04_episode": {"FAST": True, "OUT": "<tmp>/run"},
}


def _generator():
    spec = importlib.util.spec_from_file_location("make_notebooks", NOTEBOOKS / "make_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def execute(path: Path, parameters: dict, workdir: Path) -> nbformat.NotebookNode:
    """Run the notebook at `path` with `parameters` injected after its parameters cell, as
    make_notebooks.py runs one; fail naming the cell."""
    nb = nbformat.read(path, as_version=4)
    (index,) = [i for i, c in enumerate(nb.cells) if "parameters" in c.metadata.get("tags", [])]
    source = "# Injected by tests/test_notebooks.py\n" + "\n".join(f"{k} = {v!r}" for k, v in parameters.items())
    injected = nbformat.v4.new_code_cell(source, id="injected-parameters")
    injected.metadata["tags"] = ["injected-parameters"]
    nb.cells.insert(index + 1, injected)
    try:
        _generator().execute(nb, workdir, CELL_TIMEOUT_S)
    except CellExecutionError as exc:
        failed = next((i for i, c in enumerate(nb.cells) if c.cell_type == "code"
                       and any(o.get("output_type") == "error" for o in c.get("outputs", []))), None)
        pytest.fail(f"{path.name}: cell {failed} (counting the injected one) failed:\n"
                    f"{ANSI.sub('', str(exc))}", pytrace=False)
    return nb


def run_notebook(name: str, tmp_path: Path) -> str:
    """Run notebooks/<name>.ipynb with its FAST_PARAMETERS; -> its printed text and Markdown, for checks."""
    parameters = {k: (v.replace("<tmp>", str(tmp_path)) if isinstance(v, str) else v) for k, v in FAST_PARAMETERS[name].items()}
    nb = execute(NOTEBOOKS / f"{name}.ipynb", parameters, tmp_path)
    out = []
    for cell in nb.cells:
        for o in cell.get("outputs", []):
            data = o.get("data", {})
            out.append(o.get("text", "") + "".join(data.get("text/markdown", data.get("text/plain", ""))))
    return "\n".join(out)


@pytest.mark.parametrize("name", sorted(FAST_PARAMETERS))
def test_notebook_is_stored_run_with_its_pictures_and_a_parameters_cell(name):
    nb = nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code[0].metadata.get("tags") == ["parameters"], "the first code cell must be tagged 'parameters'"
    assert "FAST = False" in code[0].source
    hint = " (run .venv/bin/python notebooks/make_notebooks.py)"
    assert [c.execution_count for c in code] == list(range(1, len(code) + 1)), "not run top to bottom in one go" + hint
    assert not [o for c in code for o in c.outputs if o.output_type == "error"], "stored with an error" + hint
    pictures = [k for c in code for o in c.outputs for k in o.get("data", {}) if k.startswith("image/")]
    assert pictures, "stored without a figure" + hint


def test_notebooks_match_their_source(capsys):
    generator = _generator()
    assert set(generator.NOTEBOOKS) == set(FAST_PARAMETERS) == {p.stem for p in NOTEBOOKS.glob("*.ipynb")}
    assert generator.main(["--check"]) == 0, capsys.readouterr().err + " (run .venv/bin/python notebooks/make_notebooks.py)"


def test_01_episode_diagram(tmp_path):
    text = run_notebook("01_episode_diagram", tmp_path)
    assert "`trajectory_source` | TpGmrTrajectorySource" in text and "mm from the target" in text
    assert (tmp_path / "out" / "episode.svg").exists() or "Graphviz 'dot' not found" in text


def test_02_tp_gmm(tmp_path):
    text = run_notebook("02_tp_gmm", tmp_path)
    assert "teacher plans" in text and "trajectory AME over all 6 validation demos" in text


def test_03_perception(tmp_path):
    text = run_notebook("03_perception", tmp_path)
    assert "generated 12 demonstrations" in text and "position AME (m)" in text


def test_04_episode(tmp_path):
    text = run_notebook("04_episode", tmp_path)
    run = tmp_path / "run"
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["status"] == "complete" and len(metrics["passes"]) == 2
    for name in ("pass_1.png", "pass_2.png", "replay.html"):
        assert (run / name).stat().st_size > 0, name
    assert "status complete" in text


def test_a_failing_cell_fails_the_test_with_its_traceback(tmp_path):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("X = 1", id="p"),
                                         nbformat.v4.new_code_cell("raise ValueError(f'bad X = {X}')", id="f")])
    nb.cells[0].metadata["tags"] = ["parameters"]
    nbformat.write(nb, tmp_path / "bad.ipynb")
    with pytest.raises(pytest.fail.Exception, match=r"(?s)bad.ipynb: cell 2 .*failed.*ValueError: bad X = 7"):
        execute(tmp_path / "bad.ipynb", {"X": 7}, tmp_path)
