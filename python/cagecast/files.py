"""Reading and writing the files the command line takes: OBJ polygon meshes and
``skeleton/v1`` JSON rigs. Numbers are written exactly as the ``cagecast`` command writes
them, so the two produce the same bytes."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


class FileError(ValueError):
    """A file could not be read: the message names the file and the 1-based line."""


@dataclass
class ObjObject:
    name: str
    first_face: int
    face_count: int


@dataclass
class PolygonMesh:
    """Polygons as Maya/USD hand them over: positions (n, 3), corners per face, indices."""

    positions: np.ndarray
    face_counts: np.ndarray
    face_indices: np.ndarray
    objects: list[ObjObject] = field(default_factory=list)


def read_obj(path) -> PolygonMesh:
    """Reads the positions, polygons and ``o``/``g`` objects of an OBJ file (``v/vt/vn``
    index forms and negative indices accepted; other statements ignored)."""
    path = Path(path)
    positions: list[list[float]] = []
    counts: list[int] = []
    indices: list[int] = []
    objects: list[ObjObject] = []
    text = path.read_bytes().decode("utf-8", "replace")
    for number, line in enumerate(text.splitlines(), start=1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if words[0] == "v":
            try:
                positions.append([float(w) for w in words[1:4]])
            except ValueError as error:
                raise FileError(f"{path}: line {number}: bad vertex: {error}") from None
        elif words[0] == "f":
            corners = []
            for word in words[1:]:
                try:
                    index = int(word.split("/", 1)[0])
                except ValueError:
                    raise FileError(f"{path}: line {number}: bad face corner {word!r}") from None
                index = index - 1 if index > 0 else len(positions) + index
                if not 0 <= index < len(positions):
                    raise FileError(f"{path}: line {number}: face corner {word} is out of range")
                corners.append(index)
            counts.append(len(corners))
            indices.extend(corners)
        elif words[0] in ("o", "g"):
            name = " ".join(words[1:])
            if objects and objects[-1].face_count == 0 and objects[-1].first_face == len(counts):
                objects[-1].name = name if words[0] == "o" else objects[-1].name
                continue
            if objects:
                objects[-1].face_count = len(counts) - objects[-1].first_face
            objects.append(ObjObject(name, len(counts), 0))
    if objects:
        objects[-1].face_count = len(counts) - objects[-1].first_face
        objects = [o for o in objects if o.face_count > 0]
    return PolygonMesh(np.asarray(positions, dtype=np.float64).reshape(-1, 3),
                       np.asarray(counts, dtype=np.uint32), np.asarray(indices, dtype=np.uint32),
                       objects)


def format_float(value: float) -> str:
    """A float as Rust's ``{:?}`` writes it: the shortest text that reads back exactly."""
    text = repr(float(value))
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return text


def format_obj(positions, face_counts, face_indices, objects=(), header: str = "") -> str:
    """OBJ text with full float precision, in the ``cagecast`` command's layout."""
    lines = []
    if header:
        lines.append(f"# {header}")
    for x, y, z in np.asarray(positions, dtype=np.float64).reshape(-1, 3):
        lines.append(f"v {format_float(x)} {format_float(y)} {format_float(z)}")
    offsets = np.concatenate([[0], np.cumsum(np.asarray(face_counts, dtype=np.int64))])
    indices = np.asarray(face_indices, dtype=np.int64) + 1

    def faces(first: int, count: int) -> None:
        for face in range(first, first + count):
            lines.append("f " + " ".join(str(i) for i in indices[offsets[face]:offsets[face + 1]]))

    if objects:
        for obj in objects:
            lines.append(f"o {obj.name}")
            faces(obj.first_face, obj.face_count)
    else:
        faces(0, len(face_counts))
    return "\n".join(lines) + "\n"


@dataclass
class Rig:
    positions: np.ndarray
    parents: list[int]
    names: list[str]


def read_skeleton_json(path) -> Rig:
    """Reads a ``skeleton/v1`` JSON rig: ``{"joints": [{"name", "parent", "position"}]}``."""
    path = Path(path)
    try:
        document = json.loads(path.read_text(encoding="utf-8-sig"))
        joints = document["joints"]
        names = [str(j.get("name", f"joint {i + 1}")) for i, j in enumerate(joints)]
        parents = [int(j["parent"]) for j in joints]
        positions = np.asarray([j["position"] for j in joints], dtype=np.float64).reshape(-1, 3)
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise FileError(f"{path}: not a skeleton/v1 JSON file: {error}") from None
    return Rig(positions, parents, names)
