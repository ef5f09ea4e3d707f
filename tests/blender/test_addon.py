"""Headless Blender test of the cagecast add-on (run by tests/blender/run.sh):

    blender -b --factory-startup --python-exit-code 1 --python tests/blender/test_addon.py

Environment: CAGECAST_ADDON_ZIP (the add-on zip), CAGECAST_CLI (the cagecast command),
CAGECAST_DATA (data/makehuman), CAGECAST_WORK (a scratch folder).

The sample characters are loaded into a scene as Blender would hold them (float32 vertex and
bone coordinates). The CLI runs on exactly those coordinates, written back to OBJ and JSON,
and the add-on's results must equal the CLI's as stored in Blender's float32 meshes."""

import json
import os
import subprocess
import sys
import traceback
from pathlib import Path

import bpy
import numpy as np

ZIP = Path(os.environ["CAGECAST_ADDON_ZIP"])
CLI = os.environ["CAGECAST_CLI"]
DATA = Path(os.environ["CAGECAST_DATA"])
WORK = Path(os.environ["CAGECAST_WORK"])
END_JOINTS = "hand_l,hand_r,foot_l,foot_r,head"
results = []


def check(name, condition, detail=""):
    results.append((name, bool(condition)))
    print(f"{'ok  ' if condition else 'FAIL'} {name} {detail}", flush=True)


def files():
    import cagecast_blender.cagecast.files as module
    return module


def load_character(name):
    """Mesh + armature objects of a sample character; returns the mesh object."""
    polygons = files().read_obj(DATA / f"{name}.obj")
    rig = files().read_skeleton_json(DATA / f"{name}.skeleton.json")
    from cagecast_blender import scene_data
    mesh_obj = scene_data.new_mesh_object(name, polygons.positions, polygons.face_counts,
                                          polygons.face_indices, bpy.context.scene.collection)
    armature = bpy.data.armatures.new(f"{name}_rig")
    arm_obj = bpy.data.objects.new(f"{name}_rig", armature)
    bpy.context.scene.collection.objects.link(arm_obj)
    bpy.context.view_layer.objects.active = arm_obj
    bpy.ops.object.mode_set(mode="EDIT")
    bones = []
    for position, parent, joint in zip(rig.positions, rig.parents, rig.names):
        bone = armature.edit_bones.new(joint)
        bone.head = position
        bone.tail = position + np.array([0.0, 0.0, 0.05])
        if parent >= 0:
            bone.parent = bones[parent]
        bones.append(bone)
    bpy.ops.object.mode_set(mode="OBJECT")
    mesh_obj.parent = arm_obj
    modifier = mesh_obj.modifiers.new("Armature", "ARMATURE")
    modifier.object = arm_obj
    return mesh_obj


def write_scene_inputs(mesh_obj, folder):
    """The skin and rest skeleton exactly as the scene holds them, as OBJ + skeleton JSON."""
    from cagecast_blender import scene_data
    folder.mkdir(parents=True, exist_ok=True)
    positions, counts, indices = scene_data.mesh_arrays(mesh_obj, False)
    (folder / "skin.obj").write_text(files().format_obj(positions, counts, indices))
    joints, parents, names = scene_data.rest_skeleton(scene_data.armature_of(mesh_obj))
    document = {"format": "skeleton/v1", "joints": [
        {"name": n, "parent": p, "position": [float(c) for c in x]}
        for n, p, x in zip(names, parents, joints)]}
    (folder / "skin.skeleton.json").write_text(json.dumps(document))
    return folder / "skin.obj", folder / "skin.skeleton.json"


def object_positions(obj):
    values = np.empty(len(obj.data.vertices) * 3, dtype=np.float32)
    obj.data.vertices.foreach_get("co", values)
    local = values.reshape(-1, 3).astype(np.float64)
    m = np.array(obj.matrix_world, dtype=np.float64)
    return local @ m[:3, :3].T + m[:3, 3]


def as_stored(points):
    """What a Blender mesh stores of these points (float32)."""
    return np.asarray(points, dtype=np.float32).astype(np.float64)


def run_cli(*args):
    subprocess.run([CLI, *map(str, args)], check=True, stdout=subprocess.DEVNULL)


