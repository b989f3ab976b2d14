import json

import pytest

from icub_drake.robot.mesh_cache import MANIFEST, cached_model


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    root = tmp_path_factory.mktemp("cache")
    return root, cached_model("iCubLisboa01", cache_dir=root)


def test_clean_cache_converts_every_mesh_to_obj_with_normals(built):
    root, model = built
    assert model.rebuilt
    manifest = json.loads((model.package_root / MANIFEST).read_text())
    objs = [p for p in manifest["files"] if p.endswith(".obj")]
    assert len(objs) == 56  # 28 visual + 28 collision meshes of iCubLisboa01
    text = model.urdf.read_text()
    assert ".dae" not in text and text.count(".obj\"") >= 56
    sample = (model.package_root / objs[0]).read_text()
    assert "\nvn " in sample and "\nf " in sample
    # No temporary build folders are left behind.
    assert [p.name for p in root.iterdir()] == ["iCubLisboa01"]


def test_warm_cache_is_reused(built):
    root, model = built
    again = cached_model("iCubLisboa01", cache_dir=root)
    assert not again.rebuilt and again.urdf == model.urdf


@pytest.mark.parametrize("damage", ["truncate_mesh", "drop_manifest", "garble_manifest"])
def test_corrupt_or_partial_cache_is_rebuilt(tmp_path, damage):
    model = cached_model("iCubLisboa01", cache_dir=tmp_path)
    manifest_path = model.package_root / MANIFEST
    if damage == "truncate_mesh":
        rel = next(p for p in json.loads(manifest_path.read_text())["files"] if p.endswith(".obj"))
        mesh = model.package_root / rel
        mesh.write_text(mesh.read_text()[:100])
    elif damage == "drop_manifest":
        manifest_path.unlink()
    else:
        manifest_path.write_text("{not json")
    again = cached_model("iCubLisboa01", cache_dir=tmp_path)
    assert again.rebuilt
    assert not cached_model("iCubLisboa01", cache_dir=tmp_path).rebuilt


def test_unknown_robot_is_named():
    with pytest.raises(ValueError, match="robot 'iCubNowhere' is not in icub-models"):
        cached_model("iCubNowhere")
