import threading

import numpy as np
import pytest

import stylespheres as ss
from conftest import drawn_sphere, sphere_normals


def test_atlas_from_image_crops_the_disc_and_round_trips(tmp_path, atlas):
    assert atlas.rgb.dtype == np.uint8 and atlas.rgb.ndim == 3 and atlas.rgb.shape[2] == 3
    assert atlas.radius == pytest.approx(96 * 0.4)
    cx, cy = atlas.center
    assert cx == pytest.approx(atlas.radius + atlas.margin, abs=1.0)
    assert atlas.background == (255, 255, 255)
    # The rgb property is a view of the atlas's own pixels, not a fresh copy each time.
    assert np.shares_memory(atlas.rgb, atlas.rgb)
    path = str(tmp_path / "a.json")
    atlas.save(path, extra={"provenance": "test"})
    back = ss.Atlas.load(path)
    np.testing.assert_array_equal(back.rgb, atlas.rgb)
    assert back.radius == atlas.radius and back.margin == atlas.margin
    assert '"provenance": "test"' in open(path).read()


def test_atlas_refuses_bad_input_with_the_cpp_message(tmp_path):
    img, _ = drawn_sphere()
    with pytest.raises(ValueError, match="rgb dtype"):
        ss.Atlas.from_image(img.astype(np.float64), disc=(48, 48, 30))
    with pytest.raises(ValueError, match="rgb shape"):
        ss.Atlas.from_image(img[:, :, 0], disc=(48, 48, 30))
    with pytest.raises(ValueError):
        ss.Atlas.from_image(img, disc=(48, 48, 1))  # radius below 2
    with pytest.raises(ValueError, match="missing.json"):
        ss.Atlas.load(str(tmp_path / "missing.json"))


def test_non_contiguous_input_is_converted_not_refused():
    img, disc = drawn_sphere()
    padded = np.zeros((96, 96 * 2, 3), np.uint8)
    padded[:, ::2] = img
    view = padded[:, ::2]
    assert not view.flags["C_CONTIGUOUS"]
    a = ss.Atlas.from_image(view, disc=disc, margin=8)
    b = ss.Atlas.from_image(img, disc=disc, margin=8)
    np.testing.assert_array_equal(a.rgb, b.rgb)


def test_gbuffer_from_normals(gbuffer):
    normals, mask = sphere_normals(64, 24)
    assert gbuffer.shape == (64, 64)
    assert gbuffer.mask.dtype == np.bool_
    np.testing.assert_array_equal(gbuffer.mask, mask)
    assert gbuffer.normals.dtype == np.float32
    np.testing.assert_allclose(gbuffer.normals[mask], normals[mask], atol=1e-6)
    band = np.isfinite(gbuffer.band_distance) & ~mask
    assert band.any() and gbuffer.band_distance[band].max() <= 6 + 1e-4
    assert (gbuffer.nearest[band] >= 0).all() and (gbuffer.nearest[mask] == -1).all()
    # uint8 masks work too.
    same = ss.GBuffer.from_normals(normals, mask.astype(np.uint8) * 255, band=6)
    np.testing.assert_array_equal(same.mask, mask)


def test_gbuffer_refuses_bad_normals():
    normals, mask = sphere_normals(32, 12)
    normals[16, 16] = [np.nan, 0, 1]
    with pytest.raises(ValueError, match=r"normal at \(16, 16\)"):
        ss.GBuffer.from_normals(normals, mask)
    with pytest.raises(ValueError, match="mask"):
        ss.GBuffer.from_normals(normals, np.zeros((31, 32), bool))
    with pytest.raises(ValueError, match="mask dtype"):
        ss.GBuffer.from_normals(normals, mask.astype(np.float32))


def test_lit_sphere_reads_the_atlas_at_each_normal(atlas, gbuffer):
    flat = ss.Atlas.from_image(np.full((64, 64, 3), 90, np.uint8), disc=(32, 32, 20), margin=4,
                               background=(250, 240, 230))
    out = ss.lit_sphere(flat, gbuffer)
    mask = gbuffer.mask
    assert out.shape == (64, 64, 3) and out.dtype == np.uint8
    assert (out[mask] == 90).all()
    assert (out[~mask] == [250, 240, 230]).all()
    # A real atlas: the centre of the object takes the atlas centre's colour.
    out = ss.lit_sphere(atlas, gbuffer, inset=1.0)
    cx, cy = atlas.center
    assert np.abs(out[32, 32].astype(int) - atlas.rgb[int(round(cy)), int(round(cx))].astype(int)).max() <= 25


def test_images_round_trip(tmp_path):
    img, _ = drawn_sphere()
    p = str(tmp_path / "x.png")
    ss.write_image(p, img)
    np.testing.assert_array_equal(ss.load_image(p), img)
    f = ss.load_image(p, dtype="float32")
    assert f.dtype == np.float32
    np.testing.assert_allclose(f, img / 255.0, atol=1e-6)
    m = str(tmp_path / "m.png")
    ss.write_image(m, img[:, :, 0] < 250)
    np.testing.assert_array_equal(ss.load_mask(m), img[:, :, 0] < 250)
    with pytest.raises(ValueError, match="nope.png"):
        ss.load_image(str(tmp_path / "nope.png"))
    with pytest.raises(ValueError, match="dtype"):
        ss.load_image(p, dtype="int16")


def test_long_work_releases_the_gil():
    """While compare runs in a thread, this thread keeps running Python (it could not if the GIL were held)."""
    rng = np.random.default_rng(0)
    a = rng.integers(0, 256, (700, 700, 3), dtype=np.uint8)
    b = rng.integers(0, 256, (700, 700, 3), dtype=np.uint8)
    mask = np.zeros((700, 700), bool)
    mask[100:600, 100:600] = True
    opts = ss.metrics.CompareOptions()
    opts.patches = ss.metrics.PatchDistanceOptions(max_patches=60000, projections=64)
    t = threading.Thread(target=ss.metrics.compare, args=(a, b, mask), kwargs={"options": opts})
    ticks = 0
    t.start()
    while t.is_alive():
        ticks += 1
    t.join()
    assert ticks > 1000
