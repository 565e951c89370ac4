# SPDX-License-Identifier: MIT
"""Discretised models and exact discretisation: the step Jacobians against central differences
of the step itself, their consistency with the continuous Jacobians, the closed forms of linear
systems, and SciPy's matrix exponential."""
import math

import numpy as np
import pytest
import scipy.linalg

import nldyn

FIXED_STEP = ["ExplicitEuler", "Heun", "ExplicitMidpoint", "Ralston3", "RungeKutta4",
              "ThreeEighthsRule", "BackwardEuler", "ImplicitMidpoint", "Trapezoidal",
              "SemiImplicitEuler", "SymplecticEuler", "StormerVerlet"]
IMPLICIT = {"BackwardEuler", "ImplicitMidpoint", "Trapezoidal", "SymplecticEuler",
            "StormerVerlet"}

# (model, h, state range, input range): one of each bound model class, the mass-spring with a
# nonlinear spring and a smooth dry-friction law (the erased path with the most parameters).
CASES = [
    ("pendulum", nldyn.Pendulum(a=1.3, b=0.4, c=0.9), 0.05, 3.0, 2.0),
    ("duffing", nldyn.Duffing(mass=1.2, damping=0.2, stiffness=1.1, nonlinearity=0.8), 0.05,
     1.5, 2.0),
    ("cart-pole", nldyn.CartPole(cart_friction=0.3), 0.02, 1.0, 10.0),
    ("reduced cart-pole", nldyn.CartPoleReduced(), 0.02, 2.0, 5.0),
    ("mass-spring", nldyn.SmoothMassSpring(
        nldyn.HardeningSpring(2.0, 0.5),
        nldyn.RegularizedFriction(nldyn.StribeckFriction(0.15, 0.1, 0.2, 0.3), 0.5)), 0.05,
     1.0, 2.0),
]


def step_difference(plant, x, u, delta=1e-5):
    """d x+ / d(x, u) of plant.step by central differences, column by column."""
    x = np.asarray(x, float)
    u = np.asarray(u, float)
    columns = []
    for j in range(x.size + u.size):
        dx, du = np.zeros_like(x), np.zeros_like(u)
        scale = abs(x[j]) if j < x.size else abs(u[j - x.size])
        d = delta * max(1.0, scale)
        if j < x.size:
            dx[j] = d
        else:
            du[j - x.size] = d
        plus, status_plus = plant.step(x + dx, u + du)
        minus, status_minus = plant.step(x - dx, u - du)
        assert status_plus == status_minus == nldyn.IntegrationStatus.success
        columns.append((plus - minus) / (2 * d))
    return np.column_stack(columns)


def relative_difference(a, b):
    return np.max(np.abs(a - b) / np.maximum(1.0, np.abs(b)))


@pytest.mark.parametrize("method", FIXED_STEP)
@pytest.mark.parametrize("name, model, h, x_range, u_range", CASES, ids=[c[0] for c in CASES])
def test_step_jacobians_match_central_differences_of_step(method, name, model, h, x_range,
                                                          u_range, rng):
    plant = nldyn.DiscretizedModel(method, model, h)
    assert (plant.method, plant.h, plant.substeps) == (method, h, 1)
    assert (plant.state_dim, plant.input_dim) == (model.state_dim, model.input_dim)
    for _ in range(4):
        x = rng.uniform(-x_range, x_range, model.state_dim)
        u = rng.uniform(-u_range, u_range, model.input_dim)
        x_next, A, B, status = plant.step_and_jacobians(x, u)
        assert status == nldyn.IntegrationStatus.success
        assert A.shape == (model.state_dim, model.state_dim)
        assert B.shape == (model.state_dim, model.input_dim)
        stepped, _ = plant.step(x, u)
        np.testing.assert_allclose(x_next, stepped, rtol=1e-14, atol=1e-15)
        # Central differences with delta = 1e-5 have truncation error ~1e-10; the implicit
        # steps are solved to ~1e-12, which differencing amplifies to ~1e-7.
        tolerance = 1e-6 if method in IMPLICIT else 2e-8
        assert relative_difference(np.hstack([A, B]), step_difference(plant, x, u)) < tolerance


@pytest.mark.parametrize("method", ["RungeKutta4", "Heun", "SemiImplicitEuler",
                                    "BackwardEuler", "StormerVerlet"])
