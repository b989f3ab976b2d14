"""`CanonicalView`: a table point seen from another head pose or over another table height lands where the
default head sees it; the default view is the image itself; bad input is refused."""

import numpy as np
import pytest

from icub_drake.config import Scenario, load_scenario
from icub_drake.appearance import moved, recorded_scene
from icub_drake.perception.canonical_view import CanonicalView
from icub_drake.robot.eye_camera import eye_pose, project


def _moved(scenario, pitch=0.0, yaw=0.0, tilt=0.0, dz=0.0):
    return moved(scenario, neck_pitch_deg=pitch, neck_yaw_deg=yaw, eyes_tilt_deg=tilt, table_dz_m=dz)


def _pixels(scenario, xy):
    """Where `scenario`'s eye sees the table points xy (n, 2): pixels (n, 2)."""
    X = eye_pose(scenario)
    p_W = np.column_stack([xy, np.full(len(xy), scenario.table.xyz[2])])
    c = scenario.camera
    return project((p_W - X[:3, 3]) @ X[:3, :3], c.fx, c.fy, c.cx, c.cy, c.k1, c.k2)


def test_the_default_scenario_is_the_reference_and_its_image_is_returned_as_it_is():
    default = load_scenario()
    assert np.array_equal(eye_pose(default), eye_pose(Scenario())) and default.table.xyz == Scenario().table.xyz
    view = CanonicalView.of(default)
    image = np.random.default_rng(0).integers(0, 256, (240, 320, 3), dtype=np.uint8)
    assert view.identity and view(image) is image


@pytest.mark.parametrize("move", [dict(pitch=3.0, yaw=-3.0, tilt=2.0), dict(dz=-0.03), dict(pitch=-3.0, yaw=3.0, tilt=-2.0, dz=0.03)])
def test_a_table_point_is_moved_to_where_the_default_head_sees_it(move):
    reference = load_scenario()
    scene = _moved(reference, **move)
    view = CanonicalView.of(scene)
    assert not view.identity
    # Table points over the workspace: where the reference sees each, the map must sample the moved camera's
    # image where the moved camera sees the same (x, y) on its own table top.
    xy = np.stack(np.meshgrid(np.linspace(-0.35, -0.15, 5), np.linspace(0.0, 0.3, 7)), -1).reshape(-1, 2)
    seen_ref, seen_moved = _pixels(reference, xy), _pixels(scene, xy)
    inside = (seen_ref[:, 0] > 1) & (seen_ref[:, 0] < 318) & (seen_ref[:, 1] > 1) & (seen_ref[:, 1] < 238)
    assert inside.sum() >= 20
    u, v = seen_ref[inside].T
    sampled = np.column_stack([_bilinear(view.map_x, u, v), _bilinear(view.map_y, u, v)])
    assert np.abs(sampled - seen_moved[inside]).max() < 0.05  # pixels
    assert np.abs(seen_ref - seen_moved)[inside].max() > 3  # the move did move them


def _bilinear(grid, u, v):
    u0, v0 = np.floor(u).astype(int), np.floor(v).astype(int)
    a, b = u - u0, v - v0
    return ((1 - a) * (1 - b) * grid[v0, u0] + a * (1 - b) * grid[v0, u0 + 1]
            + (1 - a) * b * grid[v0 + 1, u0] + a * b * grid[v0 + 1, u0 + 1])


def test_the_recorded_scene_of_a_demonstration_gives_back_its_head_pose_and_table():
    from icub_drake.appearance import randomize, scene_record

    base = load_scenario()
    scene = randomize(base, np.random.default_rng(4), ("pose", "height"))
    again = recorded_scene(base, scene_record(scene, ("pose", "height")))
    assert np.allclose(eye_pose(again), eye_pose(scene)) and again.table.xyz[2] == scene.table.xyz[2]
    assert recorded_scene(base, None) is base


def test_bad_images_and_poses_are_refused():
    view = CanonicalView.of(_moved(load_scenario(), pitch=2.0))
    with pytest.raises(ValueError, match=r"shape \(240, 320\).*expected \(240, 320, 3\) uint8"):
        view(np.zeros((240, 320), np.uint8))
    with pytest.raises(ValueError, match="float32"):
        view(np.zeros((240, 320, 3), np.float32))
    with pytest.raises(ValueError, match=r"X_WC has shape \(3, 3\)"):
        CanonicalView(Scenario().camera, np.eye(3), -0.03, np.eye(4), -0.03)


def test_through_the_canonical_view_the_network_reads_a_turned_head_over_a_lower_table_as_the_default_head():
    """The corner of the randomised ranges (neck pitch +3°, yaw −3°, eyes +2°, table 3 cm lower): the frames
    the shipped network reads there are those it reads from the default head, within 1.5 cm."""
    from icub_drake.dirt.sampling import episode_dirt
    from icub_drake.estimators import ViewedNetwork, make_estimator
    from icub_drake.eye_view import EyeView

    reference = load_scenario()
    scene = _moved(reference, pitch=3.0, yaw=-3.0, tilt=2.0, dz=-0.03)
    seen_ref, seen = EyeView(reference), EyeView(scene)
    canonical, _ = make_estimator("cnn", "wipe", scene, 0, task_per_look=True)
    camera, _ = make_estimator("cnn", "wipe", scene, 0, task_per_look=True, view="camera")
    default, _ = make_estimator("cnn", "wipe", reference, 0, task_per_look=True)
    assert isinstance(canonical, ViewedNetwork) and not isinstance(camera, ViewedNetwork)
    off = {"canonical": [], "camera": []}
    for task in ("wipe", "sweep"):
        for seed in (100, 101, 102, 103):
            spec = episode_dirt(task, seed=seed)
            _, f0 = default(seen_ref.render(spec))
            image = seen.render(spec)
            for name, reader in (("canonical", canonical), ("camera", camera)):
                read, frames = reader(image)
                assert read == task, (name, task, seed)
                off[name].append(np.linalg.norm(frames[:, :2] - f0[:, :2], axis=1).mean())
    # Measured: canonical 0.3–1.0 cm, mean 0.65 cm; the camera's image as it is 2.1–5.6 cm, mean 3.9 cm.
    assert max(off["canonical"]) < 0.015, np.round(off["canonical"], 3)
    assert np.mean(off["camera"]) > 2 * np.mean(off["canonical"]), (np.round(off["camera"], 3), np.round(off["canonical"], 3))


def test_make_estimator_refuses_an_unknown_view():
    from icub_drake.estimators import make_estimator

    with pytest.raises(ValueError, match="view = 'eye'; expected one of canonical, camera"):
        make_estimator("cnn", "wipe", load_scenario(), 0, view="eye")
