"""What the cameras see beyond the paper's plain white table: table textures and colours, lights, objects
standing on the table, and the draws of all of them (with the head's pose) that randomise a scene.

The scenario's ``appearance`` (`config.AppearanceConfig`) says what to show; `add_appearance` puts it into
a plant before it is finalised and `renderer_params` gives the cameras' renderer its lights. A texture is
drawn on a visual-only quad 0.2 mm above the table top, repeated every `texture_size_m` in its image, so
contact is untouched and the ink (drawn onto the rendered image where the depth says
the table is) lies on whatever the table shows, as a marker on that surface. Distractors are visual-only
too, so they must stand where the arm never goes (`check_appearance` refuses them elsewhere).

`random_appearance` / `randomize` draw a scene from the ranges of `RANDOM_RANGES`, seeded.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
from pathlib import Path

import numpy as np

from icub_drake.config import AppearanceConfig, DistractorConfig, LightConfig, Scenario, ScenarioError

TEXTURES = ("wood", "cloth", "perlin")
TEXTURE_PIXELS = 512
# Kind: (shape, size in m, rgba). Cup: a cylinder (radius, height); pen: a cylinder lying along its yaw
# (radius, length); book: a box (length, width, thickness). Colours far from the marker's red and the
# lentils' brown, which the estimator and the clean check look for.
DISTRACTORS = {
    "cup": ("cylinder", (0.04, 0.09), (0.20, 0.35, 0.75, 1.0)),
    "pen": ("cylinder", (0.005, 0.14), (0.10, 0.10, 0.12, 1.0)),
    "book": ("box", (0.21, 0.15, 0.025), (0.15, 0.45, 0.30, 1.0)),
}
# Where a distractor may not stand (root frame, m): the dirt workspace, the arm's reach on the table and
# the edge where sweeps slide, with a margin, and the bin's gap in front of the table; where both arms
# work, the same on the left (`keep_out`).
KEEP_OUT_X, KEEP_OUT_Y = (-0.31, 0.0), (-0.01, 0.33)


def keep_out(scenario: Scenario) -> tuple[tuple[float, float], tuple[float, float]]:
    """(x range, y range) where no distractor may stand on `scenario`'s table (root frame, m)."""
    return KEEP_OUT_X, ((-KEEP_OUT_Y[1], KEEP_OUT_Y[1]) if scenario.both_arms else KEEP_OUT_Y)


