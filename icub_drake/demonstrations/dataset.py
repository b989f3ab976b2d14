"""The demonstration dataset on disk: writing (parallel, resumable, deterministic) and loading (validated).

Layout of DIR::

    manifest.json            what the dataset is: seed, count, splits, one summary per demo (no dates)
    provenance.json          how this copy was made: date, machine, versions, wall time (varies)
    demos/000123/image.png   initial right-eye image, 320×240, arm at home
    demos/000123/trajectory.npz  the Recording's arrays (times, X_hand, p_face, q, p_desired, phase, yaw)
    demos/000123/dirt.json   the dirt spec
    demos/000123/demo.json   task, frames (3, 3) as (x, y, θ), the 200-point [t, x, y, z] segment, stats

``demo.json`` is written last: a demo is done when it exists and validates, so a rerun skips done demos
and an interrupted run leaves a valid partial dataset. Demo i draws everything from
``SeedSequence(seed).spawn(count)[i]``: the result does not depend on the number of workers or the order.
Tasks are balanced (a seeded permutation of count/2 of each); splits are stratified by task: 70 % train,
30 % test, and the train part 5/7 "fit" and 2/7 "val" (the paper's 500/200 for Fig. 4).

Where both arms work (a scenario such as ``both_arms``), a demo is one arm's (``arm``, balanced within each
task): a whole table is drawn whose arm half holds dirt (`dirt.whole_table.sample_arm_table`); that half
in the arm's frame (the left's mirrored through y = 0, `arm_half`) is dirt.json, partly cleaned as a plain
demo's may be, and the right arm's teacher and kinematics demonstrate it there (the product drives the
left arm so: the right arm's skill in the mirrored frame). The image is the arm's view
(`CanonicalView.of(scene, side=arm)`) of the eye's image of the whole table, the other half's dirt as drawn
and this half as dirt.json holds it (carried back to the root frame): what that arm's estimator reads, in
the default scenario's view, so that `train` reads it as it reads a plain image. demo.json adds ``arm``,
``placement`` and ``whole_table`` (the drawn table, root frame); the manifest says ``"view": "arm"``.
"""

from __future__ import annotations

import dataclasses
import io
import json
import zipfile
from pathlib import Path

import numpy as np

from icub_drake.io import sha256_file, write_atomic, write_png

FORMAT = "icub_drake demonstrations v8"
ARRAYS = {"times": 1, "X_hand": 7, "p_face": 3, "q": 7, "p_desired": 3, "phase": 1, "yaw": 1}
# Of the demos, this many start from a partly cleaned table (`dirt.partial`): the robot looks again before
# passes 2 and 3 and must read what an earlier pass left.
PARTLY_CLEANED = 0.3
# Per demo: plans tried (new dirt after every second failure). A demo keeps its first success, so more
# attempts change no demo that succeeded within fewer; with 6, demo 1944 of `--count 3000 --seed 0` failed
# all (three draws of dirt the teacher could not execute).
MAX_ATTEMPTS = 12
SPEED_SCALES = (1.0, 0.7)


def demo_id(index: int) -> str:
    return f"{index:06d}"


def dataset_plan(count: int, seed: int, arms: tuple[str, ...] | None = None) -> list[dict]:
    """Per demo: index, id, task, split ('train'/'test'), fig4 ('fit'/'val'/None); with two `arms`, also
    arm (half of each task's demos each, the first arm taking the odd one; a stream of its own, so that
    tasks and splits are those of the plain data set of that seed)."""
    if count < 2 or count % 2:
        raise ValueError(f"--count {count}: expected an even number >= 2 (tasks are balanced half and half)")
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(2**31,)))
    tasks = np.array(["wipe"] * (count // 2) + ["sweep"] * (count // 2))[rng.permutation(count)]
    split, fig4 = np.empty(count, object), np.full(count, None, object)
    for task in ("wipe", "sweep"):
        idx = rng.permutation(np.flatnonzero(tasks == task))
        n_train = int(round(0.7 * len(idx)))
        n_fit = int(round(n_train * 5 / 7))
        split[idx[:n_train]], split[idx[n_train:]] = "train", "test"
        fig4[idx[:n_fit]], fig4[idx[n_fit:n_train]] = "fit", "val"
    plan = [{"index": i, "id": demo_id(i), "task": str(tasks[i]), "split": split[i], "fig4": fig4[i]} for i in range(count)]
    if arms is not None and len(arms) > 1:
        if len(arms) != 2:
            raise ValueError(f"arms {list(arms)}; expected one or two")
        arm_rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(2**31, 1)))
        for task in ("wipe", "sweep"):
            idx = arm_rng.permutation(np.flatnonzero(tasks == task))
            first = (len(idx) + 1) // 2
            for k, i in enumerate(idx):
                plan[i]["arm"] = arms[0] if k < first else arms[1]
    return plan


