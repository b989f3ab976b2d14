"""The typed scenario: everything a station is built from, loaded strictly from YAML.

Strict means: an unknown or repeated key, a value of the wrong type, a number that is not finite or out
of its physical range, an empty file or a model file that does not exist fails with a `ScenarioError`
naming the key path (``table.model``), the value and what was expected. Joint angles are checked against
the robot model's limits when the station is built. A key a file leaves out takes the value of
`models/scenarios/default.yaml` (the dataclass defaults below are that file's). Model paths are relative
to `DATA_ROOT` (the checkout's root, or the installed package: where `models/` lies) unless absolute.
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml



def _data_root() -> Path:
    """The folder that holds `models/`: the package itself when installed from a wheel (which ships
    `models/` as `icub_drake/models`), else the checkout the package lies in."""
    package = Path(str(importlib.resources.files("icub_drake")))
    return package if (package / "models" / "scenarios").is_dir() else package.parent


REPO_ROOT = Path(__file__).resolve().parents[1]  # the checkout, where there is one (its git commit)
DATA_ROOT = _data_root()
SCENARIO_DIR = DATA_ROOT / "models" / "scenarios"
# The shipped models (their card: models/estimator/README.md).
DEFAULT_CHECKPOINT = DATA_ROOT / "models" / "estimator" / "default.safetensors"
WHOLE_TABLE_CHECKPOINT = DATA_ROOT / "models" / "estimator" / "whole_table.safetensors"
DEFAULT_TPGMM = DATA_ROOT / "models" / "estimator" / "tpgmm.npz"

RIGHT_ARM_JOINTS = (
    "r_shoulder_pitch",
    "r_shoulder_roll",
    "r_shoulder_yaw",
    "r_elbow",
    "r_wrist_prosup",
    "r_wrist_pitch",
    "r_wrist_yaw",
)
# The iCub's arms mirror each other through the root's x-z plane with the same joint angles (the left
# shoulder's pitch and yaw axes are the right's, mirrored; tests/test_two_arms.py measures it).
LEFT_ARM_JOINTS = tuple("l_" + name[2:] for name in RIGHT_ARM_JOINTS)
ARM_JOINTS = {"right": RIGHT_ARM_JOINTS, "left": LEFT_ARM_JOINTS}
ARMS = tuple(ARM_JOINTS)
ARM_KEYS = {"right": "arm", "left": "left_arm"}  # each arm's section of a scenario
# The arms a scenario may put to work: the right (the paper's station), or the right and then the left,
# which takes its turn after the right's where their paths would meet.
ARM_SETS = (["right"], ["right", "left"])


def default_checkpoint(scenario: "Scenario") -> Path:
    """The shipped network for `scenario`: the whole table's where both arms work (it reads each arm's half,
    stumps cut at the middle included), else the right arm's strip's."""
    return WHOLE_TABLE_CHECKPOINT if scenario.both_arms else DEFAULT_CHECKPOINT


def require_one_arm(scenario: "Scenario", what: str) -> None:
    """A ScenarioError naming `what` when both of the scenario's arms work: for what serves the right arm only."""
    if scenario.both_arms:
        raise ScenarioError(f"{what} serves the right arm only; scenario {scenario.name!r} works arms {scenario.arms}")


def check_arm(side: str) -> str:
    """`side` when it names an arm; else a ValueError naming it."""
    if side not in ARMS:
        raise ValueError(f"arm {side!r}; expected one of {list(ARMS)}")
    return side


# The table top's height (m, root frame) of the default scenario, where the shipped demonstrations were
# made: the height their TP-GMMs' root frame knows (`TpGmrTrajectorySource`'s `demo_table_z`).
DEFAULT_TABLE_Z = -0.03
# On a table higher than the default the flat sponge no longer reaches the front edge, where sweeps end
# (the elbow at its 106° limit: a stroke lagged its set-point by 33 mm at +3 cm). Leaning the torso back
# by 2.5° per centimetre of lift moves the shoulders back and up and gives it back: 384-385 of the 385
# points of the reach map and 13-14 of its 14 front-edge points stay flat-reachable at +1, +2 and +3 cm
# (experiments/reach/higher_tables.py). The eye leans with the torso and, the table being nearer, sees
# it much as before; the canonical view carries the rest. Past +3 cm the lean would cost the far row.
TORSO_LEAN_DEG_PER_M = 250.0
MAX_TABLE_LIFT = 0.03


