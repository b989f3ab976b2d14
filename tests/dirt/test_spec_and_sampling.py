import json
from pathlib import Path

import numpy as np
import pytest

from icub_drake.dirt.ink import CELL, InkGrid, rasterize
from icub_drake.dirt.partial import BIN_INSIDE, MIN_LEFT, PILE_X, THINNED_LEFT, bin_positions, partly_cleaned
from icub_drake.dirt.sampling import LENTIL_DIAMETER, LENTIL_LAYOUTS, sample_dirt, sample_lentils, sample_scribble
from icub_drake.dirt.spec import PUSHED_X_MAX, PUSHED_Y_MAX, WORKSPACE, DirtSpec, DirtSpecError, Scribble, dirt_from_dict, load_dirt_spec, save_dirt_spec


@pytest.mark.parametrize("task", ["wipe", "sweep"])
def test_round_trip_through_a_spec_file_is_exact(tmp_path, task):
    spec = sample_dirt(np.random.default_rng(7), task)
    path = save_dirt_spec(spec, tmp_path / "dirt.json")
    again = load_dirt_spec(path)
    assert again.to_dict() == spec.to_dict()
    # Saving the loaded spec gives the same bytes.
    assert save_dirt_spec(again, tmp_path / "again.json").read_bytes() == path.read_bytes()


def test_the_design_doc_examples_load():
    wipe = dirt_from_dict({"task": "wipe", "scribble": {"strokes": [[[-0.22, 0.05], [-0.20, 0.09]]], "width": 0.006}})
    sweep = dirt_from_dict({"task": "sweep", "lentils": [[-0.21, 0.12], [-0.215, 0.125]]})
    assert wipe.scribble.width == 0.006 and len(sweep.lentils) == 2