def save_npz(path: Path, arrays: dict[str, np.ndarray]) -> Path:
    """An uncompressed npz with fixed zip timestamps, so the same arrays give the same bytes; atomic."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            member = io.BytesIO()
            np.lib.format.write_array(member, np.ascontiguousarray(arrays[name]), allow_pickle=False)
            zf.writestr(zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0)), member.getvalue())
    return write_atomic(path, buf.getvalue())


def as_saved(spec):
    """`spec` with its points rounded as its JSON (`DirtSpec.to_dict`) holds them, to the µm: a whole-table
    demo's files then hold exactly the dirt that was demonstrated and seen (the image's ink is drawn at
    1/32 mm, where a rounding can move a pixel's edge)."""
    scribble = spec.scribble and dataclasses.replace(spec.scribble, strokes=tuple(np.round(s, 6) for s in spec.scribble.strokes))
    return dataclasses.replace(spec, scribble=scribble, **{k: np.round(getattr(spec, k), 6) for k in ("lentils", "binned")
                                                           if getattr(spec, k) is not None})


def _r(a, digits=6):
    return np.round(np.asarray(a, float), digits).tolist()


class DemoMaker:
    """Makes demos in one process: a Recorder and an EyeView, built once; with `randomize` (families of
    `appearance.randomize`) an EyeView per demo, of a scene drawn for it. Where both arms work, the
    Recorder is the right arm's (every arm's demo is made in its own frame) and each image is carried to
    its arm's view."""

    def __init__(self, scenario, randomize: tuple[str, ...] = ()):
        from icub_drake.demonstrations.recording import Recorder
        from icub_drake.eye_view import EyeView

        self.scenario = scenario
        self.randomize = tuple(randomize)
        self.recorder = Recorder(scenario)
        self.view = None if self.randomize else EyeView(scenario)
        self.arm_views = {}
        if scenario.both_arms and not self.randomize:
            from icub_drake.perception.canonical_view import CanonicalView

            self.arm_views = {side: CanonicalView.of(scenario, side=side) for side in scenario.arms}

    def make(self, out: Path, entry: dict, seed: int) -> dict:
        """Record and write demo `entry` into out/demos/<id>/; returns its summary."""
        from icub_drake.demonstrations.recording import RecordingError, postprocess
        from icub_drake.demonstrations.teacher import Teacher
        from icub_drake.dirt.partial import partly_cleaned
        from icub_drake.dirt.sampling import sample_dirt
        from icub_drake.dirt.spec import save_dirt_spec
        from icub_drake.dirt.whole_table import SIDES, arm_half, sample_arm_table, split, to_root

        side = entry.get("arm")  # where both arms work: the arm whose half of a whole table this demo is
        ss = np.random.SeedSequence(seed, spawn_key=(entry["index"],))  # = SeedSequence(seed).spawn(n)[index]
        rng = np.random.default_rng(ss)
        scene, recorder = None, self.recorder
        if self.randomize:
            from icub_drake.appearance import randomize

            # A stream of its own: demo i's dirt and trajectory are those of the plain data set's demo i.
            scene_rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(entry["index"], 1)))
            scene = randomize(self.scenario, scene_rng, self.randomize)
            if scene.table.xyz != self.scenario.table.xyz:  # the teacher demonstrates on the table where it is
                recorder = self.recorder.on_table(scene)
        z = recorder.table_z
        failures: list[str] = []
        for attempt in range(MAX_ATTEMPTS):
            if attempt % len(SPEED_SCALES) == 0:
                if side is None:
                    spec = sample_dirt(rng, entry["task"])
                else:
                    whole = as_saved(sample_arm_table(rng, entry["task"], side))
                    layout = whole.meta.get("layout") or (whole.meta.get("layouts") or [None] * 2)[SIDES.index(side)]
                    spec = arm_half(whole, side)
                    spec = dataclasses.replace(spec, meta={"layout": layout} if layout else {})
                if rng.random() < PARTLY_CLEANED:
                    spec = partly_cleaned(spec, rng)
                if side is not None:
                    spec = as_saved(spec)
            scale = SPEED_SCALES[attempt % len(SPEED_SCALES)]
            try:
                plan = Teacher(z, scale).plan(spec, rng)
                rec = recorder.record(plan)
                X, poses = postprocess(rec, z)
                break
            except (RecordingError, ValueError) as exc:
                failures.append(f"attempt {attempt} (speed x{scale}): {exc}")
        else:
            raise RuntimeError(f"demo {entry['id']}: no executable demonstration in {MAX_ATTEMPTS} attempts: {failures}")
        folder = out / "demos" / entry["id"]
        # What the eye sees: the demo's dirt, or the whole table with this half as the demo leaves it (the
        # partly cleaned half beside the other, fresh, half: each with its own pen).
        if side is None:
            parts = [spec]
        elif spec.meta.get("partly_cleaned"):
            parts = [split(whole)[SIDES[1 - SIDES.index(side)]], to_root(spec, side)]
        else:
            parts = [whole]
        if scene is not None:
            from icub_drake.eye_view import EyeView

            pool = sum(0 if a is None else len(a) for part in parts if part is not None for a in (part.lentils, part.binned))
            eye = EyeView(scene, lentil_pool=pool)
        else:
            eye = self.view
        image = eye.render(parts[0]) if len(parts) == 1 else eye.render_parts(parts)
        if side is not None:
            from icub_drake.perception.canonical_view import CanonicalView

            view = self.arm_views[side] if scene is None else CanonicalView.of(scene, side=side)
            image = view(image)
        write_png(folder / "image.png", image)
        save_npz(folder / "trajectory.npz", rec.arrays())
        save_dirt_spec(spec, folder / "dirt.json")
        seg = X[:, 1:]
        record = {
            "id": entry["id"], "index": entry["index"], "task": entry["task"], "split": entry["split"],
            "fig4": entry["fig4"], "frames": _r(poses), "trajectory": _r(X),
            "length_m": round(float(np.linalg.norm(np.diff(seg, axis=0), axis=1).sum()), 6),
            "duration_s": round(float(rec.times[-1]), 6), "n_samples": len(rec.times),
            "tracking_error_m": round(rec.tracking_error, 7),
            "partly_cleaned": bool(spec.meta.get("partly_cleaned", False)),
            "layout": spec.meta.get("layout"),  # a sweep's lentil layout (dirt.sampling.LENTIL_LAYOUTS)
            "attempts": len(failures) + 1, "failures": failures, "speed_scale": scale,
            "teacher": {k: (_r(v) if isinstance(v, (list, np.ndarray)) else (round(v, 6) if isinstance(v, float) else v))
                        for k, v in plan.params.items()},
            "files": {name: sha256_file(folder / name) for name in ("image.png", "trajectory.npz", "dirt.json")},
        }
        if side is not None:
            record |= {"arm": side, "placement": whole.meta["placement"], "whole_table": whole.to_dict()}
        if scene is not None:
            from icub_drake.appearance import scene_record

            record["scene"] = scene_record(scene, self.randomize)
        write_atomic(folder / "demo.json", json.dumps(record, indent=1) + "\n")
        return summary(record)


