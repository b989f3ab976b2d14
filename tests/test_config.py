"""Strict scenario loading: every error names the key and what was expected."""

import dataclasses

import pytest
import yaml

from icub_drake.config import SCENARIO_DIR, ScenarioError, load_scenario, scenario_from_dict, scenario_to_dict


def write(tmp_path, data):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def default_dict():
    return scenario_to_dict(load_scenario("default"))


def default_with(path, value):
    """default.yaml's data with the key at `path` (a tuple of keys) set to `value`."""
    data = default_dict()
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return data


def test_every_shipped_scenario_loads_and_builds():
    from icub_drake.station import build_station

    names = sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))
    assert "default" in names
    for name in names:
        scenario = load_scenario(name)
        station = build_station(scenario, camera=False)
        assert station.plant.num_actuators() == 7 * len(scenario.arms)


def test_round_trip_through_yaml_is_exact(tmp_path):
    data = default_dict()
    again = load_scenario(write(tmp_path, data))
    assert scenario_to_dict(again) == data


def test_unknown_key_is_named(tmp_path):
    data = default_dict()
    data["contact"]["spnge_modulus"] = 1.0
    with pytest.raises(ScenarioError, match=r"unknown key contact\.'spnge_modulus'; expected one of"):
        load_scenario(write(tmp_path, data))


def test_unknown_top_level_key_is_named():
    with pytest.raises(ScenarioError, match=r"unknown key 'tabel'"):
        scenario_from_dict({"tabel": {}})


@pytest.mark.parametrize(
    "path, value, message",
    [
        (("contact", "time_step"), "fast", r"contact\.time_step: expected a number, got str 'fast'"),
        (("camera", "width"), 320.5, r"camera\.width: expected int, got float 320\.5"),
        (("camera", "distortion"), "yes", r"camera\.distortion: expected bool, got str 'yes'"),
        (("arm", "kp"), 40.0, r"arm\.kp: expected a list of float, got 40\.0"),
        (("table",), "table.urdf", r"table: expected a mapping for PlacementConfig"),
    ],
)
def test_wrong_type_is_named(tmp_path, path, value, message):
    with pytest.raises(ScenarioError, match=message):
        load_scenario(write(tmp_path, default_with(path, value)))


def test_missing_model_file_is_named(tmp_path):
    data = default_dict()
    data["bin"]["model"] = "models/urdf/no_such_bin.urdf"
    with pytest.raises(ScenarioError, match=r"bin\.model: model file 'models/urdf/no_such_bin\.urdf' not found"):
        load_scenario(write(tmp_path, data))


def test_semantic_errors_are_named():
    data = default_dict()
    data["arm"]["kp"] = [1.0, 2.0]
    with pytest.raises(ScenarioError, match=r"arm\.kp: expected 7 values"):
        scenario_from_dict(data)
    data = default_dict()
    data["contact"]["discrete_contact_approximation"] = "magic"
    with pytest.raises(ScenarioError, match=r"expected sap, lagged, similar or tamsi, got 'magic'"):
        scenario_from_dict(data)
    for damping in ([1.0] * 6, [1.0] * 6 + [-0.1]):
        data = default_dict()
        data["arm"]["joint_damping"] = damping
        with pytest.raises(ScenarioError, match=r"arm\.joint_damping: expected 7 values >= 0"):
            scenario_from_dict(data)
    data = default_dict()
    data["fixed_joints_deg"]["r_elbow"] = 10.0
    with pytest.raises(ScenarioError, match=r"fixed_joints_deg\.r_elbow: a right-arm joint cannot be fixed"):
        scenario_from_dict(data)


def test_joint_damping_overrides_the_urdfs_placeholder():
    from icub_drake.station import build_station

    assert load_scenario("soft_arm").arm.joint_damping == []  # the URDF's: 1 N·m·s/rad on every joint
    urdf = build_station(load_scenario("soft_arm"), camera=False).robot.arm_joints
    assert [j.default_damping() for j in urdf] == [1.0] * 7
    scenario = load_scenario("default")
    assert scenario.arm.joint_damping == [1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 0.3]
    joints = build_station(scenario, camera=False).robot.arm_joints
    assert [j.default_damping() for j in joints] == scenario.arm.joint_damping


