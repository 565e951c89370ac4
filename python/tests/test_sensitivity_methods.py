# SPDX-License-Identifier: MIT
"""Forward sensitivities of every method the C++ side differentiates: the fixed-step explicit
Runge-Kutta methods against central differences of `integrate` with the same method and step
(the same discrete map), and Rodas4 and Rodas5P (their step differentiated on dual numbers)
against central differences of a tight flow and against DormandPrince853's sensitivities."""
import numpy as np
import pytest

import nldyn

FIXED_EXPLICIT = {"ExplicitEuler": 1, "Heun": 2, "ExplicitMidpoint": 2, "Ralston3": 3,
                  "RungeKutta4": 4, "ThreeEighthsRule": 4}
ROSENBROCK = ["Rodas4", "Rodas5P"]
WITH_SENSITIVITIES = (["BogackiShampine32", "DormandPrince54", "Tsitouras54",
                       "DormandPrince853", "Verner76", "Verner98", "RadauIIA5"]
                      + list(FIXED_EXPLICIT) + ROSENBROCK)


def test_exactly_the_cpp_sensitivity_methods_are_offered():
    pendulum = nldyn.Pendulum(b=0.2)
    offered = []
    for method in nldyn.methods():
        try:
            run = nldyn.integrate_sensitivities(method, pendulum, [1.0, 0.0], (0.0, 0.5), dt=0.05)
        except ValueError as error:
            assert "has no forward sensitivities" in str(error), (method, str(error))
            assert "Rodas4" in str(error) and "RungeKutta4" in str(error)
            continue
        assert run.ok, method
        offered.append(method)
    assert sorted(offered) == sorted(WITH_SENSITIVITIES)


def integrate_x(method, model, x0, u, t1, **options):
    return nldyn.integrate(method, model, x0, (0.0, t1), u=u, **options).x


def central(function, value, delta):
    """d function / d value by central differences with the absolute step delta."""
    value = np.asarray(value, float)
    columns = []
    for j in range(value.size):
        step = np.zeros_like(value)
        step[j] = delta
        columns.append((function(value + step) - function(value - step)) / (2 * delta))
    return np.column_stack(columns)


MODELS = {
    # name: (model, x0 ranges, u range)
    "pendulum": (nldyn.Pendulum(b=0.3, c=0.8), [(-2.5, 2.5), (-1.0, 1.0)], (-0.5, 0.5)),
    "duffing": (nldyn.Duffing(damping=0.2, nonlinearity=0.7), [(-1.5, 1.5), (-1.0, 1.0)],
                (-0.5, 0.5)),
    "cart-pole": (nldyn.CartPole(), [(-0.4, 0.4), (-0.5, 0.5), (-0.5, 0.5), (-0.5, 0.5)],
                  (-2.0, 2.0)),
    "mass-spring": (nldyn.SmoothMassSpring(nldyn.HardeningSpring(2.0, 0.5),
                                           nldyn.RegularizedFriction(nldyn.CoulombFriction(0.2),
                                                                     0.05)),
                    [(-1.0, 1.0), (-1.0, 1.0)], (-0.5, 0.5)),
}


def random_points(rng, name, count=3):
    _, ranges, u_range = MODELS[name]
    for _ in range(count):
        x0 = np.array([rng.uniform(lo, hi) for lo, hi in ranges])
        yield x0, np.array([rng.uniform(*u_range)])


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("method", sorted(FIXED_EXPLICIT))
def test_fixed_step_sensitivities_are_the_derivative_of_the_same_discrete_map(name, method, rng):
    model = MODELS[name][0]
    dt, t1 = 0.01, 1.0
    for x0, u in random_points(rng, name):
        run = nldyn.integrate_sensitivities(method, model, x0, (0.0, t1), u=u, dt=dt,
                                            t_eval=[0.5])
        assert run.ok
        np.testing.assert_array_equal(run.x, integrate_x(method, model, x0, u, t1, dt=dt))
        # Central differences of the same 100-step map with step delta: truncation
        # |x'''| delta^2 / 6 with the map's third derivatives O(1) here (~1e-11), rounding
        # ~ eps |x| / delta (~1e-11 per unit of x); 1e-7 leaves a wide margin either side and
        # still fails any wrong stage or chain term (errors of order dt or 1).
        delta = 1e-5
        S_x = central(lambda x: integrate_x(method, model, x, u, t1, dt=dt), x0, delta)
        S_u = central(lambda v: integrate_x(method, model, x0, v, t1, dt=dt), u, delta)
        scale = 1.0 + np.max(np.abs(S_x))
        np.testing.assert_allclose(run.S_x, S_x, rtol=0, atol=1e-7 * scale)
        np.testing.assert_allclose(run.S_u, S_u, rtol=0, atol=1e-7 * scale)
        assert run.sample_S_x.shape == (1, len(x0), len(x0))


