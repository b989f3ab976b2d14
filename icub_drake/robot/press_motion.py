"""Scripted arm motions that press the sponge on the table: set-point and feedforward trajectories.

A press of F newtons is commanded as the iCub's impedance interface would: the feedforward torque
τ = Jᵀ·(0, 0, −F) at the sponge face, plus position set-points that sink the face by the compression the
sponge takes under F (F·h / (E·A), Drake's linear box pressure field), so that at rest the PD term is
nearly zero and the contact force is the commanded one. The press ramps in with the descent and out
with the lift, so the arm is never pushed down in the air.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.trajectories import PiecewisePolynomial

from icub_drake.robot.ik import sponge_ik

SPONGE_FACE_AREA = 0.13 * 0.05  # m², the 13 × 5 cm working face
SPONGE_FIELD_DEPTH = 0.025  # m, half the smallest box dimension: where Drake's pressure field peaks


def sponge_compression(press_N: float, modulus: float) -> float:
    """Compression (m) of the sponge face pressed flat with `press_N` newtons."""
    return press_N * SPONGE_FIELD_DEPTH / (modulus * SPONGE_FACE_AREA)


@dataclass
class PressMotion:
    """Trajectories to feed ``right_arm.position_commanded`` and ``right_arm.torque_feedforward``."""

    q: PiecewisePolynomial  # (7,) rad
    tau: PiecewisePolynomial  # (7,) N·m
    q_start: np.ndarray  # (7,) where the arm should start


def press_motion(station, plant_context, times: np.ndarray, path_W: np.ndarray, press: np.ndarray) -> PressMotion:
    """Set-points that move the sponge face along `path_W` while pressing with `press` newtons.

    times: (n_steps,) s, increasing; path_W: (n_steps, 3) face-centre targets at zero compression;
    press: (n_steps,) N, the normal force wanted at each knot (0 in the air).
    """
    times, path_W, press = np.asarray(times, float), np.asarray(path_W, float), np.asarray(press, float)
    n = len(times)
    if path_W.shape != (n, 3) or press.shape != (n,):
        raise ValueError(f"path_W {path_W.shape} and press {press.shape} must be ({n}, 3) and ({n},) like times")
    plant = station.plant
    face = station.plant.GetFrameByName("sponge_face", station.robot.tool_instance)
    joints = station.robot.arm_joints
    cols = [j.velocity_start() for j in joints]
    modulus = station.scenario.contact.sponge_hydroelastic_modulus
    qs, taus, q = [], [], None
    for p_W, f in zip(path_W, press):
        sink = np.array([0.0, 0.0, sponge_compression(f, modulus)])
        q = sponge_ik(plant, plant_context, face, joints, p_W - sink, q_seed=q)
        for joint, qi in zip(joints, q):
            joint.set_angle(plant_context, qi)
        J = plant.CalcJacobianTranslationalVelocity(
            plant_context, JacobianWrtVariable.kV, face, np.zeros(3), plant.world_frame(), plant.world_frame()
        )[:, cols]
        qs.append(q)
        taus.append(J.T @ np.array([0.0, 0.0, -f]))
    return PressMotion(
        q=PiecewisePolynomial.FirstOrderHold(times, np.array(qs).T),
        tau=PiecewisePolynomial.FirstOrderHold(times, np.array(taus).T),
        q_start=qs[0],
    )


def press_and_slide(station, plant_context, start_W, end_W, press_N: float, *, hover=0.01, descend_s=1.5,
                    settle_s=0.5, slide_speed=0.05, dt=0.05) -> PressMotion:
    """Hover `hover` m above `start_W`, descend slowly into a `press_N` press, slide to `end_W`, stay.

    The slow descent matters: friction locks in whatever lateral tracking error the arm has when the
    face lands, and that error biases the normal force (≈ 13 % at 2 N after a 1.5 s descent).
    """
    start_W, end_W = np.asarray(start_W, float), np.asarray(end_W, float)
    up = np.array([0.0, 0.0, hover])
    slide_s = np.linalg.norm(end_W - start_W) / slide_speed
    # Touch down with no press, then sink into it over the last fifth of the descent.
    t_touch, t_pressed = 0.3 + 0.8 * descend_s, 0.3 + descend_s
    knots = [(0.0, start_W + up, 0.0), (0.3, start_W + up, 0.0), (t_touch, start_W, 0.0),
             (t_pressed, start_W, press_N), (t_pressed + settle_s, start_W, press_N)]
    t_slide = knots[-1][0]
    n_slide = int(np.ceil(slide_s / dt))  # 0 for a press in place
    for k in range(1, n_slide + 1):
        s = k / n_slide
        knots.append((t_slide + s * slide_s, start_W + s * (end_W - start_W), press_N))
    knots.append((knots[-1][0] + settle_s, end_W, press_N))
    # Resample the descent so that the set-points follow a vertical line, not a joint-space chord.
    times, path, press = [], [], []
    for (t0, p0, f0), (t1, p1, f1) in zip(knots[:-1], knots[1:]):
        m = max(1, int(np.ceil((t1 - t0) / dt)))
        for s in np.arange(m) / m:
            times.append(t0 + s * (t1 - t0))
            path.append(p0 + s * (p1 - p0))
            press.append(f0 + s * (f1 - f0))
    times.append(knots[-1][0])
    path.append(knots[-1][1])
    press.append(knots[-1][2])
    return press_motion(station, plant_context, np.array(times), np.array(path), np.array(press))


def motion_diagram(station, motion: PressMotion, camera_period: float | None = None):
    """A diagram of the station driven by `motion`; returns (diagram, station subsystem).

    With `camera_period` (s) the camera image is sampled by a zero-order hold at that period, so it is
    rendered as often as a perception loop at that rate would. The arm's initial angles are set in a
    context by `start_context(diagram, station, motion)`.
    """
    from pydrake.common.value import Value
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import TrajectorySource, ZeroOrderHold
    from pydrake.systems.sensors import ImageRgba8U

    from icub_drake.config import require_one_arm

    require_one_arm(station.scenario, "motion_diagram")
    builder = DiagramBuilder()
    sub = builder.AddSystem(station.diagram)
    q_src = builder.AddNamedSystem("q_setpoints", TrajectorySource(motion.q))
    tau_src = builder.AddNamedSystem("press_feedforward", TrajectorySource(motion.tau))
    builder.Connect(q_src.get_output_port(), sub.GetInputPort("right_arm.position_commanded"))
    builder.Connect(tau_src.get_output_port(), sub.GetInputPort("right_arm.torque_feedforward"))
    if camera_period is not None:
        cam = station.scenario.camera
        hold = builder.AddNamedSystem("camera_sampler", ZeroOrderHold(camera_period, Value(ImageRgba8U(cam.width, cam.height))))
        builder.Connect(sub.GetOutputPort("camera.rgb_image"), hold.get_input_port())
    diagram = builder.Build()
    diagram.set_name("press_motion")
    return diagram, sub


def start_context(diagram, station, motion: PressMotion):
    """A context of `diagram` with the arm at `motion.q_start` and at rest."""
    context = diagram.CreateDefaultContext()
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    for joint, q in zip(station.robot.arm_joints, motion.q_start):
        joint.set_angle(plant_context, q)
    return context


def contact_summary(contact_results) -> tuple[np.ndarray, float]:
    """Total hydroelastic contact force (3,) N on the first body of each pair, and patch area m²."""
    force, area = np.zeros(3), 0.0
    for i in range(contact_results.num_hydroelastic_contacts()):
        info = contact_results.hydroelastic_contact_info(i)
        force += info.F_Ac_W().translational()
        area += info.contact_surface().total_area()
    return force, area
