"""What the add-on reads from a Blender scene: the evaluated geometry of the visible objects in
world space, and the active camera as OpenGL matrices. Plain arrays, so the rest (pipeline.py)
needs no Blender.

Geometry: every object instance of the evaluated depsgraph that renders (its own show_self, not
hidden from renders) and has a surface (mesh, curve, surface, text, metaball), with its modifiers
as the viewport evaluates them and its world matrix. The triangles are Blender's own triangulation
of each polygon (loop triangles), so a concave n-gon is cut as Blender cuts it. Corners share a
point where Blender shades them with one normal (a smooth fan: the same vertex and the same split
normal), so flat faces, sharp edges and auto smooth keep their creases, numbered by their first
corner (an order that holds while a mesh deforms); the vertex normals themselves are then ours (MeshLoadOptions: angle-weighted by default). A mirrored instance
(negative determinant) has its triangles turned, so that they still run counter-clockwise seen
from outside.

Camera: the view is the camera's world matrix without its scale, inverted; the projection is
Blender's own (Object.calc_matrix_camera at the scene's resolution and pixel aspect), so lens,
sensor size and fit, shift and clip range are Blender's. Perspective and orthographic cameras with
square pixels; a panoramic camera or a pixel aspect other than 1 is refused.
"""
from dataclasses import dataclass, field

import numpy as np

SURFACE_TYPES = {"MESH", "CURVE", "SURFACE", "FONT", "META"}


class SceneError(ValueError):
    """The scene cannot be rendered as it is; the message says what to change."""


@dataclass
class Geometry:
    points: np.ndarray     # Nx3 float32, world space
    triangles: np.ndarray  # Tx3 int64 indices into points, counter-clockwise from outside
    objects: list = field(default_factory=list)  # the names of the objects drawn

    def face_sizes(self):
        return np.full(len(self.triangles), 3, np.uint32)


@dataclass
class CameraView:
    name: str
    width: int
    height: int
    view: np.ndarray        # 4x4 float64, world to camera (rigid)
    projection: np.ndarray  # 4x4 float64, camera to clip space (OpenGL)
    ortho: bool


def resolution(scene):
    """The size Blender renders at: the resolution scaled by its percentage (integer, as Blender)."""
    r = scene.render
    return r.resolution_x * r.resolution_percentage // 100, r.resolution_y * r.resolution_percentage // 100


def _rigid_inverse(matrix_world):
    """World to camera for a camera's world matrix: its scale divided out, the rotation made exactly
    orthonormal (the nearest rotation; Blender keeps matrices in float), then inverted."""
    m = np.array(matrix_world, dtype=np.float64)
    u, _, vt = np.linalg.svd(m[:3, :3])
    rotation = u @ vt
    if np.linalg.det(rotation) < 0:
        raise SceneError("the camera is mirrored (a negative scale); give it a positive scale")
    view = np.eye(4)
    view[:3, :3] = rotation.T
    view[:3, 3] = -rotation.T @ m[:3, 3]
    return view


def camera_view(scene, depsgraph):
    camera = scene.camera
    if camera is None:
        raise SceneError("the scene has no active camera")
    if camera.type != "CAMERA":
        raise SceneError(f"the active camera '{camera.name}' is a {camera.type.lower()}, not a camera")
    if camera.data.type not in ("PERSP", "ORTHO"):
        raise SceneError(f"camera '{camera.name}' is {camera.data.type.lower()}; expected perspective or orthographic")
    r = scene.render
    if abs(r.pixel_aspect_x - r.pixel_aspect_y) > 1e-6 * max(r.pixel_aspect_x, r.pixel_aspect_y):
        raise SceneError(f"pixel aspect {r.pixel_aspect_x:g}:{r.pixel_aspect_y:g}; expected square pixels (1:1)")
    width, height = resolution(scene)
    evaluated = camera.evaluated_get(depsgraph)
    projection = np.array(evaluated.calc_matrix_camera(depsgraph, x=width, y=height, scale_x=r.pixel_aspect_x,
                                                       scale_y=r.pixel_aspect_y), dtype=np.float64)
    return CameraView(camera.name, width, height, _rigid_inverse(evaluated.matrix_world), projection,
                      camera.data.type == "ORTHO")


