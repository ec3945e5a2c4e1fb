"""The render itself, with no Blender in it: from the scene's arrays (scene.py) and a style to the
picture and the dump, through the stylespheres module. The same steps as analogy_render --mesh
--camera-matrix, so the same inputs give the same bytes (the add-on's test checks it).

A job is one frame: one Geometry and one CameraView. A frame range in the temporal mode is
animation.py's, through the same mesh and camera (mesh_and_camera) and the same picture (compose).
"""
import os
import time
from dataclasses import dataclass, field

import numpy as np

# The add-on's presets and the stylespheres presets they are.
PRESETS = {"default": "coherent", "paper": "paper"}
# The files --dump writes, in its order.
DUMP_FILES = ("normals.png", "mask.png", "envmap.png", "source.png")
MESH_SOURCE = "blender scene"  # how messages name the scene's mesh
IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".exr")


class RenderError(ValueError):
    """A render that cannot be made as asked; the message names the input and what was wrong."""


@dataclass
class Job:
    style: str                # an atlas JSON, or a drawing of a sphere (calibrated on the fly)
    filepath: str             # the picture written
    options: object           # ss.SynthOptions
    load: object              # ss.MeshLoadOptions (how the vertex normals are made)
    transparent: bool = False  # RGBA with the drawn coverage as alpha, instead of the atlas's paper
    dump: str = ""            # a folder for normals.png, mask.png, envmap.png and source.png


@dataclass
class Outcome:
    image: np.ndarray          # what was written: HxWx3 RGB or HxWx4 RGBA uint8
    files: list
    stages: list = field(default_factory=list)  # (stage, seconds)
    object_pixels: int = 0


class StyleCache:
    """Atlases by path: a drawing's calibration takes a while, so it is kept while the file is unchanged."""

    def __init__(self):
        self._atlases = {}

    def atlas(self, ss, path):
        if not path:
            raise RenderError("no style: give an atlas JSON or a drawing of a sphere")
        path = os.path.abspath(path)
        if not os.path.isfile(path):
            raise RenderError(f"style '{path}': no such file")
        stamp = (os.path.getmtime(path), os.path.getsize(path))
        held = self._atlases.get(path)
        if held and held[0] == stamp:
            return held[1]
        try:
            if path.lower().endswith(".json"):
                atlas = ss.Atlas.load(path)
            else:  # a drawing, calibrated as analogy_render calibrates a plain image
                atlas, _ = ss.calibrate(ss.read_image(path))
        except ValueError as e:
            raise RenderError(f"style '{path}': {e}") from e
        self._atlases[path] = (stamp, atlas)
        return atlas


STYLES = StyleCache()


def check_outputs(job):
    ext = os.path.splitext(job.filepath)[1].lower()
    if ext not in IMAGE_EXTENSIONS:
        raise RenderError(f"output '{job.filepath}': expected one of {', '.join(IMAGE_EXTENSIONS)}")
    if job.transparent and ext != ".png":
        raise RenderError(f"output '{job.filepath}': a transparent picture needs .png")
    folder = os.path.dirname(os.path.abspath(job.filepath))
    if not os.path.isdir(folder):
        raise RenderError(f"output '{job.filepath}': no folder {folder}")


def compose(ss, result, gb, atlas, transparent, seed, sheet=None):
    """The picture analogy_render writes: the result on the drawing's paper (seeded as the
    synthesis), or RGBA with the band's soft alpha (ss.compose, synth's compose.hpp). `sheet`: the
    paper made once by ss.background_sheet for many frames of one size."""
    return ss.compose(result, gb, atlas, "transparent" if transparent else "paper", seed=seed, sheet=sheet)


def mesh_and_camera(ss, geometry, camera, load):
    """The scene's arrays as a stylespheres Mesh (built as an OBJ of them loads) and PlacedCamera."""
    mesh = ss.Mesh.from_polygons(geometry.points, geometry.face_sizes(), geometry.triangles.reshape(-1),
                                 load=load, source=MESH_SOURCE)
    return mesh, placed_camera(ss, camera)


def placed_camera(ss, camera):
    return ss.PlacedCamera.from_matrices(ss.CameraMatrices(camera.width, camera.height, camera.view,
                                                           camera.projection))


def check_seen(object_pixels, geometry, camera):
    if object_pixels == 0:
        raise RenderError(f"camera '{camera.name}' sees none of the scene's surfaces (objects: "
                          f"{', '.join(geometry.objects)})")


def run(ss, job, geometry, camera, progress=lambda stage, fraction: None):
    """Renders one frame and writes job.filepath (and the dump). progress(stage, fraction) is called
    as each stage starts, and with ("done", 1.0) at the end."""
    check_outputs(job)
    stages = []
    started = [time.perf_counter()]

    def stage(name, fraction):
        now = time.perf_counter()
        if stages:
            stages[-1] = (stages[-1][0], now - started[0])
        started[0] = now
        stages.append((name, 0.0))
        progress(name, fraction)

    stage("style", 0.05)
    atlas = STYLES.atlas(ss, job.style)
    stage("mesh", 0.15)
    mesh, placed = mesh_and_camera(ss, geometry, camera, job.load)
    stage("G-buffer", 0.25)
    gb = ss.render(mesh, placed, band=job.options.band)
    object_pixels = int(gb.mask.sum())
    check_seen(object_pixels, geometry, camera)
    stage("synthesis", 0.35)
    if job.options.search in ("full-flann", "full-exact"):
        result = ss.synthesize(atlas, gb, job.options, analogy=ss.AnalogyOptions())
    else:
        result = ss.synthesize(atlas, gb, job.options)
    stage("writing", 0.95)
    image = compose(ss, result, gb, atlas, job.transparent, job.options.seed)
    ss.write_image(job.filepath, image)
    files = [job.filepath]
    if job.dump:
        os.makedirs(job.dump, exist_ok=True)
        paths = [os.path.join(job.dump, name) for name in DUMP_FILES]
        ss.write_image(paths[0], ss.encode_normals(gb))
        ss.write_image(paths[1], gb.mask)
        ss.write_image(paths[2], result.initial)
        ss.metrics.save_source_map(paths[3], result.source)
        files += paths
    stage("done", 1.0)
    stages.pop()
    return Outcome(image, files, stages, object_pixels)
