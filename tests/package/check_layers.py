#!/usr/bin/env python3
"""The include folders of vpc are layers: a header or definition file of a folder includes only
files of its own folder and of the folders below it, and a third-party library only from the
folder that owns it (NLopt in solver/, FCL in geometry/fcl_*, assimp and tinyxml2 in parsers/,
urdfdom in parsers/urdf.hxx and parsers/urdf_collision.*).

Usage: check_layers.py INCLUDE_DIR   (ctest include_layers)
Prints every include that breaks a rule, with its file and line, and exits 1 if there is one.
"""
import re
import sys
from pathlib import Path

# Bottom to top; each folder may include the ones before it.
LAYERS = ["core", "parsers", "kinematics", "camera", "geometry", "prediction", "constraints",
          "problem", "solver", "perception", "control", "simulation"]
# A third-party header prefix, and the files that may include it.
OWNERS = {
    "nlopt": re.compile(r"^solver/nlopt_solver\.h(pp|xx)$"),
    "fcl/": re.compile(r"^geometry/fcl_[a-z_]+\.h(pp|xx)$"),
    "assimp/": re.compile(r"^parsers/"),
    "tinyxml2": re.compile(r"^parsers/"),
    # urdfdom: the URDF reader's definitions, never its declarations (parsers/urdf.hpp).
    "urdf_": re.compile(r"^parsers/(urdf\.hxx|urdf_collision\.h(pp|xx))$"),
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def check(root):
    errors = []
    folders = {p.name for p in root.iterdir() if p.is_dir()}
    for missing in sorted(folders - set(LAYERS)):
        errors.append(f"{root / missing}: a folder that is not a layer of check_layers.py")
    for path in sorted(root.rglob("*.h[px][px]")):
        rel = path.relative_to(root).as_posix()
        if "/" not in rel:
            continue  # the umbrella headers and compiled.hxx include every layer
        folder = rel.split("/")[0]
        level = LAYERS.index(folder) if folder in LAYERS else -1
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            if target.startswith("vpc/"):
                other = target.split("/")[1]
                if other in LAYERS and LAYERS.index(other) > level:
                    errors.append(f"{path}:{n}: {folder}/ includes <{target}>, a layer above it")
                continue
            for prefix, owner in OWNERS.items():
                if target.startswith(prefix) and not owner.match(rel):
                    errors.append(f"{path}:{n}: <{target}> outside the files that own it")
    return errors


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "include") / "vpc"
    errors = check(root)
    for e in errors:
        print(e)
    print(f"check_layers: {len(errors)} include(s) breaking the layers of {root}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