# The ranges `random_appearance` and `randomize` draw from (documented in docs/system.md).
RANDOM_RANGES = {
    "texture": ("", *TEXTURES),
    "texture_size_m": (0.1, 0.4),
    "table_color_jitter": 0.1,  # each channel × U(1 − j, 1)
    # "light": one directional light near the eye's optical axis (a lamp behind the robot's head).
    "light_tilt_deg": 45.0,  # the light's direction within this of the eye's optical axis
    "light_intensity": (0.5, 1.5),
    "light_kelvin": (3000.0, 7500.0),
    # "room": a room's lights, in the root frame, placed from the table's `light_point`: a distant source
    # (a directional light: a window, a ceiling panel) or a lamp (a point light), 1 to 3 of them.
    "lights": (1, 3),  # one window or lamp alone, up to a ceiling light, a window and a desk lamp at once
    "lamp_share": 0.5,  # the chance that a light is a lamp rather than a distant source
    # Where a light comes from above the table's horizon, from any side (behind the robot, its right, the
    # far end of the table, its left: the azimuth is uniform). A distant source: from a window's low sun
    # (15°; lower, the top catches almost nothing and the robot's own body would shade it) to a ceiling
    # panel straight above (90°).
    "light_elevation_deg": (15.0, 90.0),
    # A lamp: from a desk lamp's head 30 cm above the table half a metre aside (30°; a lamp lower beside
    # the table lights the band's near end so much more than its far end that, the exposure set by the
    # near end, the band the eye sees fell to half the default's brightness) to a ceiling lamp straight
    # above; 0.5 m (a desk lamp) to 2 m (a ceiling lamp) away.
    "lamp_elevation_deg": (30.0, 90.0),
    "lamp_distance_m": (0.5, 2.0),
    "room_kelvin": (2700.0, 7500.0),  # a warm bulb (2700 K) to an overcast sky through a window (7500 K)
    "light_weight": (0.3, 1.0),  # each light's share before the exposure: a fill a third of the key light
    # All the lights' intensities scaled together so that the white table's brightest channel is this
    # fraction of full white at the brightest of the `light_points` (the band the eye sees): rooms differ
    # tenfold in lux and the camera's auto exposure takes most of that away. 1.0 is the most before white
    # clips (the table's 0.96 × 255 = 245 there); 0.7 keeps the table's median luma above half the
    # default headlight's (215, the optical axis 28° off the table's normal) even under the warmest light
    # (its luma 0.72 of its red) and a lamp's uneven light across the band: 0.55-1.05 of it over 40 draws,
    # no pixel clipped (experiments/room_lights/brightness.py).
    "light_exposure": (0.7, 1.0),
    "distractors": (0, 2),
    "neck_deg": 3.0,  # neck pitch and yaw each ± this
    "eye_tilt_deg": 2.0,
    # The table top (and the bin with it) moved by U(lo, hi) m: "height" lowers it only, as the data
    # sets of the shipped networks were drawn; "higher" then raises it instead at even odds (-3 to +3 cm
    # in all), the torso leaning back as a higher table needs (`config.torso_pitch_for_table`).
    "table_dz_m": (-0.03, 0.0),
}
# "light" and "room" are two kinds of lighting, one at a time: one light near the eye's axis, or a room's.
FAMILIES = ("texture", "light", "room", "distractors", "pose", "height", "higher")
# What `--appearance random` draws: the look and the head's pose (the table's height only when named).
RANDOM = ("texture", "light", "distractors", "pose")
# What `--appearance all` draws: `RANDOM` and the table's height.
ALL = (*RANDOM, "height")
# What `--appearance rooms` draws: the look under a room's lights, the head's pose, the table's height.
ROOMS = ("texture", "room", "distractors", "pose", "height")
# The families as the CLI's help texts name them.
FAMILIES_HELP = (
    "texture, light (one, near the eye's axis), room (1-3 lights of a room), distractors, pose (the head's), "
    f"height (the table's, moved {RANDOM_RANGES['table_dz_m'][0] * 100:g} to {RANDOM_RANGES['table_dz_m'][1] * 100:g} "
    f"cm in z), higher (height, and up to {-RANDOM_RANGES['table_dz_m'][0] * 100:g} cm higher too), appearance "
    "(texture, light, distractors), random (those and pose), all (those and height), rooms (texture, room, "
    "distractors, pose, height)"
)


def _footprint(d: DistractorConfig) -> float:
    """The radius (m) of the circle the distractor stands in."""
    _, size, _ = DISTRACTORS[d.kind]
    if d.kind == "cup":
        return size[0]
    if d.kind == "pen":
        return size[1] / 2  # lying down: half its length
    return float(np.hypot(size[0], size[1]) / 2)