def torso_pitch_for_table(table_z: float) -> float:
    """The torso pitch (degrees, negative leans back) the arms need on a table top at `table_z` (m, root
    frame): 0 on the default table and lower ones, back by `TORSO_LEAN_DEG_PER_M` per metre above it."""
    return -TORSO_LEAN_DEG_PER_M * max(0.0, table_z - DEFAULT_TABLE_Z)


class ScenarioError(ValueError):
    """A scenario file or dict that does not describe a valid station."""


@dataclass
class CameraConfig:
    """The right-eye camera: iKin v2 eye chain pose, Lisbon calibration at 320×240."""

    width: int = 320
    height: int = 240
    fx: float = 219.88
    fy: float = 220.363
    cx: float = 167.297
    cy: float = 125.909
    k1: float = -0.387
    k2: float = 0.116
    distortion: bool = True
    eyes_tilt_deg: float = -28.0
    eyes_version_deg: float = 0.0
    eyes_vergence_deg: float = 0.0
    forward_offset: float = 0.035
    near: float = 0.02
    far: float = 3.0


@dataclass
class ContactConfig:
    """Sponge–table contact and the discrete solver (see BENCHMARKS.md for the measurement)."""

    time_step: float = 0.002
    discrete_contact_approximation: str = "lagged"
    sponge_hydroelastic_modulus: float = 1.0e4
    sponge_hunt_crossley_dissipation: float = 5.0
    sponge_friction: float = 1.0
    table_friction: float = 0.3


@dataclass
class ArmConfig:
    """PD gains of an arm's 7 actuators (iCub position-control mode) and its home pose, in degrees.

    The defaults are the right arm's; the left arm's joints mirror the right's at equal angles, so the
    same numbers make it the right arm's mirror image."""

    kp: list[float] = field(default_factory=lambda: [240.0, 240.0, 180.0, 180.0, 36.0, 36.0, 36.0])
    kd: list[float] = field(default_factory=lambda: [4.95, 4.95, 3.68, 3.68, 1.23, 1.23, 1.23])
    home_deg: list[float] = field(default_factory=lambda: [-95.0, 110.0, 0.0, 20.0, 0.0, 0.0, 0.0])
    gravity_compensation: bool = True
    # Viscous damping of the 7 joints, N·m·s/rad; empty: the URDF's (icub-models gives every joint 1, with a
    # velocity limit of 100 rad/s: placeholders). The motor must overcome it, so at the wrist (0.45–0.65 N·m)
    # it caps the speed near 0.5 rad/s (experiments/sweeping/sweep_tracking.md).
    joint_damping: list[float] = field(default_factory=lambda: [1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 0.3])


@dataclass
class PlacementConfig:
    """A project-authored model and where it stands in the root frame (x, y, z in metres)."""

    model: str = ""
    xyz: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])


@dataclass
class LightConfig:
    """A light of the cameras' renderer: `type` "directional" (shining along `direction`) or "point" (at
    `position`, m), both in `frame` ("world", the root frame, or "camera": x right, y down, z along the
    optical axis, moving with each camera); `intensity` (1 = the default headlight's), `color` (r, g, b in [0, 1])."""

    type: str = "directional"
    frame: str = "world"
    direction: list[float] = field(default_factory=lambda: [0.0, 0.0, -1.0])
    position: list[float] = field(default_factory=lambda: [0.0, 0.0, 1.0])
    intensity: float = 1.0
    color: list[float] = field(default_factory=lambda: [1.0, 1.0, 1.0])


@dataclass
class DistractorConfig:
    """An everyday object standing on the table, seen and not touched: `kind` (one of
    `appearance.DISTRACTORS`), its centre `xy` on the table (m, root frame), its turn `yaw_deg`."""

    kind: str = "cup"
    xy: list[float] = field(default_factory=lambda: [-0.32, -0.06])
    yaw_deg: float = 0.0


@dataclass
class AppearanceConfig:
    """How the scene looks to the cameras; every default is the plain table of the paper.

    `table_texture`: "" (the model's white), a built-in name (`appearance.TEXTURES`) or the path of an RGB
    image, tiled over the table top in squares of `texture_size_m`; `table_color`: (r, g, b) in [0, 1] that
    the top (or its texture) is multiplied by, empty for none; `lights`: the renderer's lights, empty for
    its default headlight; `distractors`: objects on the table, outside where the arm reaches."""

    table_texture: str = ""
    texture_size_m: float = 0.2
    table_color: list[float] = field(default_factory=list)
    lights: list[LightConfig] = field(default_factory=list)
    distractors: list[DistractorConfig] = field(default_factory=list)


