"""Meshes in memory (ss.Mesh) and cameras given by matrices (ss.CameraMatrices, ss.PlacedCamera):
what a host program such as Blender hands over, checked against the file paths they stand for."""
import os
import subprocess

import numpy as np
import pytest

import stylespheres as ss
from conftest import app_path, requires

pytestmark = requires("render", "PlacedCamera")


def box_with_a_roof():
    """A closed house: a unit cube's four walls and floor as quads, a roof of two triangles and two
    quads' worth of gables; points as float32 with digits a short decimal cannot hold."""
    s = np.float32(1) / np.float32(3)
    points = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                       [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1], [0, 1 + s, -1], [0, 1 + s, 1]],
                      np.float32) * np.float32(0.7) + np.float32(0.1234567)
    faces = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [3, 0, 4, 7],
             [2, 3, 8], [6, 9, 7], [3, 7, 9, 8], [2, 8, 9, 6]]
    return points, np.array([len(f) for f in faces]), np.array([i for f in faces for i in f])


def write_obj(path, points, sizes, indices):
    """OBJ with every float32 written exactly (repr of its double)."""
    with open(path, "w") as f:
        for p in points.astype(np.float64):
            f.write("v %r %r %r\n" % tuple(p))
        start = 0
        for n in sizes:
            f.write("f " + " ".join(str(i + 1) for i in indices[start:start + n]) + "\n")
            start += n


def test_a_mesh_from_arrays_is_the_mesh_of_an_obj_of_them(tmp_path):
    points, sizes, indices = box_with_a_roof()
    obj = str(tmp_path / "house.obj")
    write_obj(obj, points, sizes, indices)
    for load in (None, ss.MeshLoadOptions(crease_angle_deg=30), ss.MeshLoadOptions(normals="face")):
        a = ss.Mesh.from_polygons(points, sizes, indices, load=load, source="house")
        b = ss.Mesh.load(obj, load=load)
        for field in ("positions", "normals", "triangles"):
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
        assert a.report["closed"] and a.report["triangulated_polygons"] == 7
        assert a.report["summary"].startswith("house: ")
    with pytest.raises(ValueError, match="out of range"):
        ss.Mesh.from_polygons(points, sizes, np.where(indices == 9, 10, indices))
    with pytest.raises(ValueError, match="points shape"):
        ss.Mesh.from_polygons(points[:, :2], sizes, indices)


def test_a_framed_camera_as_matrices_renders_the_framed_gbuffer(tmp_path):
    points, sizes, indices = box_with_a_roof()
    obj = str(tmp_path / "house.obj")
    write_obj(obj, points, sizes, indices)
    mesh = ss.Mesh.load(obj)
    for options in (ss.Camera(width=80, height=60, azimuth=35, elevation=20, roll=10),
                    ss.Camera(width=60, height=80, azimuth=-50, ortho=True)):
        framed = ss.PlacedCamera.frame(mesh, options)
        m = framed.matrices()
        m.save(str(tmp_path / "camera.json"))
        back = ss.CameraMatrices.load(str(tmp_path / "camera.json"))
        np.testing.assert_array_equal(back.view, m.view)
        np.testing.assert_array_equal(back.projection, m.projection)
        given = ss.PlacedCamera.from_matrices(back)
        assert np.allclose(given.eye, framed.eye, atol=1e-5) and abs(given.focal - framed.focal) < 1e-4
        a, b = ss.render(obj, options), ss.render(mesh, given)
        np.testing.assert_array_equal(a.mask, b.mask)
        np.testing.assert_array_equal(a.normals, b.normals)
        assert a.mask.sum() > 500


def test_a_shifted_camera_puts_the_view_axis_off_centre():
    points, sizes, indices = box_with_a_roof()
    mesh = ss.Mesh.from_polygons(points, sizes, indices)
    centre = np.array(mesh.bounding_sphere()[0])
    view = np.eye(4)
    view[:3, 3] = -(centre + [0, 0, 8])  # 8 units up +z, looking down -z at the house
    n, f, w, h = 1.0, 20.0, 90, 70
    for ortho in (False, True):
        p = np.zeros((4, 4))
        if ortho:
            p[0, 0], p[1, 1] = 30 / (w / 2), 30 / (h / 2)
            p[0, 3], p[1, 3] = 15 / (w / 2), -(-8) / (h / 2)  # the axis 15 px right, 8 px up
            p[2, 2], p[2, 3], p[3, 3] = -2 / (f - n), -(f + n) / (f - n), 1
        else:
            p[0, 0], p[1, 1] = 240 / (w / 2), 240 / (h / 2)
            p[0, 2], p[1, 2] = -15 / (w / 2), -8 / (h / 2)
            p[2, 2], p[2, 3], p[3, 2] = -(f + n) / (f - n), -2 * f * n / (f - n), -1
        cam = ss.PlacedCamera.from_matrices(ss.CameraMatrices(w, h, view, p))
        assert np.allclose(cam.shift, (15, -8)) and cam.ortho == ortho
        assert np.allclose(cam.project(centre[None]), [[(w - 1) / 2 + 15, (h - 1) / 2 - 8]])
        ys, xs = np.nonzero(ss.render(mesh, cam).mask)
        # The house is symmetric in x about its centre: its image is centred on the axis in x.
        assert abs(xs.mean() - ((w - 1) / 2 + 15)) < 0.5
    p[0, 1] = 0.1
    with pytest.raises(ValueError, match="no skew"):
        ss.PlacedCamera.from_matrices(ss.CameraMatrices(w, h, view, p))
    with pytest.raises(ValueError, match="view rotation"):
        ss.PlacedCamera.from_matrices(ss.CameraMatrices(w, h, np.diag([2.0, 2, 2, 1]), p))


def test_a_mesh_and_matrices_draw_analogy_render_camera_matrix_bytes(tmp_path, atlas):
    """The route of the Blender add-on: arrays and matrices in memory, written as the OBJ and the
    camera file analogy_render reads, give the same picture and dump."""
    app = app_path("analogy_render")
    points, sizes, indices = box_with_a_roof()
    obj, cam_json, style = str(tmp_path / "house.obj"), str(tmp_path / "camera.json"), str(tmp_path / "style.json")
    write_obj(obj, points, sizes, indices)
    atlas.save(style)
    load = ss.MeshLoadOptions(crease_angle_deg=30)
    mesh = ss.Mesh.from_polygons(points, sizes, indices, load=load)
    matrices = ss.PlacedCamera.frame(mesh, ss.Camera(width=72, height=56, azimuth=30, elevation=25)).matrices()
    matrices.save(cam_json)
    gb = ss.render(mesh, ss.PlacedCamera.from_matrices(matrices))
    out = ss.synthesize(ss.Atlas.load(style), gb, ss.SynthOptions())
    ss.write_image(str(tmp_path / "mine.png"), out)
    os.makedirs(tmp_path / "dump")
    ss.write_image(str(tmp_path / "dump" / "normals.png"), ss.encode_normals(gb))
    ss.write_image(str(tmp_path / "dump" / "mask.png"), gb.mask)
    subprocess.run([app, "--style", style, "--mesh", obj, "--crease-angle-deg", "30", "--camera-matrix", cam_json,
                    "--out", str(tmp_path / "app.png"), "--dump", str(tmp_path / "app_dump")],
                   check=True, capture_output=True)
    for mine, theirs in (("mine.png", "app.png"), ("dump/normals.png", "app_dump/normals.png"),
                         ("dump/mask.png", "app_dump/mask.png")):
        assert (tmp_path / mine).read_bytes() == (tmp_path / theirs).read_bytes(), mine
