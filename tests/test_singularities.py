"""Singularities in motion (docs/ROBUSTNESS.md, part 4; docs/MODEL.md,
"Singularity policy").

* Euler-Krylov angles through gamma = +-90 deg and classical Rodrigues
  parameters through a rotation of 180 deg end with fmi2Discard at the last
  good communication point: fmi2GetRealStatus(fmi2LastSuccessfulTime) is the
  failed step's start, the outputs are those before the step, a message
  names the quantity, and the run can go on from a saved state.
* The quaternion keeps unit norm to 1e-14 over 10^6 RK4 steps of a tumbling
  body.
* The switch of the modified Rodrigues parameters to their shadow set keeps
  every output continuous (Lambda up to sign, Phi modulo 2 pi, q away from
  180 deg, sigma as an attitude) and the trajectory that of the quaternion.
"""
import math

import numpy as np
import pytest

from fmu_fixtures import (Instance, fmi2Discard, fmi2Error, fmi2OK, fmi2Warning, isolated, real_outputs, vector)

PLANT, CONTROLLER = "SpacecraftPlant", "AttitudeController"
GAMMA_MAX = math.radians(89.0)
TORQUE_FREE = {"referenceFrame": 2, "gravityGradient": False}  # inertial frame, J = I (the default)
ATTITUDE = vector("Phi", 3) + vector("Lambda", 4) + vector("q", 3) + vector("sigma", 3) + vector("omega", 3)


def _rates(omega):
    return {f"omega_start[{i + 1}]": w for i, w in enumerate(omega)}


def _run_to_discard(parameterization, omega, step, limit_steps, start=None):
    """Steps the plant until a step is discarded: what happened around it."""
    fmu = Instance(PLANT)
    parameters = {"parameterization": parameterization, **TORQUE_FREE, **_rates(omega), **(start or {})}
    assert fmu.initialize(parameters) == fmi2OK, fmu.messages
    names = real_outputs(PLANT)
    time, k = 0.0, 0
    while k < limit_steps:
        before = fmu.get(names)
        status_state, saved = fmu.get_state()
        mark = fmu.mark()
        status = fmu.step(time, step)
        if status == fmi2Discard:
            after_status, after = fmu.get_reals(names)
            result = {
                "time": time, "steps": k, "before": before, "after": after, "after_status": after_status,
                "last": fmu.real_status(), "terminated": fmu.boolean_status(),
                "messages": fmu.messages_since(mark),
                "illegal_step": fmu.step(time, step / 10),  # stepFailed: no more steps ...
                "restored": fmu.set_state(saved),  # ... but the saved state restores
                "retry": fmu.step(time, step / 1e3),  # and a short step succeeds
            }
            fmu.free()
            return result
        assert status == fmi2OK, fmu.messages_since(mark)
        assert fmu.free_state(saved) == fmi2OK
        time += step
        k += 1
    fmu.free()
    raise AssertionError(f"no discard within {limit_steps} steps")


def _check_discard(result, quantity):
    assert [v.hex() for v in result["after"]] == [v.hex() for v in result["before"]], "outputs changed"
    assert result["after_status"] == fmi2OK
    assert result["last"] == (fmi2OK, result["time"]), "fmi2LastSuccessfulTime is not the step's start"
    assert result["terminated"] == (fmi2OK, 1)
    discards = [text for status, _, text in result["messages"] if status == fmi2Discard]
    assert any(text.startswith(quantity) for text in discards), discards
    assert f"fmi2DoStep: step from t = {result['time']:.6g} refused; the FMU stays at t = {result['time']:.6g}" \
        in discards
    assert result["illegal_step"] == fmi2Error
    assert result["restored"] == fmi2OK and result["retry"] == fmi2OK


# about a fixed axis n (J = I, no torque) S23 = sin(gamma) reaches 1 only when n2 = n3, hence the oblique axis
@pytest.mark.parametrize("omega, sign", [((1.0, 0.0, 0.0), 1), ((-1.0, 0.0, 0.0), -1), ((0.8, 0.3, 0.3), 1)],
                         ids=["+90deg", "-90deg", "oblique"])
def test_euler_angles_through_90_degrees_discard_at_the_last_good_point(omega, sign):
    result = isolated(_run_to_discard, 1, omega, 0.1, 100)
    _check_discard(result, "gamma = ")
    gamma_before = result["before"][real_outputs(PLANT).index("Phi[1]")]
    assert sign * gamma_before <= GAMMA_MAX and sign * gamma_before > GAMMA_MAX - 0.15
    if omega == (1.0, 0.0, 0.0):
        # gamma = t: the step [1.5, 1.6] is the one that crosses 89 deg
        assert result["steps"] == 15 and result["time"] == pytest.approx(1.5, abs=1e-12)


