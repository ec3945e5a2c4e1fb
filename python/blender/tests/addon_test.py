"""The Blender add-on's test, as CTest runs it (python/blender/CMakeLists.txt):

    blender -b --factory-startup --python-exit-code 1 --python python/blender/tests/addon_test.py -- \
        --addon-zip build/python/blender/stylespheres_blender.zip --module-folder build/python \
        --analogy-render build/apps/analogy_render/analogy_render --out OUT_DIR

with BLENDER_USER_SCRIPTS and BLENDER_USER_CONFIG in OUT_DIR, so that nothing reaches the user's own
Blender settings. It installs the add-on's zip as Preferences > Add-ons > Install does, enables it,
points its preferences at the module's folder, builds a scene (the default cube, a smooth UV
sphere, a subdivided and mirrored Suzanne) and renders it from three cameras (a shifted perspective camera, a rolled portrait one with a
vertical sensor fit whose near clip cuts Suzanne, a shifted orthographic one). For each: the dumped
mask agrees with the alpha of a Cycles render of the scene (1 sample, CPU, no denoiser, film
transparent, a 0.01 px pixel filter so that the one sample is the pixel centre) with IoU >= 0.98; and
the picture and the dump are the bytes analogy_render writes for the scene's mesh exported as an OBJ
(every float exact) with the camera as --camera-matrix. Then the panel's settings against the
registries, and the refusals. Any failure raises, and Blender exits 1.
"""
import argparse
import math
import os
import subprocess
import sys
import time

import bpy
import numpy as np
from mathutils import Vector

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import addon_utils  # noqa: E402

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
ADDON = "stylespheres_blender"
addon = None  # the installed add-on's package, once install_addon() has enabled it

ATLAS = os.path.join(REPO, "data", "styles", "pencil_hatching.json")
DRAWING = os.path.join(REPO, "data", "drawings", "abredvik_pencil.png")
IOU_FLOOR = 0.98


def arguments(*extra):
    """The test's flags after Blender's `--`: the add-on's zip, the module folder, the output
    folder, and each of `extra` (also required)."""
    p = argparse.ArgumentParser()
    for flag in ("--addon-zip", "--module-folder", "--out") + extra:
        p.add_argument(flag, required=True)
    return p.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def check(ok, message):
    if not ok:
        raise AssertionError(message)


# ---- the scene

def look_at(obj, target, roll_deg=0.0):
    direction = Vector(target) - obj.location
    obj.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    obj.rotation_euler.rotate_axis("Z", math.radians(roll_deg))


def build_scene():
    sc = bpy.context.scene
    check({o.name for o in sc.objects} == {"Cube", "Camera", "Light"}, "expected Blender's factory scene")
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.8, location=(2.4, 0.7, 0.2))
    sphere = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    sphere.scale = (1.0, 1.25, 0.9)
    bpy.ops.mesh.primitive_monkey_add(size=1.6, location=(-2.3, 0.4, 0.6), rotation=(0.3, 0.0, 0.6))
    monkey = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    subsurf = monkey.modifiers.new("Subdivision", "SUBSURF")
    subsurf.levels = subsurf.render_levels = 1  # Cycles renders the render level; the add-on the viewport's
    monkey.scale = (-1.0, 1.0, 1.0)  # mirrored: its triangles must be turned
    sc.render.engine = "CYCLES"
    sc.cycles.device = "CPU"
    sc.cycles.samples = 1
    sc.cycles.use_adaptive_sampling = False
    sc.cycles.use_denoising = False
    sc.cycles.filter_width = 0.01
    sc.render.film_transparent = True
    sc.render.resolution_percentage = 100
    sc.render.image_settings.file_format = "PNG"
    sc.render.image_settings.color_mode = "RGBA"
    return sc


