"""Choose the discrete contact approximation and time step by measurement.

The sponge is pressed with 5 N and slid 12 cm across the table at 5 cm/s (a wiping stroke). For each
approximation (SAP, lagged) and time step we record, during the slide: the mean normal force against
the commanded 5 N, the friction force against mu * normal (the sponge slides, so Coulomb says they are
equal), the contact patch as a fraction of the sponge face, and the real-time factor.

    .venv/bin/python benchmarks/bench_contact_solver.py [--out benchmarks/contact_solver_results.md]
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import tempfile
import time

import numpy as np
from pydrake.systems.analysis import Simulator

from icub_drake.config import load_scenario
from icub_drake.robot.press_motion import (
    SPONGE_FACE_AREA,
    contact_summary,
    motion_diagram,
    press_and_slide,
    start_context,
)
from icub_drake.station import build_station

PRESS_N = 5.0
START, END = [-0.22, 0.06, -0.03], [-0.22, 0.18, -0.03]


def measure(approximation: str, time_step: float) -> dict:
    scenario = load_scenario()
    scenario.contact.discrete_contact_approximation = approximation
    scenario.contact.time_step = time_step
    station = build_station(scenario, camera=False)
    motion = press_and_slide(station, station.plant.CreateDefaultContext(), START, END, PRESS_N)
    diagram, sub = motion_diagram(station, motion)
    context = start_context(diagram, station, motion)
    sub_context = sub.GetMyContextFromRoot(context)
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    # The slide runs between the end of the settle and the final settle (see press_and_slide).
    t_slide0, t_end = 0.3 + 1.5 + 0.5, motion.q.end_time() - 0.5
    normal, friction, area = [], [], []
    wall = time.perf_counter()
    t = 0.0
    while t < motion.q.end_time() - 1e-9:
        t = min(t + 0.01, motion.q.end_time())
        simulator.AdvanceTo(t)
        if t_slide0 + 0.3 <= t <= t_end:  # skip the slide's start (stiction to sliding)
            f, a = contact_summary(sub.GetOutputPort("plant.contact_results").Eval(sub_context))
            normal.append(abs(f[2]))
            friction.append(np.hypot(f[0], f[1]))
            area.append(a / SPONGE_FACE_AREA)
    wall = time.perf_counter() - wall
    # Drake's combination of the two surfaces' coefficients.
    m1, m2 = scenario.contact.sponge_friction, scenario.contact.table_friction
    mu = 2 * m1 * m2 / (m1 + m2)
    return {
        "approximation": approximation,
        "time_step": time_step,
        "normal_N": float(np.mean(normal)),
        "friction_over_mu_normal": float(np.mean(friction) / (mu * np.mean(normal))),
        "patch_fraction": float(np.mean(area)),
        "realtime_factor": motion.q.end_time() / wall,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="benchmarks/contact_solver_results.md")
    args = parser.parse_args()
    rows = [measure(a, dt) for a in ("sap", "lagged") for dt in (0.001, 0.002, 0.005)]
    lines = [
        f"Measured {datetime.date.today()} on {platform.machine()} with {os.cpu_count()} cores "
        f"({platform.processor() or platform.platform()}), command `.venv/bin/python benchmarks/bench_contact_solver.py`.",
        f"Press {PRESS_N} N, slide 12 cm at 5 cm/s; means over the slide.",
        "",
        "| approximation | time step (ms) | normal force (N) | friction / (mu * normal) | patch / face | real-time factor |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['approximation']} | {r['time_step'] * 1e3:g} | {r['normal_N']:.2f} | "
                     f"{r['friction_over_mu_normal']:.2f} | {r['patch_fraction']:.2f} | {r['realtime_factor']:.2f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(args.out)), suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