@pytest.mark.parametrize(
    "data, message",
    [
        ([1, 2], "a dirt spec must be a JSON object, got list"),
        ({"task": "mop"}, r"task: expected one of \['wipe', 'sweep'\], got 'mop'"),
        ({"task": "sweep", "lentils": []}, "lentils: expected at least one lentil, got none"),
        ({"task": "sweep"}, "got no 'lentils' key"),
        ({"task": "sweep", "lentils": [[-0.2, 0.1, 0.0]]}, r"lentils: expected a list of \[x, y\] points \(shape \(n, 2\)\), got shape \(1, 3\)"),
        ({"task": "sweep", "lentils": [["a", 0.1]]}, r"lentils: expected a list of \[x, y\] points in metres"),
        ({"task": "sweep", "lentils": [[-0.2, 0.1]], "scribble": {}}, r"unknown key 'scribble' for task 'sweep'"),
        ({"task": "wipe", "scribble": {"strokes": []}}, "scribble.strokes: expected at least one stroke"),
        ({"task": "wipe", "scribble": {"strokes": [[[-0.2, 0.1]]]}}, r"scribble.strokes\[0\]: a stroke needs at least 2 points"),
        ({"task": "wipe", "scribble": {"strokes": [[[-0.2, 0.1], [-0.21, 0.1]]], "width": 0.5}}, "scribble.width: expected a pen width between"),
        ({"task": "wipe", "scribble": {"strokes": [[[-0.2, 0.1], [-0.21, 0.1]]], "colour": "red"}}, r"unknown key scribble.'colour'"),
        ({"task": "sweep", "lentils": [[-0.2, 0.1], [-0.40, 0.1]]}, r"dirt point \(-0.400, 0.100\) m is outside the workspace the robot can clean"),
        ({"task": "sweep", "lentils": [[float("nan"), 0.1]]}, "points must be finite"),
        ({"task": "wipe", "scribble": {"strokes": [[[-0.2, 0.1], [-0.21, 0.1]]], "amount": 0}}, r"scribble.amount: expected the ink left as a fraction in \[0.01, 1\] \(a pen line is 1; fainter is a clean table\), got 0"),
        ({"task": "wipe", "scribble": {"strokes": [[[-0.2, 0.1], [-0.21, 0.1]]], "amount": 1e-300}}, r"scribble.amount: .* got 1e-300"),
        ({"task": "wipe", "scribble": {"strokes": [[[-0.2, 0.1 + 1e-6 * i] for i in range(20001)]]}}, r"scribble.strokes: 20001 points; expected at most 20000"),
        ({"task": "sweep", "lentils": [[-0.2, 0.1]] * 5}, r"lentils\[0\] and lentils\[1\] are 0.0 mm apart; lentils are 5 mm discs"),
        ({"task": "sweep", "lentils": [[-0.2, 0.1], [-0.22, 0.1], [-0.222, 0.1]]}, r"lentils\[1\] and lentils\[2\] are 2.0 mm apart"),
        ({"task": "sweep", "lentils": [[-0.2, 0.1]], "binned": [[-0.12, 0.1], [-0.12, 0.101]]}, r"binned\[0\] and binned\[1\] are 1.0 mm apart"),
        ({"task": "sweep", "lentils": [[-0.265 + 0.006 * (i % 13), 0.035 + 0.006 * (i // 13)] for i in range(151)]}, r"lentils: 151 lentils \(binned included\); expected at most 150"),
    ],
)
def test_bad_specs_are_named(data, message):
    with pytest.raises(DirtSpecError, match=message):
        dirt_from_dict(data)


def test_bad_files_are_named(tmp_path):
    with pytest.raises(DirtSpecError, match="not found"):
        load_dirt_spec(tmp_path / "none.json")
    with pytest.raises(DirtSpecError, match=r"is a directory; expected a JSON file"):
        load_dirt_spec(tmp_path)
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100000 + "]" * 100000)
    with pytest.raises(DirtSpecError, match=r"deep.json: nested too deeply to be a dirt spec"):
        load_dirt_spec(deep)
    binary = tmp_path / "binary.json"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(DirtSpecError, match=r"binary.json"):
        load_dirt_spec(binary)
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    with pytest.raises(DirtSpecError, match="bad.json: not valid JSON"):
        load_dirt_spec(bad)
    bad.write_text(json.dumps({"task": "sweep", "lentils": [[0.5, 0.5]]}))
    with pytest.raises(DirtSpecError, match=r"bad.json: lentils\[0\]: dirt point"):
        load_dirt_spec(bad)


def test_scribbles_are_inside_the_workspace_and_pen_sized():
    rng = np.random.default_rng(0)
    for _ in range(30):
        spec = sample_scribble(rng)
        assert WORKSPACE.contains(spec.points()).all()
        assert 0.005 <= spec.scribble.width <= 0.008
        lengths = [np.linalg.norm(np.diff(s, axis=0), axis=1).sum() for s in spec.scribble.strokes]
        assert all(0.025 <= length <= 0.205 for length in lengths)


@pytest.mark.parametrize("layout", sorted(LENTIL_LAYOUTS))
def test_lentils_are_inside_separate_and_counted(layout):
    rng = np.random.default_rng(1)
    for _ in range(30):
        spec = sample_lentils(rng, layout=layout)
        assert spec.meta["layout"] == layout
        assert 6 <= len(spec.lentils) <= 60
        assert WORKSPACE.contains(spec.lentils).all()
        gaps = np.linalg.norm(spec.lentils[:, None] - spec.lentils[None], axis=-1) + np.eye(len(spec.lentils))
        assert gaps.min() >= LENTIL_DIAMETER
        dirt_from_dict(spec.to_dict())  # a valid spec


def test_the_layouts_are_what_they_say():
    rng = np.random.default_rng(2)
    for _ in range(20):
        apart = sample_lentils(rng, layout="apart").lentils
        # Two clusters 10 cm apart with spreads of at most 1.5 cm span at least 7 cm; one cluster rarely does.
        assert np.ptp(apart, axis=0).max() >= 0.07
        clusters = sample_lentils(rng, layout="clusters").lentils
        assert 20 <= len(clusters) <= 60
        groups = sample_lentils(rng, layout="groups").lentils
        assert 6 <= len(groups) <= 32
        strays = sample_lentils(rng, layout="strays").lentils
        gaps = np.linalg.norm(strays[:, None] - strays[None], axis=-1) + np.eye(len(strays))
        assert gaps.min() >= 0.015
        line = sample_lentils(rng, layout="line").lentils
        centred = line - line.mean(0)
        singular = np.linalg.svd(centred, compute_uv=False)
        assert singular[1] / singular[0] < 0.1  # nearly one-dimensional
        assert np.ptp(centred @ np.linalg.svd(centred)[2][0]) >= 0.06


def test_layouts_are_drawn_in_their_shares():
    rng = np.random.default_rng(3)
    drawn = [sample_lentils(rng).meta["layout"] for _ in range(400)]
    for name, share in LENTIL_LAYOUTS.items():
        assert drawn.count(name) / len(drawn) == pytest.approx(share, abs=0.06), name
    with pytest.raises(ValueError, match="'pile'"):
        sample_lentils(rng, layout="pile")


# The sweeps campaigns ran before the sampler drew layouts were these clusters: seed 1's, for instance.
CLUSTERS_SEED1 = (39, [-0.1935309842931018, 0.07002326583412624])


def test_clusters_are_the_earlier_sampler_s_draws():
    # The campaigns before the layouts (and the sweeps that used to diverge) drew these lentils for seed 1.
    spec = sample_lentils(np.random.default_rng(1), layout="clusters")
    assert len(spec.lentils) == CLUSTERS_SEED1[0]
    np.testing.assert_allclose(spec.lentils[0], CLUSTERS_SEED1[1], atol=1e-12)


def test_sampling_is_repeatable_for_a_seed():
    a = sample_dirt(np.random.default_rng(5), "wipe").to_dict()
    b = sample_dirt(np.random.default_rng(5), "wipe").to_dict()
    c = sample_dirt(np.random.default_rng(6), "wipe").to_dict()
    assert a == b and a != c


def test_rasterised_ink_has_the_pen_width_and_length():
    # A straight 10 cm stroke, 6 mm wide, along y: about 10 cm × 6 mm of ink.
    x = -0.22
    grid = rasterize(Scribble((np.array([[x, 0.05], [x, 0.15]]),), 0.006))
    area = grid.total() * CELL**2
    assert area == pytest.approx(0.10 * 0.006, rel=0.15)
    xs, ys = grid.cell_centers()
    column = grid.amount[:, np.argmin(abs(xs - x))]
    assert column[(ys > 0.06) & (ys < 0.14)].min() == pytest.approx(1.0)
    assert grid.amount[:, abs(xs - x) > 0.006].max() == 0.0
    assert InkGrid.empty().total() == 0.0


def test_a_faded_scribble_round_trips_and_rasterises_scaled(tmp_path):
    stroke = np.array([[-0.23, 0.10], [-0.23, 0.16]])
    full, faded = (dirt_from_dict({"task": "wipe", "scribble": {"strokes": [stroke.tolist()], **extra}})
                   for extra in ({}, {"amount": 0.4}))
    assert "amount" not in full.to_dict()["scribble"]  # the default stays implicit: old files read the same
    assert load_dirt_spec(save_dirt_spec(faded, tmp_path / "d.json")).scribble.amount == 0.4
    assert rasterize(faded.scribble).amount.max() == pytest.approx(0.4 * rasterize(full.scribble).amount.max())


@pytest.mark.parametrize("task", ["wipe", "sweep"])
def test_a_partly_cleaned_table_keeps_some_dirt_inside_the_workspace(task):
    for seed in range(20):
        rng = np.random.default_rng(seed)
        spec = sample_dirt(rng, task)
        part = partly_cleaned(spec, rng)
        assert part.meta["partly_cleaned"] and part.task == task
        again = dirt_from_dict(part.to_dict())  # a valid spec: inside the workspace, strokes of 2+ points
        assert 1 <= len(again.points()) <= len(spec.points())  # a thinned sweep table may keep 1 lentil
        if task == "wipe":
            assert len(again.points()) >= max(2, MIN_LEFT * len(spec.points()) - 1)
            assert 0.12 - 1e-9 <= part.scribble.amount <= 1.0
    lentils = sample_dirt(np.random.default_rng(0), "sweep")
    thinned = [len(partly_cleaned(lentils, np.random.default_rng(k)).lentils) for k in range(20)]
    assert min(thinned) < len(lentils.lentils)  # a band does clear lentils


def test_a_partly_swept_table_leaves_a_pile_along_the_edge_and_no_overlaps():
    # What a pass leaves (dirt.partial's docstring): lentils pushed up to the table's edge and along it
    # in +y, as far as the reachable region and the CNN's crop go.
    piles = 0
    for seed in range(30):
        rng = np.random.default_rng(seed)
        part = partly_cleaned(sample_dirt(rng, "sweep"), rng)
        gaps = np.linalg.norm(part.lentils[:, None] - part.lentils[None], axis=2) + np.eye(len(part.lentils))
        assert gaps.min() >= LENTIL_DIAMETER
        assert part.lentils[:, 0].max() <= PUSHED_X_MAX and part.lentils[:, 1].max() <= PUSHED_Y_MAX
        piles += bool(np.any(part.lentils[:, 0] >= PILE_X[0]))
    assert piles >= 25


def test_some_partly_swept_tables_keep_only_a_few_lentils():
    # What a good second pass leaves: 1-8 lentils (the v4 network read such tables as a scribble).
    counts = np.array([len(partly_cleaned(sample_dirt(rng := np.random.default_rng(seed), "sweep"), rng).lentils)
                       for seed in range(60)])
    assert counts.min() == THINNED_LEFT[0] and np.sum(counts <= 2) >= 5
    assert np.sum(counts > THINNED_LEFT[1]) >= 20  # many still hold more


def test_binned_lentils_lie_apart_inside_the_bin_and_round_trip(tmp_path):
    rng = np.random.default_rng(3)
    binned = bin_positions(np.r_[np.full(30, 0.12), np.full(10, 0.25)], rng)
    assert len(binned) == 40 and np.all(BIN_INSIDE.contains(binned))
    gaps = np.linalg.norm(binned[:, None] - binned[None], axis=2) + np.eye(len(binned))
    assert gaps.min() >= LENTIL_DIAMETER
    assert abs(np.median(binned[:30, 1]) - 0.13) < 0.02  # near the y they left the table at
    spec = DirtSpec("sweep", lentils=np.array([[-0.21, 0.12]]), meta={"partly_cleaned": True}, binned=binned)
    again = load_dirt_spec(save_dirt_spec(spec, tmp_path / "d.json"))
    assert np.array_equal(again.binned, np.round(binned, 6))


def test_binned_lentils_are_checked():
    spec = dirt_from_dict({"task": "sweep", "lentils": [[-0.21, 0.12]], "binned": [[-0.12, 0.1]]})
    assert spec.binned.shape == (1, 2)
    with pytest.raises(DirtSpecError, match="binned: expected a list of"):
        dirt_from_dict({"task": "sweep", "lentils": [[-0.21, 0.12]], "binned": [[-0.12]]})
    with pytest.raises(DirtSpecError, match="unknown key 'binned' for task 'wipe'"):
        dirt_from_dict({"task": "wipe", "scribble": {"strokes": [[[-0.22, 0.05], [-0.20, 0.09]]]}, "binned": []})


def test_lentils_by_the_edge_need_a_spec_marked_partly_cleaned():
    by_edge = {"task": "sweep", "lentils": [[-0.16, 0.12], [-0.22, 0.10]]}
    with pytest.raises(DirtSpecError, match=r"\(-0.160, 0.120\) m is outside the workspace"):
        dirt_from_dict(by_edge)
    assert len(dirt_from_dict(dict(by_edge, meta={"partly_cleaned": True})).lentils) == 2
    assert len(dirt_from_dict({"task": "sweep", "lentils": [[-0.16, 0.295]], "meta": {"partly_cleaned": True}}).lentils) == 1
    for beyond in ([-0.151, 0.12], [-0.16, 0.305]):
        with pytest.raises(DirtSpecError, match="outside the workspace"):
            dirt_from_dict({"task": "sweep", "lentils": [beyond], "meta": {"partly_cleaned": True}})


def test_every_sampled_point_stays_inside_the_workspace_through_a_spec_file(tmp_path):
    # The first data sets held a few scribbles whose corner steps left the workspace by < 1 mm, which the
    # spec loader (rightly) refused when the demos' dirt.json files were read back.
    for seed in range(300):
        spec = sample_dirt(np.random.default_rng(seed), "wipe")
        assert WORKSPACE.contains(spec.points()).all(), f"seed {seed}: a sampled point outside the workspace"
        dirt_from_dict(spec.to_dict())
        again = load_dirt_spec(save_dirt_spec(spec, tmp_path / "dirt.json"))
        assert again.to_dict() == spec.to_dict()
        assert WORKSPACE.contains(again.points()).all(), f"seed {seed}: a point read back outside the workspace"


def test_a_jittered_layout_moves_each_lentil_a_little_and_keeps_it_in_the_workspace_and_apart():
    from icub_drake.dirt.sampling import jittered

    layout = load_dirt_spec(Path(__file__).resolve().parents[1] / "data" / "layouts" / "corners.json")
    lentils = layout.lentils
    moved = jittered(layout, np.random.default_rng(3), 0.005).lentils
    assert moved.shape == lentils.shape and np.abs(moved - lentils).max() <= 0.005
    assert (np.abs(moved - lentils) > 1e-4).mean() > 0.8 and WORKSPACE.contains(moved).all()
    d = np.linalg.norm(moved[:, None] - moved[None], axis=2) + np.eye(len(moved))
    assert d.min() >= LENTIL_DIAMETER
    assert np.array_equal(moved, jittered(layout, np.random.default_rng(3), 0.005).lentils)

