# SPDX-License-Identifier: BSD-3-Clause
"""setuptools glue of `pip install .` (pyproject.toml): the compiled core and the vkvio program
are built by the project's CMake and copied into the package.

VKVIO_BUILD_DIR=DIR reuses a configured build folder (only the two targets are brought up to
date: nothing is rebuilt when it is current); otherwise a Release build without tests is
configured in build/pip (kept, so a second `pip install .` is quick). VKVIO_BUILD_JOBS sets the
parallel jobs (default: the number of cores)."""
import glob
import os
import re
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        match = re.search(r"project\(vkvio VERSION ([0-9.]+)", f.read())
    if not match:
        raise SystemExit("vkvio: no `project(vkvio VERSION x.y.z)` in CMakeLists.txt")
    return match.group(1)


def run(cmd):
    print("vkvio:", " ".join(cmd), flush=True)
    result = subprocess.run(cmd)
    if result.returncode != 0:
        raise SystemExit(f"vkvio: {' '.join(cmd)} failed (exit status {result.returncode})")


class CMakeBuild(build_ext):
    """Builds _vkvio and vkvio with CMake and puts them where setuptools packs the extension."""

    def build_extension(self, ext):
        build_dir = os.environ.get("VKVIO_BUILD_DIR") or os.path.join(ROOT, "build", "pip")
        build_dir = os.path.abspath(build_dir)
        if not os.path.isfile(os.path.join(build_dir, "CMakeCache.txt")):
            if os.environ.get("VKVIO_BUILD_DIR"):
                raise SystemExit(f"vkvio: VKVIO_BUILD_DIR={build_dir} is not a configured CMake build folder "
                                 "(no CMakeCache.txt): configure it or unset VKVIO_BUILD_DIR")
            run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DVKVIO_BUILD_TESTS=OFF",
                 "-DVKVIO_BUILD_PYTHON=ON", f"-DVKVIO_PYTHON={sys.executable}"])
        jobs = os.environ.get("VKVIO_BUILD_JOBS") or str(os.cpu_count() or 1)
        run(["cmake", "--build", build_dir, "--target", "vkvio_python", "vkvio", "-j", jobs])

        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        module = os.path.join(build_dir, "python", "vkvio", "_vkvio" + suffix)
        if not os.path.isfile(module):
            found = glob.glob(os.path.join(build_dir, "python", "vkvio", "_vkvio*.so"))
            raise SystemExit(f"vkvio: {module} was not built for this interpreter ({sys.executable}, {suffix}); the "
                             f"build folder has {found or 'none'}: configure it with -DVKVIO_PYTHON={sys.executable}")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy2(module, target)
        # The vkvio program, which vkvio.batch runs each cell with.
        bin_dir = os.path.join(os.path.dirname(target), "bin")
        os.makedirs(bin_dir, exist_ok=True)
        shutil.copy2(os.path.join(build_dir, "apps", "vkvio"), os.path.join(bin_dir, "vkvio"))
        # Configs and calibrations a user starts from (vkvio/data/config, vkvio/data/calib).
        for folder in ("config", "calib"):
            dest = os.path.join(os.path.dirname(target), "data", folder)
            os.makedirs(dest, exist_ok=True)
            for path in glob.glob(os.path.join(ROOT, "data", folder, "*.json")):
                shutil.copy2(path, dest)


# setuptools' own work folder, out of the way of CMake's build/ (VKVIO_SETUPTOOLS_DIR for a private one).
work = os.environ.get("VKVIO_SETUPTOOLS_DIR") or os.path.join(ROOT, "build", "setuptools")
os.makedirs(work, exist_ok=True)

setup(
    version=project_version(),
    ext_modules=[Extension("vkvio._vkvio", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": work}, "egg_info": {"egg_base": work}},
    zip_safe=False,
)
