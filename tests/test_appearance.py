"""Scenario appearance (textures, colours, lights, distractors) and the draws that randomise a scene:
checked like the rest of a scenario, rendered into the eye's image, seeded."""

import copy
import dataclasses

import numpy as np
import pytest

from icub_drake.appearance import (DISTRACTORS, FAMILIES, RANDOM, RANDOM_RANGES, ROOMS, TEXTURES, episode_scene, kelvin_rgb,
                                   light_point, light_points, parse_families, random_lights, randomize, recorded_scene,
                                   renderer_params, scene_record, table_light, texture_image)
from icub_drake.config import LightConfig, ScenarioError, load_scenario, scenario_from_dict, scenario_to_dict
from icub_drake.dirt.spec import DirtSpec, Scribble


def with_appearance(scenario, **appearance):
    data = scenario_to_dict(scenario)
    data["appearance"] = {**data["appearance"], **appearance}
    return scenario_from_dict(data)


@pytest.mark.parametrize("appearance, words", [
    ({"table_texture": "marble"}, "neither a built-in texture"),
    ({"texture_size_m": 0.0}, "appearance.texture_size_m: 0.0 is out of range"),
    ({"table_color": [1.0, 0.5]}, "expected 3 values (r, g, b)"),
    ({"lights": [{"type": "spot"}]}, "appearance.lights[0].type: 'spot'; expected directional or point"),
    ({"lights": [{"intensity": 20.0}]}, "appearance.lights[0].intensity: 20.0"),
    ({"lights": [{"direction": [0, 0, 0]}]}, "not all zero"),
    ({"distractors": [{"kind": "vase"}]}, "appearance.distractors[0].kind: 'vase'; expected one of cup, pen, book"),
    ({"distractors": [{"kind": "cup", "xy": [-0.22, 0.12]}]}, "where the arms work"),
    ({"distractors": [{"kind": "book", "xy": [-0.30, -0.55]}]}, "off the table top"),
    ({"distractors": [{"kind": "cup", "xy": [-0.40, -0.10]}, {"kind": "pen", "xy": [-0.42, -0.12]}]},
     "appearance.distractors[1].xy: [-0.42, -0.12] puts the pen into the cup"),
    ({"shadows": True}, "unknown key appearance.'shadows'"),
])
def test_bad_appearance_is_refused_naming_the_value(scenario, appearance, words):
    with pytest.raises(ScenarioError) as info:
        with_appearance(scenario, **appearance)
    assert words in str(info.value)


def test_where_both_arms_work_no_distractor_stands_in_the_left_arms_way(scenario):
    both = load_scenario("both_arms")
    left_cup = {"distractors": [{"kind": "cup", "xy": [-0.22, -0.12]}]}
    with_appearance(scenario, **left_cup)  # beside the right arm's strip: allowed
    with pytest.raises(ScenarioError, match=r"where the arms work \(x in \[-0.31, 0.0\], y in \[-0.33, 0.33\]\)"):
        with_appearance(both, **left_cup)
    drawn = [d for seed in range(20) for d in randomize(both, np.random.default_rng(seed), ("distractors",)).appearance.distractors]
    assert drawn and all(d.xy[0] < -0.31 or abs(d.xy[1]) > 0.33 for d in drawn)


@pytest.mark.parametrize("name", TEXTURES)
def test_built_in_textures_tile_without_a_seam_and_repeat_with_their_seed(name):
    image = texture_image(name, seed=3).astype(float)
    assert image.shape == (512, 512, 3) and image.std() > 3
    inner = np.abs(np.diff(image, axis=1)).mean()  # between neighbouring columns inside the image
    seam = np.abs(image[:, 0] - image[:, -1]).mean()  # across the edge where two tiles meet
    seam_y = np.abs(image[0] - image[-1]).mean()
    assert seam < 3 * inner + 2 and seam_y < 3 * np.abs(np.diff(image, axis=0)).mean() + 2, (seam, seam_y, inner)
    assert np.array_equal(texture_image(name, seed=3), texture_image(name, seed=3))


