"""What a sequence is made from, through the bindings: camera paths, mesh sequences, the exact motion
between any two views, the warp, and H.264 videos."""
import json
import os

import numpy as np
import pytest

import stylespheres as ss
from conftest import requires

pytestmark = [requires("render", "CameraPath"), requires("motion", "warp"), requires("video", "VideoWriter")]
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUNNY = os.path.join(REPO, "data", "meshes", "bunny.obj")
EXAMPLE = os.path.join(REPO, "docs", "examples", "camera_path.json")


def test_camera_path_from_the_docs_and_its_refusals():
    path = ss.CameraPath.load(EXAMPLE)
    assert (path.interpolation, path.timing, path.frame_count()) == ("smooth", "frames", 120)
    assert path.keyframes[1] == {"frame": 48, "azimuth": 90.0, "elevation": 35.0}
    cams = path.frames(base=ss.Camera(width=64, height=48, ortho=True))
    assert len(cams) == 120 and all(c.width == 64 and c.ortho for c in cams)
    assert (cams[0].azimuth, cams[48].elevation, cams[119].roll) == (-30, 35, 10)
    assert len(path.frames(10)) == 10
    bad = {"keyframes": [{"frame": 0, "azimuth": 0}, {"frame": 48, "elevation": 120}]}
    with pytest.raises(ValueError, match=r"^camera path '\(text\)': keyframe 1 \(frame 48\): elevation = 120: "
                                         r"expected degrees from -90 to 90$"):
        ss.CameraPath.parse(json.dumps(bad))
    with pytest.raises(ValueError, match="frames = 0: expected 1 or more"):
        path.frames(0)
    with pytest.raises(ValueError, match="nope.json"):
        ss.CameraPath.load(os.path.join(REPO, "nope.json"))


def _sphere_frames(folder, shifts):
    """An icosahedron-ish ball written once per frame, moved along x by each shift: walk_0000.obj ..."""
    t = (1 + 5 ** 0.5) / 2
    v = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
                  [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], float)
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    for i, dx in enumerate(shifts):
        lines = [f"v {x + dx:.6f} {y:.6f} {z:.6f}" for x, y, z in v] + [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in f]
        (folder / f"walk_{i:04d}.obj").write_text("\n".join(lines) + "\n")
    return str(folder / "walk_%04d.obj")


def test_mesh_sequence_frames_and_their_exact_motion(tmp_path):
    pattern = _sphere_frames(tmp_path, [0.0, 0.25, 0.5])
    seq = ss.MeshSequence(pattern)
    assert len(seq) == 3 and seq.sources[2].endswith("walk_0002.obj")
    first, last = seq.frame(0), seq.frame(2)
    assert np.array_equal(first.triangles, last.triangles)
    assert np.allclose(last.positions - first.positions, [0.5, 0, 0], atol=1e-6)
    # One framing for the whole sequence: the ball slides across a still picture, and its exact
    # motion is the slide, the same at every pixel of it (orthographic, seen down -z).
    bounds = seq.bounding_sphere()
    cam = ss.Camera(width=80, height=60, ortho=True, fill=0.8)
    gb = ss.render(first, cam, bounds=bounds)
    field = ss.exact_motion(first, cam, cam, last, bounds=bounds)
    (cx, cy, cz), r = bounds
    px = 0.5 * 0.8 * 30 / r  # the slide (0.5) in pixels: fill x half the smaller side / radius, a world unit
    inside = gb.mask & ~field["disocclusion"]
    assert inside.sum() > 0.8 * gb.mask.sum()
    assert np.allclose(field["motion"][inside], [px, 0], atol=0.02)
    # A frame whose vertices differ is refused, naming its file; so is a missing one.
    (tmp_path / "walk_0003.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(ValueError, match=r"walk_0003\.obj has 3 vertices; the first frame \(.*walk_0000\.obj\) has 12"):
        ss.MeshSequence(pattern)
    with pytest.raises(ValueError, match=r"walk_0004\.obj \(frame 4 of 10\) does not exist"):
        ss.MeshSequence(pattern, frames=10)
    with pytest.raises(ValueError, match="expected a file name with one frame number conversion"):
        ss.MeshSequence(str(tmp_path / "walk.obj"))


def test_exact_motion_between_two_cameras_is_render_motions():
    mesh = ss.Mesh.load(BUNNY)
    cam = ss.Camera(width=72, height=64, ortho=True, azimuth=20)
    step = ss.Camera(width=72, height=64, ortho=True, azimuth=23)
    field = ss.exact_motion(mesh, cam, step)
    neighbours = ss.render_motion(BUNNY, cam, azimuth_step=3)
    assert np.array_equal(field["motion"], neighbours["next"]["motion"])
    assert np.array_equal(field["disocclusion"], neighbours["next"]["disocclusion"])
    assert np.array_equal(ss.render(mesh, cam).normals, ss.render(BUNNY, cam).normals)


def test_warp_moves_pixels_along_the_motion():
    rng = np.random.default_rng(3)
    image = rng.integers(0, 256, (20, 30, 3), dtype=np.uint8)
    motion = np.zeros((20, 30, 2), np.float32)
    motion[..., 0] = 2  # each pixel's point is 2 px to the right in the other frame
    gone = np.zeros((20, 30), bool)
    gone[5, 5] = True
    warped, valid = ss.warp(image, motion, gone)
    assert not valid[5, 5] and not valid[:, 28:].any() and valid[:, :28].sum() == 20 * 28 - 1
    assert np.array_equal(warped[:, :28][valid[:, :28]], image[:, 2:][valid[:, :28]])
    assert np.all(warped[~valid] == 0)
    grey, ok = ss.warp(image[..., 1].astype(np.float32), motion, interpolation="nearest", fill=-1)
    assert grey.dtype == np.float32 and np.all(grey[~ok] == -1)
    with pytest.raises(ValueError, match="interpolation = 'cubic'"):
        ss.warp(image, motion, interpolation="cubic")
    with pytest.raises(ValueError, match="motion"):
        ss.warp(image, motion[..., :1])


def test_video_writer_round_trip_and_nothing_left_on_error(tmp_path):
    frames = [np.full((48, 64, 3), (40 + 20 * i, 120, 200 - 10 * i), np.uint8) for i in range(6)]
    out = tmp_path / "clip.mp4"
    with ss.VideoWriter(str(out), fps=12) as video:
        for f in frames:
            video.write(f)
        assert not out.exists()
    info = ss.probe_video(str(out))
    assert (info["frames"], info["width"], info["height"], info["codec"]) == (6, 64, 48, "avc1")
    assert abs(info["fps"] - 12) < 1e-6
    back = ss.read_video(str(out))
    assert len(back) == 6
    for a, b in zip(frames, back):  # lossy, and OpenCV's 4:2:0 conversions each round down: 36 dB here
        mse = np.mean((a.astype(float) - b.astype(float)) ** 2)
        assert 10 * np.log10(255 ** 2 / mse) > 30
    broken = tmp_path / "broken.mp4"
    with pytest.raises(RuntimeError, match="boom"):
        with ss.VideoWriter(str(broken)) as video:
            video.write(frames[0])
            raise RuntimeError("boom")
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]  # neither the video nor its temporary
    with pytest.raises(ValueError, match="expected a file name ending in .mp4"):
        ss.VideoWriter(str(tmp_path / "clip.avi"))
    with pytest.raises(ValueError, match="fps = 0: expected frames per second in"):
        ss.VideoWriter(str(tmp_path / "x.mp4"), fps=0)
