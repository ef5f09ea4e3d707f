"""Builds the cagecast shared library with cargo and puts it, with its C header, into the
package (``cagecast/_lib``). The package version is the library's (``../Cargo.toml``).

Environment: ``CARGO`` (the cargo to run), ``CARGO_TARGET_DIR`` (cargo's), and
``CAGECAST_PREBUILT_LIBRARY`` (a built ``libcagecast.so`` to ship instead of building)."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
LIBRARY_NAMES = {"linux": "libcagecast.so", "darwin": "libcagecast.dylib", "win32": "cagecast.dll"}


def crate_version() -> str:
    text = (ROOT / "Cargo.toml").read_text(encoding="utf-8")
    return re.search(r'^version\s*=\s*"([^"]+)"', text, flags=re.M).group(1)


def built_library() -> Path:
    prebuilt = os.environ.get("CAGECAST_PREBUILT_LIBRARY")
    if prebuilt:
        return Path(prebuilt)
    cargo = os.environ.get("CARGO", "cargo")
    command = [cargo, "build", "--release", "--lib", "--manifest-path", str(ROOT / "Cargo.toml")]
    if re.search(r"^\[features\]", (ROOT / "Cargo.toml").read_text(encoding="utf-8"), flags=re.M):
        command.append("--no-default-features")
    subprocess.run(command, check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    name = LIBRARY_NAMES.get(sys.platform, "libcagecast.so")
    return target / "release" / name


class BuildWithLibrary(build_py):
    def run(self):
        super().run()
        destination = Path(self.build_lib) / "cagecast" / "_lib"
        destination.mkdir(parents=True, exist_ok=True)
        library = built_library()
        shutil.copy2(library, destination / library.name)
        shutil.copy2(ROOT / "include" / "cagecast.h", destination / "cagecast.h")


class BinaryDistribution(Distribution):
    """The wheel carries a native library, so it is platform-specific."""

    def has_ext_modules(self):
        return True


setup(version=crate_version(), cmdclass={"build_py": BuildWithLibrary},
      distclass=BinaryDistribution)