def test_registers():
    bpy.ops.preferences.addon_install(filepath=str(ZIP), overwrite=True)
    bpy.ops.preferences.addon_enable(module="cagecast_blender")
    check("add-on registers", hasattr(bpy.ops.cagecast, "build_cage")
          and hasattr(bpy.types.Scene, "cagecast"))


def test_build_cage(template):
    skin, skeleton = write_scene_inputs(template, WORK / "template_scene")
    run_cli("cage", "--skin", skin, "--skeleton", skeleton, "--end-joints", END_JOINTS,
            "--density", "8,8,4", "--repair", "-o", WORK / "cli_cage.obj")
    settings = bpy.context.scene.cagecast
    settings.end_joints = "auto"  # the default: the library finds wrists, ankles and head
    settings.repair = True
    bpy.context.view_layer.objects.active = template
    bpy.ops.cagecast.build_cage()
    cage = bpy.data.objects[f"{template.name}_cage"]
    expected = files().read_obj(WORK / "cli_cage.obj")
    got = object_positions(cage)
    same_faces = [list(p.vertices) for p in cage.data.polygons] == \
        expected.face_indices.reshape(-1, 3).tolist()
    difference = np.abs(got - as_stored(expected.positions)).max()
    check("Build Cage equals the CLI's cage", same_faces and difference <= 1e-9,
          f"(faces equal: {same_faces}, largest difference {difference:.3g})")


def test_retarget(template, target):
    skin, skeleton = write_scene_inputs(template, WORK / "template_scene")
    target_skin, target_skeleton = write_scene_inputs(target, WORK / "target_scene")
    muscles = files().read_obj(DATA / "template_muscles.obj")
    collection = bpy.data.collections.new("muscles")
    bpy.context.scene.collection.children.link(collection)
    from cagecast_blender import scene_data
    offsets = np.concatenate([[0], np.cumsum(muscles.face_counts, dtype=np.int64)])
    scene_objects = []
    for part in muscles.objects:
        corners = muscles.face_indices[offsets[part.first_face]:offsets[part.first_face + part.face_count]]
        used, local = np.unique(corners, return_inverse=True)
        scene_objects.append((part.name, used, scene_data.new_mesh_object(
            part.name, muscles.positions[used], muscles.face_counts[part.first_face:part.first_face + part.face_count],
            local, collection)))
    # The embed file for the CLI: the muscles as the scene holds them, one object each.
    embed_positions, embed_counts, embed_indices, embed_objects = [], [], [], []
    vertex_start = face_start = 0
    for name, _, obj in scene_objects:
        positions, counts, indices = scene_data.mesh_arrays(obj, False)
        embed_objects.append(files().ObjObject(name, face_start, len(counts)))
        embed_positions.append(positions)
        embed_counts.append(counts)
        embed_indices.append(indices + vertex_start)
        vertex_start += len(positions)
        face_start += len(counts)
    (WORK / "embed").mkdir(exist_ok=True)
    (WORK / "embed" / "muscles.obj").write_text(files().format_obj(
        np.concatenate(embed_positions), np.concatenate(embed_counts),
        np.concatenate(embed_indices), embed_objects))
    run_cli("retarget", "--template-skin", skin, "--template-skeleton", skeleton,
            "--target-skin", target_skin, "--target-skeleton", target_skeleton,
            "--end-joints", END_JOINTS, "--density", "8,8,4", "--repair",
            "--embed", WORK / "embed" / "muscles.obj", "-o", WORK / "cli_retarget")
    settings = bpy.context.scene.cagecast
    settings.template, settings.target, settings.embedded = template, target, collection
    bpy.ops.cagecast.retarget()
    result = bpy.data.collections["muscles retargeted"]
    expected = files().read_obj(WORK / "cli_retarget" / "muscles.obj")
    got = np.concatenate([object_positions(o) for o in result.objects])
    difference = np.abs(got - as_stored(expected.positions)).max()
    check("Retarget makes 32 objects", len(result.objects) == 32, f"({len(result.objects)})")
    check("Retarget equals the CLI's positions", difference <= 1e-9,
          f"(largest difference {difference:.3g})")
    sources = [o.get("cagecast_source") for o in result.objects]
    check("retargeted objects keep their names", sources == [n for n, _, _ in scene_objects])