def summary(record: dict) -> dict:
    """What the manifest keeps of a demo."""
    keys = ("id", "task", "split", "fig4", "frames", "length_m", "attempts", "files")
    return {k: record[k] for k in keys + tuple(k for k in ("arm", "placement") if k in record)}


def read_demo(folder: Path) -> dict:
    """demo.json of a demo folder, validated (files present, hashes, shapes); raises ValueError."""
    path = folder / "demo.json"
    try:
        record = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{folder.name}: demo.json missing (demo not done)") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{folder.name}: demo.json is not valid JSON ({exc})") from None
    for key in ("task", "frames", "trajectory", "files"):
        if key not in record:
            raise ValueError(f"{folder.name}: demo.json lacks {key!r}")
    if record["task"] not in ("wipe", "sweep"):
        raise ValueError(f"{folder.name}: task {record['task']!r}; expected 'wipe' or 'sweep'")
    if record.get("arm", "right") not in ("right", "left"):
        raise ValueError(f"{folder.name}: arm {record['arm']!r}; expected 'right' or 'left'")
    frames = np.asarray(record["frames"], float)
    if frames.shape != (3, 3) or not np.all(np.isfinite(frames)):
        raise ValueError(f"{folder.name}: frames has shape {frames.shape}; expected (3, 3) finite (x, y, θ)")
    if not (np.all((frames[:, 0] > -0.35) & (frames[:, 0] < -0.1)) and np.all((frames[:, 1] > -0.1) & (frames[:, 1] < 0.35))
            and np.all(np.abs(frames[:, 2]) <= np.pi + 1e-6)):
        raise ValueError(f"{folder.name}: frames {np.round(frames, 3).tolist()} outside the table region "
                         "x in (-0.35, -0.1), y in (-0.1, 0.35), |θ| <= π")
    traj = np.asarray(record["trajectory"], float)
    if traj.shape != (200, 4) or not np.all(np.isfinite(traj)):
        raise ValueError(f"{folder.name}: trajectory has shape {traj.shape}; expected (200, 4) finite [t, x, y, z]")
    for name, digest in record["files"].items():
        f = folder / name
        if not f.exists():
            raise ValueError(f"{folder.name}: {name} missing")
        if sha256_file(f) != digest:
            raise ValueError(f"{folder.name}: {name} does not match its recorded sha256 (corrupt or replaced)")
    return record


