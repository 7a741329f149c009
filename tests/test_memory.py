"""Memory errors, leaks and undefined behaviour (docs/ROBUSTNESS.md, part 6).

The C harness tests/c/fmu_cycles.c dlopens each FMU binary and runs
instantiate -> initialise -> steps -> get / set / serialize state -> free
cycles of both FMUs, then every FMI function in every state and the error
paths (bad arguments, bad blobs, double frees, NULL loggers, ...):

* under valgrind memcheck, on the FMUs under test (fmus/*.fmu or
  $ATTITUDE_FMU_DIR): 0 errors, 0 bytes definitely or indirectly lost
  (--error-exitcode; the summary lines are checked as well);
* built with -fsanitize=address,undefined (the harness and the FMU binaries,
  build-asan/ or $ATTITUDE_ASAN_BUILD): no report, LeakSanitizer included;
* the libFuzzer targets (clang) replay their seed corpus once.

tests/c/fmu_me_cycles.c runs the same cycles for model exchange (an explicit Euler
importer: states, derivatives, event indicators, event mode, FMU state) and the error
paths of the model-exchange functions, under both tools.

Counts (cycles x steps) are reduced for CI and can be raised through the
environment: ROBUSTNESS_VALGRIND_CYCLES / _STEPS (default 50 x 200),
ROBUSTNESS_ASAN_CYCLES / _STEPS (default 200 x 1000). The full 1000 x 1000
run is `fmu_cycles --cycles 1000 --steps 1000 ...` (docs/ROBUSTNESS.md).

Needs (Debian 12 packages): valgrind; gcc's libasan8 and libubsan1 (with
gcc); clang and libclang-rt-14-dev for the fuzz targets. A test is skipped,
with the package named, only when its tool is missing.
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fmu_fixtures import (MODELS, REPOSITORY, build_harnesses, harness_path, staged_fmu_folders, unpacked)

VALGRIND = shutil.which("valgrind")
CLANG = shutil.which("clang")


def _count(name, default):
    return str(int(os.environ.get(name, default)))


def _has_gcc_sanitizers():
    gcc = shutil.which("gcc")
    if not gcc:
        return False
    found = [subprocess.run([gcc, f"-print-file-name={lib}"], capture_output=True, text=True).stdout.strip()
             for lib in ("libasan.so", "libubsan.so")]
    return all(os.path.isabs(path) for path in found)


def _has_libfuzzer():
    if not CLANG:
        return False
    runtime = subprocess.run([CLANG, "-print-resource-dir"], capture_output=True, text=True).stdout.strip()
    return any(name.startswith("libclang_rt.fuzzer") for _, _, files in os.walk(runtime) for name in files)


@pytest.fixture(scope="module")
def plain_build():
    return build_harnesses("plain")


@pytest.fixture(scope="module")
def fmu_folders():
    """The unpacked FMUs under test."""
    return [str(unpacked(model)) for model in MODELS]


def _valgrind(command, log):
    return subprocess.run(
        [VALGRIND, "--tool=memcheck", "--error-exitcode=99", "--leak-check=full",
         "--errors-for-leak-kinds=definite,indirect", "--show-leak-kinds=definite,indirect",
         "--track-origins=yes", f"--log-file={log}", *command],
        capture_output=True, text=True, timeout=600, env={**os.environ, "FMU_LOADER_NO_DLCLOSE": "1"})


def _valgrind_summary(log):
    text = open(log).read()
    errors = re.search(r"ERROR SUMMARY: (\d+) errors", text)
    definitely = re.search(r"definitely lost: ([\d,]+) bytes", text)
    indirectly = re.search(r"indirectly lost: ([\d,]+) bytes", text)
    return text, errors, definitely, indirectly


# the cycle harnesses and what each reports after "N cycles x M steps" of a model
CYCLE_HARNESSES = {"fmu_cycles": "every function in every state + error paths",   # co-simulation
                   "fmu_me_cycles": "error paths"}                                 # model exchange


@pytest.mark.skipif(not VALGRIND, reason="valgrind is not installed (Debian: apt-get install valgrind)")
@pytest.mark.parametrize("harness", CYCLE_HARNESSES)
def test_cycles_under_valgrind_memcheck(plain_build, fmu_folders, tmp_path, harness):
    cycles, steps = _count("ROBUSTNESS_VALGRIND_CYCLES", 50), _count("ROBUSTNESS_VALGRIND_STEPS", 200)
    log = tmp_path / "memcheck.log"
    run = _valgrind([str(harness_path(plain_build, harness)), "--cycles", cycles, "--steps", steps,
                     *fmu_folders], log)
    text, errors, definitely, indirectly = _valgrind_summary(log)
    assert run.returncode == 0, f"{run.stdout}\n{run.stderr}\n{text[-4000:]}"
    for model in MODELS:
        assert f"{harness}: {model}: {cycles} cycles x {steps} steps + {CYCLE_HARNESSES[harness]}: OK" in run.stdout
    assert f"{harness}: 0 failure(s)" in run.stdout
    assert errors and errors.group(1) == "0", text[-4000:]
    # no leak at all ("All heap blocks were freed"), or none definitely / indirectly lost
    assert "All heap blocks were freed" in text or (
        definitely and definitely.group(1) == "0" and indirectly and indirectly.group(1) == "0"), text[-4000:]


@pytest.mark.skipif(not VALGRIND, reason="valgrind is not installed (Debian: apt-get install valgrind)")
def test_threads_under_valgrind_memcheck(plain_build, fmu_folders, tmp_path):
    log = tmp_path / "memcheck-threads.log"
    run = _valgrind([str(harness_path(plain_build, "fmu_threads")), "--threads", "4", "--steps", "100",
                     "--rounds", "1", *fmu_folders], log)
    text, errors, _, _ = _valgrind_summary(log)
    assert run.returncode == 0, f"{run.stdout}\n{run.stderr}\n{text[-4000:]}"
    assert errors and errors.group(1) == "0"
    assert "All heap blocks were freed" in text or "definitely lost: 0 bytes" in text


@pytest.fixture(scope="module")
def asan_build():
    if not _has_gcc_sanitizers():
        pytest.skip("gcc's sanitizer runtimes are missing (Debian: apt-get install gcc, which brings "
                    "libasan8 and libubsan1)")
    return build_harnesses("asan")


ASAN_ENVIRONMENT = {
    "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=1:halt_on_error=1:detect_stack_use_after_return=1:"
                    "strict_string_checks=1:check_initialization_order=1",
    "UBSAN_OPTIONS": "print_stacktrace=1:halt_on_error=1",
}


@pytest.mark.parametrize("harness", CYCLE_HARNESSES)
def test_cycles_under_address_and_undefined_behaviour_sanitizers(asan_build, harness):
    cycles, steps = _count("ROBUSTNESS_ASAN_CYCLES", 200), _count("ROBUSTNESS_ASAN_STEPS", 1000)
    run = subprocess.run([str(harness_path(asan_build, harness)), "--cycles", cycles, "--steps", steps,
                          *staged_fmu_folders(asan_build)],
                         capture_output=True, text=True, timeout=900, env={**os.environ, **ASAN_ENVIRONMENT})
    report = run.stdout + run.stderr
    assert run.returncode == 0, report[-6000:]
    assert "ERROR: AddressSanitizer" not in report and "ERROR: LeakSanitizer" not in report
    assert "runtime error" not in report  # UBSan
    for model in MODELS:
        assert f"{harness}: {model}: {cycles} cycles x {steps} steps + {CYCLE_HARNESSES[harness]}: OK" in run.stdout


def test_threads_under_address_and_undefined_behaviour_sanitizers(asan_build):
    run = subprocess.run([str(harness_path(asan_build, "fmu_threads")), "--threads", "8", "--steps", "500",
                          *staged_fmu_folders(asan_build)],
                         capture_output=True, text=True, timeout=600, env={**os.environ, **ASAN_ENVIRONMENT})
    report = run.stdout + run.stderr
    assert run.returncode == 0, report[-6000:]
    assert "runtime error" not in report and "Sanitizer" not in report
    assert run.stdout.count("bit-identical to the serial runs") == 3


def test_the_asan_build_is_instrumented(asan_build):
    """The sanitizer run proves something only if the FMU binaries are instrumented."""
    for folder in staged_fmu_folders(asan_build):
        binary = next((Path(folder) / "binaries" / "linux64").glob("*.so"))
        libraries = subprocess.run(["ldd", str(binary)], capture_output=True, text=True).stdout
        assert "libasan" in libraries and "libubsan" in libraries, libraries


@pytest.mark.skipif(not _has_libfuzzer(), reason="clang or its libFuzzer runtime is missing "
                                                  "(Debian: apt-get install clang libclang-rt-14-dev)")
@pytest.mark.parametrize("target", ["fuzz_state", "fuzz_calls"])
def test_fuzz_targets_replay_their_corpus(target):
    folder = build_harnesses("fuzz", targets=(target,))
    corpus = REPOSITORY / "tests" / "c" / "corpus" / target
    seeds = sorted(corpus.iterdir())
    assert len(seeds) >= 10
    run = subprocess.run([str(harness_path(folder, target)), "-runs=0", str(corpus)], capture_output=True,
                         text=True, timeout=300, env={**os.environ, **ASAN_ENVIRONMENT})
    assert run.returncode == 0, run.stderr[-6000:]
    assert re.search(r"INITED.*corp: \d+", run.stderr), run.stderr[-2000:]


@pytest.mark.skipif(not _has_libfuzzer(), reason="clang or its libFuzzer runtime is missing "
                                                  "(Debian: apt-get install clang libclang-rt-14-dev)")
def test_fuzz_smoke_run_finds_nothing():
    """The CI smoke run of both fuzz targets (scripts/run-fuzz.sh, 20 s each): no crash,
    leak, invariant violation or timeout."""
    run = subprocess.run(["bash", str(REPOSITORY / "scripts" / "run-fuzz.sh"), "20"], capture_output=True,
                         text=True, timeout=900, env={**os.environ, "PYTHON": sys.executable})
    assert run.returncode == 0, (run.stdout + run.stderr)[-6000:]
    assert len(re.findall(r": OK, \d+ executions in \d+ s, .* 0 crashes", run.stdout)) == 2, run.stdout[-3000:]
