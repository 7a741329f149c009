"""Self-checks of the independent reference model (tests/reference/model.py)."""

import pathlib
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "reference"))
import model  # noqa: E402
import scenarios  # noqa: E402
from model import EULER, QUATERNION, RODRIGUES, MRP, SETS, convert  # noqa: E402

DEG = np.pi / 180.0
RNG = np.random.default_rng(20210001)
SMALL_SETS = (EULER, RODRIGUES, MRP)


def random_angles(count=20):
    """Φ = (γ, ψ, θ) with |γ| < 80°, ψ and θ in (−180°, 180°)."""
    return [np.array([RNG.uniform(-80, 80), RNG.uniform(-179, 179), RNG.uniform(-179, 179)])
            * DEG for _ in range(count)]


def random_quaternions(count=20):
    return [v / np.linalg.norm(v) for v in RNG.normal(size=(count, 4))]


def random_attitude(attitude_set):
    """A regular attitude of the set (rotation below 150°)."""
    lam = RNG.normal(size=4)
    lam /= np.linalg.norm(lam)
    lam[0] = max(abs(lam[0]), 0.3)
    lam /= np.linalg.norm(lam)
    p = convert(lam, QUATERNION, attitude_set)
    if attitude_set == EULER:
        p[0] = np.clip(p[0], -1.2, 1.2)
    return p


# ---- attitude sets -------------------------------------------------------------------

@pytest.mark.parametrize("phi", random_angles())
def test_euler_S_matches_scipy(phi):
    gamma, psi, theta = phi
    expected = Rotation.from_euler("ZXY", [theta, gamma, psi]).as_matrix().T
    np.testing.assert_allclose(model.EulerKrylov312.S(phi), expected, atol=1e-15)


@pytest.mark.parametrize("lam", random_quaternions())
def test_quaternion_S_matches_scipy(lam):
    expected = Rotation.from_quat([lam[1], lam[2], lam[3], lam[0]]).as_matrix().T
    np.testing.assert_allclose(model.Quaternion.S(lam), expected, atol=1e-15)


@pytest.mark.parametrize("lam", random_quaternions())
def test_every_set_gives_the_same_S(lam):
    S = model.Quaternion.S(lam)
    for attitude_set in (RODRIGUES, MRP, EULER):
        p = convert(lam, QUATERNION, attitude_set)
        np.testing.assert_allclose(SETS[attitude_set].S(p), S, atol=1e-13)
    sigma = convert(lam, QUATERNION, MRP)
    np.testing.assert_allclose(model.ModifiedRodrigues.S(model.ModifiedRodrigues.shadow(sigma)),
                               S, atol=1e-13)


@pytest.mark.parametrize("phi", random_angles())
def test_euler_quaternion_product_reproduces_S_and_round_trips(phi):
    lam = model.EulerKrylov312.to_quaternion(phi)
    np.testing.assert_allclose(np.linalg.norm(lam), 1.0, atol=1e-15)
    np.testing.assert_allclose(model.Quaternion.S(lam), model.EulerKrylov312.S(phi), atol=1e-15)
    np.testing.assert_allclose(convert(lam, QUATERNION, EULER), phi, atol=1e-13)
    for attitude_set in (RODRIGUES, MRP):
        p = convert(phi, EULER, attitude_set)
        np.testing.assert_allclose(convert(p, attitude_set, EULER), phi, atol=1e-12)


@pytest.mark.parametrize("lam", random_quaternions())
def test_quaternion_conversions_round_trip(lam):
    positive = lam if lam[0] >= 0 else -lam
    q = convert(lam, QUATERNION, RODRIGUES)
    np.testing.assert_allclose(q, lam[1:] / lam[0], rtol=1e-15)  # (17)
    np.testing.assert_allclose(convert(q, RODRIGUES, QUATERNION), positive, atol=1e-14)
    sigma = convert(lam, QUATERNION, MRP)
    assert sigma @ sigma <= 1.0
    np.testing.assert_allclose(convert(sigma, MRP, QUATERNION), positive, atol=1e-14)
    np.testing.assert_allclose(convert(q, RODRIGUES, MRP), sigma, atol=1e-14)
    np.testing.assert_allclose(convert(sigma, MRP, RODRIGUES), q, rtol=1e-12)