def check_appearance(scenario: Scenario) -> None:
    """Raise ScenarioError naming the first bad ``appearance`` value and what was expected."""
    a = scenario.appearance
    if a.table_texture and a.table_texture not in TEXTURES and not Path(a.table_texture).is_file():
        raise ScenarioError(f"appearance.table_texture: {a.table_texture!r} is neither a built-in texture "
                            f"({', '.join(TEXTURES)}) nor an image file")
    if not 0.01 <= a.texture_size_m <= 2.0:
        raise ScenarioError(f"appearance.texture_size_m: {a.texture_size_m!r} is out of range; expected a tile size "
                            f"in m in [0.01, 2]")
    if a.table_color and (len(a.table_color) != 3 or not all(0.0 <= c <= 1.0 for c in a.table_color)):
        raise ScenarioError(f"appearance.table_color: {a.table_color}; expected 3 values (r, g, b) in [0, 1], or none")
    for i, light in enumerate(a.lights):
        where = f"appearance.lights[{i}]"
        if light.type not in ("directional", "point"):
            raise ScenarioError(f"{where}.type: {light.type!r}; expected directional or point")
        if light.frame not in ("world", "camera"):
            raise ScenarioError(f"{where}.frame: {light.frame!r}; expected world or camera")
        if len(light.direction) != 3 or not np.linalg.norm(light.direction) > 0:
            raise ScenarioError(f"{where}.direction: {light.direction}; expected 3 values, not all zero")
        if len(light.position) != 3:
            raise ScenarioError(f"{where}.position: {light.position}; expected 3 values (m)")
        if not 0.0 <= light.intensity <= 10.0:
            raise ScenarioError(f"{where}.intensity: {light.intensity!r}; expected a value in [0, 10] (1: the default light)")
        if len(light.color) != 3 or not all(0.0 <= c <= 1.0 for c in light.color):
            raise ScenarioError(f"{where}.color: {light.color}; expected 3 values (r, g, b) in [0, 1]")
    x_edge, _, _ = scenario.table.xyz
    for i, d in enumerate(a.distractors):
        where = f"appearance.distractors[{i}]"
        if d.kind not in DISTRACTORS:
            raise ScenarioError(f"{where}.kind: {d.kind!r}; expected one of {', '.join(DISTRACTORS)}")
        if len(d.xy) != 2:
            raise ScenarioError(f"{where}.xy: {d.xy}; expected 2 values (x, y in m)")
        r, (x, y) = _footprint(d), d.xy
        if not (x_edge - 0.70 + r <= x <= x_edge - r and -0.60 + r <= y <= 0.60 - r):
            raise ScenarioError(f"{where}.xy: {d.xy} puts the {d.kind} (radius {r:.2f} m) off the table top "
                                f"(x in [{x_edge - 0.70:.2f}, {x_edge:.2f}], y in [-0.60, 0.60])")
        (x0, x1), (y0, y1) = keep_out(scenario)
        dx, dy = max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1)
        if np.hypot(dx, dy) < r:
            raise ScenarioError(f"{where}.xy: {d.xy} puts the {d.kind} (radius {r:.2f} m) where the arms work "
                                f"(x in [{x0}, {x1}], y in [{y0}, {y1}]); it would stand in the sponge's way")
        for j, other in enumerate(a.distractors[:i]):
            if np.hypot(x - other.xy[0], y - other.xy[1]) < r + _footprint(other):
                raise ScenarioError(f"{where}.xy: {d.xy} puts the {d.kind} into the {other.kind} of "
                                    f"appearance.distractors[{j}] at {other.xy}")


# ---------------------------------------------------------------------------------------------- textures

def perlin_noise(size: int, period: int, rng: np.random.Generator) -> np.ndarray:
    """(size, size) float in about [-1, 1]: Perlin gradient noise on a `period` × `period` lattice that
    wraps around, so the image tiles without a seam."""
    angles = rng.uniform(0, 2 * np.pi, (period, period))
    grad = np.stack([np.cos(angles), np.sin(angles)], -1)
    u = np.arange(size) * period / size
    x, y = np.meshgrid(u, u)
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - x0, y - y0

    def corner(dx, dy):
        g = grad[(y0 + dy) % period, (x0 + dx) % period]
        return g[..., 0] * (fx - dx) + g[..., 1] * (fy - dy)

    fade = lambda t: t * t * t * (t * (t * 6 - 15) + 10)  # noqa: E731
    sx, sy = fade(fx), fade(fy)
    top = corner(0, 0) * (1 - sx) + corner(1, 0) * sx
    bottom = corner(0, 1) * (1 - sx) + corner(1, 1) * sx
    return np.sqrt(2) * (top * (1 - sy) + bottom * sy)


def fractal_noise(size: int, rng: np.random.Generator, base: int = 4, octaves: int = 5) -> np.ndarray:
    """Octaves of `perlin_noise`, each twice as fine and half as strong; (size, size) in [0, 1]."""
    total = sum(0.5 ** k * perlin_noise(size, base * 2 ** k, rng) for k in range(octaves))
    return (total - total.min()) / max(np.ptp(total), 1e-9)


