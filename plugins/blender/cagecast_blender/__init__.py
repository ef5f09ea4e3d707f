"""cagecast for Blender: build a character's deformation cage from its mesh and armature, and
retarget a collection of embedded objects (muscles) from a template character into a target.

The add-on carries the ``cagecast`` Python package and the cagecast shared library (built by
``plugins/blender/build_addon.py``); every call goes through the library's C ABI, the same
contract as the C++ Maya/Houdini plugins.
"""

bl_info = {
    "name": "cagecast",
    "author": "cagecast developers",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > cagecast",
    "description": "Skeleton-driven deformation cages and mean value coordinate retargeting",
    "category": "Rigging",
}

import bpy

from . import operators, panel

_classes = (
    panel.CagecastSettings,
    operators.CAGECAST_OT_build_cage,
    operators.CAGECAST_OT_retarget,
    panel.CAGECAST_PT_panel,
)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.cagecast = bpy.props.PointerProperty(type=panel.CagecastSettings)


def unregister():
    del bpy.types.Scene.cagecast
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
