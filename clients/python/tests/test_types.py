"""The package is typed (py.typed): mypy --strict finds nothing in it, so a student's editor can trust its hints."""

import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]


def test_mypy_strict_finds_nothing_in_the_package():
    checked = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "cablebot"],
        cwd=PACKAGE, capture_output=True, text=True,
    )
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert (PACKAGE / "cablebot" / "py.typed").is_file()
