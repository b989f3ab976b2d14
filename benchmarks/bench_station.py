"""Real-time factor of the station with the arm wiping in contact, without and with the camera at 10 Hz.

The arm hovers, presses the sponge with 5 N and slides it 12 cm at 5 cm/s (scripted set-points and
feedforward, see `icub_drake.robot.press_motion`) over a table with a sampled scribble on it (TableDirt
wipes it; the camera draws it). The real-time factor is simulated time over wall
time, for the contact phase alone and for the whole motion, best of `--repeats` runs (the machine is
shared; the best run is the least disturbed).

    .venv/bin/python benchmarks/bench_station.py [--repeats 3] [--out benchmarks/station_results.md]
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import time

import numpy as np
from pydrake.systems.analysis import Simulator

from icub_drake.config import load_scenario
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.io import write_atomic
from icub_drake.robot.press_motion import motion_diagram, press_and_slide, start_context
from icub_drake.station import build_station, set_dirt

START, END = [-0.22, 0.06, -0.03], [-0.22, 0.18, -0.03]
SCRIBBLE = sample_dirt(np.random.default_rng(0), "wipe")
T_CONTACT = 0.3 + 0.8 * 1.5  # touch-down time of press_and_slide's defaults


def measure(camera_period: float | None) -> tuple[float, float, float]:
    scenario = load_scenario()
    station = build_station(scenario, camera=camera_period is not None)
    motion = press_and_slide(station, station.plant.CreateDefaultContext(), START, END, 5.0)
    diagram, _ = motion_diagram(station, motion, camera_period=camera_period)
    context = start_context(diagram, station, motion)
    set_dirt(station, context, SCRIBBLE)  # ink on the table, so the camera composites it as when wiping
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    t0 = time.perf_counter()
    simulator.AdvanceTo(T_CONTACT)
    t1 = time.perf_counter()
    simulator.AdvanceTo(motion.q.end_time())
    t2 = time.perf_counter()
    contact_rtf = (motion.q.end_time() - T_CONTACT) / (t2 - t1)
    return contact_rtf, motion.q.end_time() / (t2 - t0), motion.q.end_time()


def frame_cost_ms(distortion: bool, n: int = 20) -> float:
    """Median wall time (ms) of one colour frame, the arm moved a little between frames."""
    import numpy as np

    scenario = load_scenario()
    scenario.camera.distortion = distortion
    station = build_station(scenario)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    set_dirt(station, context, SCRIBBLE)
    port = diagram.GetOutputPort("camera.rgb_image")
    port.Eval(context)  # the first render sets VTK up
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    times = []
    for i in range(n):
        station.plant.SetPositions(plant_context, station.home_positions + 1e-3 * (i + 1))
        t = time.perf_counter()
        port.Eval(context)
        times.append(time.perf_counter() - t)
    return 1e3 * float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", default="benchmarks/station_results.md")
    args = parser.parse_args()
    scenario = load_scenario()
    lines = [
        f"Measured {datetime.date.today()} on {platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, command `.venv/bin/python benchmarks/bench_station.py`; "
        f"time step {scenario.contact.time_step * 1e3:g} ms, {scenario.contact.discrete_contact_approximation}, "
        f"best of {args.repeats}.",
        "",
        "| configuration | real-time factor in contact | real-time factor, whole motion | simulated (s) |",
        "|---|---|---|---|",
    ]
    for label, period in (("no camera", None), ("camera at 10 Hz (320x240, distorted)", 0.1)):
        runs = [measure(period) for _ in range(args.repeats)]
        best = max(runs, key=lambda r: r[0])
        lines.append(f"| {label} | {best[0]:.2f} | {best[1]:.2f} | {best[2]:.1f} |")
    lines += ["", "| colour frame | ms (median of 20) |", "|---|---|"]
    for label, distortion in (("distorted (484x404 render + remap)", True), ("undistorted (320x240 render)", False)):
        lines.append(f"| {label} | {frame_cost_ms(distortion):.1f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    write_atomic(args.out, text)


if __name__ == "__main__":
    main()
