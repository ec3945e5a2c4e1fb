import os
import subprocess

import numpy as np
import pytest

import stylespheres as ss
from conftest import app_path, requires

pytestmark = requires("synth", "synthesize")

# ss::synth::Options' coherent-mode defaults (include/ss/synth/options.hpp).
DEFAULTS = dict(tone_weight=0.3, tone_sigma=8.0, position_weight=0.0, coherence=True, coherence_factor=0.65,
                tone_feedback=2.0, feedback_radius=3, feedback_sigma=1.0, tone_inset=1.0, tone_balance=2.5, rim_anchor=8.0, band_guide=3e4,
                tone_shift=0.0,
                shift_speed=1.5, shift_speed_span=1.0)


def test_options_mirror_the_cpp_struct():
    o = ss.SynthOptions()
    assert (o.init, o.search, o.window, o.patch, o.weighting, o.sigma, o.feature, o.order) == (
        "envmap", "coherent", 3, 5, "gaussian", 1.0, "luminance", "scanline")
    assert (o.interval, o.passes, o.silhouette, o.band, o.inset, o.seed, o.threads) == (4, 1, True, 10, 0.97, 0, 1)
    assert "window" in ss.SynthOptions.fields
    p = ss.SynthOptions.preset("paper")
    assert (p.search, p.window, p.patch) == ("targeted", 5, 5)
    assert repr(ss.SynthOptions.preset("coherent")) == repr(ss.SynthOptions())
    with pytest.raises(ValueError, match="preset = 'fast'"):
        ss.SynthOptions.preset("fast")
    o = ss.SynthOptions(search="envmap", order="random", seed=3)
    assert o.search == "envmap" and o.order == "random" and o.seed == 3
    with pytest.raises(ValueError, match="window = 4"):
        ss.SynthOptions(window=4)
    with pytest.raises(ValueError, match="search = 'bogus': expected one of targeted"):
        ss.SynthOptions(search="bogus")
    with pytest.raises(TypeError):
        ss.SynthOptions(windw=5)


def test_coherent_fields_mirror_the_cpp_struct():
    o = ss.SynthOptions()
    for f in ("tone_weight", "tone_sigma", "position_weight", "coherence", "coherence_factor", "tone_feedback",
              "feedback_radius", "feedback_sigma", "tone_inset", "tone_balance", "rim_anchor", "band_guide", "tone_shift", "shift_speed",
              "shift_speed_span"):
        assert f in ss.SynthOptions.fields
    assert (o.tone_weight, o.tone_sigma, o.position_weight, o.coherence, o.coherence_factor) == (
        DEFAULTS["tone_weight"], DEFAULTS["tone_sigma"], DEFAULTS["position_weight"], DEFAULTS["coherence"],
        DEFAULTS["coherence_factor"])
    assert (o.tone_feedback, o.feedback_radius, o.feedback_sigma, o.tone_shift) == (
        DEFAULTS["tone_feedback"], DEFAULTS["feedback_radius"], DEFAULTS["feedback_sigma"], DEFAULTS["tone_shift"])
    assert (o.shift_speed, o.shift_speed_span) == (DEFAULTS["shift_speed"], DEFAULTS["shift_speed_span"])
    assert (o.tone_inset, o.tone_balance) == (DEFAULTS["tone_inset"], DEFAULTS["tone_balance"])
    assert (o.rim_anchor, o.band_guide) == (DEFAULTS["rim_anchor"], DEFAULTS["band_guide"])
    for field, bad in (("tone_weight", -1.0), ("tone_sigma", 0.0), ("position_weight", float("nan")),
                       ("coherence_factor", 0.0), ("tone_feedback", -0.5), ("feedback_radius", 0),
                       ("feedback_sigma", 101.0), ("tone_shift", 1.5),
                       ("shift_speed", -1.0), ("shift_speed_span", 0.0), ("tone_inset", 0.0),
                       ("tone_inset", 1.5), ("tone_balance", -1.0), ("rim_anchor", -1.0), ("band_guide", -1.0)):
        with pytest.raises(ValueError, match=field):
            ss.SynthOptions(**{field: bad})
    # The coherent sweep refuses what it would ignore; the paper preset takes it.
    with pytest.raises(ValueError, match="order = 'random': expected scanline for search coherent"):
        ss.SynthOptions(order="random")
    ss.SynthOptions(search="targeted", window=5, order="random")


def test_coherent_and_paper_differ_and_coherence_matters(atlas, gbuffer):
    d = ss.synthesize(atlas, gbuffer)
    np.testing.assert_array_equal(d.rgb, ss.synthesize(atlas, gbuffer, ss.SynthOptions.preset("coherent")).rgb)
    p = ss.synthesize(atlas, gbuffer, ss.SynthOptions.preset("paper"))
    assert (d.rgb != p.rgb).any()
    assert (d.rgb != ss.synthesize(atlas, gbuffer, ss.SynthOptions(coherence=False)).rgb).any()
    assert (d.source[gbuffer.mask] >= 0).all()


