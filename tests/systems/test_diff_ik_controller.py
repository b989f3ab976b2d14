"""DiffIkController alone: inputs fixed step by step, the commanded angles' forward kinematics checked."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve
from pydrake.systems.analysis import Simulator

from icub_drake.robot.ik import PALM_DOWN, sponge_ik
from icub_drake.motion import min_jerk
from icub_drake.station import build_station, sponge_face_frame
from icub_drake.systems.diff_ik_controller import DiffIkController


@pytest.fixture(scope="module")
def arm(scenario):
    station = build_station(scenario, camera=False)
    return station, station.plant, sponge_face_frame(station), station.robot.arm_joints


def run_line(arm, start, end, duration, z):
    station, plant, face, joints = arm
    plant_context = plant.CreateDefaultContext()
    q0 = sponge_ik(plant, plant_context, face, joints, np.array([*start, z]))
    # The null space pulls towards the posture over the middle of the workspace, as in an episode.
    q_mid = sponge_ik(plant, plant_context, face, joints, np.array([-0.23, 0.14, z]))
    controller = DiffIkController(plant, joints, face, q0, q_nominal=q_mid)
    context = controller.CreateDefaultContext()
    controller.GetInputPort("cartesian").FixValue(context, [1.0])
    controller.GetInputPort("q_desired").FixValue(context, q0)
    simulator = Simulator(controller, context)
    errors, tilts = [], []
    dt = 0.01
    for k in range(int((duration + 0.5) / dt)):
        # The update at k·dt aims at where the sponge should be at the next tick; stepping to the middle
        # of the interval keeps float round-off from running the update twice or not at all.
        s = min_jerk((k + 1) * dt / duration)  # a human-like start and stop
        p = np.array([*(np.asarray(start) + s * (np.asarray(end) - start)), z])
        controller.GetInputPort("X_WE_desired").FixValue(context, RigidTransform(RotationMatrix(PALM_DOWN), p))
        simulator.AdvanceTo((k + 0.5) * dt)
        q = controller.GetOutputPort("position_commanded").Eval(context)
        plant.SetPositions(plant_context, q)
        X = face.CalcPoseInWorld(plant_context)
        errors.append(np.linalg.norm(X.translation() - p))
        tilts.append(np.degrees(np.arccos(np.clip(-X.rotation().matrix()[2, 2], -1, 1))))
        lo = np.array([j.position_lower_limit() for j in joints])
        hi = np.array([j.position_upper_limit() for j in joints])
        assert np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)
    return np.array(errors), np.array(tilts)


@pytest.mark.parametrize("start, end", [((-0.22, 0.04), (-0.22, 0.24)), ((-0.27, 0.06), (-0.19, 0.24)), ((-0.19, 0.06), (-0.27, 0.24))])
def test_tracks_a_straight_20_cm_line_at_table_height_within_3_mm(arm, scenario, start, end):
    length = np.linalg.norm(np.subtract(end, start))
    assert length == pytest.approx(0.2, abs=0.005)
    # Minimum jerk over the line peaks at 1.875× the mean speed: 0.12 m/s mean, 0.22 m/s peak.
    errors, tilts = run_line(arm, start, end, duration=length / 0.12, z=scenario.table.xyz[2])
    assert errors.max() < 3e-3, f"max tracking error {errors.max() * 1e3:.2f} mm"
    assert tilts.max() < 1.0


def test_joint_space_mode_follows_q_desired_and_blends_out_an_offset(arm):
    station, plant, face, joints = arm
    q0 = station.home_positions
    controller = DiffIkController(plant, joints, face, q0, blend=0.5)
    context = controller.CreateDefaultContext()
    controller.GetInputPort("X_WE_desired").FixValue(context, RigidTransform())
    controller.GetInputPort("q_desired").FixValue(context, q0)
    controller.GetInputPort("cartesian").FixValue(context, [0.0])
    simulator = Simulator(controller, context)
    simulator.AdvanceTo(0.1)
    np.testing.assert_allclose(controller.GetOutputPort("position_commanded").Eval(context), q0)
    # Pretend a Cartesian segment left the command elsewhere, then switch back to joint space.
    controller.set_command(context, q0 + 0.1)
    context.get_mutable_discrete_state_vector().SetAtIndex(3 * 7 + 1, 1.0)  # last mode: Cartesian
    simulator.AdvanceTo(0.11)
    first = controller.GetOutputPort("position_commanded").Eval(context)
    np.testing.assert_allclose(first, q0 + 0.1, atol=1e-3)  # no jump on the switch
    simulator.AdvanceTo(0.8)
    np.testing.assert_allclose(controller.GetOutputPort("position_commanded").Eval(context), q0, atol=1e-9)


def tilt_rad(X_WE: RigidTransform) -> float:
    """Angle between the sponge face's normal (+z of E) and straight down."""
    return float(np.arccos(np.clip(-X_WE.rotation().matrix()[2, 2], -1.0, 1.0)))


@pytest.mark.parametrize("axis", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], ids=["about_x", "about_y"])
def test_a_palm_tilted_by_a_tenth_of_a_radian_is_brought_palm_down_within_half_a_degree_in_half_a_second(arm, scenario, axis):
    # The lines above start palm-down, where the orientation error is nil: only a start away from it shows
    # that the tilt is fed back.
    station, plant, face, joints = arm
    plant_context = plant.CreateDefaultContext()
    p = np.array([-0.22, 0.14, scenario.table.xyz[2] + 0.02])  # 2 cm over the table, as before a touch-down
    plant.SetPositions(plant_context, sponge_ik(plant, plant_context, face, joints, p))
    # The same face centre and yaw, the palm exactly down (sponge_ik's is within 0.2°), then turned by
    # 0.1 rad about a horizontal axis of the world.
    x = face.CalcPoseInWorld(plant_context).rotation().matrix()[:, 0] * [1.0, 1.0, 0.0]
    x /= np.linalg.norm(x)
    R_flat = RotationMatrix(np.column_stack([x, np.cross([0.0, 0.0, -1.0], x), [0.0, 0.0, -1.0]]))
    R_tilted = RotationMatrix(AngleAxis(0.1, axis)) @ R_flat
    ik = InverseKinematics(plant, plant_context)
    ik.AddPositionConstraint(face, np.zeros(3), plant.world_frame(), p - 1e-4, p + 1e-4)
    ik.AddOrientationConstraint(plant.world_frame(), R_tilted, face, RotationMatrix(), 1e-4)
    result = Solve(ik.prog(), plant.GetPositions(plant_context))
    assert result.is_success()
    q_tilted = result.GetSolution(ik.q())
    plant.SetPositions(plant_context, q_tilted)
    assert tilt_rad(face.CalcPoseInWorld(plant_context)) == pytest.approx(0.1, abs=1e-3)

    # The null space pulls towards the start posture, as in an episode: towards the tilt, not away from it.
    controller = DiffIkController(plant, joints, face, q_tilted, q_nominal=q_tilted)
    context = controller.CreateDefaultContext()
    controller.GetInputPort("cartesian").FixValue(context, [1.0])
    controller.GetInputPort("q_desired").FixValue(context, q_tilted)
    controller.GetInputPort("X_WE_desired").FixValue(context, RigidTransform(RotationMatrix(PALM_DOWN), p))
    Simulator(controller, context).AdvanceTo(0.5)
    plant.SetPositions(plant_context, controller.GetOutputPort("position_commanded").Eval(context))
    X = face.CalcPoseInWorld(plant_context)
    assert np.degrees(tilt_rad(X)) < 0.5
    assert np.linalg.norm(X.translation() - p) < 1e-3
