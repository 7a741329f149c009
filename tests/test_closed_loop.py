"""The closed loop (plant + controller under the fmpy master) against the independent
reference model of tests/reference/ and against the analytic properties of the law.

- At the scenario's step H the FMUs reproduce the ideal co-simulation (torque sampled
  and held at each communication point, plant solved exactly) to 1e-8 rad.
- Against the continuous closed loop the error shrinks about linearly with H.
- Full law with omega(0) = omega_c(0): V_c(t) = V_c(0) exp(-t/tau) (32), (42) for the angle,
  Rodrigues and MRP laws; V_d and V_d_J decay as exp(-2t/tau) (errata 2) from any omega(0);
  the quaternion law's V_c follows the logistic of dV_c/dt = -(V_c/tau)(1 - V_c/4) and
  decreases monotonically.
- The appendix run: the simplified law tracks with a small steady error, 2 tau^2 Omega^2 A
  per angle, the full law's error vanishes but for the sampling, both as the reference
  model says."""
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
def test_dynamic_lyapunov_functions_decay_at_twice_the_rate(scenario):
    """V_d (33) and its J-weighted form V_d_J (P.4), each as the output defines it, both
    decay as exp(-2t/tau) ((36), (46), (P.7) with errata 2)."""
    tau = TAU[scenario]
    rate = required_rate_at_start(scenario) + [0.01, -0.005, 0.008]
    result = simulate(scenario, stop_time=tau, step_size=SMALL_STEP, record_interval=500,
                      parameters=starting_at(rate))
    values = result.values
    assert values["time"][-1] == pytest.approx(tau, abs=1e-9), "the run stopped early"
    inertia = np.array([[result.parameters[f"controller.J[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
    rate_error = (np.column_stack([values[f"omega[{i}]"] for i in (1, 2, 3)])
                  - np.column_stack([values[f"omega_c[{i}]"] for i in (1, 2, 3)]))
    np.testing.assert_allclose(values["V_d"], 0.5 * np.einsum("ti,ti->t", rate_error, rate_error), rtol=1e-12)
    np.testing.assert_allclose(values["V_d_J"], 0.5 * np.einsum("ti,ij,tj->t", rate_error, inertia, rate_error),
                               rtol=1e-12)
    for name in ("V_d", "V_d_J"):
        decay = values[name] / values[name][0]
        assert np.max(np.abs(decay / np.exp(-2.0 * values["time"] / tau) - 1.0)) < 1e-4, name


def logistic(v0, time, tau):
    """The solution of dV/dt = -(V/tau)(1 - V/4) from V(0) = v0."""
    decay = v0 / (4.0 - v0) * np.exp(-time / tau)
    return 4.0 * decay / (1.0 + decay)


def test_quaternion_kinematic_lyapunov_function_follows_the_logistic_law():
    """Full quaternion law, constant target, omega(0) = omega_c(0): dV_c/dt = -(V_c/tau)(1 - V_c/4)
    (docs/MODEL.md), so V_c(t) is the logistic. The FMUs carry the zero-order hold's error,
    O(H): measured 3.69e-3 H relative over 2 tau, halving with H to 1e-5, so the Richardson
    extrapolation 2 V_c(H/2) - V_c(H) removes it (2.4e-11 left at H = 1e-3) and meets 1e-9."""
    scenario = "problem2-quaternion"
    tau = TAU[scenario]
    start = starting_at(required_rate_at_start(scenario))
    coarse, fine = (completed_run(scenario, stop_time=2.0 * tau, step_size=step, record_interval=round(0.5 / step),
                        parameters=start) for step in (1e-3, 5e-4))
    assert np.array_equal(coarse["time"], fine["time"])
    expected = logistic(fine["V_c"][0], fine["time"], tau)
    errors = [np.max(np.abs(values["V_c"] / expected - 1.0)) for values in (coarse, fine)]
    assert 1.98 < errors[0] / errors[1] < 2.02, errors
    extrapolated = 2.0 * fine["V_c"] - coarse["V_c"]
    assert np.max(np.abs(extrapolated / expected - 1.0)) < 1e-9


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


def test_simplified_law_lags_the_program_by_the_linearised_amount():
    """Simplified law (domega_c/dt = 0), J = I, omega0 = 0: tau domega/dt + omega = omega_c and
    omega_c = B^-1 [dPhi_S/dt - (Phi - Phi_S)/(2 tau)]. Per angle, linearised, the error e = Phi - Phi_S
    obeys tau e'' + e' + e/(2 tau) = -tau Phi_S'', so for a sine of amplitude A and frequency
    Omega (tau Omega = 0.03) its steady amplitude is 2 tau^2 Omega^2 A: 0.0296 deg for theta and
    0.0123 deg for psi (docs/MODEL.md). The neglected terms are of relative order
    (tau Omega)^2 ~ 1e-3; the run at H = 0.01 s agrees to about 1e-4. The constant gamma_S
    lags only through the coupling B dB^-1/dt: 2 tau^2 cos(gamma) dpsi_S/dt dtheta_S/dt."""
    tau, late = 0.5, 100.0
    values = cosimulation_at("paper-tracking", 0.01)
    steady = values["time"] >= late
    time = values["time"][steady]

    def lag(index):
        return np.degrees(np.max(np.abs(values[f"Phi[{index}]"][steady] - values[f"Phi_s[{index}]"][steady])))

    program = {2: (25.0, 200.0, np.pi / 2), 3: (15.0, 100.0, 0.0)}  # psi, theta: A (deg), T (s), phase
    for index, (amplitude, period, _) in program.items():
        assert lag(index) == pytest.approx(2.0 * tau ** 2 * (2.0 * np.pi / period) ** 2 * amplitude, rel=0.02)
    psi_rate, theta_rate = (np.radians(a) * 2 * np.pi / T * np.cos(2 * np.pi * time / T + phase)
                            for a, T, phase in program.values())
    coupling = 2.0 * tau ** 2 * np.cos(np.radians(5.0)) * np.max(np.abs(psi_rate * theta_rate))
    assert lag(1) == pytest.approx(np.degrees(coupling), rel=0.02)


def test_gimbal_lock_stops_the_angle_law_cleanly_but_not_the_quaternion_law():
    with pytest.raises(SimulationStopped) as stopped:
        simulate("gimbal-lock-euler")
    assert stopped.value.instance == "controller"
    assert "gammaMax" in str(stopped.value)
    _, spec = reference("gimbal-lock-euler_cosim_H0.1")
    assert stopped.value.result.values["time"][-1] == pytest.approx(spec["refusalTime"], abs=1e-9)
    assert simulate("gimbal-lock-quaternion").values["attitudeError"][-1] < np.radians(0.1)
