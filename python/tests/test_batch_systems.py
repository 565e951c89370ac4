# SPDX-License-Identifier: MIT
"""Batch stepping on numpy views: every system of a batch against the scalar discretised model
with the same method, per-system parameters, failure statuses and errors."""
import numpy as np
import pytest

import nldyn

pytestmark = pytest.mark.skipif(not hasattr(nldyn, "BatchSystems"),
                                reason="the module was built without the batch layer (xsimd)")

METHODS = ["ExplicitEuler", "Heun", "ExplicitMidpoint", "Ralston3", "RungeKutta4",
           "ThreeEighthsRule", "SemiImplicitEuler"]
# 13 systems: not a multiple of any lane width, so the last chunk is partial.
FAMILIES = [
    ("pendulum", lambda i: nldyn.Pendulum(a=1.0 + 0.1 * i, b=0.05 * i, c=0.9), 2.0),
    ("duffing", lambda i: nldyn.Duffing(mass=1.0 + 0.05 * i, damping=0.1, stiffness=1.0,
                                        nonlinearity=0.1 * i), 1.0),
    ("cart-pole", lambda i: nldyn.CartPole(cart_mass=1.0 + 0.1 * i, cart_friction=0.2), 0.5),
    ("reduced cart-pole", lambda i: nldyn.CartPoleReduced(pivot_to_center=0.3 + 0.02 * i), 1.0),
]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name, build, x_range", FAMILIES, ids=[f[0] for f in FAMILIES])
def test_every_system_steps_as_the_scalar_discretised_model(method, name, build, x_range, rng):
    models = [build(i) for i in range(13)]
    batch = nldyn.BatchSystems(models, method=method)
    n = models[0].state_dim
    assert batch.num_systems == 13 and batch.state_dim == n and batch.method == method
    x0 = rng.uniform(-x_range, x_range, (n, 13))
    u = rng.uniform(-1.0, 1.0, (1, 13))
    batch.states[:] = x0
    batch.inputs[:] = u
    dt, steps = 0.02, 3
    assert batch.step(dt, steps) == 0
    assert not batch.status.any()
    for i, model in enumerate(models):
        expected, status = nldyn.DiscretizedModel(method, model, dt * steps,
                                                  substeps=steps).step(x0[:, i], u[:, i])
        assert status == nldyn.IntegrationStatus.success
        # xsimd's sin/cos differ from glibc's by an ulp or so.
        np.testing.assert_allclose(batch.states[:, i], expected, rtol=0, atol=1e-13)


def test_one_model_repeated_and_views_that_share_the_storage():
    batch = nldyn.BatchSystems(nldyn.Pendulum(), num_systems=5, method="RungeKutta4")
    states = batch.states
    assert states.shape == (2, 5) and states.flags.writeable and states.dtype == np.float64
    assert batch.inputs.shape == (1, 5) and batch.status.shape == (5,)
    states[0] = np.arange(5) * 0.3
    batch.step(0.1)
    assert np.shares_memory(states, batch.states)
    np.testing.assert_array_equal(states, batch.states)  # the view followed the step
    assert states[1, 0] == 0.0 and np.all(states[1, 1:] < 0)  # they fall back towards 0


def test_a_non_finite_step_stops_only_that_system():
    # Duffing with a large initial speed overflows under explicit Euler with a big step.
    batch = nldyn.BatchSystems(nldyn.Duffing(nonlinearity=1.0), num_systems=4,
                               method="ExplicitEuler")
    batch.states[:] = [[0.1, 0.2, 1e60, 0.3], [0.0, 0.0, 1e60, 0.0]]
    failed = batch.step(0.5, 5)
    assert failed == 1
    np.testing.assert_array_equal(batch.status, [0, 0, 1, 0])
    assert np.all(np.isfinite(batch.states))
    before = batch.states[:, 2].copy()
    assert batch.step(0.1) == 0
    np.testing.assert_array_equal(batch.states[:, 2], before)  # not stepped again
    batch.states[:, 2] = [0.1, 0.0]
    batch.status[2] = 0  # reset: stepped again
    batch.step(0.1)
    assert batch.states[1, 2] != 0.0


def test_batch_arguments_raise_value_error():
    pendulum = nldyn.Pendulum()
    with pytest.raises(ValueError, match="'DormandPrince54' cannot step a batch"):
        nldyn.BatchSystems(pendulum, num_systems=3, method="DormandPrince54")
    with pytest.raises(ValueError, match="'BackwardEuler' cannot step a batch"):
        nldyn.BatchSystems(pendulum, num_systems=3, method="BackwardEuler")
    with pytest.raises(ValueError, match="method 'RK4' is unknown"):
        nldyn.BatchSystems(pendulum, num_systems=3, method="RK4")
    with pytest.raises(ValueError, match="the same class as the first"):
        nldyn.BatchSystems([pendulum, nldyn.Duffing()])
    with pytest.raises(ValueError, match="CartPoleReduced or SmoothMassSpring"):
        nldyn.BatchSystems([nldyn.StickSlipMassSpring(nldyn.LinearSpring(),
                                                      nldyn.CoulombFriction(0.1))])
    with pytest.raises(ValueError, match="the spring and friction law types of the first"):
        nldyn.BatchSystems([nldyn.SmoothMassSpring(), nldyn.SmoothMassSpring(
            friction=nldyn.LinearViscousFriction(0.1))])
    with pytest.raises(ValueError, match="the same class as the first"):
        nldyn.BatchSystems([nldyn.SmoothMassSpring(), pendulum])
    with pytest.raises(ValueError, match="give num_systems"):
        nldyn.BatchSystems(pendulum)
    with pytest.raises(ValueError, match="num_systems = 0 is invalid"):
        nldyn.BatchSystems(pendulum, num_systems=0)
    with pytest.raises(ValueError, match="empty"):
        nldyn.BatchSystems([])
    batch = nldyn.BatchSystems(pendulum, num_systems=2)
    with pytest.raises(ValueError, match=r"dt = 0 is invalid: it must be finite and > 0"):
        batch.step(0.0)
    with pytest.raises(ValueError, match=r"steps = 0 is invalid"):
        batch.step(0.1, 0)


