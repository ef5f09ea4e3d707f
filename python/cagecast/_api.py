"""The Python objects over the C handles. See the package docstring."""

from __future__ import annotations

import threading
from typing import Callable, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from ._native import ffi, lib, macros

ProgressCallback = Callable[[str, float], Optional[bool]]
"""Called with a stage name ("cage", "bind", "repair", ...) and a fraction in [0, 1], possibly
from the library's worker threads (one at a time: the GIL serialises them). Return False, or
raise, to cancel the call; the call then raises :class:`CancelledError` (or re-raises the
callback's exception) and returns nothing."""


# ----------------------------------------------------------------------------- errors

class CagecastError(Exception):
    """A cagecast call failed. ``status`` is the numeric status, ``status_name`` its name
    (``"CAGECAST_OPEN_SURFACE"``) and ``message`` the library's message naming the element."""

    def __init__(self, status: int, status_name: str, message: str):
        super().__init__(f"{status_name}: {message}")
        self.status = status
        self.status_name = status_name
        self.message = message


class CancelledError(CagecastError):
    """A progress callback cancelled the call (``CAGECAST_CANCELLED``)."""


def _text(pointer) -> str:
    return ffi.string(pointer).decode("utf-8", "replace") if pointer != ffi.NULL else ""


def _raise_for(status: int) -> None:
    if status == 0:
        return
    message = _text(lib.cagecast_last_error())
    name = _text(lib.cagecast_status_name(status))
    cls = CancelledError if name == "CAGECAST_CANCELLED" else CagecastError
    raise cls(int(status), name, message)


class _Progress:
    """Bridges a Python callable to the C progress callback for one call."""

    def __init__(self, callback: Optional[ProgressCallback]):
        self.callback = callback
        self.error: Optional[BaseException] = None
        self._lock = threading.Lock()
        self.c_callback = ffi.NULL if callback is None else ffi.callback(
            "cagecast_progress_fn", self._call)

    def _call(self, stage, fraction, _user):
        with self._lock:
            if self.error is not None:
                return False
            try:
                keep_going = self.callback(_text(stage), float(fraction))
            except BaseException as error:  # any exception cancels; re-raised after the call
                self.error = error
                return False
            return keep_going is not False

    def check(self, status: int) -> None:
        if self.error is not None:
            raise self.error
        _raise_for(status)


def _call(function: str, *args, progress: Optional[_Progress] = None) -> None:
    status = getattr(lib, function)(*args)
    if progress is not None:
        progress.check(status)
    else:
        _raise_for(status)


# ----------------------------------------------------------------------------- arrays

def _points(values, name: str) -> np.ndarray:
    array = np.ascontiguousarray(values, dtype=np.float64)
    if array.ndim == 1 and array.size % 3 == 0:
        array = array.reshape(-1, 3)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must be an (n, 3) array of xyz positions, got shape {array.shape}")
    return array


def _indices(values, name: str, dtype=np.uint32) -> np.ndarray:
    array = np.asarray(values)
    if array.size and (array.min() < 0 or array.max() > np.iinfo(dtype).max):
        raise ValueError(f"{name} has values outside 0..{np.iinfo(dtype).max}")
    return np.ascontiguousarray(array, dtype=dtype).reshape(-1)


def _buffer(array: np.ndarray, ctype: str):
    return ffi.from_buffer(ctype + "[]", array) if array.size else ffi.NULL


# ----------------------------------------------------------------------------- structs

class Record:
    """A read-only record of a C struct's fields (``report.moved_vertices``)."""

    def __init__(self, fields: Mapping[str, Union[int, float, bool]]):
        self._fields = dict(fields)

    def __getattr__(self, name: str):
        try:
            return self.__dict__["_fields"][name]
        except KeyError:
            raise AttributeError(name) from None

    def as_dict(self) -> dict:
        return dict(self._fields)

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self._fields.items())
        return f"{type(self).__name__}({inner})"


class RepairReport(Record):
    """What a repair found and did (fields of ``cagecast_repair_report``)."""


