"""The closed loop (plant + controller under the fmpy master) against the independent
reference model of tests/reference/ and against the analytic properties of the law.

- At the scenario's step H the FMUs reproduce the ideal co-simulation (torque sampled
  and held at each communication point, plant solved exactly) to 1e-8 rad.
- Against the continuous closed loop the error shrinks about linearly with H.
- Full law with omega(0) = omega_c(0): V_c(t) = V_c(0) exp(-t/tau) (32), (42) for the angle,
  Rodrigues and MRP laws; V_d(t) = V_d(0) exp(-2t/tau) (errata 2) from any omega(0);
  the quaternion law's V_c decreases monotonically.
- The appendix run: the simplified law tracks with a small steady error, the full law's
  error vanishes but for the sampling, both as the reference model says."""
import json
from pathlib import Path

import numpy as np
import pytest
from fmpy.util import read_csv
from scipy.spatial.transform import Rotation

from orchestration import SimulationStopped, load_scenario, simulate

REFERENCE = Path(__file__).parent / "reference"
SCENARIOS = ["paper-tracking", "paper-tracking-full", "problem1-euler", "problem2-rodrigues",
             "problem2-quaternion", "problem2-mrp", "gimbal-lock-euler", "gimbal-lock-quaternion"]
TAU = {"problem1-euler": 20.0, "problem2-rodrigues": 20.0, "problem2-mrp": 20.0, "problem2-quaternion": 20.0}


def reference(name):
    return read_csv(REFERENCE / f"{name}.csv"), json.loads((REFERENCE / f"{name}.json").read_text())


def run(scenario, **options):
    """The recorded values, also when the run ends early with a discard."""
    try:
        return simulate(scenario, **options).values
    except SimulationStopped as stopped:
        return stopped.result.values


def completed_run(scenario, stop_time=None, **options):
    """The recorded values of a run that must reach its stop time: a discard fails the test."""
    values = simulate(scenario, stop_time=stop_time, **options).values
    expected = load_scenario(scenario).stop_time if stop_time is None else stop_time
    assert values["time"][-1] == pytest.approx(expected, abs=1e-9), "the run stopped early"
    return values


def quaternions(values):
    return np.column_stack([values[f"Lambda[{i}]"] for i in range(1, 5)])


def attitude_error(values, expected):
    """Rotation angle (rad) between the attitudes of two runs sampled at the same times."""
    a, b = quaternions(values), quaternions(expected)
    to_rotation = lambda lam: Rotation.from_quat(lam[:, [1, 2, 3, 0]])  # noqa: E731
    return (to_rotation(a) * to_rotation(b).inv()).magnitude()


def cosimulation_at(scenario, step):
    """Our co-simulation at `step`, sampled like the reference (every 0.1 s)."""
    every = max(1, round(0.1 / step))
    return run(scenario, step_size=step, record_interval=every)


def at_times(values, times):
    """The rows of `values` at `times` (each a recorded communication point)."""
    rows = np.searchsorted(values["time"], np.asarray(times) - 1e-9)
    assert np.all(rows < len(values)), "the run must reach every reference time"
    assert np.allclose(values["time"][rows], times, rtol=0, atol=1e-9)
    return values[rows]


def ideal_file(scenario, step):
    return f"{scenario}_cosim_H{step:g}"


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_cosimulation_matches_the_ideal_cosimulation(scenario):
    expected, spec = reference(ideal_file(scenario, {"paper-tracking": 0.01, "paper-tracking-full": 0.01}.get(scenario, 0.1)))
    values = cosimulation_at(scenario, spec["communicationStep"])
    assert values["time"][-1] == pytest.approx(expected["time"][-1], abs=1e-9), "the runs must end together"
    assert np.max(attitude_error(at_times(values, expected["time"]), expected)) < 1e-8


@pytest.mark.parametrize("scenario, step", [("paper-tracking", 0.01), ("problem1-euler", 0.1)])
def test_error_against_the_continuous_loop_shrinks_linearly_with_the_step(scenario, step):
    continuous, _ = reference(f"{scenario}_continuous")
    errors = []
    for h in (step, step / 2, step / 4):
        values = cosimulation_at(scenario, h)
        ideal, _ = reference(ideal_file(scenario, h))
        assert np.max(attitude_error(at_times(values, ideal["time"]), ideal)) < 1e-8
        errors.append(np.max(attitude_error(at_times(values, continuous["time"]), continuous)))
    ratios = errors[0] / errors[1], errors[1] / errors[2]
    assert all(1.7 < ratio < 2.3 for ratio in ratios), (errors, ratios)