# Every spring law x smooth friction law of SmoothMassSpring, system i's parameters moved by i.
SPRINGS = {
    "linear": lambda i: nldyn.LinearSpring(1.0 + 0.1 * i),
    "hardening": lambda i: nldyn.HardeningSpring(1.0 + 0.1 * i, 0.5 + 0.05 * i),
    "softening": lambda i: nldyn.SofteningSpring(1.0 + 0.1 * i, 0.3 + 0.02 * i),
}
FRICTIONS = {
    "none": lambda i: nldyn.NoFriction(),
    "viscous": lambda i: nldyn.LinearViscousFriction(0.1 + 0.02 * i),
    "coulomb": lambda i: nldyn.RegularizedFriction(nldyn.CoulombFriction(0.2 + 0.01 * i), 0.05),
    "coulomb-viscous": lambda i: nldyn.RegularizedFriction(
        nldyn.CoulombViscousFriction(0.2, 0.1 + 0.01 * i), 0.05 + 0.002 * i),
    "static-coulomb-viscous": lambda i: nldyn.RegularizedFriction(
        nldyn.StaticCoulombViscousFriction(0.3 + 0.01 * i, 0.2, 0.1), 0.05),
    "stribeck": lambda i: nldyn.RegularizedFriction(
        nldyn.StribeckFriction(0.3, 0.2, 0.1 + 0.01 * i, 0.05), 0.05),
    "stribeck-force": lambda i: nldyn.RegularizedFriction(
        nldyn.StribeckForceFriction(0.3 + 0.01 * i, 0.2, 0.1, 0.05), 0.05),
}
# Lanes whose laws use no exp or tanh are the scalar arithmetic lane by lane.
POLYNOMIAL = {"none", "viscous"}


def ulps(a, b):
    """|a - b| in units of eps * max(|b|, 1), as the C++ batch tests measure a lane."""
    return np.abs(a - b) / (np.finfo(float).eps * np.maximum(np.abs(b), 1.0))


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("friction", sorted(FRICTIONS))
@pytest.mark.parametrize("spring", sorted(SPRINGS))
def test_every_smooth_mass_spring_lane_steps_as_the_scalar_integrate(spring, friction, method,
                                                                     rng):
    models = [nldyn.SmoothMassSpring(SPRINGS[spring](i), FRICTIONS[friction](i),
                                     mass=1.0 + 0.05 * i, gravity=9.81) for i in range(13)]
    batch = nldyn.BatchSystems(models, method=method)
    assert batch.num_systems == 13 and batch.state_dim == 2
    x0 = rng.uniform(-1.0, 1.0, (2, 13))
    u = rng.uniform(-1.0, 1.0, (1, 13))
    batch.states[:] = x0
    batch.inputs[:] = u
    dt, steps = 0.01, 4
    assert batch.step(dt, steps) == 0
    assert not batch.status.any()
    for i, model in enumerate(models):
        expected = nldyn.integrate(method, model, x0[:, i], (0.0, steps * dt), dt=dt,
                                   u=u[0, i])
        assert expected.ok and expected.statistics.accepted_steps == steps
        mapped, status = nldyn.DiscretizedModel(method, model, dt * steps,
                                                substeps=steps).step(x0[:, i], u[:, i])
        assert status == nldyn.IntegrationStatus.success
        if friction in POLYNOMIAL:
            # The same IEEE operations in each lane: the discretised model's map bit for bit.
            np.testing.assert_array_equal(batch.states[:, i], mapped)
        # The packs' exp and tanh differ from glibc's by a few ulp, which the steps carry on
        # (the C++ tests bound one step by 4 ulps, 50 steps by 192); and integrate's last step
        # is t1 - t, which may differ from dt in its last bit.
        assert np.max(ulps(batch.states[:, i], expected.x)) <= 32, (i, batch.states[:, i],
                                                                     expected.x)


def test_a_softening_spring_lane_that_leaves_the_domain_stops_where_integrate_does():
    # |a x1| < 1: a = 0.5 allows |x1| < 2. Lanes 0 and 2 start at rest inside; lane 1 is
    # pushed out by its speed, and must stop with status 2 at its last state inside, on the
    # step where integrate with the same fixed-step method reports domain_left.
    model = nldyn.SmoothMassSpring(nldyn.SofteningSpring(1.0, 0.5), nldyn.LinearViscousFriction(0.1))
    batch = nldyn.BatchSystems(model, num_systems=3, method="RungeKutta4")
    x0 = np.array([[0.5, 1.0, -0.5], [0.0, 3.0, 0.0]])
    batch.states[:] = x0
    dt = 0.01
    failed_at = None
    for k in range(1, 200):
        if batch.step(dt) and failed_at is None:
            failed_at = k
    np.testing.assert_array_equal(batch.status, [0, 2, 0])
    held = batch.states[:, 1].copy()
    assert abs(0.5 * held[0]) < 1.0
    expected = nldyn.integrate("RungeKutta4", model, x0[:, 1], (0.0, 199 * dt), dt=dt)
    assert expected.status == nldyn.IntegrationStatus.domain_left
    assert expected.statistics.accepted_steps == failed_at - 1
    np.testing.assert_allclose(held, expected.x, rtol=0, atol=1e-13)
    assert batch.step(dt) == 0  # not stepped again
    np.testing.assert_array_equal(batch.states[:, 1], held)