def texture_image(texture: str, seed: int = 0) -> np.ndarray:
    """The (TEXTURE_PIXELS, TEXTURE_PIXELS, 3) uint8 RGB image of a built-in texture (drawn from `seed`),
    or the image file `texture` (any size, read as RGB)."""
    if texture not in TEXTURES:
        import cv2

        image = cv2.imread(str(texture), cv2.IMREAD_COLOR)
        if image is None:
            raise ScenarioError(f"appearance.table_texture: {texture!r} cannot be read as an image")
        return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
    rng = np.random.default_rng(seed)
    n = TEXTURE_PIXELS
    if texture == "perlin":
        noise = fractal_noise(n, rng, base=8, octaves=4)
        light, dark = np.array([248, 246, 240]), np.array([170, 168, 172])
        return (dark + noise[..., None] * (light - dark)).astype(np.uint8)
    if texture == "wood":
        warp = fractal_noise(n, rng, base=2, octaves=4)
        grain = fractal_noise(n, rng, base=16, octaves=3)
        y = np.arange(n)[:, None] / n
        rings = 0.5 + 0.5 * np.sin(2 * np.pi * (8 * y + 1.5 * warp))  # boards' rings run along the image's x
        t = np.clip(0.65 * rings + 0.35 * grain, 0, 1)[..., None]
        light, dark = np.array([226, 196, 156]), np.array([170, 128, 86])  # a light oak
        return (dark + t * (light - dark)).astype(np.uint8)
    # cloth: a blue gingham, woven threads and a little unevenness
    u = np.arange(n) / n
    checks = 8
    band = np.floor(u * checks * 2 + 0.5) % 2  # the tile's edge in the middle of a band: no seam where tiles meet
    bx, by = band[None, :], band[:, None]
    tone = (bx + by) / 2  # 0 white, 0.5 one band, 1 both bands
    weave = 0.5 + 0.5 * np.sin(2 * np.pi * u * 160)[None, :] * np.sin(2 * np.pi * u * 160)[:, None]
    white, blue = np.array([238, 240, 244]), np.array([70, 100, 170])
    colour = white + tone[..., None] * (blue - white)
    shade = 0.92 + 0.05 * weave[..., None] + 0.03 * fractal_noise(n, rng, base=8, octaves=2)[..., None]
    return np.clip(colour * shade, 0, 255).astype(np.uint8)


# Texture pixels per metre of table: 1 per mm, finer than the eye resolves (a millimetre at the table's
# near edge is ~0.4 of its pixels).
TABLE_PIXELS_PER_M = 1000


# Bump when the built-in textures or the quad change, so that surfaces cached before are made anew.
SURFACE_FORMAT = 1