def is_done(folder: Path) -> bool:
    try:
        read_demo(folder)
        return True
    except ValueError:
        return False


_WORKER: DemoMaker | None = None


RECYCLE_AFTER = 25  # randomised demos per worker process (see `generate`)


def _init_worker(scenario_name: str, randomize: tuple[str, ...] = ()) -> None:
    global _WORKER
    from icub_drake.config import load_scenario

    _WORKER = DemoMaker(load_scenario(scenario_name), randomize)


def _work(job):
    out, entry, seed = job
    return _WORKER.make(Path(out), entry, seed)


def manifest_bytes(meta: dict, entries: list[dict], summaries: dict) -> bytes:
    demos = [dict(e, **({"done": True, **summaries[e["id"]]} if e["id"] in summaries else {"done": False})) for e in entries]
    return (json.dumps(dict(meta, complete=all(d["done"] for d in demos), demos=demos), indent=1) + "\n").encode()


def generate(out, count: int, seed: int, workers: int = 1, scenario_name: str = "default", progress: bool = True,
             randomize: tuple[str, ...] = ()) -> dict:
    """Write (or complete) the dataset in `out`; returns {'made', 'skipped', 'attempts'}. `randomize`: the
    families of `appearance.randomize` drawn per demonstration (recorded in its demo.json as ``scene``)."""
    import multiprocessing as mp

    from tqdm import tqdm

    from icub_drake.config import load_scenario

    out = Path(out)
    scenario = load_scenario(scenario_name)
    arms = tuple(scenario.arms) if scenario.both_arms else None
    entries = dataset_plan(count, seed, arms)
    randomize = tuple(randomize)
    meta = {"format": FORMAT, "seed": seed, "count": count, "scenario": scenario_name, **({"randomize": list(randomize)} if randomize else {}),
            "splits": {"train": sum(e["split"] == "train" for e in entries), "test": sum(e["split"] == "test" for e in entries),
                       "fit": sum(e["fig4"] == "fit" for e in entries), "val": sum(e["fig4"] == "val" for e in entries)}}
    if arms is not None:
        # Each image is its arm's view, already in the default scenario's view: no reader carries it again.
        meta |= {"view": "arm", "arms": {side: sum(e["arm"] == side for e in entries) for side in arms}}
    old = out / "manifest.json"
    if old.exists():
        prev = json.loads(old.read_text())
        if (prev.get("seed"), prev.get("count"), prev.get("scenario"), prev.get("randomize", [])) != (seed, count, scenario_name, list(randomize)):
            raise ValueError(f"{out} holds a dataset with seed {prev.get('seed')}, count {prev.get('count')}, scenario "
                             f"{prev.get('scenario')!r}, randomize {prev.get('randomize', [])}; expected seed {seed}, count "
                             f"{count}, {scenario_name!r}, randomize {list(randomize)}: use another --out")
    summaries = {}
    for e in entries:
        folder = out / "demos" / e["id"]
        if folder.exists() and is_done(folder):
            summaries[e["id"]] = summary(read_demo(folder))
    todo = [e for e in entries if e["id"] not in summaries]
    write_atomic(old, manifest_bytes(meta, entries, summaries))
    skipped = len(summaries)
    jobs = [(str(out), e, seed) for e in todo]
    bar = tqdm(total=count, initial=skipped, desc="demos", unit="demo", disable=not progress)
    try:
        if workers <= 1 and not randomize:
            _init_worker(scenario_name)
            results = map(_work, jobs)
            for s in results:
                summaries[s["id"]] = s
                bar.update()
        else:
            # A randomised demo builds a station of its own, and each build keeps ~35 MB that no collection
            # frees (Drake's VTK renderer, measured): its worker is replaced every RECYCLE_AFTER demos.
            recycle = RECYCLE_AFTER if randomize else None
            with mp.get_context("spawn").Pool(max(workers, 1), initializer=_init_worker, initargs=(scenario_name, randomize),
                                              maxtasksperchild=recycle) as pool:
                for s in pool.imap_unordered(_work, jobs):
                    summaries[s["id"]] = s
                    bar.update()
    finally:
        bar.close()
        # Whatever happened, the manifest says which demos are done.
        write_atomic(old, manifest_bytes(meta, entries, summaries))
    return {"made": len(todo), "skipped": skipped, "attempts": sum(s["attempts"] for s in summaries.values())}


