"""The experiment runner's --quick grid end to end, through a local Dask cluster: every case in the
CSV, the reference rows consistent, the paper's search closer to the truth than the lit sphere, real
style spheres (a matcap and a drawing made here) calibrated and a sheet without a sphere reported,
the plots, montages and page written; and the same runner against an existing scheduler."""
import csv
import math
import os
import sys

import pytest

import stylespheres as ss
from conftest import requires

pytestmark = [requires("procedural", "procedural"), requires("synth", "synthesize")]
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "experiments"))


def _real_inputs(folder):
    """A matcap (a procedural atlas image in a folder named matcaps), a shaded sphere drawn on a
    paper sheet, and a blank sheet in which calibration must find nothing."""
    import numpy as np

    (folder / "matcaps").mkdir()
    o = ss.procedural.StyleOptions.defaults("stipple", seed=5)
    ss.write_image(str(folder / "matcaps" / "dots.png"), np.asarray(ss.procedural.make_atlas(o, 96, 8).rgb))
    h = w = 240
    yy, xx = np.mgrid[0:h, 0:w]
    cx, cy, r = 121.3, 117.6, 80.0
    d = np.hypot(xx - cx, yy - cy)
    nz = np.sqrt(np.clip(1 - (d / r) ** 2, 0, 1))
    shade = 50 + 160 * np.clip(0.6 * nz - 0.4 * (xx - cx) / r - 0.3 * (yy - cy) / r, 0, 1)
    sheet = np.full((h, w, 3), 232, np.uint8)
    drawing = sheet.copy()
    drawing[d < r] = shade[d < r, None].astype(np.uint8)
    ss.write_image(str(folder / "drawing.png"), drawing)
    ss.write_image(str(folder / "blank.png"), sheet)
    return [folder / "matcaps", folder / "drawing.png", folder / "blank.png"]


def test_quick_grid(tmp_path):
    import dask.distributed  # noqa: F401  (scripts/setup.sh installs python3-distributed: missing fails)
    import run

    out = tmp_path / "quick"
    real = _real_inputs(tmp_path)
    assert run.main(["--quick", "--out", str(out)] + [a for p in real for a in ("--real", str(p))]) == 0
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    import grid
    expected = run.quick_grid(grid.available_strategies(), run.real_files([str(p) for p in real]))
    assert len(rows) == len(expected)
    by = {(r["input"], r["strategy"]): r for r in rows}
    for style in ("hatching", "stipple"):
        inp = f"{style}/sphere64"
        lit, floor, tgt, exact = (by[(inp, s)] for s in ("envmap", "floor", "targeted", "full-exact"))
        tex = {s: float(by[(inp, s)]["object.band_energy_distance"]) for s in ("envmap", "floor", "targeted")}
        # The targeted row's gap share from the CSV's own distances: (lit - method) / (lit - floor).
        gap = (tex["envmap"] - tex["targeted"]) / (tex["envmap"] - tex["floor"])
        assert float(tgt["gap_share"]) == pytest.approx(gap, rel=1e-9, abs=1e-12), (tgt["gap_share"], tex)
        # The lit sphere stretches a 48 px atlas over a 64 px sphere and blurs its texture;
        # the paper's search copies pixels and keeps it.
        assert tex["targeted"] < tex["envmap"], tex
        assert float(tgt["seconds"]) > 0 and float(exact["seconds"]) > 0
        assert 0 <= float(tgt["object.ssim"]) <= 1
        assert math.isfinite(float(tgt["object.source.seam_contrast"]))
    real_rows = {(r["input"], r["strategy"]): r for r in rows if r["set"] == "real"}
    for name in ("real-dots/sphere64", "real-drawing/sphere64"):
        lit, tgt = real_rows[(name, "envmap")], real_rows[(name, "targeted")]
        assert (out / lit["atlas_image"]).exists() and (out / tgt["image"]).exists(), name
        assert math.isfinite(float(tgt["atlas.band_energy_distance"])) and not tgt["error"], name
    blank = real_rows[("real-blank/sphere64", "targeted")]
    assert blank["error"] and not blank["image"], blank
    bundled = [r for r in rows if r["kind"] == "bundled"]
    assert len(bundled) == 2 and all(r["object.ssim"] == "" for r in bundled)
    assert all(math.isfinite(float(r["atlas.band_energy_distance"])) for r in bundled)
    for f in ("index.html", "montage.png", "montage_real.png", "time_quality.png", "metrics.png", "findings.md"):
        assert (out / f).stat().st_size > 500, f
    assert all((out / r["image"]).exists() for r in rows if r["image"])
    page = (out / "index.html").read_text()
    assert "results.csv" in page and "montage.png" in page and "Set real" in page
    assert "Not calibrated" in (out / "findings.md").read_text()