class DistanceStats(Record):
    """Distances of points to a surface (fields of ``cagecast_distance_stats``)."""


class SkinFitReport(Record):
    """What the skin fit did (fields of ``cagecast_skin_fit_report``)."""


class CageStats(Record):
    """Counts from the cage construction (fields of ``cagecast_cage_stats``)."""


def _fields_of(struct_name: str) -> list[str]:
    return [name for name, _ in ffi.typeof(f"struct {struct_name}").fields if name != "struct_size"]


def _new_struct(struct_name: str):
    """A struct set up by the library (``cagecast_<struct>_init``: its defaults and size)."""
    pointer = ffi.new(f"struct {struct_name} *")
    _raise_for(getattr(lib, f"{struct_name}_init")(pointer))
    return pointer


def _record(cls, pointer, struct_name: str):
    return cls({name: getattr(pointer, name) for name in _fields_of(struct_name)})


class _Options:
    """Options backed by a C struct: the library's defaults, overridden by keyword."""

    _struct = ""

    def __init__(self, **overrides):
        self._pointer = _new_struct(self._struct)
        known = _fields_of(self._struct)
        for name, value in overrides.items():
            if name not in known:
                raise TypeError(f"{type(self).__name__} has no option {name!r}; options: {', '.join(known)}")
            setattr(self._pointer, name, value)

    def __getattr__(self, name: str):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self.__dict__["_pointer"], name)

    def as_dict(self) -> dict:
        return {name: getattr(self._pointer, name) for name in _fields_of(self._struct)}

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self.as_dict().items())
        return f"{type(self).__name__}({inner})"


class CageOptions(_Options):
    """Cage densities and tuning (``cagecast_cage_options``); e.g.
    ``CageOptions(cross_section=8, bone_sections=8, rings=4)``."""

    _struct = "cagecast_cage_options"

    @classmethod
    def with_density(cls, d_c: int, d_b: int, d_r: int) -> "CageOptions":
        return cls(cross_section=d_c, bone_sections=d_b, rings=d_r)


class RepairOptions(_Options):
    """Repair tuning (``cagecast_repair_options``), the library's defaults unless overridden."""

    _struct = "cagecast_repair_options"


# ----------------------------------------------------------------------------- version

def version() -> str:
    """The library's version string ("MAJOR.MINOR.PATCH")."""
    return _text(lib.cagecast_version())


def version_info() -> tuple[int, int, int]:
    """The library's (major, minor, patch)."""
    major, minor, patch = (int(part) for part in version().split(".")[:3])
    return major, minor, patch


# ----------------------------------------------------------------------------- threads

def set_worker_threads(count: int) -> None:
    """Give the library calls of the calling Python thread a pool of ``count`` workers of
    their own (``cagecast_worker_threads_set``): for example 1 in each of several Python
    threads that run calls side by side, so they do not compete for the cores; 0 (the
    default) for the library's shared pool with one worker per core. Results do not depend
    on it. Raises :class:`CagecastError` (``CAGECAST_INVALID_ARGUMENT``) above 1024."""
    _call("cagecast_worker_threads_set", count)


def worker_threads() -> int:
    """The calling thread's setting of :func:`set_worker_threads` (0: the shared pool)."""
    return int(lib.cagecast_worker_threads_get())


# ----------------------------------------------------------------------------- handles

