#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Fails when a module's file includes a module that is not below it (cmake/vkvio_modules.cmake).

  check_layering.py --module NAME --allowed=a,b,c [--stamp FILE] FILE...

Every VkVIO header is included as "vkvio/<module>/...": the first folder after vkvio/ names the
module. An include of the module itself or of an allowed one passes; anything else, including a
public facade header ("vkvio/x.hpp", which sits above every module), is reported as
`file:line: error: ...`, one line per include, and the exit status is 1. Includes inside #if are
checked too: the layering must hold in every build configuration. On success the stamp file is
written, so the build reruns the check only when one of the files changes.
"""
import argparse
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](vkvio/[^">]+)[">]')


def included_module(path):
    """'vkvio/io/x.hpp' -> 'io'; a header directly under vkvio/ (the public API) -> None."""
    parts = path.split("/")
    return parts[1] if len(parts) > 2 else None


def violations(module, allowed, files):
    found = []
    for file in files:
        with open(file, encoding="utf-8", errors="replace") as text:
            for number, line in enumerate(text, 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                header = match.group(1)
                target = included_module(header)
                if target == module or target in allowed:
                    continue
                what = f"module {target}/" if target else "the public API (include/vkvio/)"
                may = ", ".join(sorted(allowed)) or "nothing but itself"
                found.append(f'{file}:{number}: error: {module}/ includes "{header}", but {what} is not '
                             f'below {module}/ in the layering (it may include: {may}; '
                             f'the table is in src/CMakeLists.txt)')
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--module", required=True)
    parser.add_argument("--allowed", default="", help="comma-separated modules below this one")
    parser.add_argument("--stamp")
    parser.add_argument("files", nargs="*")
    args = parser.parse_args()
    allowed = {m for m in re.split(r"[,;]", args.allowed) if m}
    found = violations(args.module, allowed, args.files)
    for line in found:
        print(line, file=sys.stderr)
    if found:
        return 1
    if args.stamp:
        os.makedirs(os.path.dirname(args.stamp), exist_ok=True)
        with open(args.stamp, "w", encoding="utf-8") as stamp:
            stamp.write(f"{args.module}: {len(args.files)} files checked\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
