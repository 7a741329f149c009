"""The FMU Compliance Checker (modelica-tools/FMUComplianceChecker on FMI Library 2.0.3)
on every FMU, co-simulation and model exchange: its XML checks and its simulation, with
0 warnings and 0 errors from the FMU and from the checker.

Runs when the environment variable FMUCHECK names the checker's binary
(fmuCheck.linux64), skipped otherwise.
"""
import os
import re
import subprocess
from pathlib import Path

import pytest

from orchestration.fmus import fmu_path

CHECKER = os.environ.get("FMUCHECK")
MODELS = ("SpacecraftPlant", "AttitudeController", "AttitudeLoop")

pytestmark = pytest.mark.skipif(not (CHECKER and os.access(CHECKER, os.X_OK)),
                                reason="FMUCHECK does not name the FMU Compliance Checker's binary")


@pytest.mark.parametrize("kind", ["cs", "me"])
@pytest.mark.parametrize("model", MODELS)
def test_compliance_checker_finds_nothing(model, kind, tmp_path):
    run = subprocess.run([CHECKER, "-k", kind, "-l", "4", "-o", str(tmp_path / "result.csv"),
                          "-e", str(tmp_path / "log.txt"), "-t", str(tmp_path), str(fmu_path(model))],
                         capture_output=True, text=True, timeout=300)
    report = run.stdout + (tmp_path / "log.txt").read_text()
    assert run.returncode == 0, report
    assert re.search(r"FMU reported:\s+0 warning\(s\) and error\(s\)", report), report
    assert re.search(r"Checker reported:\s+0 Warning\(s\)\s+0 Error\(s\)", report), report
    assert "Simulation finished successfully" in report, report
    rows = Path(tmp_path / "result.csv").read_text().splitlines()
    assert len(rows) > 100  # the simulation's output, a row per output point
