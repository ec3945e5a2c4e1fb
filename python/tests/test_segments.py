"""stylespheres_segments without a cluster: the segment plan, the joins and their blends, and the
warping error (the cluster test is test_segments_cluster.py)."""
import math
import os

import numpy as np
import pytest

import stylespheres as ss
from conftest import requires

pytestmark = [requires("render", "exact_motion"), requires("motion", "warp")]
import stylespheres_segments as seg  # noqa: E402  (beside the module in <build>/python)


@pytest.mark.parametrize("frames,segment,overlap", [(1, 8, 2), (8, 8, 2), (9, 8, 2), (100, 24, 8), (101, 24, 8),
                                                    (57, 9, 3), (40, 10, 0), (1000, 48, 16), (13, 12, 4)])
def test_plan_covers_the_frames_with_overlaps_of_the_length_asked(frames, segment, overlap):
    plan = seg.plan_segments(frames, segment, overlap)
    assert plan[0].start == 0 and plan[-1].stop == frames
    assert all(len(s) <= segment for s in plan)
    if len(plan) > 1:
        assert max(map(len, plan)) - min(map(len, plan)) <= 1
        assert all(a.stop - b.start == overlap for a, b in zip(plan, plan[1:]))
        # As few segments as can be: one fewer could not cover the frames.
        assert (len(plan) - 1) * segment - (len(plan) - 2) * overlap < frames
        # No frame in two overlaps: each overlap ends before the next begins.
        assert all(b.start + overlap <= c.start for b, c in zip(plan[1:], plan[2:]))
    else:
        assert frames <= segment


def test_plan_refusals_are_one_line():
    for args, message in [((0, 8, 2), "frames = 0: expected a whole number, 1 or more"),
                          ((10, 0, 0), "segment_frames = 0: expected a whole number, 1 or more"),
                          ((10, 8, -1), "overlap = -1: expected a whole number, 0 or more"),
                          ((10, 8, 3), "overlap = 3: expected at most a third of segment_frames (8)"),
                          ((2.5, 8, 2), "frames = 2.5: expected a whole number")]:
        with pytest.raises(ValueError, match="^" + message.replace("(", r"\(").replace(")", r"\)")):
            seg.plan_segments(*args)


def _noise_segments(plan, shape=(6, 5, 3), seed=0):
    """Each segment's frames: its own noise, so that two segments differ over their overlap."""
    rng = np.random.default_rng(seed)
    return [[rng.integers(0, 256, shape, dtype=np.uint8) for _ in range(len(s))] for s in plan]


def test_joins_keep_each_segments_own_frames_and_crossfade_the_overlaps():
    plan = seg.plan_segments(30, 12, 4)
    parts = _noise_segments(plan)
    for blend in seg.BLENDS:
        frames = list(seg.join_segments(plan, parts, blend))
        assert len(frames) == 30
        blended = {t for a, b in zip(plan, plan[1:]) for t in range(b.start, a.stop)}
        for t, f in enumerate(frames):
            owner = next(i for i, s in enumerate(plan) if s.start <= t < s.stop)
            if t not in blended:
                assert np.array_equal(f, parts[owner][t - plan[owner].start]), (blend, t)
    # The crossfade, written out: frame j of the overlap weighs the later segment (j + 1) / 5.
    frames = list(seg.join_segments(plan, parts, "crossfade"))
    a, b = plan[0], plan[1]
    for j, t in enumerate(range(b.start, a.stop)):
        w = (j + 1) / 5
        want = np.floor((1 - w) * parts[0][t - a.start].astype(float) + w * parts[1][t - b.start] + 0.5)
        assert np.array_equal(frames[t], want.astype(np.uint8))
    # The cut: the earlier segment up to the overlap's middle, the later from it.
    cut = list(seg.join_segments(plan, parts, "cut"))
    assert np.array_equal(cut[b.start + 1], parts[0][b.start + 1 - a.start])
    assert np.array_equal(cut[b.start + 2], parts[1][2])
    # Segments that agree over their overlaps join into exactly their frames.
    same = [[np.full((6, 5, 3), 7 * t % 256, np.uint8) for t in range(s.start, s.stop)] for s in plan]
    for blend in seg.BLENDS:
        assert all(np.all(f == 7 * t % 256) for t, f in enumerate(seg.join_segments(plan, same, blend)))
    with pytest.raises(ValueError, match="segment 0..10: the renderer gave 3 frames, expected 11"):
        list(seg.join_segments(plan, [p[:3] for p in parts]))
    with pytest.raises(ValueError, match="blend = 'mean'"):
        list(seg.join_segments(plan, parts, "mean"))