def test_euler_angles_one_long_step_across_90_degrees_is_discarded_as_a_whole():
    result = isolated(_run_to_discard, 1, (1.0, 0.0, 0.0), 2.0, 5)
    _check_discard(result, "gamma = ")
    assert result["time"] == 0.0  # the first (and only) step, from t = 0


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_rodrigues_through_180_degrees_discards_at_the_last_good_point(axis):
    omega = [0.0, 0.0, 0.0]
    omega[axis] = 1.0
    result = isolated(_run_to_discard, 3, omega, 0.1, 100)
    _check_discard(result, "|q| = ")
    # a rotation of t rad about a body axis: |q| = tan(t/2) passes 100 at t = 2 atan(100) = 3.1216 s
    assert result["time"] == pytest.approx(3.1, abs=1e-12)
    q = np.array(result["before"][real_outputs(PLANT).index("q[1]"):][:3])
    assert 2 * math.atan(np.linalg.norm(q)) == pytest.approx(3.1, abs=1e-5)  # the rotation angle


def test_rodrigues_discard_follows_the_q_norm_max_parameter():
    result = isolated(_run_to_discard, 3, (0.0, 1.0, 0.0), 0.1, 100, {"qNormMax": 2.0})
    _check_discard(result, "|q| = ")
    assert result["time"] == pytest.approx(2.2, abs=1e-12)  # 2 atan(2) = 2.214 rad


def _controller_singular(law, inputs, quantity):
    fmu = Instance(CONTROLLER)
    assert fmu.initialize({"law": law}) == fmi2OK
    assert fmu.step(0.0, 0.1) == fmi2OK
    names = real_outputs(CONTROLLER)
    before = fmu.get(names)
    assert fmu.set(inputs) == fmi2OK
    mark = fmu.mark()
    status, singular_outputs = fmu.get_reals(names)
    warnings = [t for s, _, t in fmu.messages_since(mark) if s == fmi2Warning]
    assert status == fmi2Warning and any(t.startswith(quantity) for t in warnings), fmu.messages_since(mark)
    assert all(math.isfinite(v) for v in singular_outputs)
    mark = fmu.mark()
    assert fmu.step(0.1, 0.1) == fmi2Discard
    discards = [t for s, _, t in fmu.messages_since(mark) if s == fmi2Discard]
    assert any(t.startswith(quantity) for t in discards), discards
    assert fmu.real_status() == (fmi2OK, 0.1)
    assert fmu.boolean_status() == (fmi2OK, 1)
    assert fmu.get(names) == singular_outputs  # the outputs of the last good point's inputs
    assert before != singular_outputs
    fmu.free()


@pytest.mark.parametrize("law, inputs, quantity", [
    (1, {"Phi[1]": 1.56}, "gamma (rad) is beyond gammaMax"),
    (1, {"Phi[1]": -math.pi / 2}, "gamma (rad) is beyond gammaMax"),
    (3, {"q[1]": 80.0, "q[2]": 80.0}, "|q| is beyond qNormMax"),
], ids=["gamma-1.56", "gamma--90deg", "q-113"])
def test_controller_measured_singular_attitude_warns_then_discards(law, inputs, quantity):
    isolated(_controller_singular, law, inputs, quantity)


def _quaternion_norm_over_a_million_steps():
    fmu = Instance(PLANT)
    inertia = {"J[1,1]": 1.0, "J[2,2]": 2.0, "J[3,3]": 3.0, "J[1,2]": 0.1, "J[2,1]": 0.1, "J[2,3]": -0.2,
               "J[3,2]": -0.2}
    omega = (0.3, 1.0, -0.4)  # near the intermediate axis: a tumbling body
    assert fmu.initialize({"parameterization": 2, **TORQUE_FREE, **inertia, **_rates(omega),
                           "internalStep": 1e-3}) == fmi2OK
    j = np.array([[1.0, 0.1, 0.0], [0.1, 2.0, -0.2], [0.0, -0.2, 3.0]])
    names = vector("Lambda", 4) + vector("omega", 3)
    worst_norm, momentum_drift = 0.0, 0.0
    h0 = np.linalg.norm(j @ np.array(omega))
    rates = []
    time = 0.0
    for k in range(1000):  # 1000 s of 1 s steps, 1000 RK4 steps each
        assert fmu.step(time, 1.0) == fmi2OK
        time = k + 1.0
        values = fmu.get(names)
        worst_norm = max(worst_norm, abs(math.sqrt(sum(x * x for x in values[:4])) - 1.0))
        w = np.array(values[4:])
        rates.append(w)
        momentum_drift = max(momentum_drift, abs(np.linalg.norm(j @ w) - h0) / h0)
    fmu.free()
    rates = np.array(rates)
    return worst_norm, momentum_drift, float(np.ptp(rates[:, 0])), float(np.ptp(rates[:, 1]))