@dataclass
class Scenario:
    """A station: the robot, its fixed pose, the scene and the contact model."""

    name: str = "default"
    robot: str = "iCubLisboa01"
    # The arms that work ("right", "left"): each is position-controlled and carries a sponge; an arm not
    # named hangs welded at its zero pose.
    arms: list[str] = field(default_factory=lambda: ["right"])
    # Every joint except the working arms' is welded at this pose (degrees); unnamed joints at zero.
    fixed_joints_deg: dict[str, float] = field(
        default_factory=lambda: {"torso_pitch": 0.0, "torso_roll": 0.0, "torso_yaw": 0.0,
                                 "neck_pitch": -35.0, "neck_roll": 0.0, "neck_yaw": -10.0}
    )
    arm: ArmConfig = field(default_factory=ArmConfig)  # the right arm
    left_arm: ArmConfig = field(default_factory=ArmConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    contact: ContactConfig = field(default_factory=ContactConfig)
    table: PlacementConfig = field(default_factory=lambda: PlacementConfig("models/urdf/table.urdf", [-0.15, 0.0, DEFAULT_TABLE_Z]))
    bin: PlacementConfig = field(default_factory=lambda: PlacementConfig("models/urdf/bin.urdf", [-0.12, 0.18, -0.04]))
    # The tool is welded to r_hand_dh_frame as its URDF frame says, so it has a model and no placement.
    tool_model: str = "models/urdf/sponge_tool.urdf"
    lentil_model: str = "models/urdf/lentil.urdf"
    appearance: AppearanceConfig = field(default_factory=AppearanceConfig)

    def arm_config(self, side: str) -> ArmConfig:
        """The `ArmConfig` of arm `side` ("right" or "left")."""
        return getattr(self, ARM_KEYS[check_arm(side)])

    @property
    def both_arms(self) -> bool:
        """Whether the left arm works beside the right (the whole table)."""
        return len(self.arms) > 1

    def model_path(self, relative: str) -> Path:
        path = Path(relative)
        return path if path.is_absolute() else DATA_ROOT / path


def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp))


def _convert(value, tp, where: str):
    """Check `value` against the annotation `tp` and convert it (ints are accepted as floats)."""
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ScenarioError(f"{where}: expected a mapping for {tp.__name__}, got {type(value).__name__} {value!r}")
        return _build(tp, value, where)
    if origin is list:
        (item_tp,) = typing.get_args(tp)
        if not isinstance(value, list):
            raise ScenarioError(f"{where}: expected a list of {_type_name(item_tp)}, got {value!r}")
        return [_convert(v, item_tp, f"{where}[{i}]") for i, v in enumerate(value)]
    if origin is dict:
        key_tp, val_tp = typing.get_args(tp)
        if not isinstance(value, dict):
            raise ScenarioError(f"{where}: expected a mapping of {_type_name(key_tp)} to {_type_name(val_tp)}, got {value!r}")
        return {_convert(k, key_tp, f"{where} key"): _convert(v, val_tp, f"{where}.{k}") for k, v in value.items()}
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(f"{where}: expected a number, got {type(value).__name__} {value!r}")
        if not math.isfinite(value):
            raise ScenarioError(f"{where}: expected a finite number, got {value!r}")
        return float(value)
    if tp in (int, str, bool):
        if type(value) is not tp:
            raise ScenarioError(f"{where}: expected {tp.__name__}, got {type(value).__name__} {value!r}")
        return value
    raise TypeError(f"unsupported scenario field type {tp!r} at {where}")


def _build(cls, data: dict, where: str):
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        prefix = f"{where}." if where else ""
        raise ScenarioError(f"unknown key {prefix}{unknown[0]!r}; expected one of {sorted(names)}")
    kwargs = {k: _convert(v, hints[k], f"{where}.{k}" if where else k) for k, v in data.items()}
    return cls(**kwargs)


