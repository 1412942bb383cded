# SPDX-License-Identifier: BSD-3-Clause
"""The build's layering check (cmake/vkvio_modules.cmake, cmake/check_layering.py) on a small
project of two modules, `low` below `high`, laid out as src/ is: an upward include planted in a
source or a header fails the build naming file:line, removing it makes the build pass again, and
a module that depends on one declared after it (a cycle) fails to configure."""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("VKVIO_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CMAKE = os.environ.get("VKVIO_CMAKE", "cmake")


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def make_project(root, table):
    modules = root / "src" / "vkvio"
    write(modules / "low" / "low.hpp", "#pragma once\nint low_value();\n")
    write(modules / "low" / "low.cpp", '#include "vkvio/low/low.hpp"\n\nint low_value() { return 1; }\n')
    write(modules / "high" / "high.hpp", '#pragma once\n#include "vkvio/low/low.hpp"\nint high_value();\n')
    write(modules / "high" / "high.cpp", '#include "vkvio/high/high.hpp"\n\nint high_value() { return low_value() + 1; }\n')
    write(root / "CMakeLists.txt", f"""cmake_minimum_required(VERSION 3.25)
project(layering_fixture LANGUAGES CXX)
set(VKVIO_MODULE_ROOT ${{CMAKE_CURRENT_SOURCE_DIR}}/src)
include({SOURCE_DIR.as_posix()}/cmake/vkvio_modules.cmake)
{table}
""")
    return modules


def configure(root):
    return subprocess.run([CMAKE, "-S", str(root), "-B", str(root / "build")], capture_output=True, text=True)


def build(root):
    result = subprocess.run([CMAKE, "--build", str(root / "build")], capture_output=True, text=True)
    return result.returncode, result.stdout + result.stderr


def planted_build_fails(root, path, text):
    """Writes `text` into `path` and builds: the build must fail. Its output."""
    path.write_text(text)
    code, output = build(root)
    assert code != 0, output
    return output


TABLE = "vkvio_add_module(low)\nvkvio_add_module(high DEPENDS low)\n"


@pytest.fixture(scope="module")
def configured_project(tmp_path_factory):
    """Configured once (a configure costs seconds); each test restores the files it plants into."""
    root = tmp_path_factory.mktemp("layering")
    modules = make_project(root, TABLE + "foreach(m low high)\n  target_include_directories(vkvio_${m} PUBLIC src)\nendforeach()\n")
    configured = configure(root)
    assert configured.returncode == 0, configured.stdout + configured.stderr
    return root, modules


@pytest.fixture
def project(configured_project):
    root, modules = configured_project
    files = {path: path.read_text() for path in modules.rglob("*") if path.is_file()}
    yield root, modules
    for path, text in files.items():
        if path.read_text() != text:
            path.write_text(text)


def test_clean_layering_builds(project):
    root, _ = project
    code, output = build(root)
    assert code == 0, output
    assert (root / "build" / "layering" / "low.checked").is_file()
    assert (root / "build" / "layering" / "high.checked").is_file()


def test_upward_include_in_a_source_fails_the_build_naming_file_and_line(project):
    root, modules = project
    assert build(root)[0] == 0
    source = modules / "low" / "low.cpp"
    clean = source.read_text()
    # Planted after the build passed: the check must run again because the file changed.
    output = planted_build_fails(
        root, source, '#include "vkvio/low/low.hpp"\n\n#include "vkvio/high/high.hpp"\nint low_value() { return 1; }\n')
    assert f'{source}:3: error: low/ includes "vkvio/high/high.hpp"' in output, output
    assert "module high/ is not below low/" in output
    source.write_text(clean)
    code, output = build(root)
    assert code == 0, output


def test_upward_include_in_a_header_fails_the_build(project):
    root, modules = project
    header = modules / "low" / "low.hpp"
    output = planted_build_fails(root, header, '#pragma once\n#include <vector>\n#include "vkvio/high/high.hpp"\nint low_value();\n')
    assert f'{header}:3: error: low/ includes "vkvio/high/high.hpp"' in output, output


def test_a_module_may_not_include_the_public_facade(project):
    root, modules = project
    source = modules / "high" / "high.cpp"
    output = planted_build_fails(root, source,
                                 '#include "vkvio/high/high.hpp"\n#include "vkvio/vkvio.hpp"\nint high_value() { return 2; }\n')
    assert f'{source}:2: error: high/ includes "vkvio/vkvio.hpp", but the public API' in output, output


def test_temporary_dependency_is_allowed_and_reported(tmp_path):
    make_project(tmp_path, "vkvio_add_module(low)\nvkvio_add_module(high TEMPORARY_DEPENDS low)\n"
                 "foreach(m low high)\n  target_include_directories(vkvio_${m} PUBLIC src)\nendforeach()\n")
    configured = configure(tmp_path)
    assert configured.returncode == 0, configured.stderr
    assert "high still depends on low (TEMPORARY_DEPENDS, to be removed)" in configured.stdout
    code, output = build(tmp_path)
    assert code == 0, output


def test_dependency_on_a_module_declared_later_fails_to_configure(tmp_path):
    make_project(tmp_path, "vkvio_add_module(low DEPENDS high)\nvkvio_add_module(high DEPENDS low)\n")
    configured = configure(tmp_path)
    assert configured.returncode != 0
    assert "vkvio_add_module(low): 'high' is not declared above it" in configured.stderr
