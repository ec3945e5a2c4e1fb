"""The Blender add-on's animation test, as CTest runs it (python/blender/CMakeLists.txt):

    blender -b --factory-startup --python-exit-code 1 --python python/blender/tests/animation_test.py -- \
        --addon-zip build/python/blender/stylespheres_blender.zip --module-folder build/python --out OUT_DIR

It installs the add-on as addon_test.py does and builds a small scene: a flat-shaded Suzanne whose
shape key bulges it over six frames, seen by a camera that turns around it. bpy.ops.stylespheres.render
with animation=True renders the frame range: every frame's picture is written, the MP4 holds every
frame, every frame after the first is drawn with the previous frame's history, and the first frame
is the still render of that frame byte for byte. Along the exact motion between the frames (the
add-on's own scene arrays stepped through ss.SequenceRenderer with motion=True, whose pictures must
be the operator's), the temporal sequence's warping error is below TEMPORAL_SHARE of independent
frames'. Then a cube whose subdivision switches on at frame 3 (other triangles): that frame is drawn
without history, as its still. An error at a frame (Suzanne hidden) leaves no video. And a pattern
without a frame field is refused. Any failure raises,
and Blender exits 1.
"""
import math
import os
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.dont_write_bytecode = True
import addon_test as base  # noqa: E402
from addon_test import arguments, check, same_bytes  # noqa: E402

FRAMES = 6
# The temporal sequence's warping error must be below this share of independent frames' (a little
# above what it reaches on this scene).
TEMPORAL_SHARE = 0.75


def build_scene():
    sc = bpy.context.scene
    check({o.name for o in sc.objects} == {"Cube", "Camera", "Light"}, "expected Blender's factory scene")
    bpy.data.objects.remove(bpy.data.objects["Cube"])
    # Suzanne, flat: its corners split per face, and quads whose cut Blender changes as they bend.
    bpy.ops.mesh.primitive_monkey_add(size=2.0, location=(0, 0, 0))
    suzanne = bpy.context.active_object
    suzanne.shape_key_add(name="Basis")
    bulge = suzanne.shape_key_add(name="Bulge", from_mix=False)
    for v in bulge.data:  # the upper half swells out along x
        if v.co.z > 0:
            v.co.x *= 1.0 + 0.5 * v.co.z
    for frame, value in ((1, 0.0), (FRAMES, 1.0)):
        bulge.value = value
        bulge.keyframe_insert("value", frame=frame)
    # The camera turns around Suzanne: a child of an empty that turns 12 degrees over the range.
    pivot = bpy.data.objects.new("Pivot", None)
    sc.collection.objects.link(pivot)
    camera = bpy.data.objects["Camera"]
    camera.parent = pivot
    camera.location = (0.0, -4.5, 1.2)
    base.look_at(camera, (0.0, 0.0, 0.0))
    for frame, degrees in ((1, 0.0), (FRAMES, 12.0)):
        pivot.rotation_euler = (0.0, 0.0, math.radians(degrees))
        pivot.keyframe_insert("rotation_euler", frame=frame)
    for action in (suzanne.data.shape_keys.animation_data.action, pivot.animation_data.action):
        for fcurve in action.fcurves:
            for point in fcurve.keyframe_points:
                point.interpolation = "LINEAR"
    sc.camera = camera
    sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = 128, 96, 100
    sc.render.fps, sc.render.fps_base = 12, 1.0
    sc.frame_start, sc.frame_end, sc.frame_step = 1, FRAMES, 1
    return sc, suzanne


def render(**kw):
    result = bpy.ops.stylespheres.render(animation=True, style=base.ATLAS, **kw)
    check(result == {"FINISHED"}, f"the animation {kw} did not finish: {result}")
    return dict(base.addon.operator.LAST_RUN)


def exact_motion_pictures(ss, sc):
    """Each frame stepped through ss.SequenceRenderer from the add-on's own scene arrays: its picture
    and its motion from the previous frame."""
    addon = base.addon
    options = addon.settings.synth_options(ss, sc.stylespheres, "default")
    atlas = addon.pipeline.STYLES.atlas(ss, base.ATLAS)
    stepper = ss.SequenceRenderer(atlas, options, motion=True)
    meshes = ss.DeformingMesh(addon.settings.mesh_options(ss, sc.stylespheres))
    cuts = {}
    frames = []
    for number in range(sc.frame_start, sc.frame_end + 1):
        sc.frame_set(number)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        geometry, camera = addon.scene.geometry(depsgraph, cuts), addon.scene.camera_view(sc, depsgraph)
        mesh = meshes.frame(geometry.points, geometry.face_sizes(), geometry.triangles.reshape(-1))
        check(meshes.rebuilt == (number == sc.frame_start), f"frame {number}: the mesh was built anew")
        f = stepper.draw(mesh, addon.pipeline.placed_camera(ss, camera))
        picture = addon.pipeline.compose(ss, f.result, f.gbuffer, atlas, False, options.seed)  # as the operator writes it
        frames.append((picture, f.motion_from_previous))
    check(stepper.triangle_changes == 0, "the shape key changed the triangles")
    return frames


def warping_error(ss, pictures, motions):
    return float(np.mean([ss.warping_error(a, b, m["motion"], m["disocclusion"])["mean_squared"]
                          for a, b, m in zip(pictures, pictures[1:], motions[1:])]))


