"""Input and output derivatives of co-simulation (FMI 2.0 4.2.1), against the independent
reference model of tests/reference/ (never the C sources):

- the controller's dM_c/dt and domega_c/dt at t_k are the derivatives of its M_c and
  omega_c along the continuous closed loop (a fourth-order central difference of the
  reference's law along the reference's trajectory): all four laws, full and simplified
  feed-forward, a constant and a program target, to 1e-6 relative;
- the plant's output derivatives are those of its outputs along its motion;
- over a step, the plant applies M_c + dM_c/dt (t - t_k); the derivative holds for one
  step, and a derivative of 0, or none, is the zero-order hold to the bit;
- both calls are refused, with a message, in the wrong state, for a variable without a
  derivative and for an order other than 1."""
import ctypes
import pathlib
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmu_fixtures import Instance, fmi2Error, fmi2OK, vr_array
from single_fmu import vector

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "reference"))
import model  # noqa: E402
import scenarios  # noqa: E402

PLANT, CONTROLLER = "SpacecraftPlant", "AttitudeController"
SETS = {1: "Phi", 2: "Lambda", 3: "q", 4: "sigma"}
PLANT_OUTPUTS = vector("Phi", 3) + vector("Lambda", 4) + vector("q", 3) + vector("sigma", 3) + \
    vector("omega", 3) + vector("M_g", 3)


def output_derivatives(fmu, names, order=1):
    values = (ctypes.c_double * len(names))()
    status = fmu.dll.fmi2GetRealOutputDerivatives(fmu.c, vr_array([fmu.vr(n) for n in names]), len(names),
                                                  (ctypes.c_int * len(names))(*[order] * len(names)), values)
    return status, np.array(values)


def set_input_derivatives(fmu, names, values, order=1):
    return fmu.dll.fmi2SetRealInputDerivatives(fmu.c, vr_array([fmu.vr(n) for n in names]), len(names),
                                               (ctypes.c_int * len(names))(*[order] * len(names)),
                                               (ctypes.c_double * len(names))(*values))


def flat(values):
    """{name[i]: v_i} of the reference's {name: array} (scalars as they are)."""
    out = {}
    for name, value in values.items():
        if np.ndim(value) == 0:
            out[name] = float(value)
        else:
            out.update({f"{name}[{i}]": float(v) for i, v in enumerate(value, start=1)})
    return out


# (scenario, time of the check): a program target without gravity gradient, and a constant
# target with the gravity gradient modelled and compensated
CASES = {"program": ("paper-tracking", 3.0), "constant": ("problem2-quaternion", 40.0)}


def closed_loop_case(target, law, feedforward):
    name, t1 = CASES[target]
    scenario = scenarios.load(name)
    plant_parameters = dict(scenario.plant)
    controller_parameters = {**scenario.controller, "law": law, "feedforward": feedforward}
    plant = model.Plant(plant_parameters)
    controller = model.Controller(controller_parameters)
    return plant, controller, plant_parameters, controller_parameters, t1


def trajectory(plant, controller, t1, h):
    """The continuous closed loop of the reference model at t1 + (-2, -1, 0, 1, 2) h."""
    def rhs(t, x):
        return plant.rhs(t, x, model.closed_loop_torque(plant, controller, t, x))
    times = t1 + h * np.arange(-2, 3)
    solution = solve_ivp(rhs, (0.0, times[-1]), plant.x0, method="DOP853", rtol=1e-13, atol=1e-15,
                         t_eval=times)
    return dict(zip(times, solution.y.T))


@pytest.mark.parametrize("target", ["program", "constant"])
@pytest.mark.parametrize("feedforward", [True, False], ids=["full", "simplified"])
@pytest.mark.parametrize("law", [1, 2, 3, 4], ids=SETS.values())
def test_controller_output_derivatives_are_those_along_the_closed_loop(target, feedforward, law):
    plant, controller, _, parameters, t1 = closed_loop_case(target, law, feedforward)
    h = 1e-3
    states = trajectory(plant, controller, t1, h)
    times = sorted(states)

    def law_at(name):
        values = [controller.evaluate(t, plant.attitude_in(states[t], law), states[t][plant.set.size:])[name]
                  for t in times]
        return (values[0] - 8 * values[1] + 8 * values[3] - values[4]) / (12 * h)

    fmu = Instance(CONTROLLER)
    inputs = flat({k: v for k, v in plant.outputs(t1, states[times[2]]).items() if k != "M_g"})
    assert fmu.initialize({**parameters, **inputs}, start=t1) <= 1
    status, rates = output_derivatives(fmu, vector("M_c", 3) + vector("omega_c", 3))
    assert status == fmi2OK, fmu.messages
    for name, rate in (("M_c", rates[:3]), ("omega_c", rates[3:])):
        expected = law_at(name)
        assert np.linalg.norm(rate - expected) <= 1e-6 * np.linalg.norm(expected), (name, rate, expected)
    fmu.free()


