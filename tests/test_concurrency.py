"""Concurrency (docs/ROBUSTNESS.md, part 8): N instances stepped from N
threads give bit-identical results to the same runs made one after the other.

* Python threads: ctypes releases the GIL for the duration of every FMI
  call, so the FMU code really runs in parallel (the logger callback takes
  the GIL back);
* the C harness tests/c/fmu_threads.c with pthreads (8 threads per FMU, then
  32 threads of all four at once: plant, controller, the loop in both flavours),
  and the same harness under valgrind's
  helgrind, which reports any data race between the instances.
"""
import shutil
import subprocess
import threading

import pytest

from fmu_fixtures import (ALL_FMUS, LOOPS, MODELS, Instance, build_harnesses, fmi2OK, fmi2Warning, harness_path,
                          is_loop, isolated, real_outputs, unpacked)

PLANT, CONTROLLER = MODELS
THREADS, STEPS, STEP = 8, 300, 0.02


def _variant(model, j):
    if is_loop(model):  # both parts' variants, prefixed, and one or two sub-steps
        return ({f"plant.{k}": v for k, v in _variant(PLANT, j).items()}
                | {f"controller.{k}": v for k, v in _variant(CONTROLLER, j).items()}
                | {"loopStep": STEP / (1 + j % 2)})
    if model == PLANT:
        return {"parameterization": 1 + j % 4, "referenceFrame": 1 + (j // 4) % 2, "omega_start[1]": 0.01 * j,
                "omega_start[3]": -0.02, "J[1,1]": 2.0 + j, "internalStep": 2e-3}
    return {"law": 1 + j % 4, "program": j % 2 == 0, "Phi_amplitude[2]": 0.3, "Phi_period[2]": 30.0 + j,
            "tau": 0.5 + 0.1 * j}


def _run(model, j, barrier=None):
    fmu = Instance(model, name=f"thread{j}", logging_on=j % 2 == 0)
    if barrier:
        barrier.wait()
    assert fmu.initialize(_variant(model, j)) in (fmi2OK, fmi2Warning), fmu.messages
    names = real_outputs(model)
    rows = []
    for k in range(STEPS):
        if model == PLANT:
            assert fmu.set({"M_c[1]": 0.01 * ((k * 7 + j) % 5 - 2), "M_c[2]": 0.002 * j}) == fmi2OK
        elif model == CONTROLLER:
            assert fmu.set({"Phi[1]": 0.01 * k * STEP, "omega[2]": 0.001 * j, "Lambda[1]": 1.0,
                            "q[3]": 0.01, "sigma[1]": -0.01}) == fmi2OK
        assert fmu.step(k * STEP, STEP) == fmi2OK, fmu.messages[-2:]
        rows.append([v.hex() for v in fmu.get(names)])
    fmu.free()
    return rows


def _threads_against_serial(models):
    jobs = [(model, j) for model in models for j in range(THREADS)]
    serial = {job: _run(*job) for job in jobs}
    results, errors = {}, []
    barrier = threading.Barrier(len(jobs))

    def work(job):
        try:
            results[job] = _run(*job, barrier=barrier)
        except BaseException as error:  # noqa: BLE001 (reported below)
            errors.append((job, error))

    threads = [threading.Thread(target=work, args=(job,)) for job in jobs]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors, errors
    return [job for job in jobs if results[job] != serial[job]], len(jobs)


@pytest.mark.parametrize("models", [(PLANT,), (CONTROLLER,), LOOPS, ALL_FMUS],
                         ids=["plant", "controller", "loop-both-flavours", "all"])
def test_python_threads_give_the_serial_results(models):
    mismatched, n = isolated(_threads_against_serial, models, timeout=300)
    assert n == THREADS * len(models)
    assert mismatched == []


@pytest.fixture(scope="module")
def harness():
    return harness_path(build_harnesses("plain"), "fmu_threads")


def test_pthreads_give_the_serial_results(harness):
    run = subprocess.run([str(harness), "--threads", "8", "--steps", "1000", "--rounds", "3",
                          *[str(unpacked(m)) for m in ALL_FMUS]], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.count("bit-identical to the serial runs") == len(ALL_FMUS) + 1, run.stdout


@pytest.mark.skipif(not shutil.which("valgrind"), reason="valgrind is not installed (Debian: apt-get install valgrind)")
def test_no_data_race_under_helgrind(harness, tmp_path):
    log = tmp_path / "helgrind.log"
    run = subprocess.run(["valgrind", "--tool=helgrind", "--error-exitcode=98", f"--log-file={log}", str(harness),
                          "--threads", "4", "--steps", "50", "--rounds", "1",
                          *[str(unpacked(m)) for m in ALL_FMUS]], capture_output=True, text=True, timeout=600)
    text = log.read_text()
    assert run.returncode == 0, text[-6000:]
    assert "ERROR SUMMARY: 0 errors" in text
    assert run.stdout.count("bit-identical to the serial runs") == len(ALL_FMUS) + 1
