"""``episodes.csv``: one row per finished episode, appended whole as it finishes, read back typed.

Columns (`columns(passes)`): task, condition, seed, status, error, pass1 … passN (N = max(3, passes): the
cleaned fraction after each pass — ink removed for wipe, lentils in the bin for sweep; empty for a pass
that did not run), off_table (lentils off the table elsewhere after the last pass run), max_force_N (peak
over the passes), mean_force_N (mean of the passes' mean in-contact forces), tracking_rms_mm (the worst
pass's RMS tracking error in contact), arm_table_contacts (samples, summed over the passes), task_correct
(every pass that looked at dirt predicted the true task; a pass skipped on a clean table does not
count; where both arms work, each arm's looks), realtime_factor, wall_time_s; where both arms work
(`columns(passes, both_arms=True)`) also placement (where the dirt lay: right, left, middle or both, as
`dirt.whole_table.sample_whole_table` drew it) and arm_contacts (samples in which the arms touched).

status is ``complete``, ``diverged`` (the physics blew up; error holds Drake's message and the passes that
ran are kept) or ``failed`` (an exception, a timeout, a worker that died; error says which). Every row is
one physical line (the error text is flattened to one line) written by a single ``write`` + flush +
fsync, so a crash leaves at worst a trailing partial line: `read_episodes` ignores it and `repair`
removes it.
"""

from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path

from icub_drake.io import write_atomic
from icub_drake.tasks import CLEANED_KEY

SKIPPED = "none"  # the task a pass that found the table clean reports (systems.frame_estimator.NOTHING; tested equal)

STATUSES = ("complete", "diverged", "failed")
TASK_KEY = CLEANED_KEY
MAX_ERROR_CHARS = 500
_HEAD = ("task", "condition", "seed", "status", "error")
_TAIL = ("off_table", "max_force_N", "mean_force_N", "tracking_rms_mm", "arm_table_contacts", "task_correct",
         "realtime_factor", "wall_time_s")
# Where both arms work: where the dirt lay (dirt.whole_table.placement) and the samples the arms touched in.
_ARMS = ("placement", "arm_contacts")
_INTS = {"seed", "arm_table_contacts", "arm_contacts"}
_STRS = {"task", "condition", "status", "error", "placement"}


class ResultsError(ValueError):
    """An episodes.csv that cannot be read as this campaign's results, with the reason."""


def columns(passes: int, both_arms: bool = False) -> tuple[str, ...]:
    """The CSV header for a campaign of `passes` passes (at least pass1..pass3), with `both_arms` working."""
    return _HEAD + tuple(f"pass{k}" for k in range(1, max(3, passes) + 1)) + _TAIL + (_ARMS if both_arms else ())


def row_from_metrics(task: str, condition: str, seed: int, metrics: dict) -> dict:
    """The row of one simulated episode from `simulate_episode`'s metrics (status ``interrupted`` is kept
    as is: the caller drops such rows, the episode did not finish)."""
    status, error = metrics["status"], ""
    if status.startswith("diverged"):
        status, error = "diverged", status.partition(":")[2].strip()
    passes = metrics["passes"]
    row: dict = {"task": task, "condition": condition, "seed": seed, "status": status, "error": one_line(error)}
    for k, p in enumerate(passes, start=1):
        row[f"pass{k}"] = p.get(TASK_KEY[task])
    if passes:
        row |= {"off_table": passes[-1]["lentils_off_table_fraction"],
                "max_force_N": max(p["max_contact_force_N"] for p in passes),
                "mean_force_N": sum(p["mean_contact_force_N"] for p in passes) / len(passes),
                "tracking_rms_mm": 1e3 * max(p["tracking_error_rms_m"] for p in passes),
                "arm_table_contacts": sum(p["arm_table_contact_samples"] for p in passes),
                **({"arm_contacts": sum(p["arm_contacts"] for p in passes)} if "arm_contacts" in passes[0] else {}),
                # Every look's task: each arm's where both work (a look that rested reads SKIPPED).
                "task_correct": all(t == task for t in metrics["task_predicted"] if t != SKIPPED)
                and all(arm["task_predicted"] in (task, SKIPPED) for p in passes for arm in p.get("arms", {}).values())}
    return row | {"realtime_factor": metrics.get("realtime_factor"), "wall_time_s": metrics.get("wall_time_s")}


