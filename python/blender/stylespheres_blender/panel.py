"""The Stylespheres panel in the render properties: style, preset, output, the options of the
registries in collapsed sub-panels (one per registry group), the Render button, and the animation's
pattern, video and Render Animation button."""
import bpy

from . import locate, operator, settings

GROUP_TITLES = {"style and search": "Style and Search", "coherent-mode tuning": "Coherent Mode", "mesh": "Mesh"}


def _module(context):
    try:
        return locate.find(operator.preference_folder(context))[0], None
    except ImportError as e:
        return None, str(e)


class STYLESPHERES_PT_render(bpy.types.Panel):
    bl_label = "Stylespheres"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"

    def draw(self, context):
        layout = self.layout
        ss, problem = _module(context)
        if ss is None or not settings.registered():
            col = layout.column()
            col.label(text="The stylespheres module was not found.", icon="ERROR")
            col.label(text="Set its folder (build/python) in the add-on's preferences.")
            if problem:
                col.label(text=problem[:120])
            col.operator("stylespheres.find_module", icon="FILE_REFRESH")
            return
        s = context.scene.stylespheres
        layout.use_property_split = True
        layout.prop(s, "style")
        layout.prop(s, "preset")
        layout.prop(s, "filepath")
        layout.prop(s, "transparent")
        layout.prop(s, "dump")
        layout.operator("stylespheres.render", icon="RENDER_STILL", text="Render")
        layout.prop(s, "frames_filepath")
        layout.prop(s, "video")
        layout.operator("stylespheres.render", icon="RENDER_ANIMATION", text="Render Animation").animation = True
        if operator.LAST_RUN:
            run = operator.LAST_RUN
            layout.label(text=f"Last: {run['image']}, " +
                         ", ".join(f"{stage} {seconds:.1f} s" for stage, seconds in run["stages"]))


def _options_panel(title, group, names):
    """A collapsed sub-panel of one registry group's fields."""
    def draw(self, context):
        if not settings.registered():
            return
        s = context.scene.stylespheres
        holder = s.mesh if group == "mesh" else s.synth
        self.layout.use_property_split = True
        for name in names:
            self.layout.prop(holder, name)
    ident = "STYLESPHERES_PT_" + "".join(c if c.isalnum() else "_" for c in group)
    return type(ident, (bpy.types.Panel,), {
        "bl_label": title, "bl_space_type": "PROPERTIES", "bl_region_type": "WINDOW", "bl_context": "render",
        "bl_parent_id": "STYLESPHERES_PT_render", "bl_options": {"DEFAULT_CLOSED"}, "draw": draw})


class STYLESPHERES_OT_find_module(bpy.types.Operator):
    """Look for the stylespheres module again (after setting its folder in the preferences)"""

    bl_idname = "stylespheres.find_module"
    bl_label = "Find the Stylespheres Module"

    def execute(self, context):
        try:
            ss, folder = locate.find(operator.preference_folder(context))
        except ImportError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        register_option_panels(ss)
        self.report({"INFO"}, f"stylespheres found in {folder}")
        return {"FINISHED"}


_option_panels = []


def register_option_panels(ss):
    """The settings and their sub-panels, once the module is found."""
    settings.register(ss)
    if _option_panels:
        return
    for group, names in settings.option_groups(ss):
        panel = _options_panel(GROUP_TITLES.get(group, group.capitalize()), group, names)
        bpy.utils.register_class(panel)
        _option_panels.append(panel)


def register():
    bpy.utils.register_class(STYLESPHERES_OT_find_module)
    bpy.utils.register_class(STYLESPHERES_PT_render)


def unregister():
    while _option_panels:
        bpy.utils.unregister_class(_option_panels.pop())
    bpy.utils.unregister_class(STYLESPHERES_PT_render)
    bpy.utils.unregister_class(STYLESPHERES_OT_find_module)
