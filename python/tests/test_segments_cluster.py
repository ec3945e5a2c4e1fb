"""A sequence rendered in segments on a local Dask cluster (two worker processes on 127.0.0.1)
against the single-machine run: today's independent frames give the one-segment run's bytes
everywhere; frames with a history give the single-machine run of the same segments byte for byte,
each segment's own frames outside the overlaps, and joins whose warping error stays within 1.2
times the rest; the temporal synthesis (TemporalFrames) the same, its first segment the one-call
sequence's frames. Its own CTest entry (python.segments_cluster, labelled no_sanitizer)."""
import os
import sys

import numpy as np
import pytest

import stylespheres as ss
from conftest import requires

pytestmark = [requires("render", "exact_motion"), requires("motion", "warp")]
import stylespheres_segments as seg  # noqa: E402

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUNNY = os.path.join(REPO, "data", "meshes", "bunny.obj")
PENCIL = os.path.join(REPO, "data", "styles", "pencil_hatching.json")


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    # Worker processes import stylespheres and stylespheres_segments: hand them our sys.path.
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=40)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def turntable(n, size=80, start=10.0, step=1.0):
    return [ss.Camera(width=size, height=size, ortho=True, fill=0.85, azimuth=start + i * step) for i in range(n)]


def test_independent_frames_on_the_cluster_are_the_single_runs_bytes(client):
    render = seg.IndependentFrames(BUNNY, PENCIL, turntable(20, size=64, step=2.0))
    plan = seg.plan_segments(20, 9, 3)
    assert len(plan) == 3
    on_cluster = seg.render_segments(render, 20, segment_frames=9, overlap=3, client=client)
    single = render(0, 20)
    assert len(on_cluster) == 20
    for t, (a, b) in enumerate(zip(on_cluster, single)):
        assert np.array_equal(a, b), t  # the overlaps blend two equal frames into themselves


def test_frames_with_a_history_join_without_showing(client):
    n, segment_frames, overlap = 60, 24, 8
    render = seg.CarriedFrames(BUNNY, PENCIL, turntable(n))
    plan = seg.plan_segments(n, segment_frames, overlap)
    assert len(plan) == 4  # more segments than workers
    on_cluster = seg.render_segments(render, n, segment_frames, overlap, client=client)
    here = seg.render_segments(render, n, segment_frames, overlap)
    assert all(np.array_equal(a, b) for a, b in zip(on_cluster, here))
    # Outside the overlaps every frame is its segment's own; the first segment's are the
    # one-segment run's (its history starts at frame 0 in both).
    single = render(0, n)
    blended = {t for a, b in zip(plan, plan[1:]) for t in range(b.start, a.stop)}
    for i, s in enumerate(plan):
        own = render(s.start, s.stop) if i else single[:s.stop]
        for t in range(s.start, s.stop):
            if t not in blended:
                assert np.array_equal(on_cluster[t], own[t - s.start]), t
    # The segments disagree over their overlaps (else the joins would prove nothing), and the
    # blend hides it: 1.05 here, where a cut in the middle of each overlap gives 2.3.
    a, b = plan[0], plan[1]
    assert not np.array_equal(single[b.start + 1], render(b.start, b.stop)[1])
    ratio = seg.join_error_ratio(seg.warping_errors(render, on_cluster), plan)
    assert ratio <= 1.2
    parts = [render(s.start, s.stop) for s in plan]
    cut = seg.join_error_ratio(seg.warping_errors(render, list(seg.join_segments(plan, parts, "cut"))), plan)
    assert cut > 1.5 * ratio


@pytest.mark.skipif(not hasattr(ss, "render_sequence"), reason="sequence bindings not built")
def test_the_temporal_synthesis_in_segments_joins_without_showing(client):
    n, segment_frames, overlap = 40, 18, 6
    render = seg.TemporalFrames(BUNNY, PENCIL, turntable(n, size=64))
    plan = seg.plan_segments(n, segment_frames, overlap)
    assert len(plan) == 3
    on_cluster = seg.render_segments(render, n, segment_frames, overlap, client=client)
    here = seg.render_segments(render, n, segment_frames, overlap)
    assert all(np.array_equal(a, b) for a, b in zip(on_cluster, here))
    # The first segment is the one-call sequence's (analogy_render --frames --orbit) frames.
    single = ss.render_sequence(ss.Atlas.load(PENCIL), BUNNY, frames=n, orbit=n, camera=turntable(1, size=64)[0])
    for t in range(plan[1].start):
        assert np.array_equal(on_cluster[t], np.asarray(single[t].result.rgb)), t
    ratio = seg.join_error_ratio(seg.warping_errors(render, on_cluster), plan)
    assert ratio <= 1.2
