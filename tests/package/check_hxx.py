#!/usr/bin/env python3
"""Checks the definition files of the library (include/vpc/*/*.hxx, vpc/core/compiled.hpp).

Header-only, every header includes its .hxx, so each definition at namespace scope must be
VPC_INLINE (inline), or two translation units of one program define it twice: a link error that
no single-unit build shows. Compiled (VPC_COMPILED), the header must not reach its .hxx.

A definition starts at column 0 after a line that ends a statement or a block. Each such start
must be `VPC_INLINE ...` or `template ...`; usage: check_hxx.py INCLUDE_DIR. Exit status 1, with
the file and line of each finding, if one is not.
"""
import pathlib
import re
import sys

ALLOWED = re.compile(r"^(VPC_INLINE\b|template\b|namespace\b|#|//|\}|$)")


def findings(path):
    out = []
    last = ""
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip():
            continue
        starts = re.match(r"[A-Za-z_]", line) is not None
        after_end = last == "" or last.endswith(("}", ";", "{")) or last.startswith(("//", "#", "namespace"))
        if starts and after_end and not ALLOWED.match(line):
            out.append(f"{path}:{number}: a definition without VPC_INLINE: {line.strip()}")
        last = line.rstrip()
    return out


def main():
    root = pathlib.Path(sys.argv[1])
    files = sorted(root.glob("vpc/*/*.hxx"))
    problems = []
    if not files:
        problems.append(f"{root}: no vpc/*/*.hxx file; expected the library's include folder")
    for f in files:
        problems += findings(f)
        header = f.with_suffix(".hpp")
        text = header.read_text() if header.exists() else ""
        guard = f"#ifndef VPC_COMPILED\n#include <{f.relative_to(root).as_posix()}>\n#endif"
        if guard not in text:
            problems.append(f"{header}: expected to end with\n{guard}")
    for p in problems:
        print(p)
    print(f"check_hxx.py: {len(files)} definition files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
