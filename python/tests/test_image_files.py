"""ss.read_image and ss.write_image: core's loaders with their refusals, and its atomic writes."""
import errno
import os
import struct
import zlib

import numpy as np
import pytest

import stylespheres as ss
from conftest import drawn_sphere, sphere_normals


def test_uint8_png_round_trips_exactly(tmp_path):
    img, _ = drawn_sphere()
    p = str(tmp_path / "sphere.png")
    ss.write_image(p, img)
    back = ss.read_image(p)
    assert back.dtype == np.uint8 and back.shape == img.shape
    np.testing.assert_array_equal(back, img)
    # load_image is the same function under its older name.
    np.testing.assert_array_equal(ss.load_image(p), back)
    # One finished file and no temporary beside it.
    assert os.listdir(tmp_path) == ["sphere.png"]


def test_float32_round_trips_through_exr_exactly_and_through_png_to_8_bits(tmp_path):
    rng = np.random.default_rng(3)
    img = rng.random((17, 23, 3), dtype=np.float32)
    exr = str(tmp_path / "f.exr")
    ss.write_image(exr, img)
    np.testing.assert_array_equal(ss.read_image(exr, dtype="float32"), img)
    # An 8-bit format stores round(255 v): within half a level of the float, not truncated to 0 and 1.
    png = str(tmp_path / "f.png")
    before = img.copy()
    ss.write_image(png, img)
    np.testing.assert_array_equal(img, before)  # the caller's array is not scaled in place
    back = ss.read_image(png, dtype="float32")
    assert np.abs(back - img).max() <= 0.5 / 255 + 1e-6
    np.testing.assert_array_equal(ss.read_image(png), np.rint(img * 255).astype(np.uint8))


def test_rgba_and_16_bit_images_round_trip(tmp_path):
    # RGBA as analogy_render --background transparent writes it; 16-bit RGB as its dump's normals.
    rng = np.random.default_rng(4)
    rgba = rng.integers(0, 256, (9, 11, 4), dtype=np.uint8)
    wide = rng.integers(0, 65536, (9, 11, 3), dtype=np.uint16)
    ss.write_image(str(tmp_path / "rgba.png"), rgba)
    ss.write_image(str(tmp_path / "wide.png"), wide)
    np.testing.assert_array_equal(ss.read_image(str(tmp_path / "rgba.png")), rgba[..., :3])
    back = ss.read_image(str(tmp_path / "wide.png"), dtype="float32")
    assert np.abs(back * 65535 - wide).max() < 0.5


def test_masks_and_synthesis_results_are_written(tmp_path, atlas):
    _, mask = sphere_normals(40, 15)
    m = str(tmp_path / "mask.png")
    ss.write_image(m, mask)
    np.testing.assert_array_equal(ss.load_mask(m), mask)
    # A mask written as a picture reads back as grey replicated to RGB: 255 inside, 0 outside.
    np.testing.assert_array_equal(ss.read_image(m)[..., 1], np.where(mask, 255, 0))
    if hasattr(ss, "synthesize"):
        gb = ss.GBuffer.from_normals(*sphere_normals(48, 18), band=6)
        out = ss.synthesize(atlas, gb, ss.SynthOptions(seed=0))
        r = str(tmp_path / "out.png")
        ss.write_image(r, out)  # a SynthResult is written as its rgb image
        np.testing.assert_array_equal(ss.read_image(r), out.rgb)


@pytest.mark.parametrize(
    "read",
    [
        lambda p: ss.read_image(p),
        lambda p: ss.read_image(p, dtype="float32"),
        lambda p: ss.load_image(p),
        lambda p: ss.load_mask(p),
        lambda p: ss.Atlas.load(p),
        lambda p: ss.GBuffer.load(p),
    ],
    ids=["read_image", "read_image_float32", "load_image", "load_mask", "Atlas.load", "GBuffer.load"],
)
def test_a_missing_file_raises_file_not_found(tmp_path, read):
    p = str(tmp_path / "nope.png")
    with pytest.raises(FileNotFoundError) as info:
        read(p)
    e = info.value
    assert e.errno == errno.ENOENT and e.filename == p
    assert isinstance(e, ss.MissingFileError)
    # Still a ValueError, as it was before, so that code catching the refusals of files keeps working.
    assert isinstance(e, ValueError)


def test_a_missing_mask_beside_a_real_normal_map_is_the_one_named(tmp_path):
    normals, mask = sphere_normals(32, 12)
    n = str(tmp_path / "n.exr")
    ss.write_image(n, normals)
    missing = str(tmp_path / "no_mask.png")
    with pytest.raises(FileNotFoundError) as info:
        ss.GBuffer.load(n, missing)
    assert info.value.filename == missing


def png_bytes_declaring(width, height):
    """A well-formed PNG (signature, IHDR, IEND, their CRCs) declaring width x height RGB, with no pixels."""

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IEND", b"")


@pytest.mark.parametrize(
    "name, content, message",
    [
        ("empty.png", b"", "empty"),
        ("text.png", b"this is not an image at all, only some text\n", "text.png"),
        ("truncated.png", None, "truncated.png"),
        ("huge.png", png_bytes_declaring(20000, 20000), "megapixels"),
    ],
)
def test_bad_files_are_refused_as_value_errors_naming_them(tmp_path, name, content, message):
    p = tmp_path / name
    if content is None:
        img, _ = drawn_sphere()
        good = str(tmp_path / "good.png")
        ss.write_image(good, img)
        data = open(good, "rb").read()
        content = data[: len(data) // 2]
    p.write_bytes(content)
    with pytest.raises(ValueError, match=message) as info:
        ss.read_image(str(p))
    assert not isinstance(info.value, FileNotFoundError)
    assert name in str(info.value)


def test_a_folder_is_not_a_missing_file(tmp_path):
    with pytest.raises(ValueError) as info:
        ss.read_image(str(tmp_path))
    assert not isinstance(info.value, FileNotFoundError)


def test_bad_writes_are_refused_and_leave_nothing(tmp_path):
    img, _ = drawn_sphere()
    with pytest.raises(ValueError, match="extension"):
        ss.write_image(str(tmp_path / "x.tiff"), img)
    with pytest.raises(ValueError, match="img"):
        ss.write_image(str(tmp_path / "x.png"), np.zeros((8, 8, 2), np.uint8))
    with pytest.raises(ValueError, match="img"):  # RGBA is 8- or 16-bit
        ss.write_image(str(tmp_path / "x.png"), np.zeros((8, 8, 4), np.float32))
    with pytest.raises(ValueError, match="img"):
        ss.write_image(str(tmp_path / "x.png"), np.zeros((8, 8), np.float32))
    with pytest.raises(ValueError, match="dtype"):
        ss.read_image(str(tmp_path / "x.png"), dtype="int16")
    with pytest.raises(RuntimeError, match="does not exist"):
        ss.write_image(str(tmp_path / "no_folder" / "x.png"), img)
    assert os.listdir(tmp_path) == []
