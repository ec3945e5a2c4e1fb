import math

import numpy as np
import pytest

import stylespheres as ss
from conftest import noise_rgb, sphere_normals

M = ss.metrics


def blur(img, passes=3):
    """A plain box blur (numpy only), enough to lose texture and keep tone."""
    f = img.astype(np.float64)
    for _ in range(passes):
        f = (np.roll(f, 1, 0) + f + np.roll(f, -1, 0)) / 3
        f = (np.roll(f, 1, 1) + f + np.roll(f, -1, 1)) / 3
    return np.clip(np.rint(f), 0, 255).astype(np.uint8)


def test_compare_identical_and_blurred(gbuffer):
    truth = noise_rgb(64, 64, 30, 1)
    s = M.compare(truth, truth, gbuffer.mask, band=6)
    for r in (s.object, s.band):
        assert r.pixels > 100
        assert r.tone_error == 0 and r.patch_distance == 0
        assert math.isinf(r.psnr) and r.ssim == pytest.approx(1.0, abs=1e-6)
        assert r.source is None
    d = s.to_dict()
    assert d["object"]["psnr"] is None and d["band"]["pixels"] == s.band.pixels
    b = M.compare(blur(truth), truth, gbuffer.mask, band=6)
    assert b.object.ssim < 0.5 and b.object.tone_error < 5 and b.object.patch_distance > 10
    # A GBuffer in place of the mask uses its own band: the same regions here.
    g = M.compare(blur(truth), truth, gbuffer)
    assert g.to_dict() == b.to_dict()


def test_psnr_matches_a_numpy_reference_inside_the_mask():
    a, b = noise_rgb(40, 50, 20, 2), noise_rgb(40, 50, 20, 3, base=120)
    _, mask = sphere_normals(50, 18)
    mask = mask[:40]
    mse = np.mean((a[mask].astype(float) - b[mask].astype(float)) ** 2)
    assert M.psnr(a, b, mask) == pytest.approx(10 * math.log10(255 ** 2 / mse), abs=1e-9)
    # uint8 and bool masks agree; float images in [0, 1] agree with bytes.
    assert M.psnr(a, b, mask.astype(np.uint8)) == M.psnr(a, b, mask)
    assert M.psnr(a / np.float32(255), b / np.float32(255), mask) == pytest.approx(M.psnr(a, b, mask), abs=1e-4)


def test_tone_and_sliced_wasserstein_against_known_values():
    a = noise_rgb(60, 60, 25, 4)
    full = np.ones((60, 60), bool)
    assert M.tone_error(a, np.clip(a.astype(int) + 10, 0, 255).astype(np.uint8), full) == pytest.approx(10, abs=0.5)
    assert M.sliced_wasserstein(a, full, a, full) == 0.0
    f = a.astype(np.float32) / 255
    d10 = M.sliced_wasserstein(f, full, f + np.float32(10 / 255), full)
    d20 = M.sliced_wasserstein(f, full, f + np.float32(20 / 255), full)
    assert d10 == pytest.approx(10, abs=3) and d20 / d10 == pytest.approx(2, abs=1e-3)
    o = M.PatchDistanceOptions(seed=3)
    other = noise_rgb(60, 60, 25, 5)
    assert M.sliced_wasserstein(a, full, other, full, o) == M.sliced_wasserstein(a, full, other, full, o)
    assert M.sliced_wasserstein(a, full, other, full, o) != M.sliced_wasserstein(a, full, other, full, M.PatchDistanceOptions(seed=4))


def test_texture_sees_stroke_direction():
    x = np.arange(96)
    v = (128 + 80 * np.sin(2 * np.pi * x / 8)).astype(np.uint8)
    vertical = np.repeat(np.tile(v, (96, 1))[:, :, None], 3, axis=2)
    horizontal = np.ascontiguousarray(vertical.transpose(1, 0, 2))
    full = np.ones((96, 96), bool)
    d = M.texture_distance(vertical, horizontal, full)
    assert d["orientation"] > 0.95 and d["band_energy"] < 0.05
    st = M.texture_stats(vertical, full)
    assert len(st["band_energy"]) == 4 and sum(st["orientation"]) == pytest.approx(1)


def test_source_map_statistics_on_a_constructed_seam(tmp_path):
    # Atlas grey = u; left half copied from (x + 5, y + 5), right half from 40 px further right.
    y, x = np.mgrid[0:10, 0:20]
    src = np.stack([x + 5 + 40 * (x >= 10), y + 5], axis=-1).astype(np.int32)
    out = np.repeat(src[:, :, :1].astype(np.uint8), 3, axis=2)
    s = M.source_stats(src, out, np.ones((10, 20), bool))
    assert s.mean_run_length == 10 and s.seam_pairs == 10 and s.coherent_pairs == 360
    assert s.seam_contrast == pytest.approx(82, abs=0.05)
    assert math.isnan(s.atlas_share)
    p = str(tmp_path / "s.png")
    src[3, 4] = -1
    M.save_source_map(p, src)
    np.testing.assert_array_equal(M.load_source_map(p), src)


def test_compare_with_a_source_map_and_atlas(atlas, gbuffer):
    truth = noise_rgb(64, 64, 20, 6)
    src = np.full((64, 64, 2), -1, np.int32)
    yy, xx = np.nonzero(gbuffer.mask)
    src[yy, xx, 0], src[yy, xx, 1] = xx, yy
    s = M.compare(truth, truth, gbuffer, source=src, atlas=atlas)
    dom = M.atlas_domain(atlas)
    used = dom[yy, xx].sum()
    assert s.object.source.pixels == s.object.pixels
    assert s.object.source.atlas_share == pytest.approx(used / dom.sum())
    assert s.object.source.seam_pairs == 0


def test_options_validation_and_names():
    with pytest.raises(ValueError, match=r"patch = 4: expected an odd side"):
        M.PatchDistanceOptions(patch=4)
    with pytest.raises(TypeError, match="no field 'patchsize'"):
        M.PatchDistanceOptions(patchsize=7)
    o = M.CompareOptions()
    o.tone.sigma = -1  # a copy: nested options are values
    o.tone = M.ToneOptions(sigma=3)
    assert o.tone.sigma == 3 and o.patches.patch == 7 and o.ssim.sigma == 1.5
    bad = M.ToneOptions()
    bad.sigma = 0
    with pytest.raises(ValueError, match="sigma = 0"):
        bad.check()
    a = noise_rgb(20, 20, 10, 7)
    with pytest.raises(ValueError, match="sigma = 0"):
        M.tone_error(a, a, np.ones((20, 20), bool), bad)
    with pytest.raises(ValueError, match="truth size"):
        M.compare(a, noise_rgb(21, 20, 10, 7), np.ones((20, 20), bool))
    with pytest.raises(ValueError, match="mask"):
        M.compare(a, a, np.ones((20, 20), np.float32))
    with pytest.raises(ValueError, match="out dtype"):
        M.compare(a.astype(np.int16), a, np.ones((20, 20), bool))