@pytest.mark.parametrize("scenario, t1", [("problem2-mrp", 40.0), ("paper-tracking", 3.0)])
@pytest.mark.parametrize("frame", [1, 2], ids=["orbital", "inertial"])
def test_plant_output_derivatives_are_those_along_its_motion(scenario, t1, frame):
    parameters = {**scenarios.load(scenario).plant, "referenceFrame": frame, "gravityGradient": True}
    plant = model.Plant(parameters)
    torque = np.array([0.02, -0.01, 0.015])
    h = 1e-3
    times = t1 + h * np.arange(-2, 3)
    solution = solve_ivp(lambda t, x: plant.rhs(t, x, torque), (0.0, times[-1]), plant.x0, method="DOP853",
                         rtol=1e-13, atol=1e-15, t_eval=times)
    outputs = [flat(plant.outputs(t, x)) for t, x in zip(times, solution.y.T)]
    expected = np.array([(outputs[0][name] - 8 * outputs[1][name] + 8 * outputs[3][name] - outputs[4][name])
                         / (12 * h) for name in PLANT_OUTPUTS])
    start = flat({f"{SETS[plant.set_id]}_start": plant.attitude(solution.y.T[2]),
                  "omega_start": solution.y.T[2][plant.set.size:]})
    fmu = Instance(PLANT)
    assert fmu.initialize({**parameters, **start, **flat({"M_c": torque})}, start=t1) <= 1
    status, rates = output_derivatives(fmu, PLANT_OUTPUTS)
    assert status == fmi2OK, fmu.messages
    scale = np.maximum(np.abs(expected), 1e-9)
    assert np.all(np.abs(rates - expected) <= 1e-6 * scale + 1e-12), list(zip(PLANT_OUTPUTS, rates, expected))
    fmu.free()


PLANT_PARAMETERS = {"omega_start[1]": 0.05, "omega_start[3]": -0.02, "parameterization": 2, "gravityGradient": True,
                    "internalStep": 1e-3}


def _plant():
    fmu = Instance(PLANT)
    assert fmu.initialize(PLANT_PARAMETERS) == fmi2OK
    return fmu


TORQUE = vector("M_c", 3)


def test_plant_interpolates_the_torque_over_a_step():
    """M_c(t) = M_c + dM_c/dt (t - t_k) over [t_k, t_k + H], against the reference plant
    under that torque; the next step without a call holds M_c again."""
    torque, slope, step = np.array([0.3, -0.2, 0.1]), np.array([0.5, 0.4, -0.6]), 0.5
    reference = model.Plant({**scenarios.PLANT_DEFAULTS, **PLANT_PARAMETERS})
    expected = solve_ivp(lambda t, x: reference.rhs(t, x, torque + slope * t), (0.0, step), reference.x0,
                         method="DOP853", rtol=1e-13, atol=1e-15).y[:, -1]
    fmu = _plant()
    assert fmu.set_reals(TORQUE, torque) == fmi2OK
    assert set_input_derivatives(fmu, TORQUE, slope) == fmi2OK
    assert fmu.step(0.0, step) == fmi2OK
    omega = fmu.get(vector("omega", 3))
    assert np.max(np.abs(omega - expected[4:])) < 1e-9
    held = solve_ivp(lambda t, x: reference.rhs(t, x, torque), (step, 2 * step), expected, method="DOP853",
                     rtol=1e-13, atol=1e-15).y[:, -1]
    assert fmu.step(step, step) == fmi2OK
    assert np.max(np.abs(fmu.get(vector("omega", 3)) - held[4:])) < 1e-9
    fmu.free()


def test_a_zero_derivative_or_none_is_the_hold_to_the_bit():
    outputs = vector("Lambda", 4) + vector("omega", 3)
    runs = []
    for zero_derivative in (False, True):
        fmu = _plant()
        for k in range(20):
            assert fmu.set_reals(TORQUE, [0.01 * k, -0.02, 0.03]) == fmi2OK
            if zero_derivative:
                assert set_input_derivatives(fmu, TORQUE, [0.0, 0.0, 0.0]) == fmi2OK
            assert fmu.step(0.1 * k, 0.1) == fmi2OK
        runs.append(fmu.get(outputs))
        fmu.free()
    assert np.array_equal(runs[0], runs[1])


def _refusal(model_name, call, expected_text, initialize=True):
    fmu = Instance(model_name)
    if initialize:
        assert fmu.initialize() == fmi2OK
    else:
        assert fmu.setup() == fmi2OK and fmu.enter() == fmi2OK
    mark = fmu.mark()
    assert call(fmu) == fmi2Error
    assert any(expected_text in text for text in fmu.errors_since(mark)), fmu.messages
    fmu.free()


@pytest.mark.parametrize("call, expected", [
    (lambda f: output_derivatives(f, ["V_c"])[0], "V_c (value reference"),
    (lambda f: output_derivatives(f, ["M_c[1]"], order=2)[0], "order 2 for M_c[1]"),
    (lambda f: output_derivatives(f, ["M_c[1]"], order=0)[0], "order 0 for M_c[1]"),
    (lambda f: set_input_derivatives(f, ["omega[1]"], [1.0]), "omega[1] (value reference"),
])
def test_controller_refuses_derivatives_it_does_not_have(call, expected):
    _refusal(CONTROLLER, call, expected)


@pytest.mark.parametrize("call, expected", [
    (lambda f: set_input_derivatives(f, ["M_c[2]"], [1.0], order=2), "order 2 for M_c[2]"),
    (lambda f: set_input_derivatives(f, ["M_c[2]"], [float("nan")]), "M_c[2] = nan is not a finite number"),
    (lambda f: set_input_derivatives(f, ["mu"], [1.0]), "mu (value reference"),
    (lambda f: output_derivatives(f, ["M_c[1]"])[0], "M_c[1] (value reference"),
])
def test_plant_refuses_derivatives_it_does_not_have(call, expected):
    _refusal(PLANT, call, expected)


def test_output_derivatives_are_refused_in_initialization_mode():
    _refusal(CONTROLLER, lambda f: output_derivatives(f, ["M_c[1]"])[0],
             "fmi2GetRealOutputDerivatives: illegal call in state initializationMode", initialize=False)
