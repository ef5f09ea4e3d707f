"""Loading of the cagecast shared library and its C declarations.

The declarations come from the C header shipped beside the library (``cagecast.h``): cffi
reads the header's typedefs, structs and prototypes after its comments and preprocessor
lines are removed, so Python calls the same contract as a C or C++ host and struct layouts
always match the header the library was built with.

The library is found, in order, at ``$CAGECAST_LIBRARY`` (a path to the shared library,
with ``$CAGECAST_HEADER`` for its header, else the header beside it or in ``../include``),
or in this package's ``_lib`` folder, where ``pip install`` puts both.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import cffi

_PACKAGE_LIB = Path(__file__).resolve().parent / "_lib"


def _strip_header(text: str) -> str:
    """The header as cffi's parser accepts it: no comments, no preprocessor lines, no
    C++ guards, and enum constants kept (cffi reads them from the enum itself)."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    lines = []
    skip_cpp = 0
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            if stripped.startswith("#ifdef __cplusplus"):
                skip_cpp = 1
            elif stripped.startswith("#endif") and skip_cpp:
                skip_cpp = 0
            continue
        if skip_cpp:
            continue
        lines.append(line)
    return "\n".join(lines)


def _macros(text: str) -> dict[str, float | int]:
    """Numeric `#define CAGECAST_*` macros of the header (versions, defaults)."""
    values: dict[str, float | int] = {}
    for name, value in re.findall(r"^#define\s+(CAGECAST_\w+)\s+([-+0-9.eExXa-fA-FuUlL]+)\s*$",
                                  text, flags=re.M):
        value = value.rstrip("uUlL")
        try:
            values[name] = int(value, 0)
        except ValueError:
            try:
                values[name] = float(value)
            except ValueError:
                continue
    return values


def _library_candidates() -> list[tuple[Path, Path]]:
    """(library, header) pairs to try, first match wins."""
    found = []
    env = os.environ.get("CAGECAST_LIBRARY")
    if env:
        lib = Path(env)
        header = os.environ.get("CAGECAST_HEADER")
        candidates = [Path(header)] if header else [
            lib.parent / "cagecast.h",
            lib.parent.parent / "include" / "cagecast.h",
            lib.parent.parent.parent / "include" / "cagecast.h",
        ]
        for h in candidates:
            if h.is_file():
                found.append((lib, h))
                break
        else:
            found.append((lib, candidates[0]))
        return found
    header = _PACKAGE_LIB / "cagecast.h"
    for lib in sorted(_PACKAGE_LIB.glob("libcagecast.so*")) + sorted(_PACKAGE_LIB.glob("*.dylib")) \
            + sorted(_PACKAGE_LIB.glob("cagecast.dll")):
        found.append((lib, header))
    return found


def _load():
    candidates = _library_candidates()
    if not candidates:
        raise ImportError(
            "cagecast: no shared library found; install the package with "
            "`pip install ./python` from the repository, or set CAGECAST_LIBRARY to "
            "the path of libcagecast.so")
    lib_path, header_path = candidates[0]
    if not header_path.is_file():
        raise ImportError(f"cagecast: header {header_path} not found (set CAGECAST_HEADER)")
    header = header_path.read_text(encoding="utf-8")
    ffi = cffi.FFI()
    ffi.cdef(_strip_header(header))
    try:
        lib = ffi.dlopen(str(lib_path))
    except OSError as error:
        raise ImportError(f"cagecast: cannot load {lib_path}: {error}") from error
    return ffi, lib, _macros(header), lib_path


ffi, lib, macros, library_path = _load()
