"""A long sequence in overlapping segments, each rendered apart (on the workers of a Dask cluster),
joined by a crossfade over each overlap so that the joins do not show.

    import stylespheres as ss, stylespheres_segments as seg
    cams = [ss.Camera(width=400, height=400, ortho=True, azimuth=i * 0.5) for i in range(720)]
    render = seg.IndependentFrames("data/meshes/bunny.obj", "data/styles/pencil_hatching.json", cams)
    frames = seg.render_segments(render, len(cams), segment_frames=48, overlap=12, client=client)

A renderer is any picklable callable `render(start, stop)` returning the frames start .. stop - 1
(HxWx3 uint8 RGB, in order): a temporal renderer starts its history at `start`, which is why two
segments disagree over their overlap and the join needs a blend. `IndependentFrames` is today's
(ss.render + ss.synthesize per frame, a camera per frame); `CarriedFrames` adds a history (each
frame keeps the previous one's pixels carried along the exact motion), a stand-in with which the
joins are measured until the temporal synthesis renders segments itself. The frames outside the
overlaps are each segment's own, byte for byte; inside one, frame j of L (from 0) blends the
earlier segment's and the later one's with the later's weight w = (j + 1) / (L + 1): by default
the crossfade with its detail restored to the two frames' local contrast ("contrast"), or the
plain crossfade, or a cut (python/README.md has the measurements behind the defaults).
"""
import dataclasses
import math

import numpy as np

import stylespheres as ss

BLENDS = ("contrast", "crossfade", "cut")


@dataclasses.dataclass(frozen=True)
class Segment:
    """Frames start .. stop - 1 of the sequence."""
    start: int
    stop: int

    def __len__(self):
        return self.stop - self.start


def _count(name, value, least):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
        raise ValueError(f"{name} = {value!r}: expected a whole number, {least} or more")
    return int(value)


def plan_segments(frames, segment_frames, overlap):
    """Segments of at most `segment_frames` frames covering 0 .. frames - 1, each overlapping the next
    by `overlap` frames, as few as can be and of lengths within one frame of each other. One segment
    when the sequence fits in one. An overlap of at most a third of a segment keeps every middle
    segment at least two overlaps long, so that no frame lies in two overlaps."""
    frames = _count("frames", frames, 1)
    segment_frames = _count("segment_frames", segment_frames, 1)
    overlap = _count("overlap", overlap, 0)
    if 3 * overlap > segment_frames:
        raise ValueError(f"overlap = {overlap}: expected at most a third of segment_frames ({segment_frames}), so that "
                         "each overlap ends before the next begins")
    if frames <= segment_frames:
        return [Segment(0, frames)]
    count = math.ceil((frames - overlap) / (segment_frames - overlap))
    total = frames + (count - 1) * overlap  # frames rendered, the overlaps twice
    plan, start = [], 0
    for i in range(count):
        length = total // count + (1 if i < total % count else 0)
        plan.append(Segment(start, start + length))
        start += length - overlap
    assert plan[-1].stop == frames
    return plan


def crossfade_weights(overlap):
    """The later segment's weight in each frame of an overlap of `overlap` frames: (j + 1) / (overlap + 1).
    Linear, so that the weight changes by the same step between every two frames: the smallest
    largest step (and sum of squared steps) for an overlap of that length."""
    return (np.arange(overlap) + 1.0) / (overlap + 1.0)


def _blur(image):
    """A 9-tap binomial blur (sigma 1.4 px) along both axes, edges repeated: the low band that
    'contrast' keeps while it rescales the rest."""
    out = image
    for axis in (0, 1):
        for _ in range(2):
            pad = [(0, 0)] * out.ndim
            pad[axis] = (2, 2)
            p = np.pad(out, pad, mode="edge")
            n = out.shape[axis]
            take = lambda k: np.take(p, np.arange(k, k + n), axis=axis)  # noqa: E731
            out = (take(0) + 4 * take(1) + 6 * take(2) + 4 * take(3) + take(4)) / 16.0
    return out