def test_synthesize_is_deterministic_and_measurable(atlas, gbuffer):
    opts = ss.SynthOptions(search="targeted", seed=0, band=6)
    r1 = ss.synthesize(atlas, gbuffer, opts)
    r2 = ss.synthesize(atlas, gbuffer, ss.SynthOptions(search="targeted", seed=0, band=6, threads=2))
    assert r1.rgb.shape == (64, 64, 3) and r1.rgb.dtype == np.uint8
    np.testing.assert_array_equal(r1.rgb, r2.rgb)
    np.testing.assert_array_equal(np.asarray(r1), r1.rgb)
    assert r1.source.shape == (64, 64, 2) and r1.source.dtype == np.int32
    mask = gbuffer.mask
    assert (r1.source[mask] >= 0).all()
    assert r1.object_pixels == mask.sum()
    # compare() takes the result itself and its source map.
    s = ss.metrics.compare(r1, r1.initial, gbuffer, atlas=atlas)
    assert s.object.source is not None
    # The source statistics against the same ones counted here from the source map: a run goes on
    # from x to x + 1 while the source moves one atlas pixel right; the share counts the distinct
    # atlas pixels used within radius + margin of the atlas centre.
    src = r1.source
    has = mask & (src[..., 0] >= 0) & (src[..., 1] >= 0)
    goes_on = np.zeros_like(has)
    goes_on[:, 1:] = has[:, 1:] & has[:, :-1] & (src[:, 1:, 0] == src[:, :-1, 0] + 1) & (src[:, 1:, 1] == src[:, :-1, 1])
    runs = (has & ~goes_on).sum()
    assert s.object.source.mean_run_length == pytest.approx(has.sum() / runs, rel=1e-12)
    assert 1 < has.sum() / runs < has.sum()  # neither single pixels nor one run: the check can tell
    h, w = atlas.rgb.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w]
    domain = np.hypot(xx - atlas.center[0], yy - atlas.center[1]) <= atlas.radius + atlas.margin
    used = {(int(x), int(y)) for x, y in src[has] if domain[y, x]}
    assert s.object.source.atlas_share == pytest.approx(len(used) / domain.sum(), rel=1e-12)
    assert 0 < s.object.source.atlas_share < 1


def test_envmap_search_is_the_lit_sphere(atlas, gbuffer):
    r = ss.synthesize(atlas, gbuffer, ss.SynthOptions(search="envmap"))
    lit = ss.lit_sphere(atlas, gbuffer, inset=0.97)
    np.testing.assert_array_equal(r.rgb[gbuffer.mask], lit[gbuffer.mask])


@pytest.mark.skipif(hasattr(ss, "AnalogyOptions"), reason="this build has the analogy bindings")
def test_full_image_searches_are_refused_without_analogy(atlas, gbuffer):
    with pytest.raises(ValueError):
        ss.synthesize(atlas, gbuffer, ss.SynthOptions(search="full-flann"))


@requires("analogy", "AnalogyOptions")
def test_full_image_analogies_through_synthesize(atlas, gbuffer):
    ao = ss.AnalogyOptions(levels=2)
    assert ss.AnalogyOptions().levels == 4 and ss.AnalogyOptions().kappa == 5.0
    with pytest.raises(ValueError, match="levels"):
        ss.AnalogyOptions(levels=0)
    o = ss.SynthOptions(search="full-flann", band=6, seed=1)
    r1 = ss.synthesize(atlas, gbuffer, o, analogy=ao)
    r2 = ss.synthesize(atlas, gbuffer, o, analogy=ao)
    np.testing.assert_array_equal(r1.rgb, r2.rgb)
    assert (r1.source[gbuffer.mask] >= 0).all()


def _run_app(tmp_path, atlas, gbuffer, args):
    app = app_path("analogy_render")
    ss.write_image(str(tmp_path / "n.exr"), np.ascontiguousarray(gbuffer.normals))
    ss.write_image(str(tmp_path / "m.png"), gbuffer.mask)
    atlas.save(str(tmp_path / "a.json"))
    out = tmp_path / "out.png"
    subprocess.run([app, "--style", str(tmp_path / "a.json"), "--normals", str(tmp_path / "n.exr"), "--mask",
                    str(tmp_path / "m.png"), "--out", str(out)] + args, check=True, capture_output=True)
    gb = ss.GBuffer.load(str(tmp_path / "n.exr"), str(tmp_path / "m.png"), band=6)
    return ss.load_image(str(out)), gb, ss.Atlas.load(str(tmp_path / "a.json"))


def test_default_is_the_same_bytes_as_analogy_render_default(tmp_path, atlas, gbuffer):
    app_rgb, gb, loaded = _run_app(tmp_path, atlas, gbuffer, ["--band", "6"])
    # The app writes the result on the drawing's paper: ss.compose, as analogy_render composes it.
    np.testing.assert_array_equal(ss.compose(ss.synthesize(loaded, gb, ss.SynthOptions(band=6)), gb, loaded), app_rgb)
    # and --preset paper is SynthOptions.preset("paper")
    app_rgb, gb, loaded = _run_app(tmp_path, atlas, gbuffer, ["--preset", "paper", "--band", "6"])
    paper = ss.SynthOptions.preset("paper")
    paper.band = 6
    np.testing.assert_array_equal(ss.compose(ss.synthesize(loaded, gb, paper), gb, loaded), app_rgb)