class Mesh:
    """A validated, triangulated surface (``cagecast_mesh``).

    ``positions``: (n, 3) float64; ``face_counts``: corners per polygon (Maya/USD
    faceVertexCounts); ``face_indices``: zero-based vertex indices, polygon after polygon."""

    def __init__(self, positions, face_counts, face_indices):
        points = _points(positions, "positions")
        counts = _indices(face_counts, "face_counts")
        indices = _indices(face_indices, "face_indices")
        out = ffi.new("struct cagecast_mesh **")
        _call("cagecast_mesh_create", _buffer(points, "double"), len(points),
              _buffer(counts, "uint32_t"), len(counts), _buffer(indices, "uint32_t"),
              len(indices), out)
        self._handle = ffi.gc(out[0], lib.cagecast_mesh_free)
        self._positions = points.copy()

    @classmethod
    def prepare(cls, positions, face_counts, face_indices, inside_points=None,
                strict: bool = False) -> "Mesh":
        """A skin made ready for a cage as ``cagecast cage`` does (``cagecast_mesh_prepare``):
        coinciding vertices welded, degenerate faces dropped, non-manifold edges split, faces
        oriented outward, pieces that do not enclose ``inside_points`` (e.g. the joints) set
        aside, holes capped. ``strict=True`` refuses what would need a change instead.
        ``positions`` of the result are the input's (the caps exist only in the library)."""
        points = _points(positions, "positions")
        counts = _indices(face_counts, "face_counts")
        indices = _indices(face_indices, "face_indices")
        options = _new_struct("cagecast_prepare_options")
        options.strict = strict
        inside = None
        if inside_points is not None:
            inside = _points(inside_points, "inside points")
            options.inside_points = _buffer(inside, "double")
            options.inside_point_count = len(inside)
        out = ffi.new("struct cagecast_mesh **")
        report = ffi.new("struct cagecast_prepare_report **")
        _call("cagecast_mesh_prepare", _buffer(points, "double"), len(points),
              _buffer(counts, "uint32_t"), len(counts), _buffer(indices, "uint32_t"),
              len(indices), options, out, report)
        lib.cagecast_prepare_report_free(report[0])
        mesh = cls.__new__(cls)
        mesh._handle = ffi.gc(out[0], lib.cagecast_mesh_free)
        mesh._positions = points.copy()
        del inside
        return mesh

    @classmethod
    def from_triangles(cls, positions, triangles) -> "Mesh":
        triangles = _indices(triangles, "triangles")
        return cls(positions, np.full(len(triangles) // 3, 3, dtype=np.uint32), triangles)

    @property
    def vertex_count(self) -> int:
        return int(lib.cagecast_mesh_vertex_count(self._handle))

    @property
    def triangle_count(self) -> int:
        return int(lib.cagecast_mesh_triangle_count(self._handle))

    @property
    def positions(self) -> np.ndarray:
        """The vertex positions as handed in (a copy)."""
        return self._positions.copy()

    @property
    def diagonal(self) -> float:
        """Length of the bounding box diagonal."""
        return float(np.linalg.norm(self._positions.max(axis=0) - self._positions.min(axis=0)))


class Skeleton:
    """A rest skeleton (``cagecast_skeleton``): joint positions (n, 3), parent indices
    (-1 for the root, parents listed before children) and names."""

    def __init__(self, positions, parents: Sequence[int], names: Sequence[str]):
        points = _points(positions, "joint positions")
        parent_array = np.ascontiguousarray(parents, dtype=np.int32).reshape(-1)
        if len(parent_array) != len(points) or len(names) != len(points):
            raise ValueError(f"{len(points)} joint positions, {len(parent_array)} parents and "
                             f"{len(names)} names: they must be as many")
        encoded = [ffi.new("char[]", str(name).encode("utf-8")) for name in names]
        name_array = ffi.new("char *[]", encoded)
        out = ffi.new("struct cagecast_skeleton **")
        _call("cagecast_skeleton_create", _buffer(points, "double"),
              _buffer(parent_array, "int32_t"), len(points), name_array, out)
        self._handle = ffi.gc(out[0], lib.cagecast_skeleton_free)
        self.names = [str(name) for name in names]
        self.parents = [int(p) for p in parent_array]
        self.positions = points.copy()

    @property
    def joint_count(self) -> int:
        return int(lib.cagecast_skeleton_joint_count(self._handle))

    def auto_end_joints(self) -> list[str]:
        """The wrists, ankles and head, found from the joint names of the common conventions or
        from the rig's structure (what ``--end-joints auto`` picks)."""
        joints = ffi.new("uint32_t[]", 16)
        count = ffi.new("size_t *")
        _call("cagecast_skeleton_find_end_joints", self._handle, joints, 16, count)
        return [self.names[joints[i]] for i in range(count[0])]

    def find_joint(self, name: str) -> int:
        """Index of the joint called ``name``; raises :class:`CagecastError` when there is none."""
        out = ffi.new("uint32_t *")
        _call("cagecast_skeleton_find_joint", self._handle, name.encode("utf-8"), out)
        return int(out[0])


def _end_joint_indices(skeleton: Skeleton, end_joints) -> np.ndarray:
    indices = [skeleton.find_joint(j) if isinstance(j, str) else int(j) for j in end_joints]
    return np.ascontiguousarray(indices, dtype=np.uint32)


class Cage:
    """A cage (``cagecast_cage``): positions, triangles and each vertex's provenance."""

    def __init__(self, handle):
        self._handle = handle

    @classmethod
    def build(cls, skin: Mesh, skeleton: Skeleton, end_joints: Iterable[Union[str, int]],
              options: Optional[CageOptions] = None,
              progress: Optional[ProgressCallback] = None) -> "Cage":
        """Builds the cage of ``skin`` around ``skeleton``, capped at ``end_joints`` (names or
        indices, e.g. wrists, ankles and head)."""
        ends = _end_joint_indices(skeleton, end_joints)
        bridge = _Progress(progress)
        out = ffi.new("struct cagecast_cage **")
        _call("cagecast_cage_build", skin._handle, skeleton._handle, _buffer(ends, "uint32_t"),
              len(ends), options._pointer if options is not None else ffi.NULL,
              bridge.c_callback, ffi.NULL, out, progress=bridge)
        return cls(ffi.gc(out[0], lib.cagecast_cage_free))

    @property
    def vertex_count(self) -> int:
        return int(lib.cagecast_cage_vertex_count(self._handle))

    @property
    def triangle_count(self) -> int:
        return int(lib.cagecast_cage_triangle_count(self._handle))

    @property
    def positions(self) -> np.ndarray:
        """(n, 3) float64 vertex positions (a copy)."""
        out = np.empty((self.vertex_count, 3), dtype=np.float64)
        _call("cagecast_cage_copy_positions", self._handle, _buffer(out, "double"), out.size)
        return out

    @property
    def triangles(self) -> np.ndarray:
        """(m, 3) uint32 vertex indices, counter-clockwise seen from outside (a copy)."""
        out = np.empty((self.triangle_count, 3), dtype=np.uint32)
        _call("cagecast_cage_copy_triangles", self._handle, _buffer(out, "uint32_t"), out.size)
        return out

    @property
    def stats(self) -> CageStats:
        out = _new_struct("cagecast_cage_stats")
        _call("cagecast_cage_get_stats", self._handle, out)
        return _record(CageStats, out, "cagecast_cage_stats")

    def repair(self, skin: Mesh, options: Optional[RepairOptions] = None,
               progress: Optional[ProgressCallback] = None) -> RepairReport:
        """Repairs this cage's folds and self-intersections on ``skin``'s sphere map (directly
        in 3D on a skin of genus > 0, which has none), in place. Raises
        :class:`CagecastError` when the repair cannot finish clean."""
        bridge = _Progress(progress)
        report = _new_struct("cagecast_repair_report")
        _call("cagecast_cage_repair", self._handle, skin._handle,
              options._pointer if options is not None else ffi.NULL, bridge.c_callback,
              ffi.NULL, report, progress=bridge)
        return _record(RepairReport, report, "cagecast_repair_report")

    @staticmethod
    def repair_pair(template_cage: "Cage", template_skin: Mesh, target_cage: "Cage",
                    target_skin: Mesh, options: Optional[RepairOptions] = None,
                    progress: Optional[ProgressCallback] = None) -> tuple[RepairReport, RepairReport]:
        """Repairs a template and a target cage together, so that they keep corresponding
        vertices (what ``cagecast retarget --repair`` does)."""
        bridge = _Progress(progress)
        reports = [_new_struct("cagecast_repair_report") for _ in range(2)]
        _call("cagecast_cage_repair_pair", template_cage._handle, template_skin._handle,
              target_cage._handle, target_skin._handle,
              options._pointer if options is not None else ffi.NULL, bridge.c_callback,
              ffi.NULL, reports[0], reports[1], progress=bridge)
        return tuple(_record(RepairReport, r, "cagecast_repair_report") for r in reports)


class Binding:
    """Points bound to a cage by mean value coordinates (``cagecast_binding``)."""

    def __init__(self, cage: Cage, points, progress: Optional[ProgressCallback] = None):
        array = _points(points, "points")
        bridge = _Progress(progress)
        out = ffi.new("struct cagecast_binding **")
        _call("cagecast_binding_create", cage._handle, _buffer(array, "double"), len(array),
              bridge.c_callback, ffi.NULL, out, progress=bridge)
        self._handle = ffi.gc(out[0], lib.cagecast_binding_free)

    @property
    def point_count(self) -> int:
        return int(lib.cagecast_binding_point_count(self._handle))

    def deform(self, target: Union[Cage, np.ndarray]) -> np.ndarray:
        """The bound points moved with ``target``: a cage with the bound cage's triangles, or
        (n, 3) cage positions in the bound cage's vertex order (e.g. an animated cage)."""
        out = np.empty((self.point_count, 3), dtype=np.float64)
        if isinstance(target, Cage):
            _call("cagecast_binding_deform", self._handle, target._handle,
                  _buffer(out, "double"), out.size)
        else:
            cage_points = _points(target, "cage positions")
            _call("cagecast_binding_deform_positions", self._handle,
                  _buffer(cage_points, "double"), len(cage_points), _buffer(out, "double"),
                  out.size)
        return out


def map_points(template_cage: Cage, target_cage: Cage, points,
               progress: Optional[ProgressCallback] = None) -> np.ndarray:
    """Maps points from ``template_cage`` into ``target_cage`` (same triangles) without
    storing weights; equal to ``Binding(template_cage, points).deform(target_cage)``."""
    array = _points(points, "points")
    bridge = _Progress(progress)
    out = np.empty_like(array)
    _call("cagecast_cage_map_points", template_cage._handle, target_cage._handle,
          _buffer(array, "double"), len(array), bridge.c_callback, ffi.NULL,
          _buffer(out, "double"), out.size, progress=bridge)
    return out


def skin_fit(target_skin: Mesh, mapped_skin, points,
             radius: Optional[float] = None) -> tuple[np.ndarray, SkinFitReport]:
    """Fits mapped embedded ``points`` to ``target_skin``: points within ``radius`` (a
    fraction of the target's diagonal, default the library's) of the mapped template skin
    move by its smoothed miss of the target skin, and those still outside the target skin
    within ``radius`` of it are pulled to just under it. Returns the points and a report."""
    if radius is None:
        radius = macros["CAGECAST_SKIN_FIT_DEFAULT_RADIUS"]
    skin_points = _points(mapped_skin, "mapped skin")
    array = _points(points, "points")
    out = np.empty_like(array)
    report = _new_struct("cagecast_skin_fit_report")
    _call("cagecast_mesh_fit_points", target_skin._handle, _buffer(skin_points, "double"),
          len(skin_points), float(radius), _buffer(array, "double"), len(array),
          _buffer(out, "double"), out.size, report)
    return out, _record(SkinFitReport, report, "cagecast_skin_fit_report")


def measure_distance(points, surface: Mesh,
                     progress: Optional[ProgressCallback] = None) -> DistanceStats:
    """Distances from ``points`` to the nearest points of ``surface``."""
    array = _points(points, "points")
    bridge = _Progress(progress)
    out = _new_struct("cagecast_distance_stats")
    _call("cagecast_mesh_measure_distance", surface._handle, _buffer(array, "double"),
          len(array), bridge.c_callback, ffi.NULL, out, progress=bridge)
    return _record(DistanceStats, out, "cagecast_distance_stats")
