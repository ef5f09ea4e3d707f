"""cagecast: skeleton-driven deformation cages, cage repair and mean value coordinate
retargeting, over the library's C ABI.

Every call goes through the same C functions a C++ Maya or Houdini plugin uses (see
``cagecast.h``): arrays are copied into the library, handles are owned by Python objects and
freed with them, a failed call raises :class:`CagecastError` carrying the status name and the
library's message, and the GIL is released while the library works, so several Python
threads can build cages at once.

Example::

    import cagecast
    skin = cagecast.Mesh(positions, face_counts, face_indices)
    rig = cagecast.Skeleton(joint_positions, parents, names)
    cage = cagecast.Cage.build(skin, rig, repair=True)
    print(cage.positions.shape, cage.triangles.shape)
"""

from __future__ import annotations

from ._api import (
    Binding,
    Cage,
    CageOptions,
    CagecastError,
    CancelledError,
    DistanceStats,
    Mesh,
    RepairOptions,
    RepairReport,
    Skeleton,
    SkinFitReport,
    map_points,
    measure_distance,
    set_worker_threads,
    skin_fit,
    version,
    version_info,
    worker_threads,
)

__all__ = [
    "Binding",
    "Cage",
    "CageOptions",
    "CagecastError",
    "CancelledError",
    "DistanceStats",
    "Mesh",
    "RepairOptions",
    "RepairReport",
    "Skeleton",
    "SkinFitReport",
    "map_points",
    "measure_distance",
    "set_worker_threads",
    "skin_fit",
    "version",
    "version_info",
    "worker_threads",
]
__version__ = version()
