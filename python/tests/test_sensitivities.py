# SPDX-License-Identifier: MIT
"""Forward sensitivities: a linear system's against exp(A t) and its input integral, nonlinear
models' against central differences of the integrated flow."""
import numpy as np
import pytest
import scipy.linalg

import nldyn

ADAPTIVE_EXPLICIT = ["BogackiShampine32", "DormandPrince54", "Tsitouras54", "DormandPrince853",
                     "Verner76", "Verner98"]
# Radau IIA's sensitivities come from the implicit-function theorem on its collocation system.
SENSITIVITY_METHODS = ADAPTIVE_EXPLICIT + ["RadauIIA5"]


@pytest.mark.parametrize("method", SENSITIVITY_METHODS)
def test_linear_sensitivities_are_the_matrix_exponential_and_its_input_integral(method):
    model = nldyn.SmoothMassSpring(nldyn.LinearSpring(2.0), nldyn.LinearViscousFriction(0.3),
                                   mass=1.5)
    lin = model.linearize(np.zeros(2), np.zeros(1))
    t_eval = [0.7, 1.9, 3.0]
    run = nldyn.integrate_sensitivities(method, model, [0.4, -0.2], (0.0, 3.0), u=0.5,
                                        rtol=1e-11, atol=1e-12, t_eval=t_eval)
    assert run.status == nldyn.IntegrationStatus.success and run.ok
    assert run.S_p is None and run.sample_S_p is None
    assert run.sample_S_x.shape == (3, 2, 2) and run.sample_S_u.shape == (3, 2, 1)
    for k, t in enumerate(t_eval + [3.0]):
        E = scipy.linalg.expm(np.block([[lin.A * t, lin.B * t], [np.zeros((1, 3))]]))
        S_x = run.sample_S_x[k] if k < 3 else run.S_x
        S_u = run.sample_S_u[k] if k < 3 else run.S_u
        # Tolerances 1e-11: the sensitivities follow the state's accuracy (the dense output's
        # at samples), ~1e-9 for the low-order pair.
        tol = 5e-7 if method in ("BogackiShampine32", "RadauIIA5") else 1e-8
        np.testing.assert_allclose(S_x, E[:2, :2], rtol=0, atol=tol)
        np.testing.assert_allclose(S_u, E[:2, 2:], rtol=0, atol=tol)


def flow(model, x0, u, t1):
    return nldyn.integrate("DormandPrince853", model, x0, (0.0, t1), u=u, rtol=1e-13,
                           atol=1e-13).x


def central_flow_difference(model_of, p, x0, u, t1, which, delta=1e-5):
    """d x(t1) / d(x0 | u | p) of tight integrations by central differences."""
    base = {"x": np.asarray(x0, float), "u": np.asarray(u, float), "p": np.asarray(p, float)}
    columns = []
    for j in range(base[which].size):
        # A step relative to the value (small parameters such as J = 0.008 need it).
        step = delta * max(1e-2, abs(base[which][j]))
        moved = []
        for sign in (1, -1):
            value = {k: v.copy() for k, v in base.items()}
            value[which][j] += sign * step
            moved.append(flow(model_of(value["p"]), value["x"], value["u"], t1))
        columns.append((moved[0] - moved[1]) / (2 * step))
    return np.column_stack(columns)


@pytest.mark.parametrize("name, model_of, p, x0, u", [
    ("pendulum", lambda p: nldyn.Pendulum(a=p[0], b=p[1], c=p[2]), [1.3, 0.4, 0.9],
     [2.0, -0.5], [0.3]),
    ("cart-pole", lambda p: nldyn.CartPole(pendulum_mass=p[0], cart_mass=p[1],
                                           pivot_to_center=p[2], inertia=p[3],
                                           cart_friction=p[4], gravity=p[5]),
     [0.1, 1.0, 0.5, 0.008, 0.3, 9.81], [0.3, -0.2, 0.1, 0.4], [1.5]),
], ids=["pendulum", "cart-pole"])
@pytest.mark.parametrize("method, rtol, agreement", [("DormandPrince853", 1e-12, 1e-6),
                                                     ("RadauIIA5", 1e-11, 2e-5)])
def test_nonlinear_sensitivities_match_central_differences_of_the_flow(name, model_of, p, x0, u,
                                                                       method, rtol, agreement):
    t1 = 2.0
    run = nldyn.integrate_sensitivities(method, model_of(p), x0, (0.0, t1), u=u, rtol=rtol,
                                        atol=rtol * 0.1, parameters=True, error_control=True)
    assert run.ok and run.S_p.shape == (len(x0), len(p))
    np.testing.assert_allclose(run.x, flow(model_of(p), x0, u, t1), rtol=0, atol=100 * rtol)
    # delta = 1e-5 on runs to 1e-13: truncation ~1e-10, the runs' noise ~1e-13 / 1e-5; the
    # sensitivities themselves are as accurate as the run (Radau's to some 1e-6 here).
    for which, S in (("x", run.S_x), ("u", run.S_u), ("p", run.S_p)):
        np.testing.assert_allclose(S, central_flow_difference(model_of, p, x0, u, t1, which),
                                   rtol=agreement, atol=agreement)


def test_sensitivity_arguments_raise_value_error():
    pendulum = nldyn.Pendulum()
    with pytest.raises(ValueError, match="'BackwardEuler' has no forward sensitivities"):
        nldyn.integrate_sensitivities("BackwardEuler", pendulum, [1.0, 0.0], (0.0, 1.0), dt=0.1)
    with pytest.raises(ValueError, match="'Bdf' has no forward sensitivities"):
        nldyn.integrate_sensitivities("Bdf", pendulum, [1.0, 0.0], (0.0, 1.0))
    with pytest.raises(ValueError, match="method 'RK45' is unknown"):
        nldyn.integrate_sensitivities("RK45", pendulum, [1.0, 0.0], (0.0, 1.0))
    with pytest.raises(ValueError, match="x0 has 3 components; it must have 2"):
        nldyn.integrate_sensitivities("DormandPrince54", pendulum, [1.0, 0.0, 0.0], (0.0, 1.0))
    with pytest.raises(ValueError, match="u must be a constant input"):
        nldyn.integrate_sensitivities("DormandPrince54", pendulum, [1.0, 0.0], (0.0, 1.0),
                                      u=nldyn.CosineSignal(1.0, 1.0))
    with pytest.raises(ValueError, match="switches between stick and slip"):
        nldyn.integrate_sensitivities("DormandPrince54", nldyn.StickSlipMassSpring(
            nldyn.LinearSpring(), nldyn.CoulombFriction(0.1)), [1.0, 0.0], (0.0, 1.0))
