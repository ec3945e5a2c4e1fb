"""The experiment runner's --quick grid end to end, through a local Dask cluster: every case in the
CSV, the reference rows consistent, the paper's search closer to the truth than the lit sphere, and
the plots, montage and page written."""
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


def test_quick_grid(tmp_path):
    pytest.importorskip("dask.distributed")
    import run

    out = tmp_path / "quick"
    assert run.main(["--quick", "--out", str(out)]) == 0
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    import grid
    expected = run.quick_grid(grid.available_strategies())
    assert len(rows) == len(expected)
    by = {(r["input"], r["strategy"]): r for r in rows}
    for style in ("hatching", "stipple"):
        inp = f"{style}/sphere64"
        lit, floor, tgt, exact = (by[(inp, s)] for s in ("envmap", "floor", "targeted", "full-exact"))
        assert float(lit["gap_share"]) == pytest.approx(0.0)
        assert float(floor["gap_share"]) == pytest.approx(1.0)
        tex = {s: float(by[(inp, s)]["object.band_energy_distance"]) for s in ("envmap", "floor", "targeted")}
        # The lit sphere stretches a 48 px atlas over a 64 px sphere and blurs its texture;
        # the paper's search copies pixels and keeps it.
        assert tex["targeted"] < tex["envmap"], tex
        assert float(tgt["seconds"]) > 0 and float(exact["seconds"]) > 0
        assert 0 <= float(tgt["object.ssim"]) <= 1
        assert math.isfinite(float(tgt["object.source.seam_contrast"]))
    bundled = [r for r in rows if r["kind"] == "bundled"]
    assert len(bundled) == 2 and all(r["object.ssim"] == "" for r in bundled)
    assert all(math.isfinite(float(r["atlas.band_energy_distance"])) for r in bundled)
    for f in ("index.html", "montage.png", "time_quality.png", "metrics.png", "findings.md"):
        assert (out / f).stat().st_size > 500, f
    assert all((out / r["image"]).exists() for r in rows)
    page = (out / "index.html").read_text()
    assert "results.csv" in page and "montage.png" in page