def test_draws_repeat_with_their_seed_stay_in_their_ranges_and_keep_to_their_families(scenario):
    a, b = randomize(scenario, np.random.default_rng(5)), randomize(scenario, np.random.default_rng(5))
    assert scenario_to_dict(a) == scenario_to_dict(b)
    for seed in range(30):
        scene = randomize(scenario, np.random.default_rng(seed))
        assert abs(scene.fixed_joints_deg["neck_pitch"] - scenario.fixed_joints_deg["neck_pitch"]) <= RANDOM_RANGES["neck_deg"]
        assert abs(scene.camera.eyes_tilt_deg - scenario.camera.eyes_tilt_deg) <= RANDOM_RANGES["eye_tilt_deg"]
        (light,) = scene.appearance.lights
        assert 0.5 <= light.intensity <= 1.5 and np.degrees(np.arccos(light.direction[2])) <= 45 + 1e-9
        assert len(scene.appearance.distractors) <= 2
        lights = randomize(scenario, np.random.default_rng(seed), ROOMS).appearance.lights
        assert 1 <= len(lights) <= 3 and all(light.frame == "world" and 0 < light.intensity <= 10 for light in lights)
    only_light = randomize(scenario, np.random.default_rng(1), ("light",))
    assert only_light.appearance.lights and not only_light.appearance.table_texture
    assert only_light.fixed_joints_deg == scenario.fixed_joints_deg and not only_light.appearance.distractors
    assert scenario.appearance == type(scenario.appearance)()  # the scenario itself untouched


def test_families_and_the_episode_scene(scenario):
    assert parse_families("appearance") == ("texture", "light", "distractors")
    assert parse_families("pose,texture") == ("texture", "pose") and parse_families("all") == (*RANDOM, "height")
    assert parse_families("random") == ("texture", "light", "distractors", "pose") and "height" in FAMILIES
    assert parse_families("rooms") == ("texture", "room", "distractors", "pose", "height") == ROOMS
    for text, words in (("colour", "expected families among"), ("heights", "expected families among"), (",", "at least one"),
                        ("light,room", "'light' and 'room' are two kinds of lighting"), ("rooms,light", "expected one of them")):
        with pytest.raises(ValueError, match=words):
            parse_families(text)
    with pytest.raises(ValueError, match=r"randomize: \['light', 'room'\]; 'light' and 'room'"):
        randomize(scenario, np.random.default_rng(0), ("light", "room"))
    assert episode_scene(scenario, "plain", 3) is scenario
    assert scenario_to_dict(episode_scene(scenario, "random", 3)) == scenario_to_dict(episode_scene(scenario, "random", 3))
    assert scenario_to_dict(episode_scene(scenario, "random", 3)) != scenario_to_dict(episode_scene(scenario, "random", 4))


def test_the_table_height_moves_the_top_and_the_bin_together_and_the_other_families_draw_as_before(scenario):
    lo, hi = RANDOM_RANGES["table_dz_m"]
    drops = []
    for seed in range(30):
        scene = randomize(scenario, np.random.default_rng(seed), ("pose", "height"))
        dz = scene.table.xyz[2] - scenario.table.xyz[2]
        assert lo <= dz <= hi and scene.bin.xyz[2] - scenario.bin.xyz[2] == pytest.approx(dz)
        assert scene.table.xyz[:2] == scenario.table.xyz[:2] and scene.bin.xyz[:2] == scenario.bin.xyz[:2]
        # The height is drawn after the rest: a seed's other draws are those without it.
        assert scene.fixed_joints_deg == randomize(scenario, np.random.default_rng(seed), ("pose",)).fixed_joints_deg
        drops.append(dz)
    assert min(drops) < -0.025 and max(drops) > -0.005
    assert randomize(scenario, np.random.default_rng(0), ("pose",)).table.xyz == scenario.table.xyz


def test_higher_tables_are_the_lower_ones_mirrored_upwards_with_the_torso_leaning_back(scenario):
    from icub_drake.config import torso_pitch_for_table

    assert parse_families("higher") == ("height", "higher") == parse_families("height,higher")
    lo, _ = RANDOM_RANGES["table_dz_m"]
    lifts = []
    for seed in range(40):
        lower = randomize(scenario, np.random.default_rng(seed), ("pose", "height"))
        either = randomize(scenario, np.random.default_rng(seed), ("pose", "height", "higher"))
        drop, dz = (s.table.xyz[2] - scenario.table.xyz[2] for s in (lower, either))
        # The same draw, raised instead of lowered at even odds: the lower tables' draws stay as they were.
        assert dz == pytest.approx(drop) or dz == pytest.approx(-drop)
        assert either.bin.xyz[2] - scenario.bin.xyz[2] == pytest.approx(dz)
        assert either.fixed_joints_deg["torso_pitch"] == pytest.approx(torso_pitch_for_table(either.table.xyz[2]))
        assert {k: v for k, v in either.fixed_joints_deg.items() if k != "torso_pitch"} == \
            {k: v for k, v in lower.fixed_joints_deg.items() if k != "torso_pitch"}
        lifts.append(dz)
    assert min(lifts) < 0.7 * lo and max(lifts) > -0.7 * lo and lo <= min(lifts) and max(lifts) <= -lo
    record = scene_record(either, ("height", "higher"))
    assert recorded_scene(scenario, record).fixed_joints_deg["torso_pitch"] == either.fixed_joints_deg["torso_pitch"]