def test_quaternion_norm_stays_one_over_a_million_internal_steps():
    worst_norm, momentum_drift, spread_x, spread_y = isolated(_quaternion_norm_over_a_million_steps, timeout=600)
    assert worst_norm <= 1e-14
    # the run is a real tumble (the rates swing) and a correct one (|J omega| is kept)
    assert spread_x > 0.3 and spread_y > 0.5
    assert momentum_drift < 1e-9


def _rotate(parameterization, omega, duration, step):
    fmu = Instance(PLANT)
    assert fmu.initialize({"parameterization": parameterization, **TORQUE_FREE, **_rates(omega)}) == fmi2OK
    rows = [fmu.get(ATTITUDE)]
    for k in range(int(round(duration / step))):
        assert fmu.step(k * step, step) == fmi2OK, fmu.messages[-2:]
        rows.append(fmu.get(ATTITUDE))
    fmu.free()
    return np.array(rows)


def _mrp_to_quaternion(sigma):
    s = np.sum(sigma * sigma, axis=1, keepdims=True)
    return np.hstack([(1 - s) / (1 + s), 2 * sigma / (1 + s)])


def _up_to_sign(a, b):
    return np.minimum(np.linalg.norm(a - b, axis=1), np.linalg.norm(a + b, axis=1))


@pytest.mark.parametrize("omega", [(0.0, 1.0, 0.0), (0.6, 0.48, -0.64)], ids=["about-y", "oblique"])
def test_mrp_shadow_switch_keeps_every_output_continuous(omega):
    step, duration = 0.01, 14.0  # a rotation of 14 rad: two switches to the shadow set
    mrp = isolated(_rotate, 4, omega, duration, step)
    quaternion = isolated(_rotate, 2, omega, duration, step)
    phi, lam, q, sigma, rate = mrp[:, 0:3], mrp[:, 3:7], mrp[:, 7:10], mrp[:, 10:13], mrp[:, 13:16]
    move = np.linalg.norm(omega) * step  # the rotation of one step, rad

    # the switch happens, twice, and keeps |sigma| <= 1
    sigma_norm = np.linalg.norm(sigma, axis=1)
    assert sigma_norm.max() <= 1.0 + 1e-12
    jumps = np.flatnonzero(np.linalg.norm(np.diff(sigma, axis=0), axis=1) > 1.0)
    assert len(jumps) == 2, jumps
    # sigma as an attitude, Lambda up to sign: continuous, including at the switches
    assert _up_to_sign(_mrp_to_quaternion(sigma[1:]), _mrp_to_quaternion(sigma[:-1])).max() < move
    assert _up_to_sign(lam[1:], lam[:-1]).max() < move
    # Phi modulo 2 pi; its rates grow as 1 / cos(gamma) (12), so the bound does too
    if omega == (0.0, 1.0, 0.0):
        assert np.abs(phi[:, 0]).max() < 1e-12
    wrapped = np.abs(np.angle(np.exp(1j * np.diff(phi, axis=0))))
    cos_gamma = np.minimum(np.cos(phi[1:, 0]), np.cos(phi[:-1, 0]))
    away = cos_gamma > math.cos(math.radians(80))
    assert away.sum() > len(away) / 2
    assert (wrapped[away].max(axis=1) * cos_gamma[away]).max() < 3 * move
    # q away from 180 deg (|q| <= 3: a rotation below 143 deg)
    calm = (np.linalg.norm(q[1:], axis=1) <= 3) & (np.linalg.norm(q[:-1], axis=1) <= 3)
    assert calm.sum() > len(q) / 2
    assert np.linalg.norm(np.diff(q, axis=0), axis=1)[calm].max() < 10 * move
    # omega: torque-free with J = I, exactly constant
    assert np.all(rate == np.array(omega))
    # the MRP trajectory is the quaternion's, across the switches
    assert _up_to_sign(lam, quaternion[:, 3:7]).max() < 1e-9