def failed_row(task: str, condition: str, seed: int, error: str, wall_time_s: float | None = None) -> dict:
    """The row of an episode that produced no metrics (exception, timeout, lost worker)."""
    return {"task": task, "condition": condition, "seed": seed, "status": "failed", "error": one_line(error),
            "wall_time_s": wall_time_s}


def one_line(text: str) -> str:
    """`text` on one line, at most `MAX_ERROR_CHARS` characters (rows must be single physical lines)."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= MAX_ERROR_CHARS else flat[:MAX_ERROR_CHARS - 1] + "…"


def key(row: dict) -> tuple[str, str, int]:
    """(task, condition, seed): what identifies an episode of a campaign."""
    return row["task"], row["condition"], int(row["seed"])


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "nan" if math.isnan(value) else format(value, ".6g")
    if isinstance(value, str):
        return one_line(value)
    return str(value)


def format_line(row: dict, cols: tuple[str, ...]) -> str:
    """One CSV line (ending in a newline) for `row`; missing columns are empty, unknown keys an error."""
    unknown = sorted(set(row) - set(cols))
    if unknown:
        raise ResultsError(f"row has columns {unknown} that are not in the header {list(cols)}")
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(row.get(c)) for c in cols])
    return buf.getvalue()


def append_row(path: str | Path, row: dict, cols: tuple[str, ...]) -> None:
    """Append `row` to the CSV at `path` (writing the header first if the file is new or empty), as one
    write, flushed and fsynced."""
    path = Path(path)
    data = format_line(row, cols)
    if not path.is_file() or path.stat().st_size == 0:
        data = format_line(dict(zip(cols, cols)), cols) + data
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
    try:
        os.write(fd, data.encode())
        os.fsync(fd)
    finally:
        os.close(fd)


def _parse(name: str, text: str):
    if text == "":
        return "" if name in _STRS else None
    if name in _STRS:
        return text
    if name in _INTS:
        return int(text)
    if name == "task_correct":
        if text not in ("True", "False"):
            raise ValueError(f"{text!r} is not True or False")
        return text == "True"
    return float(text)


def read_episodes(path: str | Path, cols: tuple[str, ...] | None) -> list[dict]:
    """The typed rows of the CSV at `path` ([] if it does not exist); a trailing partial line (no final
    newline: a write cut short) is ignored. `cols` None: the file's own header, which must be
    `columns(n)` for its n pass columns. Raises ResultsError for another header, a malformed row or an
    episode that two rows give."""
    path = Path(path)
    if not path.is_file():
        return []
    text = path.read_text()
    lines = text.split("\n")[:-1]  # the last piece is "" after a final newline, or a partial line
    if not lines:
        return []
    header = tuple(next(csv.reader([lines[0]])))
    if cols is None:
        cols = columns(sum(c.startswith("pass") for c in header), both_arms=_ARMS[0] in header)
    if header != cols:
        raise ResultsError(f"{path} has columns {list(header)}; expected {list(cols)} (another campaign's "
                           f"results, or a campaign with a different number of passes)")
    rows, first_line = [], {}
    for number, line in enumerate(lines[1:], start=2):
        cells = next(csv.reader([line]), [])
        if len(cells) != len(cols):
            raise ResultsError(f"{path} line {number} has {len(cells)} fields; expected {len(cols)}")
        try:
            row = {c: _parse(c, v) for c, v in zip(cols, cells)}
        except ValueError as exc:
            raise ResultsError(f"{path} line {number}: {exc}") from None
        if row["status"] not in STATUSES:
            raise ResultsError(f"{path} line {number} has status {row['status']!r}; expected one of {STATUSES}")
        k = key(row)
        if k in first_line:  # a summary would count the episode twice
            raise ResultsError(f"{path} line {number} repeats the episode {k} of line {first_line[k]}; "
                               f"expected one row per task, condition and seed (remove one)")
        first_line[k] = number
        rows.append(row)
    return rows


def repair(path: str | Path) -> int:
    """Drop a trailing partial line from the file at `path` (atomically); returns the bytes dropped."""
    path = Path(path)
    if not path.is_file():
        return 0
    data = path.read_bytes()
    keep = data.rfind(b"\n") + 1
    if keep == len(data):
        return 0
    write_atomic(path, data[:keep])
    return len(data) - keep


def rewrite(path: str | Path, rows: list[dict], cols: tuple[str, ...]) -> None:
    """Replace the CSV at `path` with the header and `rows`, atomically."""
    write_atomic(path, "".join(format_line(r, cols) for r in [dict(zip(cols, cols)), *rows]))