def camera_scenes(sc):
    """(name, set-up, style, preset, transparent) of each view."""
    default_camera = bpy.data.objects["Camera"]

    def perspective():
        sc.camera = default_camera
        default_camera.data.lens = 42
        default_camera.data.shift_x, default_camera.data.shift_y = 0.06, -0.04
        sc.render.resolution_x, sc.render.resolution_y = 160, 120

    def portrait():
        data = bpy.data.cameras.new("Portrait")
        data.sensor_fit, data.sensor_height, data.lens = "VERTICAL", 24.0, 38.0
        data.clip_start, data.clip_end = 8.2, 40.0  # cuts the front of Suzanne
        cam = bpy.data.objects.new("Portrait", data)
        sc.collection.objects.link(cam)
        cam.location = (-6.0, -7.5, 2.5)
        look_at(cam, (0.0, 0.0, 0.3), roll_deg=12.0)
        sc.camera = cam
        sc.render.resolution_x, sc.render.resolution_y = 120, 160

    def orthographic():
        data = bpy.data.cameras.new("Ortho")
        data.type, data.ortho_scale, data.sensor_fit = "ORTHO", 8.5, "HORIZONTAL"
        data.shift_x, data.shift_y = -0.05, 0.08
        cam = bpy.data.objects.new("Ortho", data)
        sc.collection.objects.link(cam)
        cam.location = (5.0, 6.0, 7.0)
        look_at(cam, (0.0, 0.0, 0.0))
        sc.camera = cam
        sc.render.resolution_x, sc.render.resolution_y = 160, 120

    return [("perspective", perspective, ATLAS, "default", True),
            ("portrait", portrait, DRAWING, "default", False),
            ("orthographic", orthographic, ATLAS, "paper", True)]


# ---- comparisons

def alpha_mask(path):
    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.array(img.pixels[:], dtype=np.float32).reshape(h, w, 4)[::-1]  # Blender's rows run bottom-up
    bpy.data.images.remove(img)
    return px[..., 3] > 0.5


def write_obj(path, geometry):
    """The scene's evaluated mesh, world space, every float32 written exactly."""
    with open(path, "w") as f:
        f.write("# the add-on's test scene, world space (Blender's z up)\n")
        f.writelines("v %r %r %r\n" % tuple(p) for p in geometry.points.astype(np.float64))
        f.writelines("f %d %d %d\n" % tuple(t) for t in geometry.triangles + 1)


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def check_geometry_against_blenders_exporter(ss, geometry, out):
    """Our world-space surface against Blender's own OBJ export of the evaluated scene (modifiers
    applied, no axis change): the same points (to its 6 decimals) and the same area."""
    path = os.path.join(out, "blender_export.obj")
    bpy.ops.wm.obj_export(filepath=path, export_selected_objects=False, apply_modifiers=True,
                          export_eval_mode="DAG_EVAL_VIEWPORT", forward_axis="Y", up_axis="Z", export_uv=False,
                          export_normals=False, export_materials=False, export_triangulated_mesh=True)
    theirs = ss.Mesh.load(path)
    mine = ss.Mesh.from_polygons(geometry.points, geometry.face_sizes(), geometry.triangles.reshape(-1))

    def area(m):
        p, t = m.positions.astype(np.float64), m.triangles
        return 0.5 * np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1).sum()

    a, b = mine.positions.astype(np.float64), theirs.positions.astype(np.float64)
    d = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2))
    worst = max(d.min(axis=1).max(), d.min(axis=0).max())
    check(worst < 2e-6, f"the add-on's points lie up to {worst:.2g} from Blender's OBJ export's")
    check(abs(area(mine) / area(theirs) - 1) < 1e-3, f"surface area {area(mine)} against the export's {area(theirs)}")
    return area(mine)


def run_analogy_render(app, args):
    done = subprocess.run([app] + args, capture_output=True, text=True)
    check(done.returncode == 0, f"analogy_render {' '.join(args)}: exit {done.returncode}: {done.stderr.strip()}")


