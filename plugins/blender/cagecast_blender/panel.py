"""The sidebar panel and the settings it edits (stored on the scene)."""

import bpy


def _is_mesh(_self, obj):
    return obj.type == "MESH"


class CagecastSettings(bpy.types.PropertyGroup):
    cross_section: bpy.props.IntProperty(name="Cross-section (d_c)", default=8, min=4, max=64,
                                         step=2, description="Vertices of each cross-section")
    bone_sections: bpy.props.IntProperty(name="Bone sections (d_b)", default=8, min=1, max=64,
                                         description="Intervals each bone is cut into")
    rings: bpy.props.IntProperty(name="Junction rings (d_r)", default=4, min=1, max=32,
                                 description="Rings around each junction's centres")
    end_joints: bpy.props.StringProperty(
        name="End joints", default="auto",
        description="Comma-separated joints where the cage is capped, or auto (wrists, ankles "
                    "and head found from the skeleton)")
    repair: bpy.props.BoolProperty(name="Repair", default=True,
                                   description="Repair the cage's folds and self-intersections")
    strict: bpy.props.BoolProperty(
        name="Strict", default=False,
        description="Refuse a skin that is not closed, welded and one piece instead of "
                    "preparing it (welding seams, setting extra parts aside, capping holes)")
    use_evaluated: bpy.props.BoolProperty(
        name="Evaluated mesh", default=False,
        description="Read skins with their modifiers applied (else the base mesh)")
    use_skin_fit: bpy.props.BoolProperty(name="Skin fit", default=True,
                                         description="Fit embedded geometry to the target skin")
    skin_fit: bpy.props.FloatProperty(name="Skin fit radius", default=0.02, min=1e-6, max=1.0,
                                      description="Fraction of the target's diagonal")
    template: bpy.props.PointerProperty(name="Template", type=bpy.types.Object, poll=_is_mesh)
    target: bpy.props.PointerProperty(name="Target", type=bpy.types.Object, poll=_is_mesh)
    embedded: bpy.props.PointerProperty(name="Embedded", type=bpy.types.Collection)


class CAGECAST_PT_panel(bpy.types.Panel):
    bl_label = "cagecast"
    bl_idname = "CAGECAST_PT_panel"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "cagecast"

    def draw(self, context):
        settings = context.scene.cagecast
        layout = self.layout
        column = layout.column(align=True)
        column.prop(settings, "cross_section")
        column.prop(settings, "bone_sections")
        column.prop(settings, "rings")
        layout.prop(settings, "end_joints")
        layout.prop(settings, "repair")
        layout.prop(settings, "use_evaluated")
        layout.prop(settings, "strict")
        layout.operator("cagecast.build_cage")
        box = layout.box()
        box.prop(settings, "template")
        box.prop(settings, "target")
        box.prop(settings, "embedded")
        row = box.row()
        row.prop(settings, "use_skin_fit")
        row.prop(settings, "skin_fit")
        box.operator("cagecast.retarget")