def elevation_deg(light, scenario):
    """Where a drawn light comes from, in degrees above the table's horizon seen from its `light_point`."""
    to_light = np.asarray(light.position) - light_point(scenario) if light.type == "point" else -np.asarray(light.direction)
    return np.degrees(np.arcsin(to_light[2] / np.linalg.norm(to_light)))


def test_drawn_lights_are_a_rooms_one_to_three_of_both_kinds_from_every_side_warm_to_cold(scenario):
    R = RANDOM_RANGES
    blue_over_red = lambda color: color[2] / color[0]  # noqa: E731 rises with the colour temperature
    warmest, coldest = blue_over_red(kelvin_rgb(R["room_kelvin"][0])), blue_over_red(kelvin_rgb(R["room_kelvin"][1]))
    counts, kinds, sides, colours, exposures = set(), set(), set(), [], []
    points = light_points(scenario)
    for seed in range(300):
        lights = random_lights(np.random.default_rng(seed), scenario)
        counts.add(len(lights))
        for light in lights:
            kinds.add(light.type)
            assert light.frame == "world" and 0 < light.intensity <= 10, light
            lo, hi = R["lamp_elevation_deg" if light.type == "point" else "light_elevation_deg"]
            assert lo - 1e-9 <= elevation_deg(light, scenario) <= hi + 1e-9, (seed, light)
            if light.type == "point":
                distance = np.linalg.norm(np.asarray(light.position) - light_point(scenario))
                assert R["lamp_distance_m"][0] - 1e-9 <= distance <= R["lamp_distance_m"][1] + 1e-9, (seed, light)
                toward = np.asarray(light.position) - light_point(scenario)
            else:
                toward = -np.asarray(light.direction)
            # Behind the robot (+x), on its right (+y), beyond the table (−x), on its left (−y).
            sides.add(int(np.round(np.arctan2(toward[1], toward[0]) / (np.pi / 2))) % 4)
            assert max(light.color) == pytest.approx(1.0) and warmest - 1e-9 <= blue_over_red(light.color) <= coldest + 1e-9
            colours.append(blue_over_red(light.color))
        exposures.append(table_light(lights, points).max())
    assert counts == {1, 2, 3} and kinds == {"directional", "point"} and sides == {0, 1, 2, 3}
    assert min(colours) < blue_over_red(kelvin_rgb(3000)) and max(colours) > blue_over_red(kelvin_rgb(6500))
    assert R["light_exposure"][0] - 1e-9 <= min(exposures) and max(exposures) <= R["light_exposure"][1] + 1e-9
    again = random_lights(np.random.default_rng(7), scenario)
    assert again == random_lights(np.random.default_rng(7), scenario) != random_lights(np.random.default_rng(8), scenario)


def test_the_light_on_the_table_is_the_sum_of_each_lights_intensity_colour_and_cosine(scenario):
    above = LightConfig(direction=[0, 0, -1], intensity=0.5, color=[1.0, 0.5, 0.25])
    slant = LightConfig(direction=[0, -1, -1], intensity=1.0)
    points = light_points(scenario)
    assert np.allclose(table_light([above], points), [0.5, 0.25, 0.125])
    assert np.allclose(table_light([above, slant], points), 0.5 * np.array([1.0, 0.5, 0.25]) + np.sqrt(0.5))
    lamp = LightConfig(type="point", position=list(light_point(scenario) + [0, 0, 1]))
    assert table_light([lamp], light_point(scenario))[0] == pytest.approx([1, 1, 1])
    with pytest.raises(ValueError, match="a light in the 'camera' frame; expected world-frame lights"):
        table_light([LightConfig(frame="camera")], points)


def table_luma(image, mask):
    """The median luma of `image`'s `mask` pixels and the share of them with a channel at 255."""
    return float(np.median(image[mask].astype(float) @ [0.299, 0.587, 0.114])), float((image[mask] == 255).any(-1).mean())


def test_under_drawn_lights_the_table_is_neither_black_nor_saturated(scenario):
    from icub_drake.clean_table import CleanTableCheck

    mask = CleanTableCheck(scenario).mask  # the top the arm cleans
    default, clipped = table_luma(eye(scenario), mask)
    assert 200 < default < 235 and clipped == 0
    for seed in range(5):  # seed 3: a warm lamp low on the robot's left, the darkest of seeds 0-39
        scene = episode_scene(scenario, "room", seed)
        median, clipped = table_luma(eye(scene), mask)
        assert 0.5 * default <= median <= 1.5 * default and clipped == 0, (seed, median, default, scene.appearance.lights)


