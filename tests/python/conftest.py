# The pytest suite of the Python package (docs/python.md): run by ./test.sh after ctest, as
#   PYTHONPATH=build/python /usr/bin/python3 -m pytest -q tests/python
# OMNISIM_BUILD_DIR names another build tree (default: build/ of this checkout).
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("OMNISIM_BUILD_DIR", ROOT / "build")).resolve()
DATA = pathlib.Path(__file__).resolve().parent / "data"

if str(BUILD / "python") not in sys.path:
    sys.path.insert(0, str(BUILD / "python"))


@pytest.fixture
def omnisim_cli():
    """Runs build/omnisim with the arguments; returns the CompletedProcess (never raises)."""

    def run(*args, cwd=ROOT):
        return subprocess.run([str(BUILD / "omnisim"), *map(str, args)], cwd=cwd,
                              capture_output=True, text=True, timeout=600)

    return run
