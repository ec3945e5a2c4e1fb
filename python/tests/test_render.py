"""ss.render and ss.Camera: the OSMesa G-buffer of the bundled bunny."""
import os

import numpy as np
import pytest

import stylespheres as ss
from conftest import requires

pytestmark = requires("render", "render")
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUNNY = os.path.join(REPO, "data", "meshes", "bunny.obj")


def test_camera_fields_and_validation():
    c = ss.Camera()
    assert (c.width, c.height, c.fov, c.fill, c.ortho) == (800, 800, 30, 0.9, False)
    with pytest.raises(ValueError, match="fov"):
        ss.Camera(fov=0)
    with pytest.raises(ValueError, match="elevation"):
        ss.Camera(elevation=120)


def test_render_bunny_gbuffer():
    gb = ss.render(BUNNY, ss.Camera(width=96, height=80, ortho=True, fill=0.8), band=6)
    assert gb.shape == (80, 96) and gb.band == 6
    m = gb.mask
    share = m.mean()
    assert 0.15 < share < 0.7
    n = gb.normals[m]
    assert np.abs(np.linalg.norm(n, axis=1) - 1).max() < 1e-3
    assert np.mean(n[:, 2] > 0) > 0.97  # visible surfaces face the camera
    # The object fits in the frame (fill 0.8): nothing on the image border.
    assert not m[0].any() and not m[-1].any() and not m[:, 0].any() and not m[:, -1].any()
    with pytest.raises(ValueError, match="nope.obj"):
        ss.render(os.path.join(REPO, "nope.obj"))


def test_render_motion_of_a_turntable_step():
    cam = ss.Camera(width=96, height=80, ortho=True, azimuth=30)
    m = ss.render_motion(BUNNY, cam, azimuth_step=3)
    gb = ss.render(BUNNY, cam)
    nxt, prev = m["next"], m["previous"]
    assert nxt["motion"].shape == (80, 96, 2) and nxt["motion"].dtype == np.float32
    assert nxt["disocclusion"].dtype == bool
    both = gb.mask & ~nxt["disocclusion"] & ~prev["disocclusion"]
    assert both.sum() > 0.9 * gb.mask.sum()
    # One step on and one back move a point by opposite amounts, to first order in the step.
    step = np.abs(nxt["motion"][both]).max()
    assert step > 0.5
    assert np.abs(nxt["motion"][both] + prev["motion"][both]).max() < 0.1 * step
    # The backdrop stays on screen.
    assert np.all(nxt["motion"][~gb.mask] == 0)
    with pytest.raises(ValueError, match="elevation"):
        ss.render_motion(BUNNY, ss.Camera(elevation=80), elevation_step=20)