def blend_frames(earlier, later, weight, how="contrast"):
    """One frame of an overlap: `later`'s share is `weight` (0..1).
    crossfade: (1 - w) earlier + w later. cut: earlier before the overlap's middle, later from it.
    contrast: the crossfade with its detail (what a 1.4 px blur removes) scaled back, pixel by pixel,
    to the weighted mean of the two frames' local detail variances, which averaging two unrelated
    textures lowers (a variance-preserving blend, after Heitz and Neyret 2018); never scaled down,
    at most doubled."""
    if how not in BLENDS:
        raise ValueError(f"blend = {how!r}: expected one of {', '.join(BLENDS)}")
    a = np.asarray(earlier, np.float64)
    b = np.asarray(later, np.float64)
    if how == "cut":
        return np.asarray(later if weight >= 0.5 else earlier, np.uint8).copy()
    mix = (1 - weight) * a + weight * b
    if how == "contrast":
        low = _blur(mix)
        detail = mix - low
        want = (1 - weight) * _blur((a - _blur(a)) ** 2) + weight * _blur((b - _blur(b)) ** 2)
        have = _blur(detail ** 2)
        scale = np.sqrt(np.divide(want, have, out=np.ones_like(want), where=have > 1e-9))
        mix = low + detail * np.clip(scale, 1.0, 2.0)
    return np.clip(np.floor(mix + 0.5), 0, 255).astype(np.uint8)


def join_segments(plan, segment_frames, blend="contrast"):
    """The sequence's frames in order, from each segment's frames (an iterable in plan order, each a
    list of len(segment) frames), blended over each overlap. A generator: a segment is taken only
    when its frames are next, and let go once its last frame is out."""
    held = []  # the previous segment's frames in its overlap with the next
    for i, (segment, frames) in enumerate(zip(plan, segment_frames)):
        frames = list(frames)
        if len(frames) != len(segment):
            raise ValueError(f"segment {segment.start}..{segment.stop - 1}: the renderer gave {len(frames)} frames, "
                             f"expected {len(segment)}")
        weights = crossfade_weights(len(held))
        for j, earlier in enumerate(held):
            yield blend_frames(earlier, frames[j], weights[j], blend)
        following = plan[i + 1].start if i + 1 < len(plan) else segment.stop
        own_stop = following - segment.start
        yield from frames[len(held):own_stop]
        held = frames[own_stop:]


def render_segments(render, frames, segment_frames=48, overlap=12, client=None, blend="contrast"):
    """Renders `frames` frames in the segments plan_segments gives, each by render(start, stop), on
    `client`'s cluster (dask.distributed.Client) or here (None: the single-machine run of the same
    segments), and joins them. Returns the list of frames."""
    plan = plan_segments(frames, segment_frames, overlap)
    if client is None:
        results = (render(s.start, s.stop) for s in plan)
        return list(join_segments(plan, results, blend))
    futures = [client.submit(render, s.start, s.stop, pure=False) for s in plan]

    def in_order():
        for f in futures:
            result = f.result()
            f.release()
            yield result
    return list(join_segments(plan, in_order(), blend))


# ---- the warping error

def luminance(rgb):
    """The paper's luminance, y = 0.299 r + 0.587 g + 0.114 b, float64."""
    rgb = np.asarray(rgb, np.float64)
    return rgb[..., 0] * 0.299 + rgb[..., 1] * 0.587 + rgb[..., 2] * 0.114


def warping_error(frame, next_frame, field, mask=None):
    """Lai et al. (2018): the mean squared luminance difference between `frame` and `next_frame` warped
    back along `field` (this frame's exact motion to the next: {'motion', 'disocclusion'}), over the
    pixels the warp matched (and `mask`, when given). None when no pixel is left."""
    warped, valid = ss.warp(np.ascontiguousarray(next_frame), field["motion"], field["disocclusion"])
    keep = valid if mask is None else valid & mask
    if not keep.any():
        return None
    d = luminance(frame)[keep] - luminance(warped)[keep]
    return float(np.mean(d * d))


def join_error_ratio(errors, plan):
    """How much larger the warping error is across the joins than elsewhere: the mean of errors[t]
    (frame t to t + 1) over the steps that touch a blended frame or cross a cut, over the mean of the
    others. errors[t] may be None (nothing matched), which is left out."""
    joins = set()
    for a, b in zip(plan, plan[1:]):
        joins.update(range(max(b.start - 1, 0), a.stop))  # into the overlap, through it, and out of it
    at = [e for t, e in enumerate(errors) if t in joins and e is not None]
    rest = [e for t, e in enumerate(errors) if t not in joins and e is not None]
    if not at or not rest:
        raise ValueError("join_error_ratio: the plan needs a join and frames outside it")
    return float(np.mean(at) / np.mean(rest))


# ---- frame renderers

def camera_fields(camera):
    """An ss.Camera as a dict of its fields (what pickles to a worker)."""
    return {f: getattr(camera, f) for f in ss.Camera.fields}