@pytest.mark.parametrize("search", ["targeted", "full-flann"])
def test_same_pixels_as_analogy_render(tmp_path, atlas, gbuffer, search):
    if search.startswith("full"):
        requires("analogy", "AnalogyOptions")  # fails here when the build has them and they are missing
        if not hasattr(ss, "AnalogyOptions"):
            pytest.skip("analogy bindings not built")
    app_rgb, gb, loaded = _run_app(tmp_path, atlas, gbuffer,
                                   ["--search", search, "--band", "6", "--seed", "3", "--order", "random"]
                                   if search == "targeted" else ["--search", search, "--band", "6", "--seed", "3", "--levels", "2"])
    if search == "targeted":
        r = ss.synthesize(loaded, gb, ss.SynthOptions(search=search, window=3, band=6, seed=3, order="random"))
    else:
        r = ss.synthesize(loaded, gb, ss.SynthOptions(search=search, band=6, seed=3), analogy=ss.AnalogyOptions(levels=2))
    np.testing.assert_array_equal(ss.compose(r, gb, loaded, seed=3), app_rgb)


def test_threads_give_the_app_s_bytes_at_one_and_two(tmp_path, atlas, gbuffer):
    app_rgb, _, loaded = _run_app(tmp_path, atlas, gbuffer, ["--band", "6", "--threads", "2"])
    n, m = str(tmp_path / "n.exr"), str(tmp_path / "m.png")
    loads = [ss.GBuffer.load(n, m, band=6, threads=t) for t in (1, 2)]
    for field in ("normals", "mask", "band_distance", "nearest"):
        np.testing.assert_array_equal(getattr(loads[0], field), getattr(loads[1], field))
    for t, gb in zip((1, 2), loads):
        r = ss.synthesize(loaded, gb, ss.SynthOptions(band=6, threads=t))
        np.testing.assert_array_equal(ss.compose(r, gb, loaded, threads=t), app_rgb)
    with pytest.raises(ValueError, match="threads"):
        ss.compose(r, loads[0], loaded, threads=-1)
    with pytest.raises(ValueError, match="threads"):
        ss.GBuffer.load(n, m, threads=-1)


def test_compose_backgrounds_and_the_paper_texture(atlas, gbuffer):
    res = ss.synthesize(atlas, gbuffer, ss.SynthOptions(band=6))
    flat = ss.compose(res, gbuffer, atlas, "paper-flat")
    rgba = ss.compose(res, gbuffer, atlas, "transparent")
    assert flat.shape == gbuffer.shape + (3,) and rgba.shape == gbuffer.shape + (4,)
    # Over the paper colour the transparent output is the paper-flat one (to the rounding).
    a = rgba[..., 3:].astype(float) / 255
    over = a * rgba[..., :3] + (1 - a) * np.array(atlas.background, float)
    assert np.abs(over - flat).max() <= 1.0
    assert (rgba[..., 3][gbuffer.mask] == 255).all() and (rgba[..., 3][~res.coverage] == 0).all()
    assert ss.compose(res, gbuffer, atlas, "transparent", bit_depth=16).dtype == np.uint16
    with pytest.raises(ValueError, match="background"):
        ss.compose(res, gbuffer, atlas, "purple")
    sample = np.full((32, 32, 3), 200, np.uint8)
    sample[::3] = 180
    t = ss.paper_texture(sample, (50, 70), seed=4)
    assert t.shape == (50, 70, 3) and np.array_equal(t, ss.paper_texture(sample, (50, 70), seed=4))
    assert abs(t.mean() - sample.mean()) < 2


def test_a_sheet_made_once_composes_the_same_bytes(atlas, gbuffer):
    res = ss.synthesize(atlas, gbuffer, ss.SynthOptions(band=6))
    for background, seed in [("paper", 5), ("paper-flat", 0), ("color:#204060", 0)]:
        sheet = ss.background_sheet(atlas, gbuffer.shape, background, seed=seed)
        assert sheet.shape == gbuffer.shape + (3,) and sheet.dtype == np.uint8
        np.testing.assert_array_equal(ss.compose(res, gbuffer, atlas, background, seed=seed, sheet=sheet),
                                      ss.compose(res, gbuffer, atlas, background, seed=seed))
    assert ss.background_sheet(atlas, gbuffer.shape, "transparent") is None
    # The background outside the model is the sheet itself: another seed's sheet shows.
    other = ss.background_sheet(atlas, gbuffer.shape, "paper", seed=6)
    outside = ~res.coverage
    np.testing.assert_array_equal(ss.compose(res, gbuffer, atlas, "paper", seed=5, sheet=other)[outside], other[outside])
    with pytest.raises(ValueError, match="sheet"):
        ss.compose(res, gbuffer, atlas, "paper", sheet=other[:-1])
