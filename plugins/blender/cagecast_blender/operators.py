"""The add-on's operators. Each reads the scene on Blender's main thread, runs the library
(which releases the GIL) on a worker thread while a modal timer shows progress and Esc
cancels, then writes the result into the scene on the main thread. Run from a script
(``bpy.ops.cagecast.build_cage()``, or headless) the same work runs synchronously."""

import threading

import bpy
import numpy as np

from . import cagecast, scene_data


class _Job:
    """Work on a worker thread with progress a modal operator can read and a cancel flag."""

    def __init__(self, compute, inputs):
        self.fraction = 0.0
        self.cancelled = False
        self.result = None
        self.error = None
        self._thread = threading.Thread(target=self._run, args=(compute, inputs), daemon=True)

    def progress(self, _stage, fraction):
        self.fraction = fraction
        return not self.cancelled

    def _run(self, compute, inputs):
        try:
            self.result = compute(inputs, self.progress)
        except BaseException as error:  # reported on the main thread
            self.error = error

    def start(self):
        self._thread.start()

    def done(self):
        return not self._thread.is_alive()


class _LibraryOperator:
    """Shared execute/invoke/modal for operators split into gather / compute / apply."""

    _timer = None
    _job = None

    def execute(self, context):
        try:
            inputs = self.gather(context)
            result = self.compute(inputs, lambda _stage, _fraction: True)
        except (cagecast.CagecastError, ValueError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        return self.apply(context, result)

    def invoke(self, context, _event):
        try:
            inputs = self.gather(context)
        except (cagecast.CagecastError, ValueError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self._job = _Job(self.compute, inputs)
        self._job.start()
        manager = context.window_manager
        manager.progress_begin(0.0, 1.0)
        self._timer = manager.event_timer_add(0.1, window=context.window)
        manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC":
            job.cancelled = True
        if event.type != "TIMER":
            return {"RUNNING_MODAL"}
        context.window_manager.progress_update(job.fraction)
        if not job.done():
            return {"RUNNING_MODAL"}
        context.window_manager.event_timer_remove(self._timer)
        context.window_manager.progress_end()
        if isinstance(job.error, cagecast.CancelledError):
            self.report({"WARNING"}, "cagecast: cancelled; nothing was changed")
            return {"CANCELLED"}
        if job.error is not None:
            self.report({"ERROR"}, str(job.error))
            return {"CANCELLED"}
        return self.apply(context, job.result)


def _settings(context):
    return context.scene.cagecast


def _character(obj, evaluated, strict):
    """(skin Mesh, Skeleton) of a mesh object and its armature, in world space. The skin is
    prepared as the command line does (``strict`` refuses what would need a change)."""
    if obj is None or obj.type != "MESH":
        raise ValueError("cagecast: choose a mesh object")
    armature = scene_data.armature_of(obj)
    if armature is None:
        raise ValueError(f"cagecast: {obj.name} has no armature (an Armature modifier or an "
                         "armature parent)")
    positions, counts, indices = scene_data.mesh_arrays(obj, evaluated)
    joints, parents, names = scene_data.rest_skeleton(armature)
    try:
        skin = cagecast.Mesh.prepare(positions, counts, indices, inside_points=joints,
                                     strict=strict)
    except cagecast.CagecastError as error:
        raise ValueError(f"cagecast: mesh {obj.name}: {error}") from None
    try:
        rig = cagecast.Skeleton(joints, parents, names)
    except cagecast.CagecastError as error:
        raise ValueError(f"cagecast: armature {armature.name}: {error}") from None
    return skin, rig


def _end_joints(settings, rig):
    text = settings.end_joints.strip()
    if text in ("", "auto"):
        return rig.auto_end_joints()
    return [name.strip() for name in text.split(",") if name.strip()]


def _skin_fit_radius(settings):
    """The skin-fit radius, or None when the fit is off. Blender keeps float properties in
    single precision; six significant digits give back the number the user typed (0.02)."""
    return float(f"{settings.skin_fit:.6g}") if settings.use_skin_fit else None


def _options(settings):
    return cagecast.CageOptions.with_density(settings.cross_section, settings.bone_sections,
                                             settings.rings)


class CAGECAST_OT_build_cage(_LibraryOperator, bpy.types.Operator):
    """Build the deformation cage of the active mesh around its armature's rest skeleton"""

    bl_idname = "cagecast.build_cage"
    bl_label = "Build Cage"
    bl_options = {"REGISTER", "UNDO"}

    def gather(self, context):
        settings = _settings(context)
        obj = context.active_object
        skin, rig = _character(obj, settings.use_evaluated, settings.strict)
        return {"name": obj.name, "skin": skin, "rig": rig, "ends": _end_joints(settings, rig),
                "options": _options(settings), "repair": settings.repair}

    @staticmethod
    def compute(inputs, progress):
        cage = cagecast.Cage.build(inputs["skin"], inputs["rig"], inputs["ends"],
                                   inputs["options"], progress=progress)
        report = cage.repair(inputs["skin"], progress=progress) if inputs["repair"] else None
        return inputs["name"], cage.positions, cage.triangles, report

    def apply(self, context, result):
        name, positions, triangles, report = result
        obj = scene_data.new_mesh_object(f"{name}_cage", positions,
                                         np.full(len(triangles), 3), triangles.reshape(-1),
                                         context.scene.collection)
        message = f"cagecast: cage of {name}: {len(positions)} vertices, {len(triangles)} triangles"
        if report is not None:
            message += (f"; repair: {report.intersecting_pairs_before} -> "
                        f"{report.intersecting_pairs_after} intersecting face pairs, "
                        f"{report.sphere_folds_before} -> {report.sphere_folds_after} folds")
        self.report({"INFO"}, message)
        obj["cagecast_source"] = name
        return {"FINISHED"}


class CAGECAST_OT_retarget(_LibraryOperator, bpy.types.Operator):
    """Map the embedded collection's objects from the template character into the target"""

    bl_idname = "cagecast.retarget"
    bl_label = "Retarget"
    bl_options = {"REGISTER", "UNDO"}

    def gather(self, context):
        settings = _settings(context)
        if settings.embedded is None:
            raise ValueError("cagecast: choose the collection of embedded objects")
        template_skin, template_rig = _character(settings.template, settings.use_evaluated, settings.strict)
        target_skin, target_rig = _character(settings.target, settings.use_evaluated, settings.strict)
        objects = [o for o in settings.embedded.objects if o.type == "MESH"]
        if not objects:
            raise ValueError(f"cagecast: collection {settings.embedded.name} has no mesh objects")
        points = [scene_data.mesh_arrays(o, False)[0] for o in objects]
        return {"template": (template_skin, template_rig, _end_joints(settings, template_rig)),
                "target": (target_skin, target_rig, _end_joints(settings, target_rig)),
                "objects": [o.name for o in objects], "points": points,
                "options": _options(settings), "repair": settings.repair,
                "skin_fit": _skin_fit_radius(settings),
                "collection": settings.embedded.name}

    @staticmethod
    def compute(inputs, progress):
        (t_skin, t_rig, t_ends), (n_skin, n_rig, n_ends) = inputs["template"], inputs["target"]
        template_cage = cagecast.Cage.build(t_skin, t_rig, t_ends, inputs["options"], progress)
        target_cage = cagecast.Cage.build(n_skin, n_rig, n_ends, inputs["options"], progress)
        if inputs["repair"]:
            cagecast.Cage.repair_pair(template_cage, t_skin, target_cage, n_skin,
                                      progress=progress)
        skin_points = t_skin.positions
        mapped = cagecast.map_points(template_cage, target_cage,
                                     np.concatenate([skin_points] + inputs["points"]), progress)
        mapped_skin, mapped_embedded = mapped[:len(skin_points)], mapped[len(skin_points):]
        if inputs["skin_fit"] is not None:
            mapped_embedded, _ = cagecast.skin_fit(n_skin, mapped_skin, mapped_embedded,
                                                   inputs["skin_fit"])
        parts, offset = [], 0
        for points in inputs["points"]:
            parts.append(mapped_embedded[offset:offset + len(points)])
            offset += len(points)
        return inputs["collection"], inputs["objects"], parts

    def apply(self, context, result):
        collection_name, names, parts = result
        collection = bpy.data.collections.new(f"{collection_name} retargeted")
        context.scene.collection.children.link(collection)
        for name, positions in zip(names, parts):
            source = bpy.data.objects[name]
            copy = source.copy()
            copy.data = source.data.copy()
            local = scene_data.to_local(copy.matrix_world, positions)
            copy.data.vertices.foreach_set("co", local.astype(np.float32).reshape(-1))
            copy.data.update()
            copy["cagecast_source"] = name
            collection.objects.link(copy)
        self.report({"INFO"}, f"cagecast: {len(names)} objects retargeted into "
                              f"{collection.name}")
        return {"FINISHED"}