def flow(model, x0, u, t1):
    return integrate_x("DormandPrince853", model, x0, u, t1, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("method", ROSENBROCK)
def test_rosenbrock_sensitivities_match_the_flow_and_the_explicit_method(name, method, rng):
    model = MODELS[name][0]
    t1, rtol = 2.0, 1e-10
    for x0, u in random_points(rng, name, count=2):
        run = nldyn.integrate_sensitivities(method, model, x0, (0.0, t1), u=u, rtol=rtol,
                                            atol=rtol, t_eval=[0.7, 1.3], parameters=True,
                                            error_control=True)
        assert run.ok
        assert run.statistics.jacobian_evaluations > 0
        # The run's states are the plain method's: the same steps unless the tangent's error
        # joins the test (it does here), so against the flow to the tolerance.
        np.testing.assert_allclose(run.x, flow(model, x0, u, t1), rtol=0, atol=1e4 * rtol)
        # Central differences of the flow (DOP853 at 1e-13) with delta = 1e-5: truncation
        # ~1e-10, the runs' noise ~1e-13 / 1e-5 = 1e-8; the sensitivities are accurate to the
        # run's tolerance times the flow's amplification (cart-pole: ~100).
        delta = 1e-5
        S_x = central(lambda x: flow(model, x, u, t1), x0, delta)
        S_u = central(lambda v: flow(model, x0, v, t1), u, delta)
        scale = 1.0 + np.max(np.abs(S_x))
        np.testing.assert_allclose(run.S_x, S_x, rtol=0, atol=1e-6 * scale)
        np.testing.assert_allclose(run.S_u, S_u, rtol=0, atol=1e-6 * scale)
        # S_p (and the samples) against the analytic explicit tangent of DormandPrince853.
        reference = nldyn.integrate_sensitivities("DormandPrince853", model, x0, (0.0, t1), u=u,
                                                  rtol=1e-12, atol=1e-12, t_eval=[0.7, 1.3],
                                                  parameters=True, error_control=True)
        scale_p = 1.0 + np.max(np.abs(reference.S_p))
        np.testing.assert_allclose(run.S_p, reference.S_p, rtol=0, atol=1e-6 * scale_p)
        np.testing.assert_allclose(run.sample_S_x, reference.sample_S_x, rtol=0,
                                   atol=1e-6 * scale)
        np.testing.assert_allclose(run.sample_S_p, reference.sample_S_p, rtol=0,
                                   atol=1e-6 * scale_p)


@pytest.mark.parametrize("method", ROSENBROCK)
def test_rosenbrock_without_error_control_keeps_the_plain_runs_steps(method):
    model = MODELS["pendulum"][0]
    x0, u = [1.2, -0.3], [0.1]
    run = nldyn.integrate_sensitivities(method, model, x0, (0.0, 3.0), u=u, rtol=1e-6,
                                        atol=1e-6)
    plain = nldyn.integrate(method, model, x0, (0.0, 3.0), u=u, rtol=1e-6, atol=1e-6)
    np.testing.assert_array_equal(run.x, plain.x)
    assert run.statistics.accepted_steps == plain.statistics.accepted_steps
    assert run.S_p is None