def _renders(instance):
    if not instance.show_self:
        return False
    owner = instance.parent if instance.is_instance and instance.parent is not None else instance.object
    return not owner.original.hide_render


def _mesh_arrays(mesh, key=None, cuts=None):
    """Points (object space), triangles into them, and the split of corners into smooth fans. With
    `cuts` (a dict kept over a frame range), an object whose corners are those of an earlier frame
    keeps that frame's triangles: Blender may cut a deforming quad along its other diagonal, which
    would change the triangles and leave no exact motion between the frames."""
    mesh.calc_loop_triangles()
    mesh.calc_normals_split()
    n_vertices, n_loops, n_triangles = len(mesh.vertices), len(mesh.loops), len(mesh.loop_triangles)
    co = np.empty(3 * n_vertices, np.float32)
    mesh.vertices.foreach_get("co", co)
    loop_vertex = np.empty(n_loops, np.int64)
    mesh.loops.foreach_get("vertex_index", loop_vertex)
    loop_normal = np.empty(3 * n_loops, np.float32)
    mesh.loops.foreach_get("normal", loop_normal)
    triangle_loops = np.empty(3 * n_triangles, np.int64)
    mesh.loop_triangles.foreach_get("loops", triangle_loops)
    if cuts is not None:
        loop_total = np.empty(len(mesh.polygons), np.int64)
        mesh.polygons.foreach_get("loop_total", loop_total)
        corners = (loop_vertex.tobytes(), loop_total.tobytes(), n_triangles)
        held = cuts.get(key)
        if held is not None and held[0] == corners:
            triangle_loops = held[1]
        else:
            cuts[key] = (corners, triangle_loops)
    # One point per (vertex, split normal): the corners Blender shades as one.
    key = np.concatenate([loop_vertex[:, None].astype(np.float64),
                          np.round(loop_normal.reshape(-1, 3).astype(np.float64), 5)], axis=1)
    fans, loop_point = np.unique(key, axis=0, return_inverse=True)
    # Numbered by their first corner, not by their normals' values, so that a deforming mesh keeps
    # its points in one order from frame to frame (the exact motion between frames needs it).
    loop_point = loop_point.reshape(-1)
    first_loop = np.full(len(fans), n_loops, np.int64)
    np.minimum.at(first_loop, loop_point, np.arange(n_loops))
    order = np.argsort(first_loop, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    points = co.reshape(-1, 3)[fans[order, 0].astype(np.int64)]
    return points, rank[loop_point][triangle_loops].reshape(-1, 3)


def geometry(depsgraph, cuts=None):
    """The visible surfaces of the evaluated scene as one triangle soup in world space; `cuts` as
    _mesh_arrays takes it, for a frame range."""
    all_points, all_triangles, names = [], [], []
    offset = 0
    for instance in depsgraph.object_instances:
        obj = instance.object
        if obj.type not in SURFACE_TYPES or not _renders(instance):
            continue
        mesh = obj.to_mesh()
        try:
            if mesh is None or len(mesh.polygons) == 0:
                continue
            key = (obj.name, tuple(instance.persistent_id)) if instance.is_instance else (obj.name,)
            points, triangles = _mesh_arrays(mesh, key, cuts)
        finally:
            obj.to_mesh_clear()
        world = np.array(instance.matrix_world, dtype=np.float64)
        placed = points.astype(np.float64) @ world[:3, :3].T + world[:3, 3]
        if np.linalg.det(world[:3, :3]) < 0:
            triangles = triangles[:, [0, 2, 1]]
        all_points.append(placed.astype(np.float32))
        all_triangles.append(triangles + offset)
        offset += len(points)
        names.append(obj.name)
    if not all_points:
        raise SceneError("no visible mesh objects to render")
    return Geometry(np.concatenate(all_points), np.concatenate(all_triangles), names)
