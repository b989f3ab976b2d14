"""A cache of the iCub model with its COLLADA meshes converted to OBJ.

Drake 1.51 parses neither `.dae` collision geometry nor renders it, and its VTK renderer needs OBJ files
*with vertex normals*. So the official `icub-models` URDF is copied once into a cache folder with every
`package://iCub/....dae` reference rewritten to the converted `.obj`, and a `PackageMap` entry `iCub`
points at the cache.

The cache is built in a temporary folder and renamed into place, so a crash never leaves a half-built
cache under the final name; a manifest with each file's SHA-256 lets a later run detect a corrupt or
partial cache and rebuild it. Builders take a file lock beside the cache, so that processes started
together (a campaign's workers on a fresh machine) build it once and none replaces it under another.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

from icub_drake.io import sha256_file

MANIFEST = "manifest.json"
# Bump when the conversion itself changes, so that old caches are rebuilt.
CACHE_FORMAT = 2
_MESH_REF = re.compile(r'filename="package://iCub/([^"]+)\.dae"')
# A massless link with a non-zero inertia (two in icub-models) makes Drake warn on every parse.
_MASSLESS_INERTIA = re.compile(r'(<mass value="0" />\s*<origin [^>]*/>\s*)<inertia [^>]*/>')
_ZERO_INERTIA = '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" />'


@dataclass(frozen=True)
class CachedModel:
    """Where a converted model lies: ``urdf`` to parse, ``package_root`` to map as package `iCub`."""

    urdf: Path
    package_root: Path
    rebuilt: bool


def default_cache_dir() -> Path:
    """``$ICUB_DRAKE_CACHE``, else ``$XDG_CACHE_HOME/icub_drake``, else ``~/.cache/icub_drake``."""
    if env := os.environ.get("ICUB_DRAKE_CACHE"):
        return Path(env)
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return base / "icub_drake"


def _source(robot: str) -> tuple[Path, Path]:
    """The official URDF of `robot` and the icub-models folder holding `meshes/`."""
    import icub_models

    names = icub_models.get_robot_names()
    if robot not in names:
        raise ValueError(f"robot {robot!r} is not in icub-models; expected one of {sorted(names)}")
    urdf = Path(icub_models.get_model_file(robot))
    # .../share/iCub/robots/<robot>/model.urdf -> .../share/iCub
    return urdf, urdf.parents[2]


def _is_valid(folder: Path, source_digest: str) -> bool:
    try:
        manifest = json.loads((folder / MANIFEST).read_text())
        if manifest.get("format") != CACHE_FORMAT or manifest.get("source") != source_digest:
            return False
        return all(sha256_file(folder / rel) == digest for rel, digest in manifest["files"].items())
    except (OSError, ValueError, KeyError, TypeError):
        return False


def _convert_mesh(dae: Path, obj: Path) -> None:
    import trimesh

    # force="mesh" flattens the COLLADA scene graph, applying each node's transform and unit scale.
    mesh = trimesh.load(dae, force="mesh")
    obj.parent.mkdir(parents=True, exist_ok=True)
    obj.write_text(mesh.export(file_type="obj", include_normals=True, include_texture=False))


def _build(folder: Path, urdf_src: Path, share: Path, source_digest: str) -> None:
    text = urdf_src.read_text()
    rel_meshes = sorted(set(_MESH_REF.findall(text)))
    files: dict[str, str] = {}
    for rel in rel_meshes:
        out = folder / f"{rel}.obj"
        _convert_mesh(share / f"{rel}.dae", out)
        files[f"{rel}.obj"] = sha256_file(out)
    # The empty <texture/> elements of icub-models make Drake warn; the colour is kept.
    text = _MESH_REF.sub(lambda m: f'filename="package://iCub/{m.group(1)}.obj"', text)
    text = text.replace("<texture />", "")
    text = _MASSLESS_INERTIA.sub(lambda m: m.group(1) + _ZERO_INERTIA, text)
    (folder / "model.urdf").write_text(text)
    files["model.urdf"] = sha256_file(folder / "model.urdf")
    manifest = {"format": CACHE_FORMAT, "source": source_digest, "source_urdf": str(urdf_src), "files": files}
    (folder / MANIFEST).write_text(json.dumps(manifest, indent=1))


def cached_model(robot: str = "iCubLisboa01", cache_dir: Path | None = None) -> CachedModel:
    """Return the converted model of `robot`, converting it first if the cache is missing or corrupt."""
    urdf_src, share = _source(robot)
    source_digest = hashlib.sha256(f"{CACHE_FORMAT}:{sha256_file(urdf_src)}".encode()).hexdigest()
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    folder = root / robot
    if _is_valid(folder, source_digest):
        return CachedModel(folder / "model.urdf", folder, rebuilt=False)

    root.mkdir(parents=True, exist_ok=True)
    # One builder at a time: the others wait, then find the cache made. Without the lock, a second builder
    # would replace the folder that the first one's simulation is already reading meshes from.
    with open(root / f".{robot}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if _is_valid(folder, source_digest):
            return CachedModel(folder / "model.urdf", folder, rebuilt=False)
        tmp = Path(tempfile.mkdtemp(prefix=f".{robot}-", dir=root))
        try:
            _build(tmp, urdf_src, share, source_digest)
            if folder.exists():  # a stale or corrupt cache: moved aside first, so the swap is one rename
                stale = Path(tempfile.mkdtemp(prefix=f".{robot}-stale-", dir=root))
                os.replace(folder, stale / robot)
                shutil.rmtree(stale, ignore_errors=True)
            os.replace(tmp, folder)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
    return CachedModel(folder / "model.urdf", folder, rebuilt=True)
