"""The package installs into a clean virtual environment and works in a plain python with nothing else."""

import math
import os
import shutil
import subprocess
import sys
import venv

import pytest
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]


def test_pip_install_into_a_clean_venv_then_plain_python_drives_the_robot(tmp_path, robot, sim):
    # A copy, so that the build's files stay out of the source folder.
    source = tmp_path / "source"
    shutil.copytree(PACKAGE, source, ignore=shutil.ignore_patterns("tests", "build", "*.egg-info", "__pycache__"))
    # Not even pip in it: the tests' pip installs into it (`--python`), fetching the build backend (setuptools)
    # from PyPI into a build environment of its own, gone afterwards. The package itself needs nothing.
    venv.create(tmp_path / "venv", with_pip=False)
    python = tmp_path / "venv" / "bin" / "python"
    pip = [sys.executable, "-m", "pip", "--python", str(python), "--disable-pip-version-check"]
    install = subprocess.run([*pip, "install", "--quiet", str(source)], capture_output=True, text=True)
    assert install.returncode == 0, install.stdout + install.stderr
    installed = subprocess.run([*pip, "list", "--format=freeze"], capture_output=True, text=True)
    assert installed.stdout.split() == ["cablebot==0.1.0"], installed.stdout
    # -I: nothing from the environment or the current folder, only the venv's own packages.
    check = subprocess.run(
        [python, "-I", "-c",
         "import cablebot, sys; r = cablebot.connect(sys.argv[1], lang='en'); "
         "print(cablebot.__file__); print(*r.position); print(r.move_by(0, 0, 0.05)[2])",
         sim.url],
        capture_output=True, text=True, cwd=tmp_path,
    )
    assert check.returncode == 0, check.stderr
    where, position, z = check.stdout.splitlines()
    assert where.startswith(str(tmp_path / "venv")), where
    assert math.dist(map(float, position.split()), (1.5, 1.5, 1.0)) < 1e-3
    assert abs(float(z) - 1.05) < 1e-3
    assert (tmp_path / "venv" / "lib").glob("python3*/site-packages/cablebot/py.typed")
    assert sys.version_info >= (3, 9)


def test_the_oldest_python_it_supports_drives_the_robot(robot, sim):
    # CABLEBOT_OLDEST_PYTHON names one (a pyenv's), else python3.9 on the PATH if it runs.
    oldest = os.environ.get("CABLEBOT_OLDEST_PYTHON") or shutil.which("python3.9")
    if oldest is None or subprocess.run([oldest, "-c", "pass"], capture_output=True).returncode != 0:
        pytest.skip("no Python 3.9 on this machine (set CABLEBOT_OLDEST_PYTHON)")
    version = subprocess.run([oldest, "-c", "import sys; print(sys.version_info[:2])"], capture_output=True, text=True)
    assert version.stdout.strip() == "(3, 9)", version.stdout
    script = (
        "import cablebot, sys; r = cablebot.connect(sys.argv[1], lang='fr'); print(r.move_by(0, 0, 0.05)[2])\n"
        "try:\n    r.move_to(1, 1, -1)\nexcept cablebot.Refused as refused:\n    print(refused.code)"
    )
    run = subprocess.run(
        [oldest, "-c", script, sim.url], capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(PACKAGE))
    )
    assert run.returncode == 0, run.stderr
    z, code = run.stdout.split()
    assert abs(float(z) - 1.05) < 1e-3 and code == "below_floor"
