"""Diagram pictures: a Drake Diagram's Graphviz description rendered to SVG."""

from __future__ import annotations

import shutil
from pathlib import Path

from icub_drake.io import write_atomic


class GraphvizMissing(RuntimeError):
    """Graphviz's `dot` is not installed; the .dot source was written instead."""


def write_diagram_svg(diagram, path: str | Path, max_depth: int = 1) -> Path:
    """Render `diagram` to the SVG `path` (atomically).

    Without Graphviz's `dot` (Debian package `graphviz`; `make` installs it as root) the Graphviz
    source is written next to `path` as `.dot` and `GraphvizMissing` says so.
    """
    path = Path(path)
    source = diagram.GetGraphvizString(max_depth=max_depth)
    if shutil.which("dot") is None:
        dot_path = write_atomic(path.with_suffix(".dot"), source)
        raise GraphvizMissing(f"Graphviz 'dot' not found (apt-get install graphviz); wrote the source to {dot_path}")
    import pydot

    (graph,) = pydot.graph_from_dot_data(source)
    return write_atomic(path, graph.create_svg())
