# SPDX-License-Identifier: BSD-3-Clause
"""No source file of the repository is over 500 lines (DEVELOPERS.md: small files with one job;
aim for about 400). Source: C++, GLSL, Python, shell, CMake and web code, tracked by git (or, in
a copy without .git, every such file outside build folders); data/ and docs are not source."""
import os
import pathlib
import subprocess

SOURCE_DIR = pathlib.Path(os.environ.get("VKVIO_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
MAX_LINES = 500
SUFFIXES = {".cpp", ".hpp", ".h", ".cc", ".comp", ".glsl", ".py", ".pyi", ".sh", ".cmake", ".in", ".js", ".mjs",
            ".html", ".css"}
NOT_SOURCE = ("data/", "docs/", "fuzz/corpus/")


def is_source(relative: str, root: pathlib.Path) -> bool:
    if relative.startswith(NOT_SOURCE):
        return False
    path = pathlib.PurePosixPath(relative)
    if path.name == "CMakeLists.txt" or path.suffix in SUFFIXES:
        return True
    if path.suffix == "" and path.parts[0] == "scripts":  # scripts/build, scripts/test, ...
        with open(root / relative, "rb") as f:
            return f.read(2) == b"#!"
    return False


def git_top(root: pathlib.Path):
    try:
        top = subprocess.run(["git", "-C", str(root), "rev-parse", "--show-toplevel"], capture_output=True, text=True,
                             check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None
    return pathlib.Path(top).resolve()


def candidate_files(root: pathlib.Path):
    """The files git tracks when root is a checkout, else every file below root outside build and
    dot folders."""
    if git_top(root) == root.resolve():
        listed = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], capture_output=True, check=True)
        return [p for p in listed.stdout.decode().split("\0") if p and (root / p).is_file()]
    found = []
    for folder, dirs, names in os.walk(root):
        dirs[:] = [d for d in dirs if not d.startswith((".", "build"))]
        found += [os.path.relpath(os.path.join(folder, n), root).replace(os.sep, "/") for n in names]
    return found


def oversized(root: pathlib.Path):
    """(lines, path) of every source file over MAX_LINES lines."""
    out = []
    for relative in candidate_files(root):
        if is_source(relative, root):
            with open(root / relative, "rb") as f:
                lines = sum(1 for _ in f)
            if lines > MAX_LINES:
                out.append((lines, relative))
    return sorted(out, reverse=True)


def test_no_source_file_is_over_500_lines():
    found = oversized(SOURCE_DIR)
    assert not found, "over {} lines (split them into files with one job each): {}".format(
        MAX_LINES, ", ".join(f"{path} ({lines})" for lines, path in found))


def test_the_check_finds_a_long_file_and_passes_data_and_short_files(tmp_path):
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "long.cpp").write_text("int x;\n" * 501)
    (tmp_path / "src" / "short.cpp").write_text("int x;\n" * 500)
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "table.py").write_text("x = 1\n" * 900)
    (tmp_path / "scripts").mkdir()
    (tmp_path / "scripts" / "run").write_text("#!/bin/sh\n" + "true\n" * 600)
    (tmp_path / "scripts" / "notes").write_text("text\n" * 600)
    assert oversized(tmp_path) == [(601, "scripts/run"), (501, "src/long.cpp")]
