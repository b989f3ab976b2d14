"""Where a sweep's tracking error in contact comes from: the first pass, split along the path.

    .venv/bin/python experiments/sweeping/sweep_tracking.py --seeds 0,1,2

The campaign's tracking figure is the RMS over a pass's contact samples of |face centre − set-point|
(`episode._tracking_sample`). For the first pass of each seed (the sweep dirt of `sample_dirt`, the
teacher's frames, the shipped TP-GMMs; `sweep_diagnosis.first_pass`) this splits those samples into
the stroke towards the edge, the slide along it (set-point within 1 cm of the path's edge-most x) and the
lift-off the model ends with (path above the table), and the error into x, y and z (and the mean x
error: negative = the face lags behind the set-point towards the edge), and the share of samples with a
wrist actuator (prosup, pitch, yaw: 0.45, 0.65, 0.65 N·m in the URDF) at its effort limit; and what holds
the face up: its height above the table top (negative: pressed into the foam), the sponge–table normal
force and the lentils under the face (13 × 5 cm). Prints Markdown.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import warnings

import numpy as np

from icub_drake.campaign.seeds import parse_seeds

from sweep_diagnosis import first_pass

PARTS = ("stroke", "slide", "lift-off")


def track(seed: int, scenario: str = "default") -> dict:
    """Per contact sample of pass 1: part (str), error (3,) in m, set-point (3,)."""
    from icub_drake.episode import PassRecord, _contact_sample
    from icub_drake.station import sponge_face_frame

    rows = []

    def watch(episode, context):
        plant, face = episode.station.plant, sponge_face_frame(episode.station)
        source = episode.source
        table_z = episode.station.scenario.table.xyz[2]
        wrists = [plant.GetJointActuatorByName(f"{j.name()}_motor") for j in episode.station.robot.arm_joints[4:]]
        actuation = plant.get_net_actuation_output_port()

        plant_context = plant.GetMyContextFromRoot(context)

        def on_sample(t):
            plan = source.plan(source.GetMyContextFromRoot(context))
            if not plan.in_contact(t):  # pass 1 starts at t = 0
                return
            # Copies: Eval hands back the cached RigidTransform, which the next step overwrites in place.
            desired = np.array(episode.diagram.GetOutputPort("trajectory_source.X_WE_desired").Eval(context).translation())
            actual = np.array(face.CalcPoseInWorld(plant_context).translation())
            u = actuation.Eval(plant_context)
            saturated = any(abs(u[int(a.input_start())]) >= 0.99 * a.effort_limit() for a in wrists)
            record = PassRecord(frames=[], task="sweep")
            _contact_sample(episode, context, record)
            X = face.CalcPoseInWorld(plant_context)
            poses = episode.diagram.GetOutputPort("plant.body_poses").Eval(context)
            lentils = np.array([poses[int(b.index())].translation() for b in episode.station.lentils])
            local = (lentils - X.translation()) @ X.rotation().matrix()
            under = int(np.count_nonzero((np.abs(local[:, 0]) < 0.025) & (np.abs(local[:, 1]) < 0.065)))
            rows.append((t, plan, desired, actual, saturated, actual[2] - table_z, record.forces[0], under))

        return on_sample

    first_pass(seed, watch=watch, scenario=scenario)
    plan = rows[0][1]
    edge_x = plan.path_W[plan.contact > 0.99, 0].max()
    out = {"part": [], "error": [], "desired": [], "wrist_saturated": [], "height": [], "force": [], "under": []}
    for t, _, desired, actual, saturated, height, force, under in rows:
        s = np.clip((t - plan.t_path) / plan.path_duration, 0.0, 1.0)
        k = min(int(round(s * (len(plan.path_W) - 1))), len(plan.path_W) - 1)  # nearest path index (timing eased)
        lifted = plan.contact[k] < 0.99
        part = "lift-off" if lifted else ("slide" if desired[0] > edge_x - 0.01 else "stroke")
        out["part"].append(part)
        out["error"].append(actual - desired)
        out["desired"].append(desired)
        out["wrist_saturated"].append(saturated)
        out["height"].append(height)
        out["force"].append(force)
        out["under"].append(under)
    return {k: np.array(v) for k, v in out.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0,1,2")
    parser.add_argument("--scenario", default="default", help="a scenario name or YAML path (e.g. other arm gains)")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    print(f"`experiments/sweeping/sweep_tracking.py --seeds {args.seeds} --scenario {args.scenario}` — {platform.platform()}, Python {platform.python_version()}, "
          f"{os.cpu_count()} cores, {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC\n")
    print("| seed | part | samples | RMS (mm) | RMS x / y / z (mm) | mean x error (mm) | set-point x, mean (m) | max (mm) | a wrist at its effort limit "
          "| face above the table, mean (mm) | sponge on the table, mean (N) | lentils under the face, mean |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|")
    for seed in parse_seeds(args.seeds):
        r = track(seed, args.scenario)
        e = 1e3 * r["error"]
        for part in ("all",) + PARTS:
            sel = np.ones(len(e), bool) if part == "all" else r["part"] == part
            if not sel.any():
                continue
            n = np.linalg.norm(e[sel], axis=1)
            xyz = " / ".join(f"{np.sqrt(np.mean(e[sel, j] ** 2)):.2f}" for j in range(3))
            print(f"| {seed} | {part} | {sel.sum()} | {np.sqrt(np.mean(n ** 2)):.2f} | {xyz} | {e[sel, 0].mean():+.2f} | "
                  f"{r['desired'][sel, 0].mean():.3f} | {n.max():.2f} | {100 * r['wrist_saturated'][sel].mean():.0f} % | "
                  f"{1e3 * r['height'][sel].mean():+.2f} | {r['force'][sel].mean():.2f} | {r['under'][sel].mean():.1f} |")


if __name__ == "__main__":
    main()