def test_mrp_of_a_large_rotation_is_the_short_representative():
    lam = np.array([np.cos(170 * DEG), *(np.sin(170 * DEG) * np.array([1, 2, 2]) / 3)])
    sigma = convert(lam, QUATERNION, MRP)  # 340° about e is −20° about e: σ = tan(−20°/4) e
    np.testing.assert_allclose(sigma, -np.tan(5 * DEG) * np.array([1, 2, 2]) / 3, atol=1e-15)


@pytest.mark.parametrize("attitude_set", SMALL_SETS)
def test_B_times_B_inv_is_identity(attitude_set):
    for _ in range(10):
        p = random_attitude(attitude_set)
        s = SETS[attitude_set]
        np.testing.assert_allclose(s.B(p) @ s.B_inv(p), np.eye(3), atol=1e-13)
        np.testing.assert_allclose(s.B_inv(p) @ s.B(p), np.eye(3), atol=1e-13)


@pytest.mark.parametrize("lam", random_quaternions(5))
def test_quaternion_B_is_orthonormal_and_matches_the_linear_form(lam):
    B = model.Quaternion.B(lam)
    np.testing.assert_allclose(B.T @ B, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(lam @ B, np.zeros(3), atol=1e-15)
    omega, omega0 = RNG.normal(size=3), RNG.normal(size=3)
    A = np.zeros((4, 4))  # (16)
    A[0, 1:], A[1:, 0] = -(omega - omega0), omega - omega0
    A[1:, 1:] = -(model.skew(omega) + model.skew(omega0))
    np.testing.assert_allclose(B @ (omega - model.Quaternion.S(lam) @ omega0), A @ lam,
                               atol=1e-14)


@pytest.mark.parametrize("attitude_set", SETS)
def test_kinematics_satisfy_the_poisson_equation(attitude_set):
    """k ṗ = B(p)[ω − S ω0] moves S(p) as Ṡ = −[ω×]S + S[ω0×]."""
    s, h = SETS[attitude_set], 1e-6
    for _ in range(5):
        p, omega, omega0 = random_attitude(attitude_set), RNG.normal(size=3), RNG.normal(size=3)
        S = s.S(p)
        p_dot = s.B(p) @ (omega - S @ omega0) / s.k
        S_dot = (s.S(p + h * p_dot) - s.S(p - h * p_dot)) / (2 * h)
        np.testing.assert_allclose(S_dot, -model.skew(omega) @ S + S @ model.skew(omega0),
                                   atol=1e-8)


@pytest.mark.parametrize("attitude_set", SETS)
def test_partials_of_B_inv_match_finite_differences(attitude_set):
    s, h = SETS[attitude_set], 1e-6
    for _ in range(5):
        p = random_attitude(attitude_set)
        partials = s.dB_inv(p)
        for i, e in enumerate(np.eye(s.size)):
            fd = (s.B_inv(p + h * e) - s.B_inv(p - h * e)) / (2 * h)
            np.testing.assert_allclose(partials[i], fd, atol=1e-9)


@pytest.mark.parametrize("attitude_set", (QUATERNION, RODRIGUES, MRP))
def test_partials_of_B_match_finite_differences(attitude_set):
    s, h = SETS[attitude_set], 1e-6
    for _ in range(5):
        p = random_attitude(attitude_set)
        partials = s.dB(p)
        for i, e in enumerate(np.eye(s.size)):
            fd = (s.B(p + h * e) - s.B(p - h * e)) / (2 * h)
            np.testing.assert_allclose(partials[i], fd, atol=1e-9)


def test_rodrigues_B_inv_dot_equals_paper_48():
    I = np.eye(3)
    for _ in range(5):
        q, q_dot = random_attitude(RODRIGUES), RNG.normal(size=3)
        L = I - model.skew(q)
        paper = -L @ (model.skew(q_dot) + np.outer(q_dot, q) + np.outer(q, q_dot)) @ L \
            / (1 + q @ q) ** 2
        np.testing.assert_allclose(model.B_inv_dot(RODRIGUES, q, q_dot), paper, atol=1e-14)


def test_mrp_B_inv_dot_equals_the_formula_of_model_md():
    for _ in range(5):
        sigma, sigma_dot = random_attitude(MRP), RNG.normal(size=3)
        d, Bt = 1 + sigma @ sigma, model.ModifiedRodrigues.B(sigma).T
        Bt_dot = (-(sigma @ sigma_dot) * np.eye(3) - model.skew(sigma_dot)
                  + np.outer(sigma_dot, sigma) + np.outer(sigma, sigma_dot))
        documented = 4 / d ** 2 * (Bt_dot - 4 * (sigma @ sigma_dot) / d * Bt)
        np.testing.assert_allclose(model.B_inv_dot(MRP, sigma, sigma_dot), documented,
                                   atol=1e-14)


# ---- controller ----------------------------------------------------------------------

def plant_parameters(attitude_set, start, omega, **changes):
    return {**scenarios.PLANT_DEFAULTS, **scenarios.matrix("J", scenarios.J_SC),
            "parameterization": attitude_set, "referenceFrame": model.ORBITAL,
            "gravityGradient": True,
            **scenarios.vector(model.OUTPUT_NAMES[attitude_set] + "_start", start),
            **scenarios.vector("omega_start", omega), **changes}


def controller_parameters(law, **changes):
    return {**scenarios.CONTROLLER_DEFAULTS, **scenarios.matrix("J", scenarios.J_SC),
            "law": law, "tau": 5.0, "referenceFrame": model.ORBITAL, "feedforward": True,
            "compensateGravityGradient": True, **changes}


PROGRAM = {"program": True, **scenarios.vector("Phi_target", np.array([5, -10, 20]) * DEG),
           **scenarios.vector("Phi_amplitude", np.array([10, 25, 15]) * DEG),
           **scenarios.vector("Phi_period", [30, 40, 20]),
           **scenarios.vector("Phi_phase", np.array([30, 90, 0]) * DEG)}
START_PHI = np.array([30.0, -40.0, 60.0]) * DEG


@pytest.mark.parametrize("law", SETS)
def test_program_derivatives_match_finite_differences(law):
    target, h = model.Target(controller_parameters(law, **PROGRAM)), 1e-4
    for t in (0.0, 3.7, 11.2):
        p_s, p_s_dot, p_s_ddot, _ = target(t)
        before, after = target(t - h), target(t + h)
        np.testing.assert_allclose((after[0] - before[0]) / (2 * h), p_s_dot, atol=1e-8)
        np.testing.assert_allclose((after[1] - before[1]) / (2 * h), p_s_ddot, atol=1e-8)


def closed_loop_solution(plant, controller, stop):
    def rhs(t, x):
        return plant.rhs(t, x, model.closed_loop_torque(plant, controller, t, x))
    return solve_ivp(rhs, (0.0, stop), plant.x0, method="DOP853", rtol=1e-12, atol=1e-14,
                     dense_output=True)


def law_at(plant, controller, t, x):
    return controller.evaluate(t, plant.attitude_in(x, controller.set_id),
                               x[plant.set.size:])


@pytest.mark.parametrize("law", SETS)
@pytest.mark.parametrize("program", (False, True))
def test_omega_c_dot_is_the_derivative_of_omega_c_along_a_trajectory(law, program):
    start = convert(START_PHI, EULER, law)
    plant = model.Plant(plant_parameters(law, start, [0.02, -0.03, 0.025]))
    controller = model.Controller(controller_parameters(law, **(PROGRAM if program else {})))
    sol, h = closed_loop_solution(plant, controller, 6.0), 1e-3
    for t in (0.5, 2.0, 5.0):
        exact = law_at(plant, controller, t, sol.sol(t))["omega_c_dot"]
        fd = (law_at(plant, controller, t + h, sol.sol(t + h))["omega_c"]
              - law_at(plant, controller, t - h, sol.sol(t - h))["omega_c"]) / (2 * h)
        np.testing.assert_allclose(exact, fd, rtol=0, atol=1e-7 * np.abs(exact).max())


def exponential_decay_run(law, feedforward, program=False):
    """Continuous closed loop started at ω(0) = ω_C(0); returns (t, V_c, V_d, τ)."""
    start = convert(START_PHI, EULER, law)
    controller = model.Controller(controller_parameters(
        law, feedforward=feedforward, **(PROGRAM if program else {})))
    probe = model.Plant(plant_parameters(law, start, [0, 0, 0]))
    omega_c0 = law_at(probe, controller, 0.0, probe.x0)["omega_c"]
    plant = model.Plant(plant_parameters(law, start, omega_c0))
    sol = closed_loop_solution(plant, controller, 3 * controller.tau)
    times = np.linspace(0.0, 3 * controller.tau, 31)
    values = [law_at(plant, controller, t, sol.sol(t)) for t in times]
    return (times, np.array([v["V_c"] for v in values]), np.array([v["V_d"] for v in values]),
            controller.tau)


@pytest.mark.parametrize("law", SMALL_SETS)
@pytest.mark.parametrize("program", (False, True))
def test_V_c_decays_exactly_exponentially_under_the_full_law(law, program):
    times, V_c, V_d, tau = exponential_decay_run(law, feedforward=True, program=program)
    np.testing.assert_allclose(V_c / V_c[0], np.exp(-times / tau), rtol=1e-8)
    assert V_d.max() < 1e-20


@pytest.mark.parametrize("law", SMALL_SETS)
def test_V_c_is_not_exponential_without_feedforward(law):
    """The check above can fail: the simplified law misses it."""
    times, V_c, _, tau = exponential_decay_run(law, feedforward=False)
    assert np.abs(V_c / V_c[0] - np.exp(-times / tau)).max() > 1e-3


@pytest.mark.parametrize("law", SETS)
def test_V_d_decays_as_exp_minus_2t_over_tau_under_the_full_law(law):
    """Errata 2: with the controller's model exact, ω − ω_C decays as exp(−t/τ), so both
    V_d (33) and its J-weighted form V_d_J (П.4), (П.7) decay as exp(−2t/τ)."""
    start = convert(START_PHI, EULER, law)
    plant = model.Plant(plant_parameters(law, start, [0.02, -0.03, 0.025]))
    controller = model.Controller(controller_parameters(law, **PROGRAM))
    sol = closed_loop_solution(plant, controller, 10.0)
    times = np.linspace(0.0, 10.0, 21)
    values = [law_at(plant, controller, t, sol.sol(t)) for t in times]
    for name in ("V_d", "V_d_J"):
        V_d = np.array([v[name] for v in values])
        np.testing.assert_allclose(V_d / V_d[0], np.exp(-2 * times / controller.tau), rtol=1e-8)


def quaternion_run(tau, program, stop):
    """The quaternion loop from 160° about e with ω(0) = ω_C(0), continuous, rtol 1e-12."""
    lam = np.array([np.cos(80 * DEG), *(np.sin(80 * DEG) * scenarios.E_AXIS)])
    controller = model.Controller(controller_parameters(
        QUATERNION, tau=tau, **(PROGRAM if program else {})))
    probe = model.Plant(plant_parameters(QUATERNION, lam, [0, 0, 0]))
    omega_c0 = law_at(probe, controller, 0.0, probe.x0)["omega_c"]
    plant = model.Plant(plant_parameters(QUATERNION, lam, omega_c0))
    return plant, controller, closed_loop_solution(plant, controller, stop)


def quaternion_lyapunov_rate(plant, controller, t, x):
    """V_C = |Λ − Λ_S|², its exact rate 2(Λ − Λ_S)ᵀ(Λ̇ − Λ̇_S) from the equations of motion,
    and (Λ − Λ_S)ᵀΛ̇_S, with Λ_S of the shortest path."""
    lam = x[:4]
    target, target_rate, _, _ = controller.target(t)
    if lam @ target < 0.0:
        target, target_rate = -target, -target_rate
    lam_dot = plant.rhs(t, x, model.closed_loop_torque(plant, controller, t, x))[:4]
    error = lam - target
    return error @ error, 2.0 * error @ (lam_dot - target_rate), error @ target_rate


def test_quaternion_V_c_follows_the_logistic_law_for_a_constant_target():
    """MODEL.md: V̇_C = −(V_C/τ)(1 − V_C/4) exactly, whose solution is the logistic
    V_C = 4 r e^(−t/τ)/(1 + r e^(−t/τ)), r = V_C(0)/(4 − V_C(0)): monotone, not e^(−t/τ)."""
    tau, stop = 5.0, 40.0
    plant, controller, sol = quaternion_run(tau, program=False, stop=stop)
    times = np.linspace(0.0, stop, 401)
    V, rate, _ = np.array([quaternion_lyapunov_rate(plant, controller, t, sol.sol(t))
                           for t in times]).T
    law = -(V / tau) * (1.0 - V / 4.0)
    assert np.max(np.abs(rate - law) / (V / tau)) < 1e-9
    r = V[0] / (4.0 - V[0])
    decay = r * np.exp(-times / tau)
    np.testing.assert_allclose(V, 4.0 * decay / (1.0 + decay), rtol=1e-9)
    assert np.all(np.diff(V) < 0.0) and V[-1] < 1e-3 * V[0]
    # and it is not the exponential of the other laws
    assert np.max(np.abs(V / V[0] - np.exp(-times / tau))) > 0.1


def test_quaternion_V_c_with_a_program_target_need_not_decrease():
    """With a program the rate gains −V_C (Λ − Λ_S)ᵀΛ̇_S (MODEL.md), of either sign: with
    τ = 20 s and the 160° start, V_C grows for a while."""
    tau, stop = 20.0, 60.0
    plant, controller, sol = quaternion_run(tau, program=True, stop=stop)
    values = np.array([quaternion_lyapunov_rate(plant, controller, t, sol.sol(t))
                       for t in np.linspace(0.0, stop, 601)])
    V, rate, drift = values.T
    law = -(V / tau) * (1.0 - V / 4.0) - V * drift
    assert np.max(np.abs(rate - law) / (V / tau)) < 1e-9
    assert rate.max() > 1e-3


def test_quaternion_law_takes_the_shortest_path():
    controller = model.Controller(controller_parameters(QUATERNION))
    lam = np.array([np.cos(10 * DEG), np.sin(10 * DEG), 0.0, 0.0])
    plus = controller.evaluate(0.0, lam, np.zeros(3))
    minus = controller.evaluate(0.0, -lam, np.zeros(3))
    np.testing.assert_allclose(plus["V_c"], minus["V_c"], rtol=1e-14)
    np.testing.assert_allclose(plus["M_c"], minus["M_c"], rtol=1e-12)
    assert plus["V_c"] < 0.1


# ---- plant and simulators ------------------------------------------------------------

def series_vector(series, name, size, k):
    return np.array([series[f"{name}[{i}]"][k] for i in range(1, size + 1)])


def test_gravity_gradient_is_the_same_motion_in_both_frames():
    """Orbital and inertial frames coincide at t = 0: same ω(t), S_inertial = S_orbital C(t)."""
    results = {}
    for frame in (model.ORBITAL, model.INERTIAL):
        plant = model.Plant(plant_parameters(QUATERNION, convert(START_PHI, EULER, QUATERNION),
                                             [0.002, -0.001, 0.003], referenceFrame=frame))
        results[frame] = model.simulate_open_loop(plant, lambda t: np.zeros(3), 50.0, 3000.0,
                                                  [0.0, 1500.0, 3000.0])
    n = model.Orbit(scenarios.PLANT_DEFAULTS).n
    orbital, inertial = results[model.ORBITAL], results[model.INERTIAL]
    for k, t in enumerate(orbital["time"]):
        np.testing.assert_allclose(series_vector(inertial, "omega", 3, k),
                                   series_vector(orbital, "omega", 3, k), rtol=1e-9, atol=1e-14)
        C = np.array([[np.cos(n * t), -np.sin(n * t), 0], [np.sin(n * t), np.cos(n * t), 0],
                      [0, 0, 1]])  # X_orbital = C X_inertial
        np.testing.assert_allclose(model.Quaternion.S(series_vector(inertial, "Lambda", 4, k)),
                                   model.Quaternion.S(series_vector(orbital, "Lambda", 4, k)) @ C,
                                   atol=1e-10)
    assert np.abs(results[model.ORBITAL]["M_g[1]"]).max() > 1e-5


def test_gravity_gradient_matches_point_masses_in_a_central_field():
    """Σ r_i × F_i over point masses (centre of mass at 0) against 3n²[s_r×]J s_r."""
    masses = RNG.uniform(1.0, 5.0, size=8)
    positions = RNG.normal(scale=3.0, size=(8, 3))
    positions -= masses @ positions / masses.sum()
    J = sum(m * (r @ r * np.eye(3) - np.outer(r, r)) for m, r in zip(masses, positions))
    orbit = model.Orbit(scenarios.PLANT_DEFAULTS)
    mu, R = scenarios.MU, scenarios.RADIUS
    for lam in random_quaternions(3):
        S = model.Quaternion.S(lam)
        s_r = S @ model.E2  # the orbital frame's y0, the radius direction
        torque = np.zeros(3)
        for m, r in zip(masses, positions):
            d = R * s_r + r  # from the Earth's centre to the mass
            torque += model.cross(r, -mu * m * d / np.linalg.norm(d) ** 3)
        expected = orbit.gravity_torque(0.0, S, J)
        np.testing.assert_allclose(torque, expected, rtol=0, atol=1e-5 * np.abs(expected).max())


def test_zero_order_hold_error_is_first_order_in_H():
    """Halving H halves the error; the Richardson extrapolation removes almost all of it."""
    scenario = scenarios.TABLE["paper-tracking"]
    plant, controller = model.Plant(scenario.plant), model.Controller(scenario.controller)
    samples = np.arange(0.0, 4.0 + 1e-9, 0.2)
    exact = model.simulate_continuous(plant, controller, 0.04, 4.0, samples)[0]["Phi[3]"]
    coarse, fine = (model.simulate_cosimulation(plant, controller, H, 4.0, samples)[0]["Phi[3]"]
                    for H in (0.04, 0.02))
    errors = np.abs(coarse - exact).max(), np.abs(fine - exact).max()
    assert 1.8 < errors[0] / errors[1] < 2.2
    assert np.abs(2 * fine - coarse - exact).max() < 0.1 * errors[1]


def test_mrp_plant_switches_to_the_shadow_set():
    sigma = np.tan(40 * DEG) * scenarios.E_AXIS
    plant = model.Plant(plant_parameters(MRP, sigma, [0.05, 0.1, 0.1], gravityGradient=False))
    series = model.simulate_open_loop(plant, lambda t: np.zeros(3), 1.0, 60.0,
                                      np.arange(0.0, 61.0))
    sigma = np.array([series[f"sigma[{i}]"] for i in (1, 2, 3)]).T
    assert np.linalg.norm(sigma, axis=1).max() <= 1.0
    assert np.linalg.norm(np.diff(sigma, axis=0), axis=1).max() > 1.5  # σ → −σ/σᵀσ


# ---- scenarios -----------------------------------------------------------------------

def test_ssp_reader(tmp_path):
    (tmp_path / "plant.ssv").write_text(
        '<?xml version="1.0"?><ssv:ParameterSet xmlns:ssv='
        '"http://ssp-standard.org/SSP1/SystemStructureParameterValues" name="plant">'
        '<ssv:Parameters><ssv:Parameter name="parameterization"><ssv:Enumeration '
        'value="mrp"/></ssv:Parameter><ssv:Parameter name="gravityGradient"><ssv:Boolean '
        'value="true"/></ssv:Parameter><ssv:Parameter name="J[1,2]"><ssv:Real value="3.5"/>'
        '</ssv:Parameter></ssv:Parameters></ssv:ParameterSet>')
    (tmp_path / "SystemStructure.ssd").write_text(
        '<?xml version="1.0"?><ssd:SystemStructureDescription xmlns:ssd='
        '"http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv='
        '"http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssc='
        '"http://ssp-standard.org/SSP1/SystemStructureCommon" name="x" version="1.0">'
        '<ssd:System name="s"><ssd:Elements>'
        '<ssd:Component name="plant" source="resources/SpacecraftPlant.fmu">'
        '<ssd:ParameterBindings><ssd:ParameterBinding source="plant.ssv"/>'
        '</ssd:ParameterBindings></ssd:Component>'
        '<ssd:Component name="controller" source="resources/AttitudeController.fmu">'
        '<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>'
        '<ssv:ParameterSet name="c"><ssv:Parameters><ssv:Parameter name="tau">'
        '<ssv:Real value="7"/></ssv:Parameter><ssv:Parameter name="law"><ssv:Integer '
        'value="3"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>'
        '</ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>'
        '</ssd:Component></ssd:Elements></ssd:System>'
        '<ssd:DefaultExperiment startTime="0" stopTime="12.5"><ssd:Annotations>'
        '<ssc:Annotation type="t"><m:M xmlns:m="urn:m" stepSize="0.25"/></ssc:Annotation>'
        '</ssd:Annotations></ssd:DefaultExperiment></ssd:SystemStructureDescription>')
    scenario = scenarios.read_ssp(tmp_path)
    assert (scenario.communication_step, scenario.stop_time) == (0.25, 12.5)
    assert scenario.plant["parameterization"] == MRP and scenario.plant["gravityGradient"]
    assert scenario.plant["J[1,2]"] == 3.5 and scenario.plant["J[1,1]"] == 1.0
    assert scenario.controller["tau"] == 7.0 and scenario.controller["law"] == RODRIGUES


@pytest.mark.parametrize("name", scenarios.NAMES)
def test_ssp_files_agree_with_the_scenario_table(name):
    if not (scenarios.SSP_DIRECTORY / name / "SystemStructure.ssd").exists():
        pytest.skip("no SSP files for this scenario")
    read, table = scenarios.load(name), scenarios.TABLE[name]
    assert read.source == "ssp"
    assert (read.communication_step, read.stop_time) == (table.communication_step,
                                                         table.stop_time)
    for role in ("plant", "controller"):
        got, expected = getattr(read, role), getattr(table, role)
        assert set(got) == set(expected)
        for key, value in expected.items():
            unused_period = key.startswith("Phi_period") and \
                expected[key.replace("period", "amplitude")] == 0.0
            if not unused_period:
                assert got[key] == pytest.approx(value, rel=1e-15, abs=1e-15), (role, key)
