"""What each engine does with fmi2Discard, on the gimbal-lock scenario (docs/INTEROP.md).

gimbal-lock-euler drives the measured gamma past gammaMax: in the Jacobi ordering all
three engines use, the controller's fmi2DoStep from t_d = 57.3 s returns fmi2Discard
(the project's master, run in that ordering, stops there). Up to t_d every engine must
match that master (1e-9 relative to 1 + |value|, as test_interop_engines); then:

- libcosim stops: step() returns false at t_d, the execution is in its error state and
  its last error names the step that was not completed;
- Ecos goes on as if nothing happened: the time reaches the end, the refused controller
  stays frozen (its inputs and its torque keep their values of t_d, since it is in
  stepFailed and refuses every further call) and the plant goes on under that torque;
- Maestro rolls the FMUs back and retries the step with a size of 0, which the
  controller refuses ("communicationStepSize = 0 must be > 0"), so the run fails with
  "Failed to 'doStep' on 'controller'" and its CSV ends at t_d.

A change in an engine or in the FMUs' discard makes one of these fail.
"""
from __future__ import annotations

import importlib
import json
import re
from pathlib import Path

import numpy as np
import pytest

import interop_common as ic
from orchestration import SimulationStopped, simulate

SCENARIO = "gimbal-lock-euler"
DISCARD_STEP = 573              # the step from t_d = 57.3 s, in the Jacobi ordering
STEPS = DISCARD_STEP + 7        # seven steps past it
SPEC = json.loads((Path(__file__).parents[1] / "reference" / f"{SCENARIO}_cosim_H0.1.json").read_text())
RECORD_PLANT = ic.CONNECTED + ic.TORQUE     # the plant's outputs sent on, and the torque it holds
RECORD_CONTROLLER = ic.CONNECTED + ic.TORQUE  # the controller's inputs as last set, and its torque


def instances():
    return {"plant": (ic.fmu(ic.PLANT), SPEC["parameters"]["plant"]),
            "controller": (ic.fmu(ic.CONTROLLER), SPEC["parameters"]["controller"])}


@pytest.fixture(scope="module")
def ours():
    """The project's master in the Jacobi ordering: its rows up to the discard."""
    with pytest.raises(SimulationStopped) as stopped:
        simulate(SCENARIO, ordering="jacobi", record_interval=1)
    assert stopped.value.instance == "controller" and "fmi2Discard" in str(stopped.value)
    values = stopped.value.result.values
    assert round(values["time"][-1] / ic.H) == DISCARD_STEP
    return {name: values[name] for name in values.dtype.names}


def assert_matches_ours_up_to_the_discard(engine, trajectory, ours):
    rows = int(np.count_nonzero(np.asarray(trajectory["time"]) < (DISCARD_STEP + 0.5) * ic.H))
    assert rows == DISCARD_STEP + 1, f"{engine}: {rows} rows up to t_d"
    before = {name: np.asarray(values)[:rows] for name, values in trajectory.items()}
    error, name, time = ic.max_difference(before, ours, ic.CONNECTED)
    assert error <= ic.TOL, f"{engine}: {name} differs from our master by {error:.2e} at t = {time}"


def test_libcosim_stops_at_the_discard(ours):
    libcosim = importlib.import_module("test_interop_libcosim")
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimEnums import CosimExecutionState
    from libcosimpy.CosimObserver import CosimObserver
    execution, indices, _slaves = libcosim.build(instances(), ic.closed_loop_connections())
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    references = [v.reference for v in execution.slave_variables(indices["plant"]) if v.name.decode() in ic.CONNECTED]
    names = [v.name.decode() for v in execution.slave_variables(indices["plant"]) if v.name.decode() in ic.CONNECTED]
    rows, times = [], []
    for _ in range(STEPS):
        if not execution.step():
            break
        times.append(execution.status().current_time * 1e-9)
        rows.append(observer.last_real_values(indices["plant"], references))
    status = execution.status()
    assert len(times) == DISCARD_STEP, f"libcosim made {len(times)} steps, not {DISCARD_STEP}"
    assert status.current_time * 1e-9 == pytest.approx(DISCARD_STEP * ic.H, abs=1e-9)
    assert CosimExecutionState(status.state) == CosimExecutionState.ERROR
    assert "Step not complete" in get_last_error_message()
    trajectory = {"time": np.array(times)} | {n: np.array(rows)[:, j] for j, n in enumerate(names)}
    # libcosim's observer has no row at t = 0: the steps 1 .. t_d
    error, name, time = ic.max_difference(trajectory, ours, ic.CONNECTED)
    assert error <= ic.TOL, f"libcosim: {name} differs from our master by {error:.2e} at t = {time}"


def test_ecos_goes_on_with_the_refused_controller_frozen(ours):
    ecos = importlib.import_module("test_interop_ecos")
    result = ecos.run(instances(), ic.closed_loop_connections(),
                      {"plant": RECORD_PLANT, "controller": RECORD_CONTROLLER}, STEPS)
    plant, controller = result["plant"], result["controller"]
    assert plant["time"][-1] == pytest.approx(STEPS * ic.H, abs=1e-9)  # no stop, no error
    assert_matches_ours_up_to_the_discard("ecos", plant, ours)
    after = slice(DISCARD_STEP + 1, None)
    for name in RECORD_CONTROLLER:  # frozen at t_d: inputs and torque alike
        assert np.all(controller[name][after] == controller[name][DISCARD_STEP]), name
    for name in ic.TORQUE:  # the plant holds the frozen torque ...
        assert np.all(plant[name][after] == controller[name][DISCARD_STEP]), name
    # ... and moves on: gamma grows on, past the value the controller keeps seeing
    gamma = plant["Phi[1]"]
    assert np.all(np.diff(gamma[DISCARD_STEP:]) > 0)
    assert gamma[-1] > controller["Phi[1]"][-1] + 1e-3


def test_maestro_retries_with_a_zero_step_and_fails(ours):
    maestro = importlib.import_module("test_interop_maestro")
    maestro.maestro_jar()
    with pytest.raises(AssertionError) as failed:
        maestro.run(instances(), ic.closed_loop_connections(), {"plant": ic.CONNECTED}, STEPS)
    message = str(failed.value)
    assert "maestro interpret failed" in message and "Failed to 'doStep' on 'controller'" in message
    log = Path(re.search(r"log (\S+interpret\.log)", message).group(1))
    text = log.read_text()
    assert re.search(r"'controller' DISCARDED step at sim-time: 57\.3", text), "no discard in Maestro's log"
    assert "Discard occurred! FMUs are rolled back and step-size reduced to: 0.000000" in text
    assert "fmi2DoStep: communicationStepSize = 0 must be > 0" in text  # the FMU's refusal
    table = maestro.read_outputs_csv(log.parent / "res" / "outputs.csv")
    plant = {"time": table["time"]} | {n: table[f"{{{ic.PLANT}}}.plant.{n}"] for n in ic.CONNECTED}
    assert round(plant["time"][-1] / ic.H) == DISCARD_STEP  # the CSV ends at t_d
    assert_matches_ours_up_to_the_discard("maestro", plant, ours)