def render_views(ss, sc, app, out):
    results = []
    for name, set_up, style, preset, transparent in camera_scenes(sc):
        set_up()
        t0 = time.perf_counter()
        cycles_png = os.path.join(out, f"cycles_{name}.png")
        sc.render.filepath = cycles_png
        bpy.ops.render.render(write_still=True)
        t1 = time.perf_counter()
        picture, dump = os.path.join(out, f"stylespheres_{name}.png"), os.path.join(out, f"dump_{name}")
        check(bpy.ops.stylespheres.render(style=style, filepath=picture, preset=preset, transparent=transparent,
                                          dump=dump) == {"FINISHED"}, f"{name}: the operator did not finish")
        t2 = time.perf_counter()
        run_info = dict(addon.operator.LAST_RUN)
        stages = [stage for stage, _ in run_info["progress"]]
        check(stages == ["style", "mesh", "G-buffer", "synthesis", "writing", "done"], f"{name}: progress {stages}")
        image = bpy.data.images[run_info["image"]]
        check(os.path.samefile(bpy.path.abspath(image.filepath), picture) and tuple(image.size) == sc_size(sc),
              f"{name}: the image datablock {image.name} is not the picture written")

        # The camera: our mask against Cycles' alpha.
        mine, cycles = ss.load_mask(os.path.join(dump, "mask.png")), alpha_mask(cycles_png)
        iou = (mine & cycles).sum() / max((mine | cycles).sum(), 1)
        print(f"addon_test: {name}: mask IoU {iou:.4f} ({mine.sum()} pixels against Cycles' {cycles.sum()})",
              flush=True)
        check(iou >= IOU_FLOOR, f"{name}: mask IoU {iou:.4f} against Cycles' alpha, below {IOU_FLOOR}")

        # The pixels: analogy_render on the same mesh as an OBJ, with the same camera as matrices.
        depsgraph = bpy.context.evaluated_depsgraph_get()
        geometry, camera = addon.scene.geometry(depsgraph), addon.scene.camera_view(sc, depsgraph)
        obj, camera_json = os.path.join(out, f"scene_{name}.obj"), os.path.join(out, f"camera_{name}.json")
        write_obj(obj, geometry)
        ss.CameraMatrices(camera.width, camera.height, camera.view, camera.projection).save(camera_json)
        app_picture, app_dump = os.path.join(out, f"analogy_render_{name}.png"), os.path.join(out, f"app_dump_{name}")
        run_analogy_render(app, ["--style", style, "--mesh", obj, "--camera-matrix", camera_json, "--out", app_picture,
                                 "--dump", app_dump] + (["--preset", "paper"] if preset == "paper" else []) +
                           (["--background", "transparent"] if transparent else []))
        t3 = time.perf_counter()
        check(same_bytes(picture, app_picture), f"{name}: the add-on's picture differs from analogy_render's")
        for f in addon.pipeline.DUMP_FILES:
            check(same_bytes(os.path.join(dump, f), os.path.join(app_dump, f)), f"{name}: dump {f} differs")
        results.append((name, iou, t1 - t0, t2 - t1, t3 - t2))
    return results


def sc_size(sc):
    return addon.scene.resolution(sc)


# ---- the panel's settings and the refusals

def check_settings(ss, sc):
    s = sc.stylespheres
    for info in ss.SynthOptions.field_info():
        want = addon.settings.ADDON_DEFAULTS.get(info["name"], info["default"])
        have = getattr(s.synth, info["name"])
        check(np.float32(have) == np.float32(want) if info["type"] == "real" else have == want,
              f"panel field {info['name']} = {have!r}, the registry's default {want!r}")
    groups = addon.settings.option_groups(ss)
    check([g for g, _ in groups] == ["style and search", "coherent-mode tuning", "sequences", "mesh"], f"option groups {groups}")
    for group, _ in groups:
        ident = "STYLESPHERES_PT_" + "".join(c if c.isalnum() else "_" for c in group)
        check(hasattr(bpy.types, ident), f"no sub-panel {ident}")
    check(hasattr(bpy.types, "STYLESPHERES_PT_render"), "no Stylespheres panel")
    # Untouched, the options are the preset's exactly (float32 fields are not read as changes).
    check(repr(addon.settings.synth_options(ss, s, "default")) == repr(ss.SynthOptions(threads=0)), "default options")
    paper = ss.SynthOptions.preset("paper")
    paper.threads = 0
    check(repr(addon.settings.synth_options(ss, s, "paper")) == repr(paper), "paper options")
    # A change in the panel overrides the preset, as a flag does --preset; choosing a preset loads it.
    s.synth.tone_weight = 0.7
    check(addon.settings.synth_options(ss, s, "default").tone_weight == 0.7, "a panel change is the shortest decimal")
    s.preset = "paper"
    check(s.synth.window == paper.window and s.synth.search == paper.search, "choosing the paper preset loads it")
    s.preset = "default"
    check(abs(s.synth.tone_weight - 0.3) < 1e-6 and s.synth.window == 3, "choosing the default preset loads it")
    s.mesh.crease_angle_deg = 30
    check(addon.settings.mesh_options(ss, s).crease_angle_deg == 30, "mesh options")
    s.mesh.crease_angle_deg = 180


