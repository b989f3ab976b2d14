"""Pure statistics over a campaign's rows (`results.read_episodes`): no files, no processes.

`summarise(rows, passes)` -> one dict per (task, condition): n; how many episodes completed, diverged,
failed; successes (a complete episode whose cleaned fraction after the last pass is at least
`SUCCESS_THRESHOLD[task]`; diverged and failed episodes count as not successful) with their 95 % Wilson
interval; and, over the complete episodes, statistics (n, mean, median, q25, q75, min, max) of the
cleaned fraction after each pass, lentils off the table, peak and mean contact force, tracking RMS, the
real-time factor, and the task accuracy; the median after the last pass also with a 95 % bootstrap
interval (a sweep's episode is partly chance: README). `summary_markdown` renders them as a table;
`cleaned_vs_pass_png` draws the median cleaned fraction per pass with its interquartile band.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence

import numpy as np

from icub_drake.dirt.whole_table import PLACEMENTS

# The paper's and the project's targets for a cleaned table after the last pass.
SUCCESS_THRESHOLD = {"wipe": 0.95, "sweep": 0.90}
TASK_ORDER = ("wipe", "sweep")
CONDITION_ORDER = ("cnn", "paper", "truth", "blind")
_METRICS = ("off_table", "max_force_N", "mean_force_N", "tracking_rms_mm", "realtime_factor")


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval (lower, upper) for `successes` of `n` Bernoulli trials; z = 1.96 is the
    two-sided 95 % interval. Unlike the normal approximation it stays inside [0, 1] and is not empty at
    0 / n or n / n."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n = {n!r}; expected an integer number of trials >= 1")
    if isinstance(successes, bool) or not isinstance(successes, (int, np.integer)) or not 0 <= successes <= n:
        raise ValueError(f"successes = {successes!r}; expected an integer in [0, n = {n}]")
    if not z > 0:
        raise ValueError(f"z = {z!r}; expected a positive normal quantile (1.96 for 95 %)")
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def stats(values: Sequence) -> dict:
    """n, mean, median, q25, q75, min, max of the finite numbers among `values` (None where there are none)."""
    x = np.array([v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))], float)
    if x.size == 0:
        return {"n": 0, "mean": None, "median": None, "q25": None, "q75": None, "min": None, "max": None}
    q25, median, q75 = np.percentile(x, [25, 50, 75])
    return {"n": int(x.size), "mean": float(x.mean()), "median": float(median), "q25": float(q25),
            "q75": float(q75), "min": float(x.min()), "max": float(x.max())}


def median_interval(values: Sequence, resamples: int = 10_000, seed: int = 0) -> tuple[float, float] | None:
    """The 95 % percentile-bootstrap interval (lower, upper) of the median of the finite `values` (seeded,
    so a summary repeats); None for fewer than 2 values."""
    x = np.array([v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))], float)
    if x.size < 2:
        return None
    medians = np.median(x[np.random.default_rng(seed).integers(0, x.size, size=(resamples, x.size))], axis=1)
    lo, hi = np.percentile(medians, [2.5, 97.5])
    return float(lo), float(hi)


def _order(rows: list[dict]) -> list[tuple[str, str]]:
    def rank(value, known):
        return (known.index(value), "") if value in known else (len(known), value)

    groups = {(r["task"], r["condition"]) for r in rows}
    return sorted(groups, key=lambda g: (rank(g[0], TASK_ORDER), rank(g[1], CONDITION_ORDER)))


def succeeded(row: dict, passes: int) -> bool:
    """A complete episode that cleaned at least the task's threshold by pass `passes`."""
    value = row.get(f"pass{passes}")
    return row["status"] == "complete" and value is not None and value >= SUCCESS_THRESHOLD[row["task"]]


