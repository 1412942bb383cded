# SPDX-License-Identifier: BSD-3-Clause
"""Runs every ```sh and ```python block of docs/integration.md in order, as written, from the
repository root: the demo folder /tmp/vkvio_demo becomes a fresh temporary folder, and `build`
the build tree under test (the same text when the build is in build/)."""
import os
import re
import subprocess

SOURCE_DIR = os.environ["VKVIO_SOURCE_DIR"]
BUILD_DIR = os.environ["VKVIO_BUILD_DIR"]
PYTHON = os.environ["VKVIO_PYTHON"]
DOC = os.path.join(SOURCE_DIR, "docs", "integration.md")


def blocks():
    text = open(DOC).read()
    return re.findall(r"```(sh|python)\n(.*?)```", text, flags=re.S)


def localise(code, demo):
    code = code.replace("/tmp/vkvio_demo", str(demo))
    return re.sub(r"(?<![\w/.-])build(?=/| )", BUILD_DIR, code)


def test_the_doc_has_all_three_ways_in():
    kinds = [k for k, _ in blocks()]
    assert kinds.count("sh") >= 4 and kinds.count("python") == 1


def test_every_command_of_the_doc_runs(tmp_path):
    demo = tmp_path / "vkvio_demo"
    demo.mkdir()
    # `python3` in the doc is Debian's (numpy, rosbag): put it first on PATH.
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    os.symlink(PYTHON, bin_dir / "python3")
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}")
    env.pop("PYTHONPATH", None)
    for number, (kind, code) in enumerate(blocks()):
        code = localise(code, demo)
        if kind == "sh":
            cmd = ["bash", "-euo", "pipefail", "-c", code]
            run_env = env
        else:
            cmd = [PYTHON, "-c", code]
            run_env = dict(env, PYTHONPATH=os.path.join(BUILD_DIR, "python"))
        result = subprocess.run(cmd, cwd=SOURCE_DIR, env=run_env, capture_output=True, text=True, timeout=300)
        assert result.returncode == 0, f"block {number} ({kind}) failed:\n{code}\n{result.stdout}\n{result.stderr}"
    assert (demo / "trajectory.png").stat().st_size > 10_000
    assert (demo / "converted" / "mav0" / "imu0" / "data.csv").exists()
