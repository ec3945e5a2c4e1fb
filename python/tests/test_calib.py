"""ss.calibrate: the sphere_calibrate pipeline from numpy, against a disc drawn at a known place."""
import numpy as np
import pytest

import stylespheres as ss
from conftest import requires

pytestmark = requires("calib", "calibrate")


def drawn_disc(w=320, h=240, cx=171.3, cy=118.6, r=77.0):
    """A shaded disc with an ink rim on paper, anti-aliased by supersampling."""
    s = 4
    y, x = np.mgrid[0:h * s, 0:w * s].astype(np.float64)
    x, y = (x + 0.5) / s - 0.5, (y + 0.5) / s - 0.5
    d = np.hypot(x - cx, y - cy)
    shade = np.clip(0.35 + 0.5 * (-(x - cx) / r * 0.5 - (y - cy) / r * 0.5 + 0.6), 0.1, 1.0)
    grey = np.where(d < r, 60 + 150 * shade, 236.0)
    grey = np.where(np.abs(d - r) < 1.5, 30.0, grey)
    img = grey.reshape(h, s, w, s).mean(axis=(1, 3))
    return np.repeat(img[:, :, None], 3, axis=2).round().astype(np.uint8)


def test_calibrate_finds_the_disc_and_returns_an_atlas():
    atlas, report = ss.calibrate(drawn_disc(), ss.CalibOptions(size=128))
    e = report["ellipse"]
    assert abs(e["cx"] - 171.3) < 0.7 and abs(e["cy"] - 118.6) < 0.7
    assert abs((e["a"] + e["b"]) / 2 - 77.0) < 1.0
    assert report["fit"]["inliers"] > 100 and report["fit"]["rms_px"] < 1.0
    assert isinstance(atlas, ss.Atlas)
    assert abs(atlas.radius - 64) < 1e-6 and atlas.margin == 16


def test_calibrate_is_repeatable():
    a1, r1 = ss.calibrate(drawn_disc())
    a2, r2 = ss.calibrate(drawn_disc())
    assert np.array_equal(np.asarray(a1.rgb), np.asarray(a2.rgb))
    assert r1["ellipse"] == r2["ellipse"]


def test_no_sphere_and_bad_options_raise_value_error():
    blank = np.full((200, 260, 3), 236, np.uint8)
    with pytest.raises(ValueError, match="no sphere"):
        ss.calibrate(blank)
    with pytest.raises(ValueError, match="size"):
        ss.CalibOptions(size=3)
    with pytest.raises(ValueError, match="shape"):
        ss.CalibOptions(shape="square")
    assert ss.CalibOptions(hint=(10.0, 20.0, 30.0)).hint == (10.0, 20.0, 30.0)


def test_options_mirror_the_cpp_defaults_and_refusals():
    """The refusal thresholds are Python fields with the C++ defaults; a threshold nothing can pass
    turns the drawn disc into "no sphere" unless a hint is given (then the hinted outline is taken)."""
    o = ss.CalibOptions()
    assert (o.min_rim_snr, o.min_arc_bend, o.max_spill_runs) == (1.6, 0.5, 2)
    assert {"min_rim_snr", "min_arc_bend", "max_spill_runs"} <= set(ss.CalibOptions.fields)
    with pytest.raises(ValueError, match="no sphere"):
        ss.calibrate(drawn_disc(), ss.CalibOptions(min_rim_snr=100.0))
    _, report = ss.calibrate(drawn_disc(), ss.CalibOptions(min_rim_snr=100.0, hint=(171.0, 119.0, 77.0)))
    assert abs(report["ellipse"]["cx"] - 171.3) < 0.7
    with pytest.raises(ValueError, match="min_rim_snr"):
        ss.CalibOptions(min_rim_snr=1e6)
