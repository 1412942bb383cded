# SPDX-License-Identifier: BSD-3-Clause
"""PEP 517 build backend of the vkvio package: Debian's setuptools, found even inside pip's
isolated build environment, driving setup.py (which drives CMake).

pip builds in an environment that hides the system's site-packages and installs the backend's
requirements from an index; with no index (an offline machine, or a policy of Debian packages
only) that fails. This backend needs nothing installed: it adds the interpreter's own
site-packages (where python3-setuptools and python3-wheel live) at the end of sys.path and hands
every hook to setuptools.build_meta, asking pip for no further requirements.
"""
import site
import sys


def _find_system_setuptools() -> None:
    try:
        import setuptools  # noqa: F401  (already visible: --no-build-isolation)
        return
    except ImportError:
        pass
    import os
    for folder in site.getsitepackages() + ["/usr/lib/python3/dist-packages"]:
        if os.path.isdir(os.path.join(folder, "setuptools")) and folder not in sys.path:
            sys.path.append(folder)
    try:
        import setuptools  # noqa: F401,F811
    except ImportError:
        raise SystemExit("vkvio: building needs setuptools and wheel (Debian: apt-get install python3-setuptools "
                         "python3-wheel)") from None


_find_system_setuptools()

from setuptools import build_meta as _meta  # noqa: E402

build_wheel = _meta.build_wheel
build_sdist = _meta.build_sdist
prepare_metadata_for_build_wheel = _meta.prepare_metadata_for_build_wheel
build_editable = _meta.build_editable
prepare_metadata_for_build_editable = _meta.prepare_metadata_for_build_editable


def get_requires_for_build_wheel(config_settings=None):
    """Nothing to fetch: setuptools and wheel come from the system (setuptools would ask for wheel)."""
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def get_requires_for_build_editable(config_settings=None):
    return []
