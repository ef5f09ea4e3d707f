"""Builds the installable add-on zip: the add-on, the cagecast Python package, the shared
library and its header, all under ``cagecast_blender/``.

    python3 plugins/blender/build_addon.py --library target/release/libcagecast.so -o cagecast_blender.zip
"""

import argparse
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def build(library: Path, output: Path) -> None:
    with zipfile.ZipFile(output, "w", zipfile.ZIP_DEFLATED) as archive:
        for path in sorted((HERE / "cagecast_blender").glob("*.py")):
            archive.write(path, f"cagecast_blender/{path.name}")
        for path in sorted((ROOT / "python" / "cagecast").glob("*.py")):
            archive.write(path, f"cagecast_blender/cagecast/{path.name}")
        archive.write(library, f"cagecast_blender/cagecast/_lib/{library.name}")
        archive.write(ROOT / "include" / "cagecast.h", "cagecast_blender/cagecast/_lib/cagecast.h")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--library", type=Path, default=ROOT / "target" / "release" / "libcagecast.so")
    parser.add_argument("-o", "--output", type=Path, default=Path("cagecast_blender.zip"))
    args = parser.parse_args()
    if not args.library.is_file():
        raise SystemExit(f"{args.library}: no such library; build it with cargo build --release --lib")
    build(args.library, args.output)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
