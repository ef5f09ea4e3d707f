"""What the add-on reads from and writes to the scene: world-space mesh arrays, the rest
skeleton of an armature, and new mesh objects."""

import bpy
import numpy as np


def armature_of(obj):
    """The armature deforming ``obj``: its Armature modifier's object, else its parent."""
    for modifier in obj.modifiers:
        if modifier.type == "ARMATURE" and modifier.object is not None:
            return modifier.object
    if obj.parent is not None and obj.parent.type == "ARMATURE":
        return obj.parent
    return None


def mesh_arrays(obj, evaluated: bool, depsgraph=None):
    """(positions (n, 3) world space, face counts, face indices) of a mesh object, from the
    evaluated mesh (modifiers applied) or the base mesh."""
    if evaluated:
        depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
        source = obj.evaluated_get(depsgraph)
        mesh = source.to_mesh()
    else:
        source, mesh = obj, obj.data
    try:
        local = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
        mesh.vertices.foreach_get("co", local)
        counts = np.empty(len(mesh.polygons), dtype=np.int32)
        mesh.polygons.foreach_get("loop_total", counts)
        indices = np.empty(len(mesh.loops), dtype=np.int32)
        mesh.loops.foreach_get("vertex_index", indices)
    finally:
        if evaluated:
            source.to_mesh_clear()
    return to_world(obj.matrix_world, local.reshape(-1, 3)), counts, indices


def to_world(matrix, points):
    m = np.array(matrix, dtype=np.float64)
    return np.asarray(points, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]


def to_local(matrix, points):
    m = np.linalg.inv(np.array(matrix, dtype=np.float64))
    return np.asarray(points, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]


def rest_skeleton(armature):
    """(positions (n, 3) world space, parents, names) of the armature's bones in rest pose:
    each bone's head, parents listed before children."""
    bones = list(armature.data.bones)
    order, placed = [], set()
    while len(order) < len(bones):
        progressed = False
        for bone in bones:
            if bone.name not in placed and (bone.parent is None or bone.parent.name in placed):
                order.append(bone)
                placed.add(bone.name)
                progressed = True
        if not progressed:
            raise ValueError(f"armature {armature.name}: bone hierarchy has a cycle")
    index = {bone.name: i for i, bone in enumerate(order)}
    heads = np.array([bone.head_local for bone in order], dtype=np.float64).reshape(-1, 3)
    parents = [index[bone.parent.name] if bone.parent is not None else -1 for bone in order]
    return to_world(armature.matrix_world, heads), parents, [bone.name for bone in order]


def new_mesh_object(name, positions, face_counts, face_indices, collection):
    """A new mesh object at the origin with these world-space polygons."""
    mesh = bpy.data.meshes.new(name)
    set_polygons(mesh, positions, face_counts, face_indices)
    obj = bpy.data.objects.new(name, mesh)
    collection.objects.link(obj)
    return obj


def set_polygons(mesh, positions, face_counts, face_indices):
    counts = np.asarray(face_counts, dtype=np.int32)
    mesh.vertices.add(len(positions))
    mesh.vertices.foreach_set("co", np.asarray(positions, dtype=np.float32).reshape(-1))
    mesh.loops.add(int(counts.sum()))
    mesh.loops.foreach_set("vertex_index", np.asarray(face_indices, dtype=np.int32))
    mesh.polygons.add(len(counts))
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int32)
    mesh.polygons.foreach_set("loop_start", starts)
    mesh.polygons.foreach_set("loop_total", counts)
    mesh.update()
    mesh.validate()