def test_contrast_keeps_the_detail_a_crossfade_averages_away():
    rng = np.random.default_rng(5)
    a = np.clip(128 + 40 * rng.normal(size=(64, 64, 3)), 0, 255).astype(np.uint8)
    b = np.clip(128 + 40 * rng.normal(size=(64, 64, 3)), 0, 255).astype(np.uint8)
    detail = lambda f: np.std(seg.luminance(f) - seg._blur(seg.luminance(f)))  # noqa: E731
    mid = seg.blend_frames(a, b, 0.5, "crossfade"), seg.blend_frames(a, b, 0.5, "contrast")
    own = 0.5 * (detail(a) + detail(b))
    assert detail(mid[0]) < 0.75 * own  # two unrelated textures averaged: about 1 / sqrt(2)
    assert detail(mid[1]) > 0.9 * own
    assert np.array_equal(seg.blend_frames(a, a, 0.5, "contrast"), a)  # nothing to restore


def test_warping_error_along_a_known_motion_and_the_join_ratio():
    rng = np.random.default_rng(1)
    frame = rng.integers(0, 256, (16, 20, 3), dtype=np.uint8)
    following = np.roll(frame, 3, axis=1)  # everything moved 3 px right
    motion = np.zeros((16, 20, 2), np.float32)
    motion[..., 0] = 3
    field = {"motion": motion, "disocclusion": np.zeros((16, 20), bool)}
    assert seg.warping_error(frame, following, field) == 0.0
    brighter = np.clip(following.astype(int) + 10, 0, 255).astype(np.uint8)
    e = seg.warping_error(frame, brighter, field)
    valid = np.zeros((16, 20), bool)
    valid[:, :17] = True
    d = seg.luminance(frame)[valid] - seg.luminance(brighter)[:, 3:].reshape(-1)
    assert math.isclose(e, float(np.mean(d * d)))
    assert seg.warping_error(frame, following, {**field, "disocclusion": np.ones((16, 20), bool)}) is None
    plan = seg.plan_segments(20, 8, 2)  # joins over steps 5..7 and 11..13
    errors = [1.0] * 19
    for t in (5, 6, 7, 11, 12, 13):
        errors[t] = 3.0
    assert seg.join_error_ratio(errors, plan) == 3.0


def test_frame_renderers_pickle_without_their_loaded_parts():
    import pickle

    repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    cams = [ss.Camera(width=48, height=48, ortho=True, azimuth=a) for a in (0, 2, 4)]
    r = seg.IndependentFrames(os.path.join(repo, "data", "meshes", "bunny.obj"),
                              os.path.join(repo, "data", "styles", "pencil_hatching.json"), cams,
                              options=ss.SynthOptions(seed=3))
    first = r(0, 3)
    again = pickle.loads(pickle.dumps(r))
    assert again._loaded is None and again.options["seed"] == 3
    assert all(np.array_equal(x, y) for x, y in zip(first, again(0, 3)))
    assert np.array_equal(first[1], np.asarray(ss.synthesize(ss.Atlas.load(r.style), ss.render(
        ss.Mesh.load(r.mesh), cams[1]), ss.SynthOptions(seed=3))))
