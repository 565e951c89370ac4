# SPDX-License-Identifier: MIT
"""StiffnessSwitching from Python: Dormand-Prince 5(4) until its stiffness test fires, then
the BDF. Checked against SciPy's Radau at a tight tolerance on a stiff problem, and against
DormandPrince54 bit for bit where the problem never turns stiff or before the switch."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import nldyn

MU = 1000.0


def van_der_pol(t, x):
    return np.array([x[1], MU * (1.0 - x[0] ** 2) * x[1] - x[0]])


def van_der_pol_jacobian(t, x):
    return np.array([[0.0, 1.0], [-2.0 * MU * x[0] * x[1] - 1.0, MU * (1.0 - x[0] ** 2)]])


X0 = [2.0, 0.0]
T1 = 3000.0  # past the first fast transition (near t = 807)


T_EVAL = np.linspace(0.0, T1, 61)


@pytest.fixture(scope="module")
def radau_reference():
    """SciPy's Radau with the exact Jacobian at rtol = atol = 1e-12: the reference."""
    sol = solve_ivp(van_der_pol, (0.0, T1), X0, method="Radau", jac=van_der_pol_jacobian,
                    rtol=1e-12, atol=1e-12, t_eval=T_EVAL)
    assert sol.success
    return sol.y.T


def test_stiffness_switching_is_listed_by_its_cpp_name():
    assert "StiffnessSwitching" in nldyn.methods()


@pytest.mark.parametrize("tolerance", [1e-5, 1e-7])
def test_van_der_pol_stiff_run_switches_and_agrees_with_radau(tolerance, radau_reference):
    t_eval = T_EVAL
    expected = radau_reference
    result = nldyn.integrate("StiffnessSwitching", van_der_pol, X0, (0.0, T1), rtol=tolerance,
                             atol=tolerance, t_eval=t_eval, jacobian=van_der_pol_jacobian)
    assert result.status == nldyn.IntegrationStatus.success
    np.testing.assert_array_equal(result.times, t_eval)
    # The switch: the stiffness test fired early in the slow phase, and the BDF (the only
    # part that evaluates and factorises the Jacobian) took over from there.
    assert result.probably_stiff_at is not None
    assert 0.0 < result.probably_stiff_at < 10.0
    stats = result.statistics
    assert stats.jacobian_evaluations > 0 and stats.lu_factorizations > 0
    assert stats.finite_difference_jacobians == 0  # the given jacobian was used
    # Dormand-Prince 5(4) alone stays on its stability bound (h ~ 3.3/|lambda|, lambda ~ -mu
    # ... -2 mu * x0^2) and needs far more steps; the composite's are the BDF's.
    assert stats.accepted_steps < 20000
    # Global error against the reference, relative to the tolerance asked. The BDF holds its
    # local error at the tolerance; over the run the two fast transitions (near t = 807 and
    # t = 2420) turn a small error in their timing into a large state error, so a BDF's global
    # error here is some 100-600 tol (SciPy's BDF measured 203 and 234 at these tolerances;
    # Radau's 0.3). The yardstick is therefore SciPy's BDF at the same tolerance: within a
    # small factor of it, where a wrong switch (a lost step, a stale Jacobian, the explicit
    # method's state handed over wrongly) misses by orders of magnitude.
    scale = np.max(np.abs(expected), axis=0)

    def relative_error(states):
        return np.max(np.abs(states - expected) / (tolerance * (1.0 + scale)))

    error = relative_error(result.states)
    scipy_bdf = solve_ivp(van_der_pol, (0.0, T1), X0, method="BDF", jac=van_der_pol_jacobian,
                          rtol=tolerance, atol=tolerance, t_eval=t_eval)
    assert scipy_bdf.success
    scipy_error = relative_error(scipy_bdf.y.T)
    assert error < 3.0 * scipy_error, (error, scipy_error)
    assert error < 1000.0, error
    # And of the accuracy of nldyn's BDF run alone from the start (measured 0.97x-1.15x).
    bdf = nldyn.integrate("Bdf", van_der_pol, X0, (0.0, T1), rtol=tolerance, atol=tolerance,
                          t_eval=t_eval, jacobian=van_der_pol_jacobian)
    assert error < 2.0 * relative_error(bdf.states), (error, relative_error(bdf.states))


