"""Stylespheres for Blender: render the scene's camera in the style of a drawing of a sphere.

The add-on reads the evaluated scene (scene.py), renders it through the stylespheres module
(pipeline.py, found as locate.py says) and loads the picture into an image datablock
(operator.py: bpy.ops.stylespheres.render); the render properties hold its panel (panel.py) and
the scene its settings (settings.py). See python/blender/README.md.
"""
import bpy

from . import locate, operator, panel, settings

bl_info = {
    "name": "Stylespheres",
    "author": "the stylespheres authors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Render > Stylespheres",
    "description": "Render the active camera in the style of a drawn sphere (Style Spheres, Roy & Humphreys)",
    "category": "Render",
}


def _on_module_folder(preferences, context):
    """Setting the folder finds the module there and makes the options at once."""
    try:
        ss, _ = locate.find(preferences.module_folder)
    except ImportError:
        return  # the preferences and the panel say what is missing
    panel.register_option_panels(ss)


class StylespheresPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    module_folder: bpy.props.StringProperty(
        name="Stylespheres module folder", subtype="DIR_PATH", update=_on_module_folder,
        description="The folder holding stylespheres.cpython-*.so: <build>/python after a build; empty when it "
                    "is installed (cmake --install, the Debian package)")

    def draw(self, context):
        self.layout.prop(self, "module_folder")
        try:
            _, folder = locate.find(self.module_folder)
            self.layout.label(text=f"Found in {folder}", icon="CHECKMARK")
        except ImportError as e:
            self.layout.label(text=str(e)[:160], icon="ERROR")
        self.layout.operator("stylespheres.find_module", icon="FILE_REFRESH")


def register():
    bpy.utils.register_class(StylespheresPreferences)
    bpy.utils.register_class(operator.STYLESPHERES_OT_render)
    panel.register()
    try:  # without the module the panel says where to point the add-on; the options come once it is found
        ss, _ = locate.find(operator.preference_folder(bpy.context))
    except ImportError:
        return
    panel.register_option_panels(ss)


def unregister():
    panel.unregister()
    settings.unregister()
    bpy.utils.unregister_class(operator.STYLESPHERES_OT_render)
    bpy.utils.unregister_class(StylespheresPreferences)