def check_animation(ss, sc, out):
    numbers = list(range(1, FRAMES + 1))
    video = os.path.join(out, "temporal.mp4")
    run = render(filepath=os.path.join(out, "temporal_%04d.png"), video=video)
    files = [os.path.join(out, f"temporal_{n:04d}.png") for n in numbers]
    check(run["files"] == files and all(os.path.isfile(f) for f in files), f"frames written: {run['files']}")
    check(run["with_history"] == numbers[1:] and run["without_history"] == [], f"history: {run}")
    stages = [stage for stage, _ in run["progress"]]
    check(stages == [f"frame {n} ({k + 1} of {FRAMES})" for k, n in enumerate(numbers)], f"progress {stages}")
    info = ss.probe_video(video)
    check(info["frames"] == FRAMES, f"the MP4 holds {info['frames']} frames, not {FRAMES}")
    check(abs(info["fps"] - 12) < 1e-6 and (info["width"], info["height"]) == (128, 96), f"the MP4: {info}")
    check(sc.frame_current == 1, "the scene's frame was not restored")

    sc.stylespheres.synth.temporal = False
    render(filepath=os.path.join(out, "independent_%04d.png"))
    sc.stylespheres.synth.temporal = True
    temporal = [ss.read_image(f) for f in files]
    independent = [ss.read_image(os.path.join(out, f"independent_{n:04d}.png")) for n in numbers]

    stepped = exact_motion_pictures(ss, sc)
    for n, (picture, _), written in zip(numbers, stepped, temporal):
        check(np.array_equal(picture, written), f"frame {n}: ss.SequenceRenderer's picture differs from the operator's")
    motions = [m for _, m in stepped]
    e_temporal, e_independent = warping_error(ss, temporal, motions), warping_error(ss, independent, motions)
    print(f"addon_test: animation: warping error temporal {e_temporal:.1f}, independent {e_independent:.1f} "
          f"({e_temporal / e_independent:.2f})", flush=True)
    check(e_temporal < TEMPORAL_SHARE * e_independent,
          f"warping error {e_temporal:.1f}, not below {TEMPORAL_SHARE} of independent frames' {e_independent:.1f}")

    # The first frame has no history: the still of that frame, byte for byte.
    sc.frame_set(1)
    still = os.path.join(out, "still_0001.png")
    check(bpy.ops.stylespheres.render(style=base.ATLAS, filepath=still) == {"FINISHED"}, "the still did not finish")
    check(same_bytes(still, files[0]), "the animation's first frame differs from the still of that frame")
    return e_temporal, e_independent


def check_topology_change(ss, sc, out):
    """A cube whose subdivision switches on at frame 3: other triangles, so no exact motion there."""
    bpy.ops.mesh.primitive_cube_add(size=0.8, location=(1.6, 0.0, 0.0))
    cube = bpy.context.active_object
    subsurf = cube.modifiers.new("Subdivision", "SUBSURF")
    for frame, on in ((1, False), (3, True)):
        subsurf.show_viewport = on
        cube.keyframe_insert('modifiers["Subdivision"].show_viewport', frame=frame)
    sc.frame_end = 4
    run = render(filepath=os.path.join(out, "topology_%04d.png"))
    check(run["with_history"] == [2, 4] and run["without_history"] == [3], f"history across the change: {run}")
    sc.frame_set(3)
    still = os.path.join(out, "topology_still_0003.png")
    check(bpy.ops.stylespheres.render(style=base.ATLAS, filepath=still) == {"FINISHED"}, "the still did not finish")
    check(same_bytes(still, os.path.join(out, "topology_0003.png")), "frame 3 (new triangles) is not its still")
    sc.frame_end = FRAMES
    bpy.data.objects.remove(cube)


def check_error_leaves_no_video(sc, suzanne, out):
    """Suzanne hidden from renders at frame 2: the run stops there with no video, nor its temporary."""
    for frame, hidden in ((1, False), (2, True)):
        suzanne.hide_render = hidden
        suzanne.keyframe_insert("hide_render", frame=frame)
    sc.frame_end = 2
    base.refused("no visible mesh objects", animation=True, style=base.ATLAS,
                 filepath=os.path.join(out, "stopped_%04d.png"), video=os.path.join(out, "stopped.mp4"))
    check(not [f for f in os.listdir(out) if f.startswith("stopped") and ".mp4" in f], "a stopped run left a video")
    check(os.path.isfile(os.path.join(out, "stopped_0001.png")), "the frame drawn before the error is not written")
    suzanne.animation_data_clear()
    suzanne.hide_render = False
    sc.frame_end = FRAMES


def check_refusals(out):
    plain = os.path.join(out, "plain.png")
    base.refused("printf pattern", animation=True, style=base.ATLAS, filepath=plain)
    base.refused("expected an .mp4", animation=True, style=base.ATLAS, filepath=os.path.join(out, "r_%d.png"),
                 video=os.path.join(out, "r.avi"))
    check(not os.path.exists(plain) and not os.path.exists(os.path.join(out, "r_1.png")), "a refusal wrote a picture")


def main():
    args = arguments()
    os.makedirs(args.out, exist_ok=True)
    start = time.perf_counter()
    base.addon = base.install_addon(args)
    try:
        ss, _ = base.addon.locate.find()
        sc, suzanne = build_scene()
        check_refusals(args.out)
        e_temporal, e_independent = check_animation(ss, sc, args.out)
        check_topology_change(ss, sc, args.out)
        check_error_leaves_no_video(sc, suzanne, args.out)
    finally:
        base.addon_utils.disable(base.ADDON, default_set=True, handle_error=None)
    print(f"addon_test: animation: all checks passed in {time.perf_counter() - start:.1f} s", flush=True)


if __name__ == "__main__":
    main()