def summarise(rows: list[dict], passes: int) -> list[dict]:
    """One summary dict per (task, condition) present in `rows`, tasks then conditions in the usual order."""
    out = []
    for task, condition in _order(rows):
        group = [r for r in rows if r["task"] == task and r["condition"] == condition]
        complete = [r for r in group if r["status"] == "complete"]
        wins = sum(succeeded(r, passes) for r in group)
        lo, hi = wilson_interval(wins, len(group))
        summary = {
            "task": task, "condition": condition, "n": len(group), "complete": len(complete),
            "diverged": sum(r["status"] == "diverged" for r in group),
            "failed": sum(r["status"] == "failed" for r in group),
            "success_threshold": SUCCESS_THRESHOLD[task], "successes": wins, "success_rate": wins / len(group),
            "success_ci95": [lo, hi],
            "cleaned": [stats([r.get(f"pass{k}") for r in complete]) for k in range(1, passes + 1)],
            "cleaned_last_median_ci95": median_interval([r.get(f"pass{passes}") for r in complete]),
            "task_accuracy": (sum(bool(r["task_correct"]) for r in complete) / len(complete)) if complete else None,
            "episodes_with_arm_table_contact": sum((r["arm_table_contacts"] or 0) > 0 for r in complete),
            "not_complete": [{"seed": r["seed"], "status": r["status"], "error": r["error"]}
                             for r in sorted(group, key=lambda r: r["seed"]) if r["status"] != "complete"],
        }
        summary |= {name: stats([r.get(name) for r in complete]) for name in _METRICS}
        if any(r.get("placement") for r in group):  # both arms: where the dirt lay, and the arms' touches
            summary["arm_contacts"] = sum(r.get("arm_contacts") or 0 for r in complete)
            summary["by_placement"] = {place: _placement_summary([r for r in group if r.get("placement") == place], passes)
                                       for place in PLACEMENTS if any(r.get("placement") == place for r in group)}
        out.append(summary)
    return out


def _placement_summary(group: list[dict], passes: int) -> dict:
    wins = sum(succeeded(r, passes) for r in group)
    complete = [r for r in group if r["status"] == "complete"]
    return {"n": len(group), "successes": wins, "success_ci95": list(wilson_interval(wins, len(group))),
            "cleaned_last": stats([r.get(f"pass{passes}") for r in complete]),
            "arm_contacts": sum(r.get("arm_contacts") or 0 for r in complete)}


def _num(value, fmt: str = ".3f") -> str:
    return "–" if value is None else format(value, fmt)


def summary_markdown(summaries: list[dict], passes: int, command: str, note: str = "") -> str:
    """The Markdown page: the command on top, `note` (e.g. date and machine), the table, the failures."""
    lines = [f"`{command}`", ""]
    if note:
        lines += [note, ""]
    cleaned = [f"cleaned after pass {k}" for k in range(1, passes + 1)]
    head = ["task", "condition", "n", "successes (95 % CI)", *cleaned, "off table", "peak force (N)",
            "tracking RMS (mm)", "task accuracy", "diverged / failed"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in summaries:
        lo, hi = s["success_ci95"]
        cells = [s["task"], s["condition"], str(s["n"]),
                 f"{s['successes']} ({s['success_rate']:.0%}; {lo:.0%}–{hi:.0%})",
                 *(f"{_num(c['mean'])} ({_num(c['median'])})" for c in s["cleaned"]),
                 f"{_num(s['off_table']['mean'])} ({_num(s['off_table']['max'])})",
                 f"{_num(s['max_force_N']['median'], '.1f')} ({_num(s['max_force_N']['max'], '.1f')})",
                 f"{_num(s['tracking_rms_mm']['median'], '.2f')} ({_num(s['tracking_rms_mm']['max'], '.2f')})",
                 "–" if s["task_accuracy"] is None else f"{s['task_accuracy']:.0%}",
                 f"{s['diverged']} / {s['failed']}"]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", f"Success: a complete episode with at least {SUCCESS_THRESHOLD['wipe']:.0%} of the ink removed "
              f"(wipe) or {SUCCESS_THRESHOLD['sweep']:.0%} of the lentils in the bin (sweep) after pass {passes}; "
              "diverged and failed episodes count as unsuccessful. Cleaned fraction: mean (median); "
              "off table: mean (max); force and tracking: median (max); all over the complete episodes."]
    intervals = [f"{s['task']} / {s['condition']} {s['cleaned'][-1]['median']:.1%} "
                 f"({s['cleaned_last_median_ci95'][0]:.1%}–{s['cleaned_last_median_ci95'][1]:.1%})"
                 for s in summaries if s.get("cleaned_last_median_ci95")]
    if intervals:
        lines += ["", f"Median cleaned after pass {passes}, with its 95 % bootstrap interval (10 000 resamples of the "
                  "complete episodes, seeded): " + "; ".join(intervals) + "."]
    split = [s for s in summaries if s.get("by_placement")]
    if split:
        lines += ["", "By where the dirt lay (both arms):", "",
                  f"| task | condition | placement | n | successes (95 % CI) | cleaned after pass {passes}, median | arm contacts |",
                  "|---|---|---|---|---|---|---|"]
        for s in split:
            for place, p in s["by_placement"].items():
                lo, hi = p["success_ci95"]
                lines.append(f"| {s['task']} | {s['condition']} | {place} | {p['n']} | {p['successes']} ({lo:.0%}–{hi:.0%}) | "
                             f"{_num(p['cleaned_last']['median'])} | {p['arm_contacts']} |")
    failures = [(s, f) for s in summaries for f in s["not_complete"]]
    if failures:
        lines += ["", "Not complete:", ""]
        lines += [f"- {s['task']} / {s['condition']} / seed {f['seed']}: {f['status']} — {f['error'] or 'no message'}"
                  for s, f in failures]
    return "\n".join(lines) + "\n"


