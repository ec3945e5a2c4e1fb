"""A frame range in the temporal mode, with no Blender in it: each frame's scene arrays (scene.py)
drawn by one ss.SequenceRenderer, so that every frame after the first takes the previous frame's
history along the exact motion between them (the camera's and the objects' own animation, and the
deforming meshes as Blender evaluates them). The meshes are built by one ss.DeformingMesh: while
Blender's topology holds, every frame keeps the first frame's render vertices and triangles (the
welding and creases decided once), only the positions and normals move. Each frame's picture is written to a printf pattern
numbered by Blender's frame number, and on request every frame goes to an H.264 MP4 at the scene's
fps, which appears only once the last frame is in (an error or a cancel leaves none).

Exact motion needs the same triangles in both frames. Where the evaluated topology changes from one
frame to the next (a modifier that changes the face count, an object appearing), that frame is drawn
without history, as a still, and its number is reported (Outcome.without_history).
"""
import os
import time
from dataclasses import dataclass, field

from . import pipeline
from .pipeline import RenderError

VIDEO_EXTENSIONS = (".mp4",)


@dataclass
class SequenceJob:
    style: str          # an atlas JSON, or a drawing of a sphere
    pattern: str        # a printf pattern of pictures (frame_%04d.png), numbered by Blender's frame
    frames: list        # Blender's frame numbers, in order
    options: object     # ss.SynthOptions (the temporal mode is SynthOptions.temporal)
    load: object        # ss.MeshLoadOptions
    transparent: bool = False
    video: str = ""     # an MP4 of every frame ("" for none)
    fps: float = 24.0


@dataclass
class Outcome:
    files: list = field(default_factory=list)            # the pictures written, in order
    with_history: list = field(default_factory=list)     # frame numbers drawn with the previous one's history
    without_history: list = field(default_factory=list)  # frame numbers after the first whose triangles changed
    video: str = ""
    seconds: float = 0.0
    last_image: object = None                            # the last picture, as written


def check_outputs(ss, job):
    """One clear line for a pattern without a frame field, a picture type, or a video that cannot be written."""
    if not job.frames:
        raise RenderError("the scene's frame range is empty")
    if not ss.is_frame_pattern(job.pattern):
        raise RenderError(f"output '{job.pattern}': an animation writes one picture a frame; give a printf "
                          f"pattern such as //stylespheres_%04d.png")
    try:
        first = ss.frame_path(job.pattern, job.frames[0], f"output '{job.pattern}'")
    except ValueError as e:
        raise RenderError(str(e)) from e
    pipeline.check_outputs(pipeline.Job(job.style, first, job.options, job.load, job.transparent))
    if job.video:
        if os.path.splitext(job.video)[1].lower() not in VIDEO_EXTENSIONS:
            raise RenderError(f"video '{job.video}': expected an .mp4")
        folder = os.path.dirname(os.path.abspath(job.video))
        if not os.path.isdir(folder):
            raise RenderError(f"video '{job.video}': no folder {folder}")


class SequenceRun:
    """draw() each frame in order, then finish(); discard() on an error or a cancel."""

    def __init__(self, ss, job):
        check_outputs(ss, job)
        self.ss, self.job = ss, job
        self.atlas = atlas = pipeline.STYLES.atlas(ss, job.style)
        try:
            self.renderer = ss.SequenceRenderer(atlas, job.options)
        except ValueError as e:
            raise RenderError(str(e)) from e
        # Welding, creases and dropped faces decided on the first frame while the topology holds.
        self.meshes = ss.DeformingMesh(job.load)
        self.cuts = {}  # each object's triangulation while its corners hold (scene.geometry's cuts)
        self.video = ss.VideoWriter(job.video, job.fps) if job.video else None
        self.outcome = Outcome(video=job.video)
        self.sheets = {}  # the paper of each frame size, made once (ss.background_sheet)
        self.started = time.perf_counter()

    def draw(self, number, geometry, camera):
        """Frame `number` (Blender's) from its scene arrays; writes its picture (and video frame)."""
        mesh = self.meshes.frame(geometry.points, geometry.face_sizes(), geometry.triangles.reshape(-1),
                                 source=pipeline.MESH_SOURCE)
        frame = self.renderer.draw(mesh, pipeline.placed_camera(self.ss, camera))
        pipeline.check_seen(int(frame.gbuffer.mask.sum()), geometry, camera)
        seed = self.job.options.seed
        shape = frame.gbuffer.mask.shape
        if shape not in self.sheets:
            self.sheets = {shape: self.ss.background_sheet(self.atlas, shape, "paper", seed)}
        sheet = self.sheets[shape]
        image = pipeline.compose(self.ss, frame.result, frame.gbuffer, self.atlas, self.job.transparent, seed, sheet)
        path = self.ss.frame_path(self.job.pattern, number)
        self.ss.write_image(path, image)
        if self.video is not None:  # an MP4 has no alpha: its frames are on the paper
            opaque = image if not self.job.transparent else pipeline.compose(
                self.ss, frame.result, frame.gbuffer, self.atlas, False, seed, sheet)
            self.video.write(opaque)
        o = self.outcome
        o.files.append(path)
        o.last_image = image
        if frame.with_history:
            o.with_history.append(number)
        elif frame.index > 0 and self.renderer.triangle_changes > len(o.without_history):
            o.without_history.append(number)
        return frame

    def finish(self):
        if self.video is not None:
            self.video.finish()
            self.video = None
        self.outcome.seconds = time.perf_counter() - self.started
        return self.outcome

    def discard(self):
        """No video (its temporary removed); the pictures already written stay."""
        if self.video is not None:
            self.video.discard()
            self.video = None