def load_dataset(path, require_complete: bool = True) -> list[dict]:
    """Every demo's record (demo.json content plus 'folder'), in index order, validated.

    Raises ValueError naming the first bad record and what is wrong.
    """
    path = Path(path)
    try:
        manifest = json.loads((path / "manifest.json").read_text())
    except FileNotFoundError:
        raise ValueError(f"{path}: no manifest.json; expected a dataset written by `icub-drake demos`") from None
    if manifest.get("format") != FORMAT:
        raise ValueError(f"{path}/manifest.json: format {manifest.get('format')!r}; expected {FORMAT!r}")
    records = []
    for entry in manifest["demos"]:
        folder = path / "demos" / entry["id"]
        if not entry.get("done"):
            if require_complete:
                raise ValueError(f"demo {entry['id']}: not done (interrupted dataset; rerun `icub-drake demos` to finish)")
            continue
        try:
            record = read_demo(folder)
        except ValueError as exc:
            raise ValueError(f"demo {exc}") from None
        if record["task"] != entry["task"] or record["frames"] != entry["frames"]:
            raise ValueError(f"demo {entry['id']}: demo.json disagrees with manifest.json (task/frames)")
        record["folder"] = folder
        records.append(record)
    return records


def load_trajectory(record: dict) -> dict[str, np.ndarray]:
    """The recorded arrays of a loaded record, shape-checked."""
    with np.load(Path(record["folder"]) / "trajectory.npz") as data:
        arrays = {k: data[k] for k in data.files}
    T = len(arrays.get("times", []))
    for name, width in ARRAYS.items():
        a = arrays.get(name)
        want = (T,) if width == 1 else (T, width)
        if a is None or a.shape != want:
            raise ValueError(f"demo {record['id']}: trajectory.npz {name} has shape {None if a is None else a.shape}; expected {want}")
    return arrays