# The ranges a value must lie in, (low, high, what it is): beyond them the model is not what it
# describes (a time step past 10 ms loses the sponge's contact, one under 0.1 ms only costs time; foams
# and rubbers span 1 kPa to 100 MPa; friction coefficients of real surfaces lie below 2).
_RANGES = {
    "contact.time_step": (1e-4, 0.01, "a step in seconds"),
    "contact.sponge_hydroelastic_modulus": (1e3, 1e8, "a modulus in Pa"),
    "contact.sponge_hunt_crossley_dissipation": (0.0, 100.0, "a dissipation in s/m"),
    "contact.sponge_friction": (0.01, 2.0, "a friction coefficient"),
    "contact.table_friction": (0.01, 2.0, "a friction coefficient"),
    "camera.fx": (1.0, 1e5, "a focal length in pixels"),
    "camera.fy": (1.0, 1e5, "a focal length in pixels"),
    "camera.near": (1e-4, 1.0, "a clipping distance in m"),
    "camera.forward_offset": (0.0, 0.2, "an offset in m"),
}


def _lookup(scenario: Scenario, key: str):
    value = scenario
    for part in key.split("."):
        value = getattr(value, part)
    return value


def _check_arm(arm: ArmConfig, key: str, joints: tuple[str, ...]) -> None:
    n = len(joints)
    for name in ("kp", "kd", "home_deg"):
        values = getattr(arm, name)
        if len(values) != n:
            raise ScenarioError(f"{key}.{name}: expected {n} values (one per arm joint), got {len(values)}")
    for i, (kp, kd) in enumerate(zip(arm.kp, arm.kd)):
        if not kp > 0:
            raise ScenarioError(f"{key}.kp[{i}] ({joints[i]}): {kp!r}; expected a stiffness > 0 N·m/rad")
        if not kd >= 0:
            raise ScenarioError(f"{key}.kd[{i}] ({joints[i]}): {kd!r}; expected a damping >= 0 N·m·s/rad")
    if arm.joint_damping and (len(arm.joint_damping) != n or min(arm.joint_damping) < 0):
        raise ScenarioError(f"{key}.joint_damping: expected {n} values >= 0 N·m·s/rad (or none: the URDF's), got {arm.joint_damping}")


