import json
import multiprocessing
import os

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
    # No temporary build folders are left behind (the builders' lock file stays).
    assert sorted(p.name for p in root.iterdir()) == [".iCubLisboa01.lock", "iCubLisboa01"]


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


def _build_then_wait(root, barrier, queue):
    barrier.wait()  # both processes start on an empty cache together, as a campaign's workers do
    model = cached_model("iCubLisboa01", cache_dir=root)
    inode = os.stat(model.package_root).st_ino
    barrier.wait()  # until the other one has its cache too
    queue.put((model.rebuilt, inode == os.stat(model.package_root).st_ino))


def test_builders_started_together_build_once_and_replace_nothing(tmp_path):
    ctx = multiprocessing.get_context("spawn")
    barrier, queue = ctx.Barrier(2), ctx.Queue()
    workers = [ctx.Process(target=_build_then_wait, args=(tmp_path, barrier, queue)) for _ in range(2)]
    for w in workers:
        w.start()
    results = [queue.get(timeout=300) for _ in workers]
    for w in workers:
        w.join(timeout=60)
    # Each still reads the folder it was given (a second build would have moved it away from under the
    # first), and only one of them converted the meshes.
    assert sorted(r for r, _ in results) == [False, True]
    assert all(same for _, same in results)


def test_unknown_robot_is_named():
    with pytest.raises(ValueError, match="robot 'iCubNowhere' is not in icub-models"):
        cached_model("iCubNowhere")
