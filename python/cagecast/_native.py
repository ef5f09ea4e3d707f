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


def _condition(expression: str) -> bool:
    """Value of an `#if` condition for a C99 compiler (``__cplusplus`` undefined,
    ``__STDC_VERSION__`` 199901), the only macros the header's conditions test."""
    expression = re.sub(r"defined\s*\(\s*__cplusplus\s*\)", "0", expression)
    expression = expression.replace("__cplusplus", "0").replace("__STDC_VERSION__", "199901")
    expression = re.sub(r"(\d+)L\b", r"\1", expression)
    expression = expression.replace("||", " or ").replace("&&", " and ")
    expression = re.sub(r"!(?!=)", " not ", expression)
    if not re.fullmatch(r"[\d\s()<>=!orandt]*", expression):
        raise ImportError(f"cagecast: unexpected #if condition in the header: {expression}")
    return bool(eval(expression))  # digits, comparisons and boolean words only (checked above)


def _strip_header(text: str) -> str:
    """The header as cffi's parser takes it: comments and preprocessor lines removed, and of
    each `#if`/`#ifdef`/`#ifndef` block the branch a C99 compiler would read."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    lines, active, defined = [], [True], set()
    for line in text.splitlines():
        directive = line.strip()
        if directive.startswith("#"):
            words = directive[1:].split(None, 1) + [""]
            keyword, rest = words[0], words[1].strip()
            if keyword == "define" and active[-1]:
                defined.add(rest.split("(")[0].split()[0])
            elif keyword == "if":
                active.append(active[-1] and _condition(rest))
            elif keyword == "ifdef":
                active.append(active[-1] and rest in defined)
            elif keyword == "ifndef":
                active.append(active[-1] and rest not in defined)
            elif keyword == "else":
                active[-1] = active[-2] and not active[-1]
            elif keyword == "endif":
                active.pop()
            continue
        if active[-1]:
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

_header_version = (macros["CAGECAST_VERSION_MAJOR"] * 1000000
                   + macros["CAGECAST_VERSION_MINOR"] * 1000 + macros["CAGECAST_VERSION_PATCH"])
if lib.cagecast_version_check(_header_version) != 0:
    raise ImportError("cagecast: " + ffi.string(lib.cagecast_last_error()).decode("utf-8", "replace"))