def validate(scenario: Scenario) -> Scenario:
    """Semantic checks that types alone cannot express; returns the scenario."""
    for key, (low, high, what) in _RANGES.items():
        value = _lookup(scenario, key)
        if not low <= value <= high:
            raise ScenarioError(f"{key}: {value!r} is out of range; expected {what} in [{low:g}, {high:g}]")
    cam = scenario.camera
    for key, size in (("width", cam.width), ("height", cam.height)):
        if not 16 <= size <= 4096:
            raise ScenarioError(f"camera.{key}: {size!r} is out of range; expected an image size in pixels in [16, 4096]")
    for key, c, size in (("cx", cam.cx, cam.width), ("cy", cam.cy, cam.height)):
        if not 0 < c < size:
            raise ScenarioError(f"camera.{key}: {c!r} is outside the image; expected a principal point in (0, {size})")
    # The iCub head's ranges: eye tilt −35…15°, the right eye's pan (version − vergence / 2) ±50°.
    if not -35.0 <= cam.eyes_tilt_deg <= 15.0:
        raise ScenarioError(f"camera.eyes_tilt_deg: {cam.eyes_tilt_deg!r} is out of range; expected the iCub's eye "
                            f"tilt in [-35, 15] degrees")
    if not 0.0 <= cam.eyes_vergence_deg <= 90.0:
        raise ScenarioError(f"camera.eyes_vergence_deg: {cam.eyes_vergence_deg!r} is out of range; expected [0, 90] degrees")
    pan = cam.eyes_version_deg - cam.eyes_vergence_deg / 2
    if not -50.0 <= pan <= 50.0:
        raise ScenarioError(f"camera.eyes_version_deg: {cam.eyes_version_deg!r} with vergence {cam.eyes_vergence_deg!r} "
                            f"turns the right eye by {pan:g}°; expected its pan (version − vergence / 2) in [-50, 50]")
    if not cam.far > cam.near:
        raise ScenarioError(f"camera.far: {cam.far!r}; expected a clipping distance beyond camera.near ({cam.near!r})")
    if scenario.arms not in ARM_SETS:
        raise ScenarioError(f"arms: {scenario.arms!r}; expected one of {[list(a) for a in ARM_SETS]}")
    for side, key in ARM_KEYS.items():
        _check_arm(scenario.arm_config(side), key, ARM_JOINTS[side])
    working = {name for side in scenario.arms for name in ARM_JOINTS[side]}
    arm_in_fixed = sorted(set(scenario.fixed_joints_deg) & working)
    if arm_in_fixed:
        side = "right" if arm_in_fixed[0] in RIGHT_ARM_JOINTS else "left"
        raise ScenarioError(f"fixed_joints_deg.{arm_in_fixed[0]}: a {side}-arm joint cannot be fixed while the {side} "
                            f"arm works (arms: {scenario.arms}); set {ARM_KEYS[side]}.home_deg")
    approx = scenario.contact.discrete_contact_approximation
    if approx not in ("sap", "lagged", "similar", "tamsi"):
        raise ScenarioError(f"contact.discrete_contact_approximation: expected sap, lagged, similar or tamsi, got {approx!r}")
    for key in ("table", "bin"):
        placement = getattr(scenario, key)
        if len(placement.xyz) != 3:
            raise ScenarioError(f"{key}.xyz: expected 3 coordinates, got {placement.xyz}")
    # The table's frame is its top surface, the bin's its rim (models/urdf/*.urdf): lentils swept over the
    # table's edge fall in only over a rim at or below the top. Each placement is where the file says, so a
    # lowered table is refused here rather than moving the bin the file placed (`appearance.moved` moves both).
    top, rim = scenario.table.xyz[2], scenario.bin.xyz[2]
    if rim > top:
        raise ScenarioError(f"bin.xyz: the bin's rim at z = {rim:g} m stands above the table top at z = {top:g} m "
                            f"(table.xyz); expected the rim at or below the top: lower the bin with the table")
    lift = top - DEFAULT_TABLE_Z
    if lift > MAX_TABLE_LIFT + 1e-9:
        raise ScenarioError(f"table.xyz: the top at z = {top:g} m stands {lift * 100:.1f} cm above the default "
                            f"({DEFAULT_TABLE_Z:g} m); expected at most {MAX_TABLE_LIFT * 100:g} cm above it, as high "
                            f"as the arms reach")
    lean = torso_pitch_for_table(top)
    torso = scenario.fixed_joints_deg.get("torso_pitch", 0.0)
    if torso > lean + 1e-6:
        raise ScenarioError(f"fixed_joints_deg.torso_pitch: {torso:g}° on a table top {lift * 100:.1f} cm above the "
                            f"default (table.xyz z = {top:g} m); expected {lean:.3g}° or less (leaned back), else "
                            f"the arms cannot reach its front edge flat")
    for key, rel in (("table.model", scenario.table.model), ("bin.model", scenario.bin.model),
                     ("tool_model", scenario.tool_model), ("lentil_model", scenario.lentil_model)):
        if not scenario.model_path(rel).is_file():
            raise ScenarioError(f"{key}: model file {rel!r} not found (looked in {scenario.model_path(rel)})")
    from icub_drake.appearance import check_appearance

    check_appearance(scenario)
    return scenario


def scenario_from_dict(data: dict) -> Scenario:
    if not isinstance(data, dict):
        raise ScenarioError(f"a scenario must be a mapping, got {type(data).__name__}")
    return validate(_build(Scenario, data, ""))


class _UniqueKeyLoader(yaml.SafeLoader):
    """yaml's safe loader, refusing a key that a mapping repeats (yaml keeps the last one silently)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, (str, int, float, bool)) and key is not None:
                raise ScenarioError(f"line {key_node.start_mark.line + 1}: key {key!r} is not a name")
            if key in seen:
                raise ScenarioError(f"line {key_node.start_mark.line + 1}: key {key!r} appears twice in one mapping")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def scenario_to_dict(scenario: Scenario) -> dict:
    """The resolved scenario as plain data, to write next to a run's outputs."""
    return dataclasses.asdict(scenario)


def load_scenario(name_or_path: str | Path = "default") -> Scenario:
    """Load a scenario by name (``models/scenarios/<name>.yaml``) or by path."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = SCENARIO_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))
        raise ScenarioError(f"scenario {str(name_or_path)!r} not found (looked for {path}); known scenarios: {known}")
    try:
        data = yaml.load(path.read_text(), Loader=_UniqueKeyLoader)
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{path}: not valid YAML: {' '.join(str(exc).split())}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: cannot be read: {exc}") from None
    if data is None or data == {}:
        raise ScenarioError(f"{path}: the file is empty; expected a scenario mapping (models/scenarios/default.yaml is one)")
    try:
        return scenario_from_dict(data)
    except ScenarioError as exc:
        raise ScenarioError(f"{path.name}: {exc}") from None
