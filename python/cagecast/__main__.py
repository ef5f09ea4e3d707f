"""``python -m cagecast``: the ``cage`` and ``retarget`` commands of the ``cagecast`` command
line, run through the C ABI. The geometry files they write are byte for byte those of the
``cagecast`` command; the JSON report holds what the C ABI reports (counts, repair reports,
times), not the Metro fit figures of ``cagecast retarget --report``."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import Cage, CageOptions, CagecastError, Mesh, Skeleton, map_points, skin_fit, version
from .files import FileError, format_obj, read_obj, read_skeleton_json

DEFAULT_SKIN_FIT = 0.02


def _density(text: str) -> CageOptions:
    try:
        d_c, d_b, d_r = (int(part) for part in text.split(","))
    except ValueError:
        raise SystemExit(f"cagecast: error: --density '{text}' must be three whole numbers "
                         "d_c,d_b,d_r such as 8,4,2") from None
    return CageOptions.with_density(d_c, d_b, d_r)


def _character(skin_path: Path, skeleton_path: Path, strict: bool = False):
    """The polygons, prepared skin and rig of one character (as `cagecast` prepares it)."""
    polygons = read_obj(skin_path)
    rig_file = read_skeleton_json(skeleton_path)
    try:
        rig = Skeleton(rig_file.positions, rig_file.parents, rig_file.names)
    except CagecastError as error:
        raise CagecastError(error.status, error.status_name, f"{skeleton_path}: {error.message}") from None
    try:
        skin = Mesh.prepare(polygons.positions, polygons.face_counts, polygons.face_indices,
                            inside_points=rig_file.positions, strict=strict)
    except CagecastError as error:
        raise CagecastError(error.status, error.status_name, f"{skin_path}: {error.message}") from None
    return polygons, skin, rig


def _end_joints(text: str, rig: Skeleton) -> list[str]:
    if text.strip() == "auto":
        return rig.auto_end_joints()
    return [name.strip() for name in text.split(",") if name.strip()]


def _write_all(files: list[tuple[Path, str]]) -> None:
    """Writes every file to a temporary name beside it, then renames them all: on a failure
    nothing is left behind and existing files keep their bytes."""
    temporary: list[tuple[Path, Path]] = []
    try:
        for path, text in files:
            path.parent.mkdir(parents=True, exist_ok=True)
            handle, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
            with os.fdopen(handle, "w", encoding="utf-8", newline="\n") as out:
                out.write(text)
            temporary.append((Path(name), path))
        for name, path in temporary:
            os.replace(name, path)
    except OSError:
        for name, _ in temporary:
            if name.exists():
                name.unlink()
        raise


def _cage_obj(cage: Cage, header: str) -> str:
    triangles = cage.triangles
    return format_obj(cage.positions, np.full(len(triangles), 3), triangles.reshape(-1),
                      header=f"cagecast {header}")


def _repair_line(which: str, report, together: bool = False) -> str:
    """The repair's outcome as the ``cagecast`` command prints it: ``repair{which}: ...``, the
    intersecting face pairs and folds before and after, the time, and whether folds are left.
    A skin without a sphere map (genus > 0) reports a smallest relative area of 0."""
    sphere = report.sphere_smallest_relative_area > 0
    how = "" if sphere else (" in 3D only, as the skin has handles (genus > 0) and so no "
                             "sphere map:")
    folds = "sphere folds" if sphere else "faces turned against the skin"
    why = ("patches overlap others on the skin's sphere map" if sphere
           else "turn against the skin under them")
    left = report.sphere_folds_after
    complete = report.intersecting_pairs_after == 0 and report.degenerate_faces_after == 0
    tail = ""
    if left and complete:
        faces = "1 face's" if left == 1 else f"{left} faces'"
        tail = f": usable (no faces meet), not clean ({faces} {why})"
    return (f"repair{which}:{how} {report.intersecting_pairs_before} -> "
            f"{report.intersecting_pairs_after} intersecting face pairs, "
            f"{report.sphere_folds_before} -> {left} {folds} in {report.seconds:.2f} s"
            f"{' (both cages together)' if together else ''}{tail}")


def run_cage(args) -> int:
    started = time.perf_counter()
    options = _density(args.density)
    _, skin, rig = _character(args.skin, args.skeleton, args.strict)
    cage = Cage.build(skin, rig, _end_joints(args.end_joints, rig), options)
    report = {"cage": {"vertices": cage.vertex_count, "triangles": cage.triangle_count},
              "overshoot": cage.stats.as_dict()}
    repair = cage.repair(skin) if args.repair else None
    if repair is not None:
        report["repair"] = repair.as_dict()
    files = [(args.output, _cage_obj(cage, "cage"))]
    report["times_ms"] = {"total": 1e3 * (time.perf_counter() - started)}
    if args.report:
        files.append((args.report, json.dumps(report, indent=2)))
    _write_all(files)
    stats = cage.stats
    print(f"cage: {cage.vertex_count} vertices, {cage.triangle_count} triangles "
          f"({stats.rays_replaced} rays replaced by the over-shooting fix, "
          f"{stats.rays_through_cavities} moved out of a cavity) -> {args.output}")
    if repair is not None:
        print(_repair_line("", repair))
    return 0


def run_retarget(args) -> int:
    started = time.perf_counter()
    options = _density(args.density)
    template_polygons, template_skin, template_rig = _character(
        args.template_skin, args.template_skeleton, args.strict)
    _, target_skin, target_rig = _character(args.target_skin, args.target_skeleton, args.strict)
    embedded = [read_obj(path) for path in args.embed]
    names = [path.name for path in args.embed]
    if len(set(names)) != len(names):
        raise SystemExit("cagecast: error: two --embed files have the same name; their outputs "
                         "would overwrite each other")
    template_cage = Cage.build(template_skin, template_rig,
                               _end_joints(args.end_joints, template_rig), options)
    target_cage = Cage.build(target_skin, target_rig, _end_joints(args.end_joints, target_rig),
                             options)
    report: dict = {"cage": {"vertices": template_cage.vertex_count,
                             "triangles": template_cage.triangle_count}}
    repairs = None
    if not args.no_repair:
        repairs = Cage.repair_pair(template_cage, template_skin, target_cage, target_skin)
        report["repair"] = {"template": repairs[0].as_dict(), "target": repairs[1].as_dict()}
    points = np.concatenate([template_polygons.positions] + [m.positions for m in embedded])
    mapped = map_points(template_cage, target_cage, points)
    skin_count = len(template_polygons.positions)
    mapped_skin, mapped_embedded = mapped[:skin_count], mapped[skin_count:]
    if not args.no_skin_fit and len(mapped_embedded):
        mapped_embedded, fit = skin_fit(target_skin, mapped_skin, mapped_embedded, args.skin_fit)
        report["skin_fit"] = fit.as_dict()
    files = [
        (args.output / "template_cage.obj", _cage_obj(template_cage, "template cage")),
        (args.output / "target_cage.obj", _cage_obj(target_cage, "target cage")),
        (args.output / "mapped_skin.obj",
         format_obj(mapped_skin, template_polygons.face_counts, template_polygons.face_indices,
                    template_polygons.objects, "template skin mapped into the target")),
    ]
    offset = 0
    for path, mesh in zip(args.embed, embedded):
        part = mapped_embedded[offset:offset + len(mesh.positions)]
        offset += len(mesh.positions)
        files.append((args.output / path.name,
                      format_obj(part, mesh.face_counts, mesh.face_indices, mesh.objects,
                                 "mapped into the target by cagecast")))
    report["times_ms"] = {"total": 1e3 * (time.perf_counter() - started)}
    if args.report:
        files.append((args.report, json.dumps(report, indent=2)))
    _write_all(files)
    for which, repair in zip((" (template)", " (target)"), repairs or ()):
        print(_repair_line(which, repair, together=True))
    print(f"written to {args.output}")
    return 0


def parser() -> argparse.ArgumentParser:
    main = argparse.ArgumentParser(prog="python -m cagecast",
                                   description="cagecast through its C ABI (library "
                                               f"{version()})")
    commands = main.add_subparsers(dest="command", required=True)
    cage = commands.add_parser("cage", help="build the cage of one character")
    cage.add_argument("--skin", type=Path, required=True, help="closed OBJ skin")
    cage.add_argument("--skeleton", type=Path, required=True, help="skeleton/v1 JSON rig")
    cage.add_argument("--end-joints", default="auto",
                      help="comma-separated end joints, or auto (the default)")
    cage.add_argument("--density", default="8,8,4", help="d_c,d_b,d_r (default 8,8,4)")
    cage.add_argument("-o", "--output", type=Path, required=True, help="cage OBJ to write")
    cage.add_argument("--report", type=Path, help="JSON report to write")
    cage.add_argument("--repair", action="store_true", help="repair folds and intersections")
    cage.add_argument("--strict", action="store_true",
                      help="refuse a skin that needs preparation instead of preparing it")
    cage.set_defaults(run=run_cage)
    retarget = commands.add_parser("retarget", help="map a template's skin and embedded "
                                                    "geometry into a target character")
    for side in ("template", "target"):
        retarget.add_argument(f"--{side}-skin", type=Path, required=True)
        retarget.add_argument(f"--{side}-skeleton", type=Path, required=True)
    retarget.add_argument("--end-joints", default="auto")
    retarget.add_argument("--density", default="8,8,4")
    retarget.add_argument("--embed", type=Path, action="append", default=[],
                          help="OBJ of geometry inside the template (repeatable)")
    retarget.add_argument("-o", "--output", type=Path, required=True, help="output folder")
    retarget.add_argument("--report", type=Path)
    repair = retarget.add_mutually_exclusive_group()
    repair.add_argument("--repair", action="store_true", help="repair both cages (the default)")
    repair.add_argument("--no-repair", action="store_true", help="keep the cages as built")
    fit = retarget.add_mutually_exclusive_group()
    fit.add_argument("--skin-fit", type=float, default=DEFAULT_SKIN_FIT)
    fit.add_argument("--no-skin-fit", action="store_true")
    retarget.add_argument("--strict", action="store_true",
                          help="refuse skins that need preparation instead of preparing them")
    retarget.set_defaults(run=run_retarget)
    return main


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.run(args)
    except (CagecastError, FileError, OSError) as error:
        print(f"cagecast: error: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
