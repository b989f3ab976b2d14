"""Recording plans through diff IK: limits honoured, mm tracking, frames at the contact ends."""

import numpy as np
import pytest

from icub_drake.demonstrations.recording import TRACKING_TOL, Recorder, RecordingError, postprocess
from icub_drake.demonstrations.teacher import Teacher, covered_fraction
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.robot.diff_ik import ARM_VELOCITY_LIMIT


@pytest.fixture(scope="module")
def recorder(scenario):
    return Recorder(scenario)


@pytest.fixture(scope="module")
def recordings(recorder):
    out = []
    z = recorder.table_z
    for seed, task in enumerate(["wipe", "sweep"] * 3):
        rng = np.random.default_rng(100 + seed)
        spec = sample_dirt(rng, task)
        for scale in (1.0, 0.7, 0.5):
            try:
                out.append((spec, recorder.record(Teacher(z, scale).plan(spec, rng))))
                break
            except (RecordingError, ValueError):  # refused plan or too fast: slower / next draw
                continue
    assert len(out) >= 5
    return out


def test_motion_honours_limits_and_tracks(recorder, recordings):
    lo, hi = recorder.ik.q_limits
    for _, rec in recordings:
        assert np.all(rec.q >= lo - 1e-5) and np.all(rec.q <= hi + 1e-5)
        assert np.abs(np.diff(rec.q, axis=0)).max() / 0.02 <= ARM_VELOCITY_LIMIT * 1.001
        assert rec.tracking_error <= TRACKING_TOL
        assert np.allclose(np.diff(rec.times), 0.02)
        assert np.allclose(rec.q[0], recorder.q_home) and np.allclose(rec.q[-1], recorder.q_home)
        assert np.allclose(np.linalg.norm(rec.X_hand[:, 3:], axis=1), 1.0)


def test_recorded_wipes_cover_their_scribble(recorder, recordings):
    z = recorder.table_z
    for spec, rec in recordings:
        if spec.task == "wipe":
            flat = rec.p_face[:, 2] - z <= 1e-3
            assert covered_fraction(spec.points(), rec.p_face[:, :2], rec.yaw, flat) >= 0.9


def test_postprocess_frames_at_contact_ends(recorder, recordings):
    z = recorder.table_z
    for _, rec in recordings:
        X, poses = postprocess(rec, z)
        assert X.shape == (200, 4)
        contact = np.flatnonzero(rec.p_face[:, 2] - z <= 0.01)
        assert np.linalg.norm(poses[0, :2] - rec.p_face[contact[0], :2]) < 1e-6
        assert np.linalg.norm(poses[2, :2] - rec.p_face[contact[-1], :2]) < 1e-6
        # The first contact lies on the glide, within 3 cm of where the sponge lands flat.
        flat = np.flatnonzero(rec.p_face[:, 2] - z <= 1e-4)
        assert np.linalg.norm(poses[0, :2] - rec.p_face[flat[0], :2]) < 0.03


def test_unreachable_plan_is_rejected(recorder):
    from icub_drake.demonstrations.teacher import Plan, Segment, _line

    p0, p1 = np.array([-0.22, 0.1, recorder.table_z + 0.03]), np.array([-0.05, 0.1, recorder.table_z + 0.03])
    plan = Plan("wipe", [Segment("air", 0.5, _line(p0, p1), p1)], recorder.table_z, 1.5, 1.5)
    with pytest.raises(RecordingError, match="tracking error|no flat sponge posture|no solution"):
        recorder.record(plan)


def test_a_recorder_moved_to_a_lower_table_records_as_one_built_for_it(recorder, scenario):
    import copy

    lower = copy.deepcopy(scenario)
    lower.table.xyz = [*lower.table.xyz[:2], lower.table.xyz[2] - 0.02]
    lower.bin.xyz = [*lower.bin.xyz[:2], lower.bin.xyz[2] - 0.02]
    lower.fixed_joints_deg["neck_yaw"] = lower.fixed_joints_deg.get("neck_yaw", 0.0) + 2.0  # the head: no matter
    moved, built = recorder.on_table(lower), Recorder(lower)
    assert moved.plant is recorder.plant and moved.table_z == built.table_z == lower.table.xyz[2]
    assert recorder.table_z == scenario.table.xyz[2]  # the original stays on its own table
    rng = np.random.default_rng(7)
    plan = Teacher(lower.table.xyz[2], 1.0).plan(sample_dirt(rng, "wipe"), rng)
    a, b = moved.record(plan), built.record(plan)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.p_face, b.p_face)
    leaned = copy.deepcopy(scenario)  # a higher table's leaned torso moves the shoulders: built anew for it
    leaned.fixed_joints_deg["torso_pitch"] = -5.0
    on_leaned = recorder.on_table(leaned)
    assert on_leaned.plant is not recorder.plant and on_leaned.scenario is leaned
    from icub_drake.robot.ik import sponge_fk

    home = [sponge_fk(r.plant, r.face, r.joints)(r.q_home) for r in (recorder, on_leaned)]
    assert np.linalg.norm(home[1] - home[0]) > 0.01  # the same angles, the hand elsewhere
    other_arm = copy.deepcopy(scenario)
    other_arm.arm.kp = [2 * k for k in other_arm.arm.kp]
    with pytest.raises(ValueError, match="moves the arm; expected another table"):
        recorder.on_table(other_arm)
