"""Shared fixtures: synthetic styles and targets built in numpy, so the tests need no files."""
import os

import numpy as np
import pytest

import stylespheres as ss

# CMake says which optional bindings it compiled in (SS_EXPECT_BINDINGS="synth,analogy,"), so that a
# binding that should be there and is missing fails instead of being skipped.
EXPECTED = set(filter(None, os.environ.get("SS_EXPECT_BINDINGS", "").split(",")))


# The apps the build has (SS_EXPECT_APPS="analogy_render,") and where CTest says each is
# (SS_ANALOGY_RENDER): a test of an app the build has fails, rather than skips, when it cannot run it.
EXPECTED_APPS = set(filter(None, os.environ.get("SS_EXPECT_APPS", "").split(",")))


def app_path(name):
    var = "SS_" + name.upper()
    path = os.environ.get(var, "")
    if name in EXPECTED_APPS or path:
        if not (path and os.path.isfile(path) and os.access(path, os.X_OK)):
            raise AssertionError(f"{name} is in the build but {var}={path!r} is not a program to run")
        return path
    pytest.skip(f"{name} is not in this build (CTest sets {var} when it is)")


def requires(binding, attr):
    present = hasattr(ss, attr)
    if binding in EXPECTED and not present:
        raise AssertionError(f"stylespheres.{attr} should be built ({binding} is in the build) but is missing")
    return pytest.mark.skipif(not present, reason=f"{binding} bindings not built")


def sphere_normals(w, r):
    """Orthographic unit sphere of radius r centred in a w x w image: (normals float32, mask bool)."""
    c = (w - 1) / 2.0
    y, x = np.mgrid[0:w, 0:w].astype(np.float64)
    nx, ny = (x - c) / r, -(y - c) / r
    rr = nx * nx + ny * ny
    mask = rr < 1.0
    nz = np.sqrt(np.clip(1.0 - rr, 0.0, None))
    normals = np.stack([nx, ny, nz], axis=-1).astype(np.float32)
    normals[~mask] = 0
    return normals, mask


def drawn_sphere(size=96, seed=0):
    """An RGB image of a shaded, grainy sphere on white paper, its disc centred with radius size*0.4."""
    rng = np.random.default_rng(seed)
    normals, mask = sphere_normals(size, size * 0.4)
    light = np.array([-0.4, 0.5, 0.77])
    shade = np.clip(normals @ light, 0.1, 1.0)
    grey = 40 + 200 * shade + rng.normal(0, 12, shade.shape)
    img = np.full((size, size, 3), 255, np.uint8)
    img[mask] = np.clip(grey[mask], 0, 255).astype(np.uint8)[:, None]
    return img, ((size - 1) / 2.0, (size - 1) / 2.0, size * 0.4)


def noise_rgb(h, w, sigma, seed, base=128.0):
    rng = np.random.default_rng(seed)
    g = np.clip(np.rint(base + sigma * rng.normal(size=(h, w))), 0, 255).astype(np.uint8)
    return np.repeat(g[:, :, None], 3, axis=2)


@pytest.fixture
def atlas():
    img, disc = drawn_sphere()
    return ss.Atlas.from_image(img, disc=disc, margin=8)


@pytest.fixture
def gbuffer():
    normals, mask = sphere_normals(64, 24)
    return ss.GBuffer.from_normals(normals, mask, band=6)
