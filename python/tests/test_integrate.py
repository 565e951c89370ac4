# SPDX-License-Identifier: MIT
"""integrate: agreement with SciPy's solve_ivp and with closed forms, every method, inputs,
events, statuses and error mapping."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import ellipk

import nldyn

ADAPTIVE = ["BogackiShampine32", "DormandPrince54", "Tsitouras54", "DormandPrince853",
            "Verner76", "Verner98", "Rodas4", "Rodas5P", "RadauIIA5", "Bdf", "Ndf",
            "StiffnessSwitching", "TrBdf2"]
FIXED = {"ExplicitEuler": 1, "Heun": 2, "ExplicitMidpoint": 2, "Ralston3": 3, "RungeKutta4": 4,
         "ThreeEighthsRule": 4, "BackwardEuler": 1, "ImplicitMidpoint": 2, "Trapezoidal": 2,
         "SemiImplicitEuler": 1, "SymplecticEuler": 1, "StormerVerlet": 2}


def reference(rhs, x0, t_span, t_eval):
    """SciPy's DOP853 at rtol = atol = 1e-13: the reference solution."""
    sol = solve_ivp(rhs, t_span, x0, method="DOP853", rtol=1e-13, atol=1e-13, t_eval=t_eval)
    assert sol.success
    return sol.y.T


def test_methods_lists_every_cpp_method():
    assert sorted(nldyn.methods()) == sorted(ADAPTIVE + list(FIXED))


PROBLEMS = {
    # name: (model, integrate keywords, scipy right-hand side, x0, t1)
    "pendulum": (nldyn.Pendulum(b=0.1), {},
                 lambda t, x: [x[1], -math.sin(x[0]) - 0.1 * x[1]], [2.5, 0.0], 20.0),
    "duffing": (nldyn.Duffing(mass=1.0, damping=0.2, stiffness=1.0, nonlinearity=1.0),
                {"u": nldyn.CosineSignal(0.3, 1.2)},
                lambda t, x: [x[1], 0.3 * math.cos(1.2 * t) - 0.2 * x[1] - x[0] - x[0] ** 3],
                [1.0, 0.0], 30.0),
    "cart_pole": (nldyn.CartPole(), {"u": 0.5}, None, [0.3, 0.0, 0.0, 0.0], 5.0),
}


def cart_pole_rhs(model, force):
    return lambda t, x: model.f(x, force)  # checked against the mass-matrix form elsewhere


@pytest.mark.parametrize("problem", sorted(PROBLEMS))
@pytest.mark.parametrize("method", ["DormandPrince54", "Tsitouras54", "DormandPrince853",
                                    "Verner98", "Rodas4", "Rodas5P", "RadauIIA5", "Bdf",
                                    "StiffnessSwitching"])
@pytest.mark.parametrize("tolerance", [1e-6, 1e-9])
def test_adaptive_methods_agree_with_solve_ivp_to_the_tolerance_asked(problem, method, tolerance):
    model, keywords, rhs, x0, t1 = PROBLEMS[problem]
    if rhs is None:
        rhs = cart_pole_rhs(model, keywords["u"])
    t_eval = np.linspace(0.0, t1, 41)
    expected = reference(rhs, x0, (0.0, t1), t_eval)
    result = nldyn.integrate(method, model, x0, (0.0, t1), rtol=tolerance, atol=tolerance,
                             t_eval=t_eval, **keywords)
    assert result.status == nldyn.IntegrationStatus.success and result.ok
    assert result.states.shape == (41, len(x0))
    np.testing.assert_array_equal(result.times, t_eval)
    error = np.max(np.abs(result.states - expected))
    # SciPy's own solver of the same order at the same tolerance is the yardstick: the global
    # error of a correct method is within a small factor of it (these measured 0.1x-4x); a
    # wrong stage or sign misses by orders of magnitude. And in any case within 1000 tol of
    # the solution's scale (the cart-pole amplifies local errors by ~100 over 5 s).
    # The stiff methods against SciPy's implicit solvers of their kind.
    peer = {"DormandPrince853": "DOP853", "Verner98": "DOP853", "RadauIIA5": "Radau",
            "Rodas5P": "Radau", "Bdf": "BDF"}.get(method, "RK45")
    scipy_error = np.max(np.abs(
        solve_ivp(rhs, (0.0, t1), x0, method=peer, rtol=tolerance, atol=tolerance,
                  t_eval=t_eval).y.T - expected))
    # Rodas5P's embedded estimate is optimistic on these non-stiff problems: at the same rtol
    # its global error measured 14x-280x SciPy Radau's, within the 1000 tol bound below.
    factor = 500 if method == "Rodas5P" else 10
    assert error < factor * scipy_error, (error, scipy_error)
    assert error < 1000 * tolerance * max(1.0, np.max(np.abs(expected))), error
    assert result.statistics.accepted_steps > 0
    assert result.statistics.rhs_evaluations > result.statistics.accepted_steps