def test_existing_scheduler(tmp_path):
    """--scheduler ADDRESS: the runner uploads grid.py to an existing cluster's workers and gets the
    same pixels and numbers as with its own local cluster."""
    from dask.distributed import LocalCluster
    import run

    args = ["--quick", "--strategies", "envmap,targeted", "--real", "none"]
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tcp",
                      dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://")
        assert run.main(args + ["--out", str(tmp_path / "remote"), "--scheduler", cluster.scheduler_address]) == 0
    assert run.main(args + ["--out", str(tmp_path / "local"), "--workers", "1"]) == 0
    read = {}
    for name in ("remote", "local"):
        with open(tmp_path / name / "results.csv") as f:
            read[name] = {(r["input"], r["strategy"]): r for r in csv.DictReader(f)}
    assert read["remote"].keys() == read["local"].keys() and len(read["remote"]) == 8
    for key, r in read["remote"].items():
        loc = read["local"][key]
        assert r["object.band_energy_distance"] == loc["object.band_energy_distance"], key
        assert (tmp_path / "remote" / r["image"]).read_bytes() == (tmp_path / "local" / loc["image"]).read_bytes(), key


def test_seeds_averages_the_per_seed_gaps(capsys):
    """seeds.py's mean over seeds 1-2 is the mean of its one-seed runs (printed to 3 decimals), and
    bad input is refused naming it."""
    import seeds

    def run(args):
        seeds.main(args)
        out = capsys.readouterr().out.strip().splitlines()
        assert out[0].startswith("scene s320, seeds ")
        rows = {line.split()[0]: line for line in out[1:]}
        return {name: (float(line.split(" gap ")[1].split()[0]), float(line.split(" tone ")[1].split()[0]))
                for name, line in rows.items()}

    args = ["--scene", "s320", "--styles", "stipple", "--variant", "", "--variant", "rim_anchor=0"]
    first = run(args + ["--seeds", "1"])
    second = run(args + ["--seeds", "1", "--first", "2"])
    both = run(args + ["--seeds", "2"])
    assert set(first) == set(both) == {"defaults", "rim_anchor=0"}
    for name in both:
        for i in (0, 1):  # gap, tone
            assert both[name][i] == pytest.approx((first[name][i] + second[name][i]) / 2, abs=0.0011)
        assert 0.5 < both[name][0] < 1.0  # stipple closes most of its gap at these seeds
    assert first["defaults"][1] != second["defaults"][1]  # the seed reaches the drawing
    with pytest.raises(SystemExit, match="--variant 'rim_anchor=-1': .*rim_anchor = -1"):
        seeds.main(["--seeds", "1", "--variant", "rim_anchor=-1"])
    with pytest.raises(SystemExit, match="--variant 'bogus=1': .*no field 'bogus'"):
        seeds.main(["--seeds", "1", "--variant", "bogus=1"])
    assert seeds.parse_variant("coherence=off,window=5,tone_weight=0.5,search=targeted") == dict(
        coherence=False, window=5, tone_weight=0.5, search="targeted")
    assert seeds.parse_variant("inner_contours=on") == dict(inner_contours="on")  # a name, not a flag
    with pytest.raises(SystemExit, match="--seeds 0"):
        seeds.main(["--seeds", "0"])
