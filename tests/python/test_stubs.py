"""The checked-in stub python/robodyn/_core.pyi is what pybind11-stubgen makes of the built module.

After a change to the bindings, regenerate it (from outside the source tree) with
    pybind11-stubgen robodyn._core -o <repo>/python --exit-code
"""

import subprocess
import sys
from pathlib import Path

CHECKED_IN = Path(__file__).resolve().parents[2] / "python" / "robodyn" / "_core.pyi"


def test_checked_in_stub_matches_the_built_module(tmp_path):
    command = [sys.executable, "-m", "pybind11_stubgen", "robodyn._core", "-o", str(tmp_path), "--exit-code"]
    run = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    generated = (tmp_path / "robodyn" / "_core.pyi").read_text()
    assert generated == CHECKED_IN.read_text(), (
        f"{CHECKED_IN} is stale: regenerate it with `pybind11-stubgen robodyn._core -o {CHECKED_IN.parents[1]}`"
    )