def _table_surface(scenario: Scenario) -> Path:
    """An OBJ quad over the table top and its PNG beside it (same name) in the cache, the texture repeated
    every `texture_size_m` in the image itself (the renderer clamps texture coordinates beyond 0–1 to the
    edge instead of repeating). Both are named by what they are made from (the texture's name or its
    file's sha256, the tile size, the colour), so a later station build finds them made."""
    import cv2

    from icub_drake.io import sha256_file, write_atomic
    from icub_drake.robot.mesh_cache import default_cache_dir

    a = scenario.appearance
    source = a.table_texture if a.table_texture in TEXTURES else sha256_file(a.table_texture)
    key = json.dumps([SURFACE_FORMAT, TABLE_PIXELS_PER_M, source, a.texture_size_m, a.table_color])
    folder = default_cache_dir() / "textures"
    mesh = folder / f"table_{hashlib.sha256(key.encode()).hexdigest()[:16]}.obj"
    if mesh.is_file() and mesh.with_suffix(".png").is_file():
        return mesh
    lx, ly, lift = 0.70, 1.20, 0.0002  # the top's size (m) and the quad's height above it
    tile = max(2, round(a.texture_size_m * TABLE_PIXELS_PER_M))
    one = cv2.resize(texture_image(a.table_texture), (tile, tile), interpolation=cv2.INTER_AREA)
    h, w = round(lx * TABLE_PIXELS_PER_M), round(ly * TABLE_PIXELS_PER_M)  # image rows along x, columns along y
    image = np.tile(one, (-(-h // tile), -(-w // tile), 1))[:h, :w]
    if a.table_color:
        image = np.clip(image * np.asarray(a.table_color)[None, None, :], 0, 255).astype(np.uint8)
    ok, png = cv2.imencode(".png", cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2BGR))
    assert ok
    # The quad in the table body's frame (its model frame: the front edge's centre on the top surface);
    # texture u along y, v along x (the image's first row at the front edge).
    obj = "\n".join([
        f"v {-lx:.6f} {-ly / 2:.6f} {lift}", f"v 0 {-ly / 2:.6f} {lift}", f"v 0 {ly / 2:.6f} {lift}", f"v {-lx:.6f} {ly / 2:.6f} {lift}",
        "vt 0 0", "vt 0 1", "vt 1 1", "vt 1 0", "vn 0 0 1", "f 1/1/1 2/2/1 3/3/1", "f 1/1/1 3/3/1 4/4/1", ""])
    folder.mkdir(parents=True, exist_ok=True)
    write_atomic(mesh.with_suffix(".png"), png.tobytes())  # the image first: the mesh says both are there
    write_atomic(mesh, obj)
    return mesh


def add_appearance(plant, scenario: Scenario) -> None:
    """Register the scenario's table texture or colour and its distractors as visual geometry (illustration
    and perception) of the table body of the (not yet finalised) `plant`, whose table model is loaded."""
    from pydrake.geometry import Box, Cylinder, GeometryInstance, IllustrationProperties, Mesh, PerceptionProperties, Rgba
    from pydrake.math import RigidTransform, RollPitchYaw

    a = scenario.appearance
    table = plant.GetBodyByName("table_top")

    def register(X_TG, shape, name, rgba, texture=None):
        illustration, perception = IllustrationProperties(), PerceptionProperties()
        for props in (illustration, perception):
            props.AddProperty("phong", "diffuse", Rgba(*rgba))
        if texture is not None:  # the cameras' renderer only: Meshcat draws no texture
            perception.AddProperty("phong", "diffuse_map", str(texture))
        instance = GeometryInstance(X_TG, shape, name)
        instance.set_illustration_properties(illustration)
        instance.set_perception_properties(perception)
        plant.RegisterVisualGeometry(table, instance)

    if a.table_texture:
        mesh = _table_surface(scenario)
        register(RigidTransform(), Mesh(str(mesh)), "table_surface", (1.0, 1.0, 1.0, 1.0), mesh.with_suffix(".png"))
    elif a.table_color:
        # The model's white (0.96, 0.96, 0.94) times the colour.
        register(RigidTransform([-0.35, 0.0, 0.0002]), Box(0.70, 1.20, 0.0004), "table_surface",
                 (*(0.96 * np.asarray(a.table_color)), 1.0))
    for i, d in enumerate(a.distractors):
        _, size, rgba = DISTRACTORS[d.kind]
        yaw = np.deg2rad(d.yaw_deg)
        if d.kind == "cup":
            shape, lift, rpy = Cylinder(size[0], size[1]), size[1] / 2, RollPitchYaw(0, 0, yaw)
        elif d.kind == "pen":
            shape, lift, rpy = Cylinder(size[0], size[1]), size[0], RollPitchYaw(0, np.pi / 2, yaw)
        else:
            shape, lift, rpy = Box(*size), size[2] / 2, RollPitchYaw(0, 0, yaw)
        x_T, y_T, _ = scenario.table.xyz  # the table body's frame is on its top surface
        register(RigidTransform(rpy, [d.xy[0] - x_T, d.xy[1] - y_T, lift]), shape, f"distractor_{i}_{d.kind}", rgba)


def renderer_params(scenario: Scenario):
    """RenderEngineVtkParams with the scenario's lights (none given: VTK's default headlight)."""
    from pydrake.geometry import LightParameter, RenderEngineVtkParams, Rgba

    params = RenderEngineVtkParams()
    lights = []
    for light in scenario.appearance.lights:
        direction = np.asarray(light.direction, float)
        lights.append(LightParameter(type=light.type, color=Rgba(*light.color, 1.0), frame=light.frame,
                                     intensity=light.intensity, direction=direction / np.linalg.norm(direction),
                                     position=np.asarray(light.position, float)))
    params.lights = lights
    return params


# ---------------------------------------------------------------------------------------------- draws

def kelvin_rgb(kelvin: float) -> list[float]:
    """The (r, g, b) in [0, 1] of a black body at `kelvin` (1000–40000 K), normalised to its largest channel
    (Tanner Helland's fit of Mitchell Charity's table)."""
    t = np.clip(kelvin, 1000.0, 40000.0) / 100.0
    r = 255.0 if t <= 66 else 329.698727446 * (t - 60) ** -0.1332047592
    g = 99.4708025861 * np.log(t) - 161.1195681661 if t <= 66 else 288.1221695283 * (t - 60) ** -0.0755148492
    b = 255.0 if t >= 66 else (0.0 if t <= 19 else 138.5177312231 * np.log(t - 10) - 305.0447927307)
    rgb = np.clip([r, g, b], 0, 255) / 255.0
    return [float(c) for c in rgb / rgb.max()]


# The band of the table top in front of the robot that the arms clean (from the front edge, m): drawn lights
# are placed from its middle and measured where the eye sees it.
LIGHT_BAND_X, LIGHT_BAND_Y = (-0.14, 0.0), (-0.27, 0.27)


def light_points(scenario: Scenario, n: int = 9) -> np.ndarray:
    """(m, 3) points of `scenario`'s table top (root frame, m), an n × n grid over the light band, those the
    right eye sees (inside its pinhole image, which its barrel distortion only widens): where the
    camera's exposure is set. All n² where it sees none of them."""
    from icub_drake.robot.eye_camera import eye_pose, project

    x, y, z = scenario.table.xyz
    gx, gy = np.meshgrid(x + np.linspace(*LIGHT_BAND_X, n), y + np.linspace(*LIGHT_BAND_Y, n))
    points = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)])
    X_CW = np.linalg.inv(eye_pose(scenario))
    c = scenario.camera
    uv = project(points @ X_CW[:3, :3].T + X_CW[:3, 3], c.fx, c.fy, c.cx, c.cy)
    seen = np.isfinite(uv).all(1) & (uv[:, 0] >= 0) & (uv[:, 0] <= c.width) & (uv[:, 1] >= 0) & (uv[:, 1] <= c.height)
    return points[seen] if seen.any() else points