def required_rate_at_start(scenario):
    first = completed_run(scenario, stop_time=0.01, step_size=0.01, record_interval=1)[0]
    return np.array([first[f"omega_c[{i}]"] for i in range(1, 4)])


def starting_at(rate):
    return {f"plant.omega_start[{i}]": float(rate[i - 1]) for i in range(1, 4)}


SMALL_STEP = 2e-4  # s: the zero-order hold's departure from the law is O(H)


@pytest.mark.parametrize("scenario", ["problem1-euler", "problem2-rodrigues", "problem2-mrp"])
def test_kinematic_lyapunov_function_decays_exactly_exponentially(scenario):
    tau = TAU[scenario]
    values = completed_run(scenario, stop_time=tau, step_size=SMALL_STEP, record_interval=500,
                           parameters=starting_at(required_rate_at_start(scenario)))
    decay = values["V_c"] / values["V_c"][0]
    assert np.max(np.abs(decay / np.exp(-values["time"] / tau) - 1.0)) < 1e-6


@pytest.mark.parametrize("scenario", ["problem1-euler", "problem2-rodrigues", "problem2-quaternion", "problem2-mrp"])
def test_dynamic_lyapunov_function_decays_at_twice_the_rate(scenario):
    tau = TAU[scenario]
    rate = required_rate_at_start(scenario) + [0.01, -0.005, 0.008]
    values = completed_run(scenario, stop_time=tau, step_size=SMALL_STEP, record_interval=500,
                           parameters=starting_at(rate))
    decay = values["V_d"] / values["V_d"][0]
    assert np.max(np.abs(decay / np.exp(-2.0 * values["time"] / tau) - 1.0)) < 1e-4


def test_quaternion_kinematic_lyapunov_function_decreases_monotonically():
    scenario = "problem2-quaternion"
    values = completed_run(scenario, step_size=0.01, record_interval=10,
                           parameters=starting_at(required_rate_at_start(scenario)))
    assert values["V_c"][0] > 1.0  # 160 deg away
    above_rounding = values["V_c"][:-1] > 1e-24  # |Lambda - Lambda_S| above 1e-12
    assert np.count_nonzero(above_rounding) > 1000
    assert np.all(np.diff(values["V_c"])[above_rounding] < 0.0)


def steady_tracking_error(values, start=100.0):
    """Largest |Phi - Phi_s| (rad) after the initial transient."""
    late = values["time"] >= start
    return max(np.max(np.abs(values[f"Phi[{i}]"][late] - values[f"Phi_s[{i}]"][late])) for i in range(1, 4))


def test_appendix_run_tracks_as_the_reference_model_says():
    expected_simplified_run = reference("paper-tracking_cosim_H0.01")[0]
    expected_full_run = reference("paper-tracking-full_cosim_H0.01")[0]
    simplified = at_times(cosimulation_at("paper-tracking", 0.01), expected_simplified_run["time"])
    full = at_times(cosimulation_at("paper-tracking-full", 0.01), expected_full_run["time"])
    expected_simplified = steady_tracking_error(expected_simplified_run)
    expected_full = steady_tracking_error(expected_full_run)
    continuous_full = steady_tracking_error(reference("paper-tracking-full_continuous")[0])
    assert steady_tracking_error(simplified) == pytest.approx(expected_simplified, rel=1e-6)
    assert steady_tracking_error(full) == pytest.approx(expected_full, rel=1e-3)
    # the simplified law's error is small against the program's 25 deg, the full law's
    # is only the sampling's and vanishes in the continuous loop
    assert expected_simplified < np.radians(0.05)
    assert steady_tracking_error(full) < 1e-2 * steady_tracking_error(simplified)
    assert continuous_full < 1e-9


def test_gimbal_lock_stops_the_angle_law_cleanly_but_not_the_quaternion_law():
    with pytest.raises(SimulationStopped) as stopped:
        simulate("gimbal-lock-euler")
    assert stopped.value.instance == "controller"
    assert "gammaMax" in str(stopped.value)
    _, spec = reference("gimbal-lock-euler_cosim_H0.1")
    assert stopped.value.result.values["time"][-1] == pytest.approx(spec["refusalTime"], abs=1e-9)
    assert simulate("gimbal-lock-quaternion").values["attitudeError"][-1] < np.radians(0.1)