class IndependentFrames:
    """Today's frames: each one rendered (ss.render) and synthesised (ss.synthesize) alone, with its own
    camera. `mesh` is a mesh file, or with `mesh_sequence=True` a printf pattern of one file per frame
    (ss.MeshSequence, framed alike by its sphere around every frame). `cameras` are ss.Camera or dicts
    of their fields, `options` an ss.SynthOptions or a dict of its fields. Only these plain values
    travel to a worker; the mesh, the style and the options are loaded there, once."""

    def __init__(self, mesh, style, cameras, options=None, band=10, mesh_sequence=False):
        self.mesh, self.style, self.band, self.mesh_sequence = str(mesh), str(style), int(band), bool(mesh_sequence)
        self.cameras = [c if isinstance(c, dict) else camera_fields(c) for c in cameras]
        if options is not None and not isinstance(options, dict):
            options = {f: getattr(options, f) for f in ss.SynthOptions.fields}
        self.options = dict(options or {})
        self._loaded = None

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_loaded"] = None
        return state

    def _load(self):
        if self._loaded is None:
            if self.mesh_sequence:
                seq = ss.MeshSequence(self.mesh, frames=len(self.cameras))
                meshes, bounds = [seq.frame(i) for i in range(len(seq))], seq.bounding_sphere()
            else:
                meshes, bounds = [ss.Mesh.load(self.mesh)], None
            self._loaded = (meshes, bounds, ss.Atlas.load(self.style), ss.SynthOptions(**self.options))
        return self._loaded

    def __len__(self):
        return len(self.cameras)

    def mesh_of(self, i):
        meshes = self._load()[0]
        return meshes[i] if self.mesh_sequence else meshes[0]

    def camera(self, i):
        return ss.Camera(**self.cameras[i])

    def gbuffer(self, i):
        return ss.render(self.mesh_of(i), self.camera(i), self.band, bounds=self._load()[1])

    def motion(self, i, j):
        """The exact motion of frame i's pixels to frame j."""
        return ss.exact_motion(self.mesh_of(i), self.camera(i), self.camera(j), self.mesh_of(j), bounds=self._load()[1])

    def synthesize(self, gbuffer):
        _, _, atlas, options = self._load()
        return np.asarray(ss.synthesize(atlas, gbuffer, options))

    def frame(self, i):
        return self.synthesize(self.gbuffer(i))

    def __call__(self, start, stop):
        return [self.frame(i) for i in range(start, stop)]


class CarriedFrames(IndependentFrames):
    """Frames with a history, as a temporal renderer's are: the first frame of a segment is synthesised
    alone; every later one keeps the previous frame's pixels carried along the exact motion (nearest,
    as a source map is carried), the fresh synthesis where the surface is newly seen. Two segments
    started at different frames differ over their overlap, which is what the joins are measured with."""

    def __call__(self, start, stop):
        out = []
        for i in range(start, stop):
            gbuffer = self.gbuffer(i)
            fresh = self.synthesize(gbuffer)
            if i > start:
                back = self.motion(i, i - 1)
                carried, valid = ss.warp(out[-1], back["motion"], back["disocclusion"], interpolation="nearest")
                fresh = np.where((valid & gbuffer.mask)[..., None], carried, fresh)
            out.append(fresh)
        return out


class TemporalFrames(IndependentFrames):
    """The temporal synthesis's frames (ss.render_sequence, the frames of analogy_render --frames): a
    segment is one sequence call from its first frame, its cameras a camera path keyed at every frame
    (azimuth, elevation, fov, fill, roll; the size and projection of the segment's first camera). A
    mesh file only (a mesh sequence's segment would need its files renumbered)."""

    def __init__(self, mesh, style, cameras, options=None, band=10):
        super().__init__(mesh, style, cameras, options, band)
        if self.options.get("band", band) != self.band:
            raise ValueError("TemporalFrames: options.band must be the renderer's band")
        self.options["band"] = self.band

    def __call__(self, start, stop):
        import json
        keys = [{"frame": k, **{f: self.cameras[i][f] for f in ("azimuth", "elevation", "fill", "roll")}}
                for k, i in enumerate(range(start, stop))]
        if not self.cameras[start]["ortho"]:
            for k, i in zip(keys, range(start, stop)):
                k["fov"] = self.cameras[i]["fov"]
        path = ss.CameraPath.parse(json.dumps({"keyframes": keys}), "segment")
        atlas = self._load()[2]
        frames = ss.render_sequence(atlas, self.mesh, frames=stop - start, camera_path=path,
                                    camera=self.camera(start), options=ss.SynthOptions(**self.options))
        return [np.asarray(f.result.rgb) for f in frames]


def warping_errors(renderer, frames, object_only=True):
    """errors[t] = warping_error(frames[t], frames[t + 1]) along the renderer's exact motion, over the
    matched pixels of the object (of the whole image when not object_only)."""
    errors = []
    for t in range(len(frames) - 1):
        mask = renderer.gbuffer(t).mask if object_only else None
        errors.append(warping_error(frames[t], frames[t + 1], renderer.motion(t, t + 1), mask))
    return errors
