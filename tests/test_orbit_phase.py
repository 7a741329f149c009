"""The orbit phase in the inertial frame (docs/MODEL.md, "Gravity-gradient torque").

The radius direction is r(t) = (sin nt, cos nt, 0) in inertial axes with t the FMU's
absolute time, so a run that starts at startTime t0 starts at the orbit phase n t0. The
plant, the controller (its gravity-gradient compensation) and AttitudeLoop, each started
at t0, against the independent reference model (tests/reference/model.py) with the orbit
at phase n t0, and, as the negative control, against the same model at phase 0."""
import json
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from single_fmu import SingleFmu, vector, vector_values

REFERENCE = Path(__file__).parent / "reference"
sys.path.insert(0, str(REFERENCE))
import model  # noqa: E402
import scenarios  # noqa: E402

START = 1500.0  # s: the orbit phase n t0 is 95 deg (n = 1.107e-3 rad/s)
PLANT_CASE = "open_gravity_gradient_quaternion_inertial"  # a tumble under the gravity gradient


def rotation_angle(a, b):
    """Rotation angle (rad) between the quaternions (scalar first) of the rows of a and b."""
    def rotation(lam):
        return Rotation.from_quat(np.asarray(lam)[:, [1, 2, 3, 0]])
    return (rotation(a) * rotation(b).inv()).magnitude()


def test_plant_started_at_t0_is_at_the_orbit_phase_n_t0():
    parameters = json.loads((REFERENCE / f"{PLANT_CASE}.json").read_text())["parameters"]["plant"]
    parameters.pop("internalStep")  # the FMU's default
    step, steps, every = 1.0, 600, 60
    fmu = SingleFmu("SpacecraftPlant")
    fmu.initialize(parameters, start_time=START)
    outputs = vector("Lambda", 4) + vector("omega", 3) + vector("M_g", 3)
    times = START + step * np.arange(0, steps + 1, every)
    samples = []
    for k in range(steps + 1):
        if k % every == 0:
            samples.append(fmu.get(outputs))
        if k < steps:
            fmu.step(START + k * step, step)
    fmu.close()
    samples = np.array(samples)

    plant = model.Plant(parameters)

    def exact(t0):
        """The plant solved from its start state at time t0 (orbit phase n t0), M_c = 0."""
        solution = solve_ivp(lambda t, x: plant.rhs(t, x, np.zeros(3)), (t0, t0 + steps * step),
                             plant.x0, method="DOP853", rtol=model.RTOL, atol=model.ATOL,
                             t_eval=times - START + t0)
        return solution.y.T

    at_phase, at_zero = exact(START), exact(0.0)
    assert np.max(rotation_angle(samples[:, :4], at_phase[:, :4])) < 1e-9
    assert np.max(np.abs(samples[:, 4:7] - at_phase[:, 4:])) < 1e-10
    # M_g output: the torque at phase n t for the FMU's own attitude
    expected_torque = np.array([plant.gravity_torque(t, x) for t, x in zip(times, samples[:, :7])])
    np.testing.assert_allclose(samples[:, 7:], expected_torque, rtol=0,
                               atol=1e-12 * np.abs(expected_torque).max())
    # the phase matters: started at phase 0 the same plant moves elsewhere
    assert np.max(rotation_angle(samples[:, :4], at_zero[:, :4])) > 1e-3


def closed_loop_parameters():
    """problem2-quaternion (160 deg slew, gravity gradient compensated) in the inertial frame."""
    scenario = scenarios.load("problem2-quaternion")
    return ({**scenario.plant, "referenceFrame": model.INERTIAL},
            {**scenario.controller, "referenceFrame": model.INERTIAL})


def test_controller_compensates_the_gravity_gradient_at_the_orbit_phase_n_t0():
    plant_parameters, controller_parameters = closed_loop_parameters()
    controller = model.Controller(controller_parameters)
    fmu = SingleFmu("AttitudeController")
    fmu.initialize(controller_parameters, start_time=START)
    rng = np.random.default_rng(15)
    step, errors, phase_effects = 7.0, [], []
    for k in range(5):
        time = START + k * step
        lam = rng.normal(size=4)
        lam /= np.linalg.norm(lam)
        omega = rng.uniform(-0.02, 0.02, size=3)
        fmu.set({**vector_values("Lambda", lam), **vector_values("omega", omega)})
        torque = fmu.get(vector("M_c", 3))
        expected = controller.evaluate(time, lam, omega)["M_c"]
        at_zero = controller.evaluate(time - START, lam, omega)["M_c"]
        errors.append(np.max(np.abs(torque - expected)) / np.max(np.abs(expected)))
        phase_effects.append(np.max(np.abs(torque - at_zero)) / np.max(np.abs(expected)))
        fmu.step(time, step)
    fmu.close()
    assert max(errors) < 1e-12
    assert min(phase_effects) > 1e-4  # the compensated M_g is a visible part of M_c


def test_attitude_loop_started_at_t0_matches_the_reference_at_the_orbit_phase_n_t0():
    """AttitudeLoop (loopStep = H) from t0 against the reference's ideal co-simulation from t0
    (M_c sampled and held over each step, plant solved exactly). The reference whose
    controller compensates at phase 0 instead of n t0 moves elsewhere."""
    plant_parameters, controller_parameters = closed_loop_parameters()
    H, steps = 0.5, 200
    fmu = SingleFmu("AttitudeLoop")
    fmu.initialize({"loopStep": H, **{f"plant.{k}": v for k, v in plant_parameters.items()},
                    **{f"controller.{k}": v for k, v in controller_parameters.items()}},
                   start_time=START)
    for k in range(steps):
        fmu.step(START + k * H, H)
    lam = fmu.get(vector("plant.Lambda", 4))
    fmu.close()

    plant, controller = model.Plant(plant_parameters), model.Controller(controller_parameters)

    def ideal_cosimulation(controller_clock):
        x = plant.x0.copy()
        for k in range(steps):
            t = START + k * H
            x = plant.step(t, t + H, x, model.closed_loop_torque(plant, controller, controller_clock(t), x))
        return x[:4]

    same_phase = ideal_cosimulation(lambda t: t)
    phase_zero_controller = ideal_cosimulation(lambda t: t - START)
    assert rotation_angle([lam], [same_phase])[0] < 1e-9
    assert rotation_angle([lam], [phase_zero_controller])[0] > 1e-4