def test_parameter_jacobian_matches_central_differences_in_the_parameters(method, rng):
    # P = dx+/dp for the pendulum (a, b, c) and the cart-pole (m, M, L, J, k, g), against the
    # step of the model rebuilt with each parameter moved.
    builders = [
        (lambda p: nldyn.Pendulum(a=p[0], b=p[1], c=p[2]), [1.3, 0.4, 0.9], 0.05, 2.0),
        (lambda p: nldyn.CartPole(pendulum_mass=p[0], cart_mass=p[1], pivot_to_center=p[2],
                                  inertia=p[3], cart_friction=p[4], gravity=p[5]),
         [0.1, 1.0, 0.5, 0.008, 0.3, 9.81], 0.02, 1.0),
    ]
    for build, p0, h, x_range in builders:
        model = build(p0)
        np.testing.assert_array_equal(model.parameter_vector(), p0)
        plant = nldyn.DiscretizedModel(method, model, h)
        assert plant.parameter_dim == len(p0)
        x = rng.uniform(-x_range, x_range, model.state_dim)
        u = rng.uniform(-1.0, 1.0, model.input_dim)
        x_next, A, B, P, status = plant.step_and_jacobians(x, u, parameters=True)
        assert status == nldyn.IntegrationStatus.success
        assert P.shape == (model.state_dim, len(p0))
        x_plain, A_plain, B_plain, _ = plant.step_and_jacobians(x, u)
        np.testing.assert_allclose(A, A_plain, rtol=1e-13, atol=1e-15)
        columns = []
        for k in range(len(p0)):
            d = 1e-6 * max(1.0, abs(p0[k]))
            up, down = list(p0), list(p0)
            up[k] += d
            down[k] -= d
            plus, _ = nldyn.DiscretizedModel(method, build(up), h).step(x, u)
            minus, _ = nldyn.DiscretizedModel(method, build(down), h).step(x, u)
            columns.append((plus - minus) / (2 * d))
        # delta = 1e-6: truncation ~1e-12, rounding and Newton's ~1e-12 / 1e-6.
        assert relative_difference(P, np.column_stack(columns)) < 1e-6


@pytest.mark.parametrize("method", ["ExplicitEuler", "RungeKutta4", "BackwardEuler",
                                    "SemiImplicitEuler", "StormerVerlet"])
def test_step_jacobians_tend_to_identity_plus_h_times_the_linearisation(method):
    # A = I + h f_x + O(h^2) and B = h f_u + O(h^2) for every consistent method: the error of
    # (A - I) / h against linearize's A halves with h.
    model = nldyn.CartPole(cart_friction=0.3)
    x, u = np.array([0.4, -0.3, 0.2, 0.5]), np.array([1.5])
    lin = model.linearize(x, u)
    errors = []
    for h in [1e-2, 5e-3, 2.5e-3]:
        _, A, B, _ = nldyn.DiscretizedModel(method, model, h).step_and_jacobians(x, u)
        errors.append(max(np.max(np.abs((A - np.eye(4)) / h - lin.A)),
                          np.max(np.abs(B / h - lin.B))))
    if method == "ExplicitEuler":  # x+ = x + h f(x, u): A = I + h f_x, B = h f_u exactly
        assert max(errors) < 1e-13
        return
    assert errors[-1] < 0.05
    for coarse, fine in zip(errors, errors[1:]):
        assert 1.8 < coarse / fine < 2.2  # first order in h


def test_rk4_step_of_a_linear_model_is_the_taylor_polynomial_of_exp():
    # For x' = A x + B u, one RK4 step is x+ = T4(hA) x + h (I + hA/2 + (hA)^2/6 + (hA)^3/24) B u.
    model = nldyn.SmoothMassSpring(nldyn.LinearSpring(2.0), nldyn.LinearViscousFriction(0.3),
                                   mass=1.5)
    lin = model.linearize(np.zeros(2), np.zeros(1))
    h = 0.1
    M = h * lin.A
    T4 = np.eye(2) + M + M @ M / 2 + M @ M @ M / 6 + M @ M @ M @ M / 24
    S4 = h * (np.eye(2) + M / 2 + M @ M / 6 + M @ M @ M / 24) @ lin.B
    x, u = np.array([0.3, -0.7]), np.array([0.4])
    x_next, A, B, _ = nldyn.DiscretizedModel("RungeKutta4", model, h).step_and_jacobians(x, u)
    np.testing.assert_allclose(A, T4, rtol=0, atol=1e-15)
    np.testing.assert_allclose(B, S4, rtol=0, atol=1e-15)
    np.testing.assert_allclose(x_next, T4 @ x + S4 @ u, rtol=0, atol=1e-15)