def test_joint_errors_are_named_when_building():
    from icub_drake.station import build_station

    scenario = load_scenario("default")
    scenario.fixed_joints_deg["neck_pitch"] = -80.0
    with pytest.raises(ScenarioError, match=r"fixed_joints_deg\.neck_pitch: -80\.00° is outside the joint's limits \[-40\.00, 30\.00\]°"):
        build_station(scenario, camera=False)
    scenario = dataclasses.replace(load_scenario("default"), fixed_joints_deg={"nek_pitch": 0.0})
    with pytest.raises(ScenarioError, match=r"fixed_joints_deg\.nek_pitch: no such joint in iCubLisboa01"):
        build_station(scenario, camera=False)


def test_missing_scenario_and_bad_yaml_are_named(tmp_path):
    with pytest.raises(ScenarioError, match=r"scenario 'nowhere' not found .* known scenarios: \[.*'default'"):
        load_scenario("nowhere")
    bad = tmp_path / "bad.yaml"
    bad.write_text("contact: [unclosed")
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(bad)


def test_the_dataclass_defaults_are_default_yaml():
    """A key a file leaves out takes default.yaml's value, never an older arm's."""
    from icub_drake.config import Scenario

    assert scenario_to_dict(Scenario()) == default_dict()
    partial = scenario_from_dict({"contact": {"time_step": 0.001}})
    assert partial.arm == load_scenario("default").arm


@pytest.mark.parametrize(
    "path, value, message",
    [
        (("contact", "time_step"), 10.0, r"contact\.time_step: 10\.0 is out of range; expected a step in seconds in \[0\.0001, 0\.01\]"),
        (("contact", "time_step"), float("inf"), r"contact\.time_step: expected a finite number, got inf"),
        (("contact", "time_step"), 0.0, r"contact\.time_step: 0\.0 is out of range"),
        (("contact", "sponge_hydroelastic_modulus"), -1e4, r"contact\.sponge_hydroelastic_modulus: -10000\.0 is out of range; expected a modulus in Pa"),
        (("contact", "sponge_friction"), -0.5, r"contact\.sponge_friction: -0\.5 is out of range; expected a friction coefficient"),
        (("contact", "table_friction"), float("nan"), r"contact\.table_friction: expected a finite number, got nan"),
        (("contact", "sponge_hunt_crossley_dissipation"), -5.0, r"contact\.sponge_hunt_crossley_dissipation: -5\.0 is out of range"),
        (("camera", "fx"), -219.88, r"camera\.fx: -219\.88 is out of range; expected a focal length in pixels"),
        (("camera", "width"), 0, r"camera\.width: 0 is out of range; expected an image size in pixels"),
        (("camera", "cx"), 400.0, r"camera\.cx: 400\.0 is outside the image; expected a principal point in \(0, 320\)"),
        (("camera", "far"), 0.01, r"camera\.far: 0\.01; expected a clipping distance beyond camera\.near \(0\.02\)"),
        (("camera", "near"), 0.0, r"camera\.near: 0\.0 is out of range"),
        (("arm", "kp"), [240.0, 240.0, 180.0, -1.0, 36.0, 36.0, 36.0], r"arm\.kp\[3\] \(r_elbow\): -1\.0; expected a stiffness > 0"),
        (("arm", "kd"), [4.95, 4.95, 3.68, 3.68, 1.23, 1.23, -1.0], r"arm\.kd\[6\] \(r_wrist_yaw\): -1\.0; expected a damping >= 0"),
        (("arm", "home_deg"), [-95.0, 110.0, 0.0, float("nan"), 0.0, 0.0, 0.0], r"arm\.home_deg\[3\]: expected a finite number, got nan"),
        (("table", "xyz"), [-0.15, float("inf"), -0.03], r"table\.xyz\[1\]: expected a finite number, got inf"),
    ],
)
def test_values_out_of_their_physical_range_are_named(tmp_path, path, value, message):
    with pytest.raises(ScenarioError, match=message):
        load_scenario(write(tmp_path, default_with(path, value)))


def test_an_empty_file_and_a_repeated_key_are_refused(tmp_path):
    empty = tmp_path / "empty.yaml"
    empty.write_text("# nothing here\n")
    with pytest.raises(ScenarioError, match=r"empty\.yaml: the file is empty; expected a scenario mapping"):
        load_scenario(empty)
    twice = tmp_path / "twice.yaml"
    twice.write_text("contact:\n  time_step: 0.002\n  time_step: 0.004\n")
    with pytest.raises(ScenarioError, match=r"twice\.yaml: line 3: key 'time_step' appears twice in one mapping"):
        load_scenario(twice)
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    with pytest.raises(ScenarioError, match=r"not found"):
        load_scenario(folder)