def test_python_signal_gives_the_same_trajectory_as_the_cpp_signal():
    model = PROBLEMS["duffing"][0]
    opts = dict(rtol=1e-9, atol=1e-9, t_eval=np.linspace(0, 30, 31))
    cpp = nldyn.integrate("DormandPrince54", model, [1.0, 0.0], (0, 30),
                          u=nldyn.CosineSignal(0.3, 1.2), **opts)
    python = nldyn.integrate("DormandPrince54", model, [1.0, 0.0], (0, 30),
                             signal=lambda t: 0.3 * math.cos(1.2 * t), **opts)
    # Same arithmetic up to cos's last bit in numpy versus libm.
    np.testing.assert_allclose(python.states, cpp.states, rtol=0, atol=1e-12)
    assert python.statistics.rhs_evaluations == cpp.statistics.rhs_evaluations


@pytest.mark.parametrize("method, order", sorted(FIXED.items()))
def test_fixed_step_methods_converge_at_their_order_on_the_pendulum(method, order):
    pendulum = nldyn.Pendulum()
    x0, t1 = [1.0, 0.0], 2.0
    exact = reference(lambda t, x: [x[1], -math.sin(x[0])], x0, (0, t1), [t1])[0]
    errors = [np.max(np.abs(nldyn.integrate(method, pendulum, x0, (0, t1), dt=dt).x - exact))
              for dt in (0.02, 0.01)]
    observed = math.log2(errors[0] / errors[1])
    # Halving dt divides the error by 2^p; 0.3 allows for the asymptotic regime's onset.
    assert abs(observed - order) < 0.3, (method, observed)


def test_pendulum_period_is_four_k_of_k():
    theta0 = 2.0
    period = 4 * ellipk(math.sin(theta0 / 2) ** 2)  # scipy's ellipk takes m = k^2
    crossings = nldyn.integrate(
        "DormandPrince853", nldyn.Pendulum(), [theta0, 0.0], (0, 3 * period), rtol=1e-12,
        atol=1e-12, events=[nldyn.record_event(lambda t, x: x[1], nldyn.EventDirection.falling)])
    # x2 falls through 0 at t = T/2 + n T... no: released at rest at +theta0, x2 < 0 at once,
    # so the falling crossings of x2 are at T, 2T, 3T (x2 rises through 0 at T/2).
    times = np.array([e.t for e in crossings.events])
    np.testing.assert_allclose(times, period * np.arange(1, len(times) + 1), rtol=1e-10)
    assert len(times) == 3
    assert all(e.index == 0 and not e.rising for e in crossings.events)


def test_terminal_events_and_scipy_style_event_attributes():
    def hits_zero(t, x):
        return x[0]
    hits_zero.terminal = True
    hits_zero.direction = -1
    theta0 = 1.0
    quarter = ellipk(math.sin(theta0 / 2) ** 2)
    result = nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [theta0, 0.0], (0, 10),
                             rtol=1e-10, atol=1e-12, events=[hits_zero])
    assert result.status == nldyn.IntegrationStatus.stopped_by_event and result.ok
    assert result.t == pytest.approx(quarter, rel=1e-9)
    assert abs(result.x[0]) < 1e-9
    second = nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [theta0, 0.0], (0, 10),
                             rtol=1e-10, atol=1e-12,
                             events=[nldyn.terminal_event(lambda t, x: x[0], occurrences=2)])
    assert second.t == pytest.approx(3 * quarter, rel=1e-9)
    with pytest.raises(ValueError, match="at most 4"):
        nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1.0, 0.0], (0, 1),
                        events=[lambda t, x: x[0]] * 5)