def light_point(scenario: Scenario) -> np.ndarray:
    """(3,) the middle of the light band on `scenario`'s table top (root frame, m)."""
    x, y, z = scenario.table.xyz
    return np.array([x + np.mean(LIGHT_BAND_X), y + np.mean(LIGHT_BAND_Y), z])


def table_light(lights, points: np.ndarray) -> np.ndarray:
    """(n, 3) the light (r, g, b) that world-frame `lights` (LightConfigs) cast on the table top at `points`
    (n, 3), in units of a white light of intensity 1 straight above: the renderer's diffuse shading sums
    intensity × colour × the cosine between the top's normal and the way to the light (no falloff with
    distance, no ambient term)."""
    points = np.atleast_2d(np.asarray(points, float))
    total = np.zeros((len(points), 3))
    for light in lights:
        if light.frame != "world":
            raise ValueError(f"table_light: a light in the {light.frame!r} frame; expected world-frame lights")
        if light.type == "point":
            to_light = np.asarray(light.position, float) - points
        else:
            to_light = np.broadcast_to(-np.asarray(light.direction, float), points.shape)
        cosine = np.clip(to_light[:, 2] / np.linalg.norm(to_light, axis=1), 0.0, None)
        total += light.intensity * cosine[:, None] * np.asarray(light.color, float)[None, :]
    return total


def random_lights(rng: np.random.Generator, scenario: Scenario) -> list[LightConfig]:
    """1 to 3 room lights drawn from `RANDOM_RANGES` around `scenario`'s `light_point`: each a directional
    light from the upper hemisphere or a point light (a lamp) above the table, with its colour
    temperature and weight; then all intensities scaled together so that the brightest channel of
    `table_light` over the `light_points` is the drawn exposure."""
    R = RANDOM_RANGES
    p = light_point(scenario)
    lights = []
    for _ in range(int(rng.integers(R["lights"][0], R["lights"][1] + 1))):
        lamp = bool(rng.random() < R["lamp_share"])
        elevation = np.deg2rad(rng.uniform(*R["lamp_elevation_deg" if lamp else "light_elevation_deg"]))
        azimuth = rng.uniform(0, 2 * np.pi)
        toward = np.array([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])
        light = LightConfig(frame="world", color=kelvin_rgb(float(rng.uniform(*R["room_kelvin"]))),
                            intensity=float(rng.uniform(*R["light_weight"])))
        if lamp:
            light.type = "point"
            light.position = [float(v) for v in p + rng.uniform(*R["lamp_distance_m"]) * toward]
        else:
            light.direction = [float(v) for v in -toward]
        lights.append(light)
    scale = float(rng.uniform(*R["light_exposure"])) / table_light(lights, light_points(scenario)).max()
    for light in lights:
        light.intensity = float(light.intensity * scale)
    return lights