def test_a_home_angle_outside_the_joints_limits_is_named_when_building():
    from icub_drake.station import build_station

    scenario = load_scenario("default")
    scenario.arm.home_deg[3] = 500.0
    with pytest.raises(ScenarioError, match=r"arm\.home_deg\[3\] \(r_elbow\): 500\.00° is outside the joint's limits \[[-\d.]+, [-\d.]+\]°"):
        build_station(scenario, camera=False)


@pytest.mark.parametrize("path, value", [(("table", "xyz"), [-0.15, 0.0, -0.045]), (("bin", "xyz"), [-0.12, 0.18, -0.025])])
def test_a_bin_whose_rim_stands_above_the_table_top_is_refused_naming_both_heights(tmp_path, path, value):
    # The table lowered 1.5 cm and not its bin (or the bin raised): swept lentils cannot fall in over its rim.
    data = default_with(path, value)
    rim, top = data["bin"]["xyz"][2], data["table"]["xyz"][2]
    with pytest.raises(ScenarioError, match=rf"bin.xyz: the bin's rim at z = {rim:g} m stands above the table top "
                                            rf"at z = {top:g} m \(table.xyz\)"):
        load_scenario(write(tmp_path, data))


def test_a_table_lowered_with_its_bin_is_accepted_as_moved_and_drawn_scenes_lower_them():
    from icub_drake.appearance import RANDOM_RANGES, episode_scene, moved

    default = load_scenario("default")
    lowest = RANDOM_RANGES["table_dz_m"][0]
    lower = scenario_from_dict(scenario_to_dict(moved(default, table_dz_m=lowest)))  # validated again
    assert lower.table.xyz[2] == pytest.approx(default.table.xyz[2] + lowest)
    for appearance in ("height", "all"):  # each drawn scene is validated as it is drawn
        tables = {episode_scene(default, appearance, seed).table.xyz[2] for seed in range(20)}
        assert len(tables) == 20 and min(tables) < default.table.xyz[2] + 0.7 * lowest


def test_a_higher_table_is_refused_unless_the_torso_leans_back_and_above_three_centimetres():
    from icub_drake.appearance import moved
    from icub_drake.config import DEFAULT_TABLE_Z, torso_pitch_for_table

    default = load_scenario("default")
    assert torso_pitch_for_table(DEFAULT_TABLE_Z - 0.02) == 0.0 and torso_pitch_for_table(DEFAULT_TABLE_Z) == 0.0
    assert torso_pitch_for_table(DEFAULT_TABLE_Z + 0.03) == pytest.approx(-7.5)
    data = scenario_to_dict(default)
    data["table"]["xyz"][2] += 0.03
    data["bin"]["xyz"][2] += 0.03
    with pytest.raises(ScenarioError, match=r"fixed_joints_deg\.torso_pitch: 0° on a table top 3\.0 cm above the default "
                                            r"\(table\.xyz z = 0 m\); expected -7\.5° or less"):
        scenario_from_dict(data)
    data["fixed_joints_deg"]["torso_pitch"] = -7.5
    assert scenario_from_dict(data).table.xyz[2] == pytest.approx(0.0)
    higher = moved(default, table_dz_m=0.03)  # moved leans the torso back as far as the height needs
    assert higher.fixed_joints_deg["torso_pitch"] == pytest.approx(-7.5)
    assert scenario_from_dict(scenario_to_dict(higher)).fixed_joints_deg["torso_pitch"] == pytest.approx(-7.5)
    back = moved(higher, table_dz_m=-0.05)  # and back upright on a lower one
    assert back.fixed_joints_deg["torso_pitch"] == pytest.approx(0.0, abs=1e-12)
    data["table"]["xyz"][2] += 0.01
    data["bin"]["xyz"][2] += 0.01
    data["fixed_joints_deg"]["torso_pitch"] = -10.0
    with pytest.raises(ScenarioError, match=r"table\.xyz: the top at z = 0\.01 m stands 4\.0 cm above the default "
                                            r"\(-0\.03 m\); expected at most 3 cm above it"):
        scenario_from_dict(data)