def cleaned_vs_pass_png(rows: list[dict], passes: int) -> bytes:
    """PNG: cleaned fraction vs pass, the median over complete episodes with its interquartile band, one
    line per condition (labelled with its seeds: rows may come from several campaigns), one panel per
    task."""
    from matplotlib.figure import Figure  # no pyplot: no global backend state

    groups = _order(rows)
    tasks = [t for t in TASK_ORDER if any(g[0] == t for g in groups)] or ["wipe"]
    fig = Figure(figsize=(4.2 * len(tasks), 3.4), layout="constrained")
    axes = fig.subplots(1, len(tasks), squeeze=False)[0]
    x = np.arange(1, passes + 1)
    conditions = list(dict.fromkeys(c for _, c in groups))  # one colour per condition in every panel
    for ax, task in zip(axes, tasks):
        lowest = SUCCESS_THRESHOLD[task]
        for condition in conditions:
            complete = [r for r in rows
                        if (r["task"], r["condition"]) == (task, condition) and r["status"] == "complete"]
            s = [stats([r.get(f"pass{k}") for r in complete]) for k in x]
            if not complete or any(v["median"] is None for v in s):
                continue
            median, q25, q75 = (np.array([v[q] for v in s]) for q in ("median", "q25", "q75"))
            colour = f"C{conditions.index(condition)}"
            seeds = [r["seed"] for r in complete]
            ax.errorbar(x, median, yerr=[median - q25, q75 - median], fmt="o-", color=colour, capsize=3,
                        label=f"{condition}, seeds {min(seeds)}–{max(seeds)} (n = {len(complete)})")
            ax.fill_between(x, q25, q75, color=colour, alpha=0.2, lw=0)
            lowest = min(lowest, float(q25.min()))
        threshold = SUCCESS_THRESHOLD[task]
        ax.axhline(threshold, color="grey", ls=":", lw=1)
        ax.annotate(f"success ≥ {threshold:.0%} after pass {passes}", (x[0], threshold), xytext=(0, 3),
                    textcoords="offset points", fontsize=7, color="grey")
        # From just under the lowest quartile shown: wipes end within a point of 100 %, a 0–1 axis hides them.
        bottom = max(0.0, np.floor((lowest - 0.02) * 20) / 20)
        ax.set(title=task, xlabel="pass", xticks=x, ylim=(bottom, 1.0 + 0.02 * (1.0 - bottom)),
               ylabel="ink removed" if task == "wipe" else "lentils in the bin")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="lower right", fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    return buf.getvalue()