def random_appearance(rng: np.random.Generator, families=("texture", "light", "distractors"),
                      scenario: Scenario | None = None) -> AppearanceConfig:
    """An AppearanceConfig drawn from `RANDOM_RANGES` for the named families (the others left plain), its
    distractors placed where `check_appearance` allows them on `scenario`'s table (default: the default one)."""
    R = RANDOM_RANGES
    scenario = Scenario() if scenario is None else scenario
    a = AppearanceConfig()
    if "texture" in families:
        a.table_texture = str(rng.choice(R["texture"]))
        a.texture_size_m = float(rng.uniform(*R["texture_size_m"]))
        j = R["table_color_jitter"]
        a.table_color = [float(c) for c in rng.uniform(1 - j, 1.0, 3)]
    if "light" in families:
        tilt, azimuth = np.deg2rad(rng.uniform(0, R["light_tilt_deg"])), rng.uniform(0, 2 * np.pi)
        direction = [float(np.sin(tilt) * np.cos(azimuth)), float(np.sin(tilt) * np.sin(azimuth)), float(np.cos(tilt))]
        a.lights = [LightConfig(type="directional", frame="camera", direction=direction,
                                intensity=float(rng.uniform(*R["light_intensity"])),
                                color=kelvin_rgb(float(rng.uniform(*R["light_kelvin"]))))]
    if "room" in families:
        a.lights = random_lights(rng, scenario)
    if "distractors" in families:
        for _ in range(int(rng.integers(R["distractors"][0], R["distractors"][1] + 1))):
            kind = str(rng.choice(list(DISTRACTORS)))
            for _attempt in range(100):
                # The table's left part and its far end, both in the eye's view; where both arms work, the
                # far end across the table (the left part is the left arm's).
                if scenario.both_arms:
                    xy = [float(rng.uniform(-0.46, -0.36)), float(rng.uniform(-0.30, 0.30))]
                else:
                    xy = [float(rng.uniform(-0.42, -0.18)), float(rng.uniform(-0.22, -0.04))] if rng.random() < 0.7 else \
                         [float(rng.uniform(-0.46, -0.40)), float(rng.uniform(-0.05, 0.30))]
                d = DistractorConfig(kind=kind, xy=xy, yaw_deg=float(rng.uniform(0, 180)))
                try:
                    check_appearance(dataclasses.replace(scenario, appearance=AppearanceConfig(distractors=[*a.distractors, d])))
                except ScenarioError:
                    continue
                a.distractors.append(d)
                break
    return a


def moved(scenario: Scenario, *, neck_pitch_deg: float | None = None, neck_yaw_deg: float | None = None,
          eyes_tilt_deg: float | None = None, table_dz_m: float | None = None) -> Scenario:
    """A copy of `scenario` with the head turned by these angles (added to its neck pitch and yaw and its
    eye tilt) and the table top lowered or raised by `table_dz_m`, the bin with it and, above the default
    height, the torso leaned back as the arms need (`config.torso_pitch_for_table`); what is None stays."""
    out = copy.deepcopy(scenario)
    for joint, delta in (("neck_pitch", neck_pitch_deg), ("neck_yaw", neck_yaw_deg)):
        if delta is not None:
            out.fixed_joints_deg[joint] = scenario.fixed_joints_deg.get(joint, 0.0) + delta
    if eyes_tilt_deg is not None:
        out.camera.eyes_tilt_deg = scenario.camera.eyes_tilt_deg + eyes_tilt_deg
    if table_dz_m is not None:
        from icub_drake.config import torso_pitch_for_table

        top = scenario.table.xyz[2]
        out.table.xyz = [*scenario.table.xyz[:2], top + table_dz_m]
        out.bin.xyz = [*scenario.bin.xyz[:2], scenario.bin.xyz[2] + table_dz_m]
        # Above the default height the torso leans back as far as the new height asks more than the old.
        lean = torso_pitch_for_table(top + table_dz_m) - torso_pitch_for_table(top)
        if lean:
            out.fixed_joints_deg["torso_pitch"] = scenario.fixed_joints_deg.get("torso_pitch", 0.0) + lean
    return out


def recorded_scene(scenario: Scenario, scene: dict | None) -> Scenario:
    """`scene_record` undone for the view: `scenario` (a data set's) with the head pose and table height of
    a demonstration's ``scene`` record (None: `scenario` as it is)."""
    if scene is None:
        return scenario
    out = copy.deepcopy(scenario)
    out.fixed_joints_deg["neck_pitch"] = float(scene["neck_pitch_deg"])
    out.fixed_joints_deg["neck_yaw"] = float(scene["neck_yaw_deg"])
    out.fixed_joints_deg["torso_pitch"] = float(scene.get("torso_pitch_deg", out.fixed_joints_deg.get("torso_pitch", 0.0)))
    out.camera.eyes_tilt_deg = float(scene["eyes_tilt_deg"])
    out.table.xyz = [*out.table.xyz[:2], float(scene["table_z_m"])]
    return out


