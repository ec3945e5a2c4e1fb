"""ss.render_sequence: the bytes of analogy_render --frames, the temporal mode against independent
frames on the warping error, the refusals; ss.warping_error against its definition in numpy;
ss.SequenceRenderer, the same step one frame at a time, against render_sequence's bytes."""
import os
import subprocess

import numpy as np
import pytest

import stylespheres as ss
from conftest import app_path, requires

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUNNY = os.path.join(REPO, "data", "meshes", "bunny.obj")
PENCIL = os.path.join(REPO, "data", "styles", "pencil_hatching.json")

pytestmark = requires("sequence", "render_sequence")


def small_camera():
    c = ss.Camera()
    c.width = c.height = 64
    c.ortho = True
    return c


def test_the_bytes_of_the_cli(tmp_path):
    app = app_path("analogy_render")
    subprocess.run([app, "--style", PENCIL, "--mesh", BUNNY, "--width", "64", "--height", "64", "--ortho",
                    "--frames", "3", "--orbit", "6", "--out", str(tmp_path / "cli_%d.png")], check=True)
    frames = ss.render_sequence(ss.Atlas.load(PENCIL), BUNNY, frames=3, orbit=6, camera=small_camera(),
                                out=str(tmp_path / "py_%d.png"))
    assert [f.path for f in frames] == [str(tmp_path / f"py_{i}.png") for i in range(3)]
    assert frames[1].kept_pixels > 0
    for i in range(3):
        assert (tmp_path / f"py_{i}.png").read_bytes() == (tmp_path / f"cli_{i}.png").read_bytes()


def test_temporal_beats_independent_frames_and_warping_error_follows_its_definition():
    atlas = ss.Atlas.load(PENCIL)
    errors = {}
    for temporal in (True, False):
        o = ss.SynthOptions()
        o.temporal = temporal
        frames = ss.render_sequence(atlas, BUNNY, frames=4, orbit=4, camera=small_camera(), options=o, motion=True)
        e = [ss.warping_error(a.result.rgb, b.result.rgb, b.motion_from_previous["motion"],
                              b.motion_from_previous["disocclusion"])["mean_squared"] for a, b in zip(frames, frames[1:])]
        errors[temporal] = np.mean(e)
    assert errors[True] < 0.5 * errors[False]  # 0.42 here
    # The definition: bilinear warp of the next frame's luminance, disoccluded and off-image pixels out.
    a = np.zeros((8, 8, 3), np.uint8)
    b = np.zeros((8, 8, 3), np.uint8)
    b[:, 4:] = 200
    motion = np.zeros((8, 8, 2), np.float32)
    motion[..., 0] = 1.0  # every pixel moves one to the right
    dis = np.zeros((8, 8), bool)
    dis[0] = True
    e = ss.warping_error(a, b, motion, dis)
    y = 0.299 * 200 + 0.587 * 200 + 0.114 * 200
    # Pixels 3..6 of rows 1..7 land on the bright half; column 7 lands off the image.
    assert e["pixels"] == 7 * 7
    assert e["mean_squared"] == pytest.approx(4 * 7 * y * y / 49, rel=1e-5)


def test_sequence_renderer_gives_render_sequences_bytes_for_an_orbit():
    atlas = ss.Atlas.load(PENCIL)
    whole = ss.render_sequence(atlas, BUNNY, frames=4, orbit=12, camera=small_camera(), motion=True)
    mesh = ss.Mesh.load(BUNNY)
    stepper = ss.SequenceRenderer(atlas, motion=True)
    for i, expected in enumerate(whole):
        c = small_camera()
        c.azimuth = i * 12 / 4
        frame = stepper.draw(mesh, ss.PlacedCamera.frame(mesh, c))
        assert frame.index == i and frame.with_history == (i > 0)
        assert np.array_equal(frame.result.rgb, expected.result.rgb), f"frame {i}"
        if i > 0:
            assert np.array_equal(frame.motion_from_previous["motion"], expected.motion_from_previous["motion"])
    assert stepper.frames_drawn == 4 and stepper.triangle_changes == 0
    # Other triangles: no exact motion, so the frame is drawn without history, as a still.
    fewer = ss.Mesh.from_polygons(mesh.positions, np.full(len(mesh.triangles) - 1, 3, np.uint32),
                                  mesh.triangles[:-1].reshape(-1))
    camera = ss.PlacedCamera.frame(mesh, small_camera())
    frame = stepper.draw(fewer, camera)
    assert not frame.with_history and frame.motion_from_previous is None and stepper.triangle_changes == 1
    still = ss.synthesize(atlas, ss.render(fewer, camera), ss.SynthOptions())
    assert np.array_equal(frame.result.rgb, still.rgb)
    with pytest.raises(ValueError, match="search"):
        o = ss.SynthOptions()
        o.search = "full-flann"
        ss.SequenceRenderer(atlas, o)


def test_refusals():
    atlas = ss.Atlas.load(PENCIL)
    with pytest.raises(ValueError, match="out"):
        ss.render_sequence(atlas, BUNNY, frames=2, orbit=2, camera=small_camera(), out="plain.png")
    with pytest.raises(ValueError, match="frames"):
        ss.render_sequence(atlas, BUNNY, frames=0, orbit=2, camera=small_camera())
    with pytest.raises(ValueError, match="walk_00.obj"):
        ss.render_sequence(atlas, mesh_sequence="/nonexistent/walk_%02d.obj", camera=small_camera())