def test_world_transform_honoured(template):
    """Moving, turning and scaling the armature (the mesh is its child) moves the cage with it:
    the built cage equals the CLI's cage of the unmoved character under the same transform.
    (Unrepaired: the greedy repair may take another path for inputs that differ by rounding.)"""
    from mathutils import Matrix
    skin, skeleton = write_scene_inputs(template, WORK / "template_scene")
    run_cli("cage", "--skin", skin, "--skeleton", skeleton, "--end-joints", END_JOINTS,
            "--density", "8,8,4", "-o", WORK / "cli_cage_unrepaired.obj")
    bpy.context.scene.cagecast.repair = False
    armature = template.parent
    transform = Matrix.Translation((3.0, -1.0, 2.0)) @ Matrix.Rotation(0.6, 4, "Y") \
        @ Matrix.Scale(1.5, 4)
    armature.matrix_world = transform
    bpy.context.view_layer.update()
    bpy.context.view_layer.objects.active = template
    bpy.ops.cagecast.build_cage()
    armature.matrix_world = Matrix.Identity(4)
    bpy.context.view_layer.update()
    bpy.context.scene.cagecast.repair = True
    cage = bpy.data.objects[f"{template.name}_cage.001"]
    expected = files().read_obj(WORK / "cli_cage_unrepaired.obj")
    m = np.array(transform, dtype=np.float64)
    moved = expected.positions @ m[:3, :3].T + m[:3, 3]
    diagonal = np.linalg.norm(moved.max(axis=0) - moved.min(axis=0))
    same_faces = [list(p.vertices) for p in cage.data.polygons] == \
        expected.face_indices.reshape(-1, 3).tolist()
    difference = np.abs(object_positions(cage) - moved).max() / diagonal
    check("world transform honoured", same_faces and difference <= 1e-6,
          f"(faces equal: {same_faces}, largest difference {difference:.3g} of the diagonal)")


def test_missing_end_joint(template):
    settings = bpy.context.scene.cagecast
    settings.end_joints = "hand_l,hand_r,foot_l,foot_r,no_such_joint"
    bpy.context.view_layer.objects.active = template
    try:
        bpy.ops.cagecast.build_cage()
        check("missing end joint gives an error report", False, "(no error)")
    except RuntimeError as error:
        check("missing end joint gives an error report", "no_such_joint" in str(error),
              f"({str(error).strip()})")
    settings.end_joints = END_JOINTS


def test_hole_in_strict_mode(template):
    """A skin with a hole: prepared (capped) by default, an error report in strict mode."""
    polygons = files().read_obj(DATA.parent / "production" / "template_holes.obj")
    from cagecast_blender import scene_data
    holes = scene_data.new_mesh_object("holes", polygons.positions, polygons.face_counts,
                                       polygons.face_indices, bpy.context.scene.collection)
    holes.parent = template.parent
    holes.modifiers.new("Armature", "ARMATURE").object = template.parent
    settings = bpy.context.scene.cagecast
    settings.repair = False
    bpy.context.view_layer.objects.active = holes
    bpy.ops.cagecast.build_cage()
    check("a skin with holes is prepared by default", "holes_cage" in bpy.data.objects)
    settings.strict = True
    try:
        bpy.ops.cagecast.build_cage()
        check("a hole in strict mode gives an error report", False, "(no error)")
    except RuntimeError as error:
        check("a hole in strict mode gives an error report", "OPEN_SURFACE" in str(error),
              f"({str(error).strip()})")
    settings.strict, settings.repair = False, True


def test_unregisters():
    bpy.ops.preferences.addon_disable(module="cagecast_blender")
    check("add-on unregisters", not hasattr(bpy.types.Scene, "cagecast")
          and not hasattr(bpy.types, "CAGECAST_PT_panel"))


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    try:
        test_registers()
        template = load_character("template")
        target = load_character("fat")
        test_build_cage(template)
        test_world_transform_honoured(template)
        test_missing_end_joint(template)
        test_retarget(template, target)
        test_hole_in_strict_mode(template)
        test_unregisters()
    except Exception:
        traceback.print_exc()
        results.append(("test script ran to the end", False))
    failed = [name for name, ok in results if not ok]
    print(f"{len(results) - len(failed)} passed, {len(failed)} failed", flush=True)
    sys.exit(1 if failed else 0)


main()