def scene_record(scene: Scenario, families) -> dict:
    """What a randomised scene drew, as plain data: its families, appearance, the head's pose and the
    table top's height."""
    return {"families": list(families), "appearance": dataclasses.asdict(scene.appearance),
            "neck_pitch_deg": scene.fixed_joints_deg.get("neck_pitch", 0.0),
            "neck_yaw_deg": scene.fixed_joints_deg.get("neck_yaw", 0.0), "eyes_tilt_deg": scene.camera.eyes_tilt_deg,
            "table_z_m": scene.table.xyz[2], "torso_pitch_deg": scene.fixed_joints_deg.get("torso_pitch", 0.0)}


def parse_families(text: str, flag: str = "--randomize") -> tuple[str, ...]:
    """The families named in `text` (comma-separated; "appearance" is texture, light and distractors;
    "random" those and the head's pose; "all" those and the table's height; "rooms" `ROOMS`), or
    ValueError naming the unknown one, or "light" with "room" (and the option `flag` it came with)."""
    names = []
    for word in (w.strip() for w in text.split(",") if w.strip()):
        if word == "all":
            names += ALL
        elif word == "random":
            names += RANDOM
        elif word == "rooms":
            names += ROOMS
        elif word == "appearance":
            names += ["texture", "light", "distractors"]
        elif word == "higher":
            names += ["height", "higher"]
        elif word in FAMILIES:
            names.append(word)
        else:
            raise ValueError(f"{flag} {word!r}: expected families among {', '.join(FAMILIES)}, appearance, random, "
                             f"all or rooms")
    if not names:
        raise ValueError(f"{flag} {text!r}: expected at least one family ({', '.join(FAMILIES)}, appearance, random, "
                         f"all or rooms)")
    if {"light", "room"} <= set(names):
        raise ValueError(f"{flag} {text!r}: 'light' and 'room' are two kinds of lighting; expected one of them")
    return tuple(f for f in FAMILIES if f in names)


def appearance_families(appearance: str) -> tuple[str, ...]:
    """The families an ``--appearance`` value draws: none for "plain", `RANDOM` for "random", else those
    named (see `parse_families`)."""
    if appearance == "plain":
        return ()
    return parse_families(appearance, "--appearance")


def episode_scene(scenario: Scenario, appearance: str, seed: int) -> Scenario:
    """The scenario of an episode: `scenario` itself for "plain"; else the `appearance_families` drawn from
    the episode's `seed` (a stream of its own, so the dirt is that of the plain episode)."""
    families = appearance_families(appearance)
    if not families:
        return scenario
    return randomize(scenario, np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0xA99E,))), families)


def randomize(scenario: Scenario, rng: np.random.Generator, families=RANDOM) -> Scenario:
    """A copy of `scenario` with its appearance (texture, light, distractors), the head's pose ("pose":
    neck pitch and yaw, eye tilt) and the table's height ("height": the top and the bin moved together;
    the dirt, the frames and the paths lie on the table wherever it is) drawn from `RANDOM_RANGES`;
    `families` names which."""
    unknown = sorted(set(families) - set(FAMILIES))
    if unknown:
        raise ValueError(f"randomize: {unknown[0]!r}; expected families among {', '.join(FAMILIES)}")
    if {"light", "room"} <= set(families):
        raise ValueError(f"randomize: {list(families)}; 'light' and 'room' are two kinds of lighting, expected one")
    out = copy.deepcopy(scenario)
    out.appearance = random_appearance(rng, families, scenario)
    R = RANDOM_RANGES
    if "pose" in families:
        pitch = float(rng.uniform(-R["neck_deg"], R["neck_deg"]))
        yaw = float(rng.uniform(-R["neck_deg"], R["neck_deg"]))
        out = moved(out, neck_pitch_deg=pitch, neck_yaw_deg=yaw,
                    eyes_tilt_deg=float(rng.uniform(-R["eye_tilt_deg"], R["eye_tilt_deg"])))
    if "height" in families or "higher" in families:
        dz = float(rng.uniform(*R["table_dz_m"]))
        # Drawn after the lowering, so that without "higher" the draws are those of the lower tables alone.
        if "higher" in families and rng.random() < 0.5:
            dz = -dz
        out = moved(out, table_dz_m=dz)
    from icub_drake.config import validate

    return validate(out)
