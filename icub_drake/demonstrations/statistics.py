"""The statistics of a data set of demonstrations, from its records (pure numpy, a few seconds for 1000).

Counts per task and split, partly cleaned tables, contact-trajectory length (mean ± std), recording
duration, worst accepted tracking error, retries and failed attempts, the frames' positions (mean ± std
and range) and circular mean headings, the sweeps' stroke headings and drop points, and the lentils left
on the partly swept tables (and in their bins, where a dirt spec gives them). DATASET.md's table.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from icub_drake.dirt.spec import load_dirt_spec


def _circ_mean(theta: np.ndarray) -> tuple[float, float]:
    """(circular mean, resultant length) of angles (n,)."""
    z = np.exp(1j * np.asarray(theta)).mean()
    return float(np.angle(z)), float(abs(z))


def statistics_table(records: list[dict]) -> str:
    """Markdown: the records' counts per task and split, lengths, durations, tracking, retries, frame
    statistics, sweep headings and the lentils on partly swept tables (records as `load_dataset` gives)."""
    tasks = ("wipe", "sweep")
    by = {t: [r for r in records if r["task"] == t] for t in tasks}
    cols = [by["wipe"], by["sweep"], records]

    def row(name, f):
        return f"| {name} | " + " | ".join(f(rs) for rs in cols) + " |"

    def count(pred):
        return lambda rs: str(sum(pred(r) for r in rs))

    def mean_std(key, scale, unit):
        return lambda rs: f"{scale * np.mean([r[key] for r in rs]):.1f} ± {scale * np.std([r[key] for r in rs]):.1f} {unit}"

    lines = ["| | wipe | sweep | all |", "|---|---|---|---|",
             row("demonstrations", lambda rs: str(len(rs))),
             row("train / test", lambda rs: f"{sum(r['split'] == 'train' for r in rs)} / {sum(r['split'] == 'test' for r in rs)}"),
             row("Fig. 4 fit / val (of train)", lambda rs: f"{sum(r['fig4'] == 'fit' for r in rs)} / {sum(r['fig4'] == 'val' for r in rs)}"),
             row("partly cleaned tables", count(lambda r: r["partly_cleaned"])),
             row("contact-trajectory length, mean ± std", mean_std("length_m", 100, "cm")),
             row("recording duration, mean", lambda rs: f"{np.mean([r['duration_s'] for r in rs]):.1f} s"),
             row("max tracking error (accepted ≤ 4 mm)", lambda rs: f"{1e3 * max(r['tracking_error_m'] for r in rs):.2f} mm"),
             row("demos needing a retry", count(lambda r: r["attempts"] > 1)),
             row("failed attempts (rejected plans/recordings)", lambda rs: str(sum(len(r["failures"]) for r in rs)))]
    heading = np.array([r["teacher"]["heading"] for r in by["sweep"] if "heading" in r["teacher"]])
    if len(heading):
        drop = np.array([r["teacher"]["drop_y"] for r in by["sweep"] if "heading" in r["teacher"]])
        lines += ["", f"Sweep strokes: heading {np.degrees(heading).mean():.0f} ± {np.degrees(heading).std():.0f}° from "
                      f"straight towards the robot (range {np.degrees(heading).min():.0f}–{np.degrees(heading).max():.0f}°), "
                      f"ending at the edge at y {drop.mean():.3f} ± {drop.std():.3f} m."]
    specs = [load_dirt_spec(Path(r["folder"]) / "dirt.json") for r in by["sweep"] if r["partly_cleaned"]]
    if specs:
        n = np.array([len(s.lentils) for s in specs])
        b = np.array([0 if s.binned is None else len(s.binned) for s in specs])
        lines += ["", f"Lentils on the {len(n)} partly swept tables: median {np.median(n):.0f}, range {n.min()}–{n.max()}; "
                      f"{np.sum(n <= 8)} with 1–8, {np.sum(n <= 2)} with 1 or 2."
                      + (f" In their bins: median {np.median(b):.0f}, range {b.min()}–{b.max()}." if b.any() else "")]
    lines += ["", "Frame positions, mean ± std (m) [range], and circular mean heading (rad; resultant length):", "",
              "| frame | wipe x | wipe y | wipe θ | sweep x | sweep y | sweep θ |", "|---|---|---|---|---|---|---|"]
    for k, name in enumerate(("initial", "intermediate", "final")):
        cells = []
        for t in tasks:
            f = np.array([r["frames"][k] for r in by[t]])
            if not len(f):
                cells += ["—"] * 3
                continue
            for j in (0, 1):
                cells.append(f"{f[:, j].mean():.3f} ± {f[:, j].std():.3f} [{f[:, j].min():.3f}, {f[:, j].max():.3f}]")
            m, r = _circ_mean(f[:, 2])
            cells.append(f"{m:.2f} ({r:.2f})")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