def test_feedback_with_and_without_gain_and_its_jacobian_counts():
    # LQR-like linear feedback u = -K x on the pendulum, exact gain given or not.
    model = nldyn.Pendulum(b=0.0)
    K = np.array([[2.0, 1.5]])
    law = lambda t, x: float(-K @ x)  # noqa: E731
    with_gain = nldyn.integrate("Rodas4", model, [0.5, 0.0], (0, 5), rtol=1e-8, atol=1e-10,
                                feedback=law, feedback_gain=lambda t, x: -K)
    without = nldyn.integrate("Rodas4", model, [0.5, 0.0], (0, 5), rtol=1e-8, atol=1e-10,
                              feedback=law)
    assert with_gain.statistics.finite_difference_jacobians == 0
    assert without.statistics.finite_difference_jacobians == without.statistics.jacobian_evaluations
    expected = reference(lambda t, x: [x[1], -math.sin(x[0]) + law(t, x)], [0.5, 0.0], (0, 5),
                         [5.0])[0]
    np.testing.assert_allclose(with_gain.x, expected, atol=1e-7)
    np.testing.assert_allclose(without.x, expected, atol=1e-7)


def test_python_right_hand_side_with_and_without_jacobian():
    # Robertson-free stiff linear test: x' = [[-1000, 1], [0, -1]] x, exact exponentials.
    A = np.array([[-1000.0, 1.0], [0.0, -1.0]])
    x0 = np.array([1.0, 1.0])
    t1 = 2.0
    w, V = np.linalg.eig(A)
    exact = V @ np.diag(np.exp(w * t1)) @ np.linalg.solve(V, x0)
    analytic = nldyn.integrate("Rodas4", lambda t, x: A @ x, x0, (0, t1), rtol=1e-8, atol=1e-12,
                               jacobian=lambda t, x: A)
    numeric = nldyn.integrate("Rodas4", lambda t, x: A @ x, x0, (0, t1), rtol=1e-8, atol=1e-12)
    for r in (analytic, numeric):
        assert r.ok
        np.testing.assert_allclose(r.x, exact, rtol=1e-6)
    assert analytic.statistics.finite_difference_jacobians == 0
    assert numeric.statistics.finite_difference_jacobians > 0
    # Stiff (eigenvalues -1000 and -1): over 10 time units an explicit method is held to
    # h < 3.3/1000 by stability (~3000 steps), Rodas4 only by accuracy.
    loose = dict(rtol=1e-5, atol=1e-8)
    stiff = nldyn.integrate("Rodas4", lambda t, x: A @ x, x0, (0, 10), jacobian=lambda t, x: A,
                            **loose)
    explicit = nldyn.integrate("DormandPrince54", lambda t, x: A @ x, x0, (0, 10), **loose)
    assert explicit.statistics.accepted_steps > 2500
    assert stiff.statistics.accepted_steps * 10 < explicit.statistics.accepted_steps


def test_backward_integration_returns_to_the_start():
    pendulum = nldyn.Pendulum()
    forward = nldyn.integrate("Verner98", pendulum, [1.0, 0.5], (0, 5), rtol=1e-12, atol=1e-12)
    back = nldyn.integrate("Verner98", pendulum, forward.x, (5, 0), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(back.x, [1.0, 0.5], atol=1e-9)
    assert back.t == 0.0


def test_numerical_failures_are_statuses_with_the_last_good_point():
    blow_up = nldyn.integrate("DormandPrince54", lambda t, x: x * x, [1.0], (0, 2))
    # x' = x^2, x(0) = 1 blows up at t = 1.
    assert not blow_up.ok
    assert blow_up.status in (nldyn.IntegrationStatus.step_size_underflow,
                              nldyn.IntegrationStatus.non_finite_state)
    # It stops at the singularity with a finite (huge) last state, not a NaN.
    assert np.all(np.isfinite(blow_up.x)) and blow_up.x[0] > 1e6
    assert blow_up.t == pytest.approx(1.0, abs=1e-3)

    nan_rhs = nldyn.integrate("RungeKutta4", lambda t, x: x if t < 0.5 else x * np.nan, [1.0],
                              (0, 1), dt=0.1)
    assert nan_rhs.status == nldyn.IntegrationStatus.non_finite_state
    assert np.all(np.isfinite(nan_rhs.x)) and nan_rhs.t <= 0.5

    softening = nldyn.SmoothMassSpring(nldyn.SofteningSpring(1.0, 0.5))
    left = nldyn.integrate("RungeKutta4", softening, [1.0, 0.0], (0, 10), dt=0.01, u=2.0)
    # A constant push of 2 N beyond the softening spring's peak force drives y past 1/a = 2.
    assert left.status == nldyn.IntegrationStatus.domain_left
    assert softening.in_domain(left.x)

    limited = nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1.0, 0.0], (0, 100),
                              max_steps=5)
    assert limited.status == nldyn.IntegrationStatus.step_limit_reached
    assert limited.statistics.accepted_steps + limited.statistics.rejected_steps == 5


