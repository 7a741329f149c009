"""Memory errors, leaks and undefined behaviour of the FMI 3.0 editions
(docs/ROBUSTNESS.md, part 6): tests/c/fmu3_cycles.c runs co-simulation and
model-exchange cycles of each 3.0 FMU (whole arrays in and out, an output array's
derivatives, FMU state taken, serialized, restored and freed) and refused calls,
under valgrind memcheck on the FMUs under test and built with
-fsanitize=address,undefined (harness and FMU binaries, build-asan/). Counts:
ROBUSTNESS_VALGRIND_CYCLES / _STEPS (default 10 x 200), ROBUSTNESS_ASAN_CYCLES /
_STEPS (default 50 x 500)."""
import os
import subprocess

import pytest

from fmu3_fixtures import description3, unpacked3
from fmu_fixtures import build_harnesses, harness_path
from orchestration.fmus import FMUS
from test_memory import ASAN_ENVIRONMENT, VALGRIND, _count, _has_gcc_sanitizers, _valgrind, _valgrind_summary

# per FMU: the parameter array read and written in initialization, the input set and the output (one with a
# derivative) read with its derivatives each step
ARRAYS = {"SpacecraftPlant": ("J", "M_c", "Lambda"), "AttitudeController": ("J", "Phi", "M_c"),
          "AttitudeLoop": ("plant.J", None, "plant.Lambda")}


def harness_arguments(model, folder):
    d = description3(model)

    def ref(name):
        return "-" if name is None else f"{d.variables[name].vr}:{d.variables[name].size}"

    return [str(folder), d.identifier, d.token, *map(ref, ARRAYS[model])]


@pytest.mark.skipif(not VALGRIND, reason="valgrind is not installed (Debian: apt-get install valgrind)")
@pytest.mark.parametrize("model", FMUS)
def test_fmi3_cycles_under_valgrind_memcheck(model, tmp_path):
    build = build_harnesses("plain", targets=("fmu3_cycles",))
    cycles, steps = _count("ROBUSTNESS_VALGRIND_CYCLES", 10), _count("ROBUSTNESS_VALGRIND_STEPS", 200)
    log = tmp_path / "memcheck.log"
    run = _valgrind([str(harness_path(build, "fmu3_cycles")), "--cycles", cycles, "--steps", steps,
                     *harness_arguments(model, unpacked3(model))], log)
    text, errors, definitely, indirectly = _valgrind_summary(log)
    assert run.returncode == 0, f"{run.stdout}\n{run.stderr}\n{text[-4000:]}"
    assert f"{model}: {cycles} cycles x {steps} steps, CS and ME: 0 failures" in run.stdout
    assert errors and errors.group(1) == "0", text[-4000:]
    assert "All heap blocks were freed" in text or (
        definitely and definitely.group(1) == "0" and indirectly and indirectly.group(1) == "0"), text[-4000:]


@pytest.mark.parametrize("model", FMUS)
def test_fmi3_cycles_under_address_and_undefined_behaviour_sanitizers(model):
    if not _has_gcc_sanitizers():
        pytest.skip("gcc's sanitizer runtimes are missing (Debian: apt-get install gcc)")
    build = build_harnesses("asan", targets=("fmu3_cycles",))
    cycles, steps = _count("ROBUSTNESS_ASAN_CYCLES", 50), _count("ROBUSTNESS_ASAN_STEPS", 500)
    run = subprocess.run([str(harness_path(build, "fmu3_cycles")), "--cycles", cycles, "--steps", steps,
                          *harness_arguments(model, build / model / "fmu3")],
                         capture_output=True, text=True, timeout=600, env={**os.environ, **ASAN_ENVIRONMENT})
    assert run.returncode == 0, f"{run.stdout}\n{run.stderr[-4000:]}"
    assert f"{model}: {cycles} cycles x {steps} steps, CS and ME: 0 failures" in run.stdout
    assert "ERROR: AddressSanitizer" not in run.stderr and "runtime error" not in run.stderr