def test_a_drawn_scene_s_record_gives_back_its_lights(scenario):
    import json

    scene = randomize(scenario, np.random.default_rng(4), ROOMS)
    record = json.loads(json.dumps(scene_record(scene, ROOMS)))  # as a demo.json holds it
    assert record["families"] == list(ROOMS) and {light.type for light in scene.appearance.lights} == {"point", "directional"}
    again = scenario_from_dict({**scenario_to_dict(scenario), "appearance": record["appearance"]})
    assert again.appearance == scene.appearance
    fields = ("type", "frame", "direction", "position", "intensity", "color")
    drawn, rebuilt = renderer_params(scene).lights, renderer_params(again).lights
    assert [[np.asarray(getattr(light, f)).tolist() for f in fields] for light in drawn] == \
           [[np.asarray(getattr(light, f)).tolist() for f in fields] for light in rebuilt]


def test_the_warm_side_light_scene_is_the_whole_table_on_a_checked_cloth_under_a_warm_low_light_from_the_right():
    from icub_drake.clean_table import CleanTableCheck
    from icub_drake.dirt.spec import Workspace

    scene, both = load_scenario("warm_side_light"), load_scenario("both_arms")
    assert {k: v for k, v in scenario_to_dict(scene).items() if k not in ("name", "appearance")} == \
           {k: v for k, v in scenario_to_dict(both).items() if k not in ("name", "appearance")}
    (light,) = scene.appearance.lights
    assert scene.appearance.table_texture == "cloth" and light.frame == "world" and light.type == "directional"
    assert light.direction[1] < 0 and elevation_deg(light, scene) == pytest.approx(30, abs=0.1)  # from +y: the right
    assert light.color == pytest.approx(kelvin_rgb(3000), abs=1e-3)
    image = eye(scene).astype(float)
    table = image[CleanTableCheck(scene, Workspace(x=(-0.29, -0.155), y=(-0.27, 0.27))).mask]
    assert table[:, 0].mean() > table[:, 2].mean() + 50  # the gingham's white and blue turned orange and grey


def test_warm_light_is_red_and_daylight_white():
    warm, day = kelvin_rgb(3000), kelvin_rgb(6600)
    assert warm[0] == 1.0 and warm[2] < 0.7 and min(day) > 0.95


def red_pixels(rgb):
    r, g, b = (rgb[..., i].astype(int) for i in range(3))
    return int(((r > g + 60) & (r > b + 60)).sum())


def eye(scenario, spec=None):
    from icub_drake.eye_view import EyeView

    return EyeView(scenario, lentil_pool=0).render(spec)


def test_the_eye_sees_the_texture_the_distractors_and_the_ink_on_them(scenario, tmp_path):
    import cv2

    scribble = DirtSpec("wipe", scribble=Scribble((np.array([[-0.25, 0.08], [-0.22, 0.12], [-0.20, 0.18]]),), 0.006))
    plain = eye(scenario).astype(int)
    # A user's own picture (a check of 2 cm squares, blue and yellow), given by path.
    check = ((np.indices((200, 200)).sum(0) // 20) % 2).astype(bool)
    picture = np.where(check[..., None], [40, 200, 230], [200, 120, 40]).astype(np.uint8)  # BGR
    cv2.imwrite(str(tmp_path / "check.png"), picture)
    textured = with_appearance(scenario, table_texture=str(tmp_path / "check.png"), texture_size_m=0.04)
    seen = eye(textured).astype(int)
    table = plain.sum(-1) > 600  # the white top in the plain image
    assert np.abs(seen - plain)[table].mean() > 40  # the top shows the picture
    assert seen[table][:, 2].std() > 40  # both colours of the check
    for rows in (slice(60, 100), slice(150, 200)):  # repeated over the whole top, near and far
        assert seen[rows, 100:250, 2].std() > 10, rows  # a texture stretched or clamped would be flat
    assert red_pixels(eye(textured, scribble)) > red_pixels(seen) + 100  # the marker shows on the picture
    with_cup = with_appearance(scenario, distractors=[{"kind": "cup", "xy": [-0.32, -0.08]}])
    assert np.abs(eye(with_cup).astype(int) - plain).sum(-1).astype(bool).sum() > 300
    lit = with_appearance(scenario, lights=[{"type": "directional", "frame": "camera", "direction": [0, 0, 1],
                                            "intensity": 0.5, "color": [1.0, 1.0, 1.0]}])
    assert eye(lit)[table].mean() < plain[table].mean() - 20  # half the light: a darker table


def test_scenario_yaml_round_trips_an_appearance(scenario):
    scene = randomize(scenario, np.random.default_rng(2))
    again = scenario_from_dict(copy.deepcopy(scenario_to_dict(scene)))
    assert dataclasses.asdict(again) == dataclasses.asdict(scene)
    assert set(DISTRACTORS) == {"cup", "pen", "book"}
