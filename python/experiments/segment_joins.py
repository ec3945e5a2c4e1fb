#!/usr/bin/python3
"""How the joins of a sequence rendered in segments show: the warping error across each join over the
error elsewhere, and the detail left in the middle of an overlap, for each blend and overlap length.

  PYTHONPATH=build/python /usr/bin/python3 python/experiments/segment_joins.py            # ~3 min
  ... segment_joins.py --size 96 --frames 48 --styles pencil_hatching                     # seconds

The frames come from stylespheres_segments.CarriedFrames (each frame keeps the previous one's pixels
along the exact motion), so that segments disagree over their overlaps as a temporal renderer's do,
or with --renderer temporal from TemporalFrames (the temporal synthesis itself);
a turntable of the bundled bunny, orthographic, 1 degree a frame. Rendered here, segment by segment
(the cluster gives the same bytes). Prints a table.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))

import stylespheres as ss  # noqa: E402
import stylespheres_segments as seg  # noqa: E402


def detail(frame, mask):
    """The standard deviation of the luminance's detail (what a 1.4 px blur removes) on the object."""
    y = seg.luminance(frame)
    return float(np.std((y - seg._blur(y))[mask]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--frames", type=int, default=96)
    ap.add_argument("--step", type=float, default=1.0, help="degrees of azimuth a frame")
    ap.add_argument("--styles", default="pencil_hatching,ink_stipple")
    ap.add_argument("--overlaps", default="0,4,8,12,16")
    ap.add_argument("--renderer", default="carried", choices=["carried", "temporal"],
                    help="CarriedFrames, or TemporalFrames (the temporal synthesis, ss.render_sequence)")
    args = ap.parse_args(argv)

    renderer = seg.CarriedFrames if args.renderer == "carried" else seg.TemporalFrames
    print(f"bunny turntable, {args.size} px, {args.frames} frames at {args.step} degrees a frame; {renderer.__name__}")
    print("| style | overlap | segment | blend | join / rest warping error | detail mid-overlap / segments' |")
    print("|---|---|---|---|---|---|")
    for style in args.styles.split(","):
        cams = [ss.Camera(width=args.size, height=args.size, ortho=True, fill=0.85, azimuth=i * args.step)
                for i in range(args.frames)]
        render = renderer(os.path.join(REPO, "data", "meshes", "bunny.obj"),
                                   os.path.join(REPO, "data", "styles", style + ".json"), cams)
        single = render(0, args.frames)
        base = seg.warping_errors(render, single)
        print(f"| {style} | (one segment) | {args.frames} | | mean {np.mean(base):.1f} | |")
        for overlap in (int(o) for o in args.overlaps.split(",")):
            segment_frames = max(3 * overlap, args.frames // 2 - 1) if overlap else args.frames // 2 - 1
            plan = seg.plan_segments(args.frames, segment_frames, overlap)
            parts = [render(s.start, s.stop) for s in plan]
            # The same windows over the one-segment run: how much the ratio varies with no join at all.
            print(f"| {style} | {overlap} | {segment_frames} | (one segment) | {seg.join_error_ratio(base, plan):.2f} | |")
            for blend in (("cut",) if overlap == 0 else seg.BLENDS):
                frames = list(seg.join_segments(plan, parts, blend))
                ratio = seg.join_error_ratio(seg.warping_errors(render, frames), plan)
                kept = ""
                if overlap:
                    a, b = plan[0], plan[1]
                    mid = b.start + overlap // 2
                    mask = render.gbuffer(mid).mask
                    own = 0.5 * (detail(parts[0][mid - a.start], mask) + detail(parts[1][mid - b.start], mask))
                    kept = f"{detail(frames[mid], mask) / own:.2f}"
                print(f"| {style} | {overlap} | {segment_frames} | {blend} | {ratio:.2f} | {kept} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
