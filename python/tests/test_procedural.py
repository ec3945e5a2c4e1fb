"""ss.procedural: options as classes, drawing determinism, tone and targets against plain formulas,
and the bundled atlases redrawn from their JSON."""
import os

import numpy as np
import pytest

import stylespheres as ss
from conftest import requires, sphere_normals

pytestmark = requires("procedural", "procedural")
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def test_style_options_fields_defaults_and_validation():
    o = ss.procedural.StyleOptions()
    assert o.kind == "hatching" and o.seed == 0 and o.hatch_spacing == 5.0 and o.shading == "smooth"
    assert o.light == pytest.approx((-0.45, 0.55, 0.70)) and o.paper == (246, 242, 232)
    assert "outline_px" in ss.procedural.StyleOptions.fields
    with pytest.raises(ValueError, match="toon_levels"):
        ss.procedural.StyleOptions(toon_levels=1)
    with pytest.raises(ValueError, match="kind"):
        ss.procedural.StyleOptions(kind="charcoal")
    with pytest.raises(ValueError, match="ink"):
        ss.procedural.StyleOptions(ink=(0, 0, 300))
    with pytest.raises(TypeError):
        ss.procedural.StyleOptions(spacing=3)
    o = ss.procedural.StyleOptions.defaults("outlined", seed=4)
    assert o.kind == "outlined" and o.seed == 4 and o.has_outline


def test_target_options_validation():
    t = ss.procedural.TargetOptions(shape="torus", width=64, height=48)
    assert (t.width, t.height, t.shape) == (64, 48, "torus")
    assert len(t.spheres) == 3
    with pytest.raises(ValueError, match="shape"):
        ss.procedural.TargetOptions(shape="cube")
    with pytest.raises(ValueError, match="width"):
        ss.procedural.TargetOptions(width=0)


def test_sphere_target_matches_the_plain_formula():
    t = ss.procedural.TargetOptions(shape="sphere", width=64, height=64, radius=24, band=6)
    gb = ss.procedural.analytic_target(t)
    normals, mask = sphere_normals(64, 24)
    # Pixels right on the rim may go either way; everywhere else the mask is the disc.
    c = 31.5
    y, x = np.mgrid[0:64, 0:64]
    rr = np.hypot(x - c, y - c)
    far = np.abs(rr - 24) > 0.05
    assert np.array_equal(gb.mask[far], mask[far])
    inside = mask & (rr < 23)
    assert np.abs(gb.normals[inside] - normals[inside]).max() < 1e-4
    assert gb.band == 6


def test_tone_is_the_lambert_formula_and_draw_is_deterministic():
    gb = ss.procedural.sphere_gbuffer(80, 32, 8)
    o = ss.procedural.StyleOptions.defaults("grain", seed=3)
    tone = ss.procedural.tone(gb, o)
    assert tone.shape == (80, 80) and tone.dtype == np.float32
    light = np.array(o.light) / np.linalg.norm(o.light)
    m = gb.mask
    expect = o.ambient + (1 - o.ambient) * np.clip(gb.normals[m] @ light, 0, None)
    assert np.abs(tone[m] - expect).max() < 1e-4
    assert np.all(tone[~m] == 1)
    a = ss.procedural.draw(gb, o)
    b = ss.procedural.draw(gb, o)
    assert a.shape == (80, 80, 3) and a.dtype == np.uint8 and np.array_equal(a, b)
    o.seed = 4
    c = ss.procedural.draw(gb, o)
    assert np.mean(a[m] != c[m]) > 0.3  # another hand: the grain differs almost everywhere
    # Dark side darker than the lit side.
    lum = a.astype(float).mean(axis=2)
    lit = m & (gb.normals @ light > 0.8)
    dark = m & (gb.normals @ light < 0.0)
    assert lum[lit].mean() - lum[dark].mean() > 60


def test_make_atlas_geometry_and_the_bundled_atlases_redraw():
    o = ss.procedural.StyleOptions.defaults("stipple", seed=1)
    a = ss.procedural.make_atlas(o, 96, 8)
    assert a.rgb.shape == (96, 96, 3)
    assert a.center == pytest.approx((47.5, 47.5)) and a.radius == pytest.approx(39.5)
    j = o.to_json()
    assert j["kind"] == "stipple"
    back = ss.procedural.StyleOptions.from_json(j)
    assert repr(back) == repr(o)
    path = os.path.join(REPO, "data", "styles", "pencil_hatching.json")
    style = ss.procedural.StyleOptions.from_atlas(path)
    assert style.kind == "hatching" and style.has_outline
    bundled = ss.Atlas.load(path)
    redrawn = ss.procedural.make_atlas(style, bundled.rgb.shape[1], bundled.margin)
    assert np.array_equal(redrawn.rgb, bundled.rgb)