def test_before_the_switch_the_run_is_dormand_prince_54_step_for_step():
    options = dict(rtol=1e-6, atol=1e-6, record_steps=True, jacobian=van_der_pol_jacobian)
    switching = nldyn.integrate("StiffnessSwitching", van_der_pol, X0, (0.0, 50.0), **options)
    explicit = nldyn.integrate("DormandPrince54", van_der_pol, X0, (0.0, 50.0), **options)
    assert switching.status == nldyn.IntegrationStatus.success
    switch = switching.probably_stiff_at
    assert switch is not None and switch == explicit.probably_stiff_at
    before = switching.times <= switch
    assert before.sum() > 10
    np.testing.assert_array_equal(switching.times[before], explicit.times[: before.sum()])
    np.testing.assert_array_equal(switching.states[before], explicit.states[: before.sum()])
    # After the switch the steps differ: far fewer than the explicit method's.
    assert switching.statistics.accepted_steps < explicit.statistics.accepted_steps / 2


def test_a_problem_that_never_turns_stiff_is_dormand_prince_54_bit_for_bit():
    pendulum = nldyn.Pendulum(b=0.1)
    options = dict(rtol=1e-8, atol=1e-8, t_eval=np.linspace(0.0, 20.0, 21))
    switching = nldyn.integrate("StiffnessSwitching", pendulum, [2.5, 0.0], (0.0, 20.0), **options)
    explicit = nldyn.integrate("DormandPrince54", pendulum, [2.5, 0.0], (0.0, 20.0), **options)
    assert switching.probably_stiff_at is None and explicit.probably_stiff_at is None
    np.testing.assert_array_equal(switching.states, explicit.states)
    assert switching.x.tolist() == explicit.x.tolist()
    assert switching.statistics.rhs_evaluations == explicit.statistics.rhs_evaluations
    assert switching.statistics.jacobian_evaluations == 0
    assert switching.statistics.lu_factorizations == 0


def test_stiff_built_in_model_under_the_composite():
    # A built-in stiff linear oscillator in C++ with its analytic Jacobian: Duffing without
    # the cubic term, m = 1, c = 10001, k = 10000, eigenvalues -1 and -10000. The slow mode's
    # decay over 10 s against SciPy's Radau.
    c, k = 10001.0, 10000.0
    rhs = lambda t, x: [x[1], -c * x[1] - k * x[0]]  # noqa: E731
    t_eval = np.linspace(0.0, 10.0, 21)
    expected = solve_ivp(rhs, (0.0, 10.0), [1.0, 0.0], method="Radau", rtol=1e-12, atol=1e-14,
                         t_eval=t_eval).y.T
    model = nldyn.Duffing(mass=1.0, damping=c, stiffness=k, nonlinearity=0.0)
    tolerance = 1e-7
    result = nldyn.integrate("StiffnessSwitching", model, [1.0, 0.0], (0.0, 10.0),
                             rtol=tolerance, atol=tolerance, t_eval=t_eval)
    assert result.status == nldyn.IntegrationStatus.success
    assert result.probably_stiff_at is not None and result.probably_stiff_at < 1.0
    assert result.statistics.jacobian_evaluations > 0
    explicit = nldyn.integrate("DormandPrince54", model, [1.0, 0.0], (0.0, 10.0),
                               rtol=tolerance, atol=tolerance)
    assert result.statistics.accepted_steps < explicit.statistics.accepted_steps / 10
    error = np.max(np.abs(result.states - expected) / (tolerance * (1.0 + np.abs(expected))))
    assert error < 50.0, error