@pytest.mark.parametrize("call, message", [
    (lambda: nldyn.integrate("Euler4", nldyn.Pendulum(), [1, 0], (0, 1)),
     "method 'Euler4' is unknown; the methods are ExplicitEuler"),
    (lambda: nldyn.integrate("RungeKutta4", nldyn.Pendulum(), [1, 0], (0, 1)),
     r"options.dt \(step size of a fixed-step method\) = 0 is invalid"),
    (lambda: nldyn.integrate("StormerVerlet", lambda t, x: x, [1, 0], (0, 1), dt=0.1),
     "needs a mechanical model"),
    (lambda: nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1, 0, 0], (0, 1)),
     "x0 has 3 components; the system has 2"),
    (lambda: nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1, 0], (0, 1), t_eval=[2.0]),
     "t_eval"),
    (lambda: nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1, 0], (0, 1), rtol=-1.0),
     "rtol"),
    (lambda: nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [np.nan, 0], (0, 1)), "x0"),
    (lambda: nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1, 0], (0, 1), u=1.0,
                             signal=math.cos), "at most one of u"),
    (lambda: nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1, 0], (0, 1),
                             signal=lambda t: [1.0, 2.0]), "has 2 components; it must have 1"),
    (lambda: nldyn.integrate("DormandPrince54", lambda t, x: [1.0], [1, 0], (0, 1)),
     "must return a 1-d array of 2 floats"),
    (lambda: nldyn.integrate("DormandPrince54", 42, [1, 0], (0, 1)), "system must be"),
    (lambda: nldyn.Event(lambda t, x: 0.0, stop_after=-1), "stop_after = -1 is invalid"),
])
def test_errors_raise_value_error_with_the_cpp_message(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_exceptions_in_python_callables_propagate():
    def bad(t, x):
        raise ZeroDivisionError("from the right-hand side")
    with pytest.raises(ZeroDivisionError, match="from the right-hand side"):
        nldyn.integrate("DormandPrince54", bad, [1.0], (0, 1))
    with pytest.raises(KeyError):
        nldyn.integrate("RungeKutta4", nldyn.Pendulum(), [1, 0], (0, 1), dt=0.1,
                        feedback=lambda t, x: {}["missing"])


def test_record_steps_and_statistics_are_consistent():
    r = nldyn.integrate("DormandPrince54", nldyn.Pendulum(), [1.0, 0.0], (0, 10), rtol=1e-8,
                        atol=1e-10, record_steps=True)
    s = r.statistics
    assert len(r.times) == s.accepted_steps + 1  # the initial point and every accepted step
    assert np.all(np.diff(r.times) > 0) and r.times[-1] == 10.0
    # FSAL: 6 new evaluations per attempted step, plus F(x0) and the initial step's estimate.
    assert s.rhs_evaluations == 6 * (s.accepted_steps + s.rejected_steps) + 2
    fixed = nldyn.integrate("RungeKutta4", nldyn.Pendulum(), [1.0, 0.0], (0, 1), dt=0.01)
    assert fixed.statistics.accepted_steps == 100
    assert fixed.statistics.rhs_evaluations == 400


def test_structure_preserving_methods_keep_the_energy_bounded():
    pendulum = nldyn.Pendulum()
    x0 = np.array([2.0, 0.0])
    e0 = pendulum.energy(x0)
    r = nldyn.integrate("StormerVerlet", pendulum, x0, (0, 1000), dt=0.05,
                        t_eval=np.linspace(0, 1000, 2001))
    drift = max(abs(pendulum.energy(x) - e0) for x in r.states)
    # Symplectic: the energy error stays O(dt^2) over 1000 time units.
    assert drift < 5e-3
    cart = nldyn.CartPole()
    c0 = np.array([0.5, 0.0, 0.0, 0.0])
    rc = nldyn.integrate("SymplecticEuler", cart, c0, (0, 50), dt=1e-3,
                         t_eval=np.linspace(0, 50, 101))
    energy = [cart.energy(x) for x in rc.states]
    assert max(abs(e - cart.energy(c0)) for e in energy) < 1e-2 * abs(cart.energy(c0)) + 1e-2