def refused(words, **kw):
    try:
        bpy.ops.stylespheres.render(**kw)
    except RuntimeError as e:
        check(words in str(e), f"refusal {kw}: {e}")
        return
    raise AssertionError(f"stylespheres.render({kw}) was not refused")


def check_refusals(sc, out):
    pic = os.path.join(out, "refused.png")
    refused("no such file", style=os.path.join(out, "nope.json"), filepath=pic)
    refused("needs .png", style=ATLAS, filepath=os.path.join(out, "refused.jpg"), transparent=True)
    sc.render.pixel_aspect_x = 2.0
    refused("square pixels", style=ATLAS, filepath=pic)
    sc.render.pixel_aspect_x = 1.0
    sc.camera.data.type = "PANO"
    refused("expected perspective or orthographic", style=ATLAS, filepath=pic)
    sc.camera.data.type = "ORTHO"
    sc.camera.rotation_euler.rotate_axis("X", math.pi)  # looking away from everything
    refused("sees none of the scene's surfaces", style=ATLAS, filepath=pic)
    check(not os.path.exists(pic), "a refused render wrote its picture")


def install_addon(args):
    """As a user does: Install from the zip, enable, and set the module's folder in the preferences."""
    user_scripts = os.environ.get("BLENDER_USER_SCRIPTS", "")
    check(user_scripts.startswith(os.path.abspath(args.out)), "BLENDER_USER_SCRIPTS is not the test's own folder")
    check(bpy.ops.preferences.addon_install(filepath=os.path.abspath(args.addon_zip), overwrite=True) == {"FINISHED"},
          f"installing {args.addon_zip}")
    module = addon_utils.enable(ADDON, default_set=True, handle_error=None)
    check(module is not None and module.__file__.startswith(user_scripts), f"enabling the add-on gave {module}")
    check(set(module.bl_info) >= {"name", "blender", "category", "version", "location"}, "bl_info")
    prefs = bpy.context.preferences.addons[ADDON].preferences
    prefs.module_folder = os.path.abspath(args.module_folder)  # its update finds the module and makes the options
    check(hasattr(bpy.types.Scene, "stylespheres"), "setting the module folder did not make the scene's settings")
    return module


def main():
    args = arguments("--analogy-render")
    os.makedirs(args.out, exist_ok=True)
    check(os.access(args.analogy_render, os.X_OK), f"no analogy_render at {args.analogy_render}")
    start = time.perf_counter()
    global addon
    addon = install_addon(args)
    try:
        ss, folder = addon.locate.find()
        check(os.path.samefile(folder, args.module_folder), f"the module came from {folder}")
        sc = build_scene()
        check_settings(ss, sc)
        area = check_geometry_against_blenders_exporter(ss, addon.scene.geometry(bpy.context.evaluated_depsgraph_get()),
                                                        args.out)
        results = render_views(ss, sc, args.analogy_render, args.out)
        check_refusals(sc, args.out)
    finally:
        addon_utils.disable(ADDON, default_set=True, handle_error=None)
    check(not hasattr(bpy.types.Scene, "stylespheres"), "disabling the add-on left scene.stylespheres")
    for name, iou, cycles_s, addon_s, app_s in results:
        print(f"addon_test: {name}: IoU {iou:.4f}; Cycles {cycles_s:.2f} s, add-on {addon_s:.2f} s, "
              f"analogy_render {app_s:.2f} s", flush=True)
    print(f"addon_test: surface area {area:.3f}; all checks passed in {time.perf_counter() - start:.1f} s", flush=True)


if __name__ == "__main__":  # animation_test.py imports the helpers
    main()
