"""The scene's settings (scene.stylespheres): style, preset, output, and one Blender property per
field of the options registries (ss.SynthOptions.field_info(), ss.MeshLoadOptions.field_info()),
made when the stylespheres module is found, with the registry's name, type, default, range, help
and choices.

The synthesis options a render uses are analogy_render's: the preset's values, with every field
the panel holds at another value than the scene's preset has on top (so `--preset paper` and
explicit flags, in panel form). Choosing a preset in the panel loads its values. Blender keeps
float properties in single precision: a field counts as changed only when its float differs from
the preset value's, and a changed value is read as the shortest decimal of that float (0.3, not
0.30000001). The one default the add-on changes is `threads`, 0 (every core): the output is the
same at any thread count.
"""
import bpy
import numpy as np

from . import pipeline

# Mesh fields the add-on leaves out: the camera's matrices are in Blender's own world, so the mesh
# is never turned up.
MESH_FIELDS_LEFT_OUT = {"up_axis"}
ADDON_DEFAULTS = {"threads": 0}
INT_LIMIT = 2**31 - 1  # Blender's IntProperty is 32-bit

_registered = []  # the property-group classes made from the registries


def _label(name):
    return name.replace("_", " ").capitalize()


def _prop(info, default):
    kind, description = info["type"], info["help"] + (f" ({info['expected']})" if info.get("expected") else "")
    lo = info["min"] if info["min"] is not None else None
    hi = info["max"] if info["max"] is not None else None
    if kind == "bool":
        return bpy.props.BoolProperty(name=_label(info["name"]), description=description, default=bool(default))
    if kind in ("int", "count"):
        lo = int(lo) if lo is not None else (0 if kind == "count" else -INT_LIMIT)
        hi = int(min(hi, INT_LIMIT)) if hi is not None else INT_LIMIT
        return bpy.props.IntProperty(name=_label(info["name"]), description=description, default=int(default),
                                     min=lo, max=hi)
    if kind == "real":
        kw = {}
        if lo is not None:
            kw["min"] = lo
        if hi is not None:
            kw["max"] = hi
        return bpy.props.FloatProperty(name=_label(info["name"]), description=description, default=float(default),
                                       precision=4, **kw)
    if kind == "choice":
        return bpy.props.EnumProperty(name=_label(info["name"]), description=description,
                                      items=[(c, c, "") for c in info["choices"]], default=default)
    raise TypeError(f"field {info['name']}: no Blender property for type {kind}")


def _group(name, infos, defaults):
    annotations = {i["name"]: _prop(i, defaults.get(i["name"], i["default"])) for i in infos}
    return type(name, (bpy.types.PropertyGroup,), {"__annotations__": annotations})


def _as_option(value):
    """A Blender property's value as the option it stands for (a float32's shortest decimal)."""
    if isinstance(value, float):
        return float(repr(np.float32(value)))
    return value


def _same(a, b):
    if isinstance(a, float) or isinstance(b, float):
        return np.float32(a) == np.float32(b)
    return a == b


def load_preset(settings, ss):
    preset = ss.SynthOptions.preset(pipeline.PRESETS[settings.preset])
    for info in ss.SynthOptions.field_info():
        value = ADDON_DEFAULTS.get(info["name"], getattr(preset, info["name"]))
        setattr(settings.synth, info["name"], value)


def synth_options(ss, settings, preset):
    """`preset`'s options with the panel's changes from the scene's preset on top."""
    scene_preset = ss.SynthOptions.preset(pipeline.PRESETS[settings.preset])
    options = ss.SynthOptions.preset(pipeline.PRESETS[preset])
    for info in ss.SynthOptions.field_info():
        name = info["name"]
        value = getattr(settings.synth, name)
        if not _same(value, getattr(scene_preset, name)):
            setattr(options, name, _as_option(value))
    options.check()
    return options


def mesh_options(ss, settings):
    options = ss.MeshLoadOptions()
    for info in ss.MeshLoadOptions.field_info():
        if info["name"] in MESH_FIELDS_LEFT_OUT:
            continue
        value = getattr(settings.mesh, info["name"])
        if not _same(value, getattr(options, info["name"])):
            setattr(options, info["name"], _as_option(value))
    options.check()
    return options


def option_groups(ss):
    """(title, [field names]) of the synthesis options by registry group, then the mesh's."""
    groups = {}
    for info in ss.SynthOptions.field_info():
        groups.setdefault(info["group"], []).append(info["name"])
    out = [(g, names) for g, names in groups.items()]
    out.append(("mesh", [i["name"] for i in ss.MeshLoadOptions.field_info() if i["name"] not in MESH_FIELDS_LEFT_OUT]))
    return out


def _on_preset(self, context):
    from . import locate
    try:
        ss, _ = locate.find()
    except ImportError:
        return
    load_preset(self, ss)


def register(ss):
    """Makes scene.stylespheres from the registries of `ss`; again after the module is found late."""
    if _registered:
        return
    synth = _group("StylespheresSynthOptions", ss.SynthOptions.field_info(), ADDON_DEFAULTS)
    mesh = _group("StylespheresMeshOptions",
                  [i for i in ss.MeshLoadOptions.field_info() if i["name"] not in MESH_FIELDS_LEFT_OUT], {})
    settings = type("StylespheresSettings", (bpy.types.PropertyGroup,), {"__annotations__": {
        "style": bpy.props.StringProperty(name="Style", subtype="FILE_PATH",
                                          description="An atlas JSON (sphere_calibrate, make_style) or a drawing "
                                                      "of a sphere (calibrated when rendering)"),
        "preset": bpy.props.EnumProperty(name="Preset", default="default", update=_on_preset, items=[
            ("default", "Default", "the coherent mode: runs of the drawing's own strokes (analogy_render's default)"),
            ("paper", "Paper", "the paper's targeted search, window 5 (analogy_render --preset paper)")]),
        "filepath": bpy.props.StringProperty(name="Output", subtype="FILE_PATH", default="//stylespheres.png",
                                             description="The picture written (.png, .jpg, .bmp, .exr); // is the "
                                                         ".blend file's folder, or Blender's temporary folder "
                                                         "while the file is unsaved"),
        "frames_filepath": bpy.props.StringProperty(
            name="Frames", subtype="FILE_PATH", default="//stylespheres_%04d.png",
            description="The animation's pictures: a printf pattern numbered by the frame (%04d: 0001)"),
        "video": bpy.props.StringProperty(name="Video", subtype="FILE_PATH", default="",
                                          description="An H.264 MP4 of the animation at the scene's fps "
                                                      "(empty: none)"),
        "transparent": bpy.props.BoolProperty(name="Transparent", default=False,
                                              description="RGBA with the drawn coverage as alpha, instead of the "
                                                          "atlas's paper (PNG)"),
        "dump": bpy.props.StringProperty(name="Dump", subtype="DIR_PATH", default="",
                                         description="A folder for what analogy_render --dump writes: normals.png, "
                                                     "mask.png, envmap.png, source.png (empty: none)"),
        "synth": bpy.props.PointerProperty(type=synth),
        "mesh": bpy.props.PointerProperty(type=mesh),
    }})
    for cls in (synth, mesh, settings):
        bpy.utils.register_class(cls)
        _registered.append(cls)
    bpy.types.Scene.stylespheres = bpy.props.PointerProperty(type=settings)


def registered():
    return bool(_registered)


def unregister():
    if hasattr(bpy.types.Scene, "stylespheres"):
        del bpy.types.Scene.stylespheres
    while _registered:
        bpy.utils.unregister_class(_registered.pop())