def test_substeps_chain_the_steps_and_their_jacobians():
    model = nldyn.Pendulum(a=1.3, b=0.4, c=0.9)
    x, u = np.array([2.0, -0.5]), np.array([0.3])
    whole = nldyn.DiscretizedModel("RungeKutta4", model, 0.3, substeps=3)
    third = nldyn.DiscretizedModel("RungeKutta4", model, 0.1)
    y, A_total, B_total = x, np.eye(2), np.zeros((2, 1))
    for _ in range(3):
        y, A, B, _ = third.step_and_jacobians(y, u)
        A_total, B_total = A @ A_total, A @ B_total + B
    x_next, A_whole, B_whole, _ = whole.step_and_jacobians(x, u)
    np.testing.assert_allclose(x_next, y, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(A_whole, A_total, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(B_whole, B_total, rtol=1e-14, atol=1e-15)


def test_many_rk4_substeps_approach_the_exact_discretisation():
    # A linear model: RK4 with 40 substeps of h / 40 differs from exp(A h) by O((h/40)^4).
    model = nldyn.SmoothMassSpring(nldyn.LinearSpring(2.0), nldyn.LinearViscousFriction(0.3),
                                   mass=1.5)
    lin = model.linearize(np.zeros(2), np.zeros(1))
    h = 0.5
    A_d, B_d = nldyn.exact_discretization(lin.A, lin.B, h)
    _, A, B, _ = nldyn.DiscretizedModel("RungeKutta4", model, h, substeps=40).step_and_jacobians(
        np.zeros(2), np.zeros(1))
    np.testing.assert_allclose(A, A_d, rtol=0, atol=1e-9)
    np.testing.assert_allclose(B, B_d, rtol=0, atol=1e-9)


def test_exact_discretisation_of_the_double_integrator_is_its_closed_form():
    for h in [1e-3, 0.1, 2.0]:
        A_d, B_d = nldyn.exact_discretization(np.array([[0.0, 1.0], [0.0, 0.0]]),
                                              np.array([0.0, 1.0]), h)
        np.testing.assert_allclose(A_d, [[1.0, h], [0.0, 1.0]], rtol=1e-15, atol=1e-16)
        np.testing.assert_allclose(B_d, [[h * h / 2], [h]], rtol=1e-14, atol=1e-17)


def test_exact_discretisation_matches_scipy_expm_of_the_van_loan_block(rng):
    for n in range(1, 7):
        for m in range(1, 4):
            A = rng.normal(size=(n, n))
            B = rng.normal(size=(n, m))
            h = rng.uniform(0.01, 1.0)
            block = np.zeros((n + m, n + m))
            block[:n, :n], block[:n, n:] = A * h, B * h
            E = scipy.linalg.expm(block)
            A_d, B_d = nldyn.exact_discretization(A, B, h)
            assert A_d.shape == (n, n) and B_d.shape == (n, m)
            # Two Pade exponentials of the same matrix agree to a few ulps of its norm.
            np.testing.assert_allclose(A_d, E[:n, :n], rtol=1e-12, atol=1e-13)
            np.testing.assert_allclose(B_d, E[:n, n:], rtol=1e-12, atol=1e-13)


def test_refused_step_returns_x_identity_and_the_status():
    # The softening spring's domain is |a y| < 1; a step that leaves it is refused.
    model = nldyn.SmoothMassSpring(nldyn.SofteningSpring(1.0, 0.5))
    plant = nldyn.DiscretizedModel("RungeKutta4", model, 0.1)
    x = np.array([1.99, 5.0])
    x_next, status = plant.step(x, 0.0)
    assert status == nldyn.IntegrationStatus.domain_left
    np.testing.assert_array_equal(x_next, x)
    x_next, A, B, status = plant.step_and_jacobians(x, 0.0)
    assert status == nldyn.IntegrationStatus.domain_left
    np.testing.assert_array_equal(x_next, x)
    np.testing.assert_array_equal(A, np.eye(2))
    np.testing.assert_array_equal(B, np.zeros((2, 1)))


@pytest.mark.parametrize("h", [0.0, -0.1, math.inf, math.nan])
def test_invalid_step_size_raises_value_error_naming_it(h):
    with pytest.raises(ValueError, match=r"h \(step size\)"):
        nldyn.DiscretizedModel("RungeKutta4", nldyn.Pendulum(), h)


def test_invalid_arguments_raise_value_error_with_the_rule():
    pendulum = nldyn.Pendulum()
    with pytest.raises(ValueError, match=r"substeps .* = 0 is invalid: it must be at least 1"):
        nldyn.DiscretizedModel("RungeKutta4", pendulum, 0.1, substeps=0)
    with pytest.raises(ValueError, match="'DormandPrince54' is adaptive"):
        nldyn.DiscretizedModel("DormandPrince54", pendulum, 0.1)
    with pytest.raises(ValueError, match="'RK4' is unknown"):
        nldyn.DiscretizedModel("RK4", pendulum, 0.1)
    with pytest.raises(ValueError, match="switches between stick and slip"):
        nldyn.DiscretizedModel("RungeKutta4", nldyn.StickSlipMassSpring(
            nldyn.LinearSpring(), nldyn.CoulombFriction(0.1)), 0.1)
    plant = nldyn.DiscretizedModel("RungeKutta4", pendulum, 0.1)
    with pytest.raises(ValueError, match="the state x has 3 components; it must have 2"):
        plant.step([0.0, 1.0, 2.0], 0.0)
    with pytest.raises(ValueError, match="the input u has 2 components; it must have 1"):
        plant.step_and_jacobians([0.0, 1.0], [1.0, 2.0])
    with pytest.raises(ValueError, match=r"h \(step size\)"):
        nldyn.exact_discretization(np.eye(2), np.ones((2, 1)), 0.0)
    with pytest.raises(ValueError, match="A is 2 x 3; it must be square"):
        nldyn.exact_discretization(np.ones((2, 3)), np.ones((2, 1)), 0.1)
    with pytest.raises(ValueError, match="B is 3 x 1; it must be n x m with n = 2"):
        nldyn.exact_discretization(np.eye(2), np.ones((3, 1)), 0.1)
    with pytest.raises(ValueError, match="must be finite"):
        nldyn.exact_discretization(np.array([[math.nan]]), np.ones((1, 1)), 0.1)
