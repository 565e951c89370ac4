# SPDX-License-Identifier: MIT
"""integrate_ensemble: every member, on any number of C++ threads, is bit for bit the single
integrate of that member; failures stay with their member; bad arguments raise ValueError."""
import numpy as np
import pytest

import nldyn


def assert_same_run(member, single):
    assert member.status == single.status
    assert member.t == single.t
    np.testing.assert_array_equal(member.x, single.x)
    np.testing.assert_array_equal(member.times, single.times)
    np.testing.assert_array_equal(member.states, single.states)
    for name in ("accepted_steps", "rejected_steps", "rhs_evaluations", "jacobian_evaluations",
                 "lu_factorizations", "newton_iterations"):
        assert getattr(member.statistics, name) == getattr(single.statistics, name), name
    assert member.probably_stiff_at == single.probably_stiff_at


@pytest.mark.parametrize("method, options", [
    ("DormandPrince54", dict(rtol=1e-8, atol=1e-8)),
    ("Rodas4", dict(rtol=1e-6, atol=1e-6)),
    ("StiffnessSwitching", dict(rtol=1e-6, atol=1e-6)),
    ("RungeKutta4", dict(dt=0.01)),
])
@pytest.mark.parametrize("threads", [1, 2, 3])
def test_every_member_is_the_single_integrate_bit_for_bit(method, options, threads, rng):
    members = 23
    models = [nldyn.Pendulum(a=rng.uniform(0.5, 2.0), b=rng.uniform(0.0, 0.5),
                             c=rng.uniform(0.5, 1.5)) for _ in range(members)]
    x0 = rng.uniform(-2.0, 2.0, (members, 2))
    t_span = [(0.0, rng.uniform(1.0, 5.0)) for _ in range(members)]
    u = rng.uniform(-0.5, 0.5, (members, 1))
    t_eval = [0.25, 0.5, 0.75]
    results = nldyn.integrate_ensemble(method, models, x0, t_span, u=u, t_eval=t_eval,
                                       threads=threads, **options)
    assert len(results) == members
    for i, result in enumerate(results):
        single = nldyn.integrate(method, models[i], x0[i], t_span[i], u=u[i], t_eval=t_eval,
                                 **options)
        assert result.ok
        assert_same_run(result, single)


def test_shared_model_and_span_with_per_member_states_and_a_cosine_input():
    model = nldyn.Duffing(damping=0.2, nonlinearity=1.0)
    x0 = np.column_stack([np.linspace(-2.0, 2.0, 17), np.zeros(17)])
    signal = nldyn.CosineSignal(0.3, 1.2)
    results = nldyn.integrate_ensemble("Verner98", model, x0, (0.0, 10.0), u=signal,
                                       rtol=1e-10, atol=1e-10, record_steps=True, threads=2)
    for i, result in enumerate(results):
        assert_same_run(result, nldyn.integrate("Verner98", model, x0[i], (0.0, 10.0), u=signal,
                                                rtol=1e-10, atol=1e-10, record_steps=True))
    # Different members, different runs (the states are not one member's repeated).
    assert len({tuple(r.x) for r in results}) == 17


def test_a_member_that_fails_numerically_keeps_its_status_and_the_others_go_on():
    model = nldyn.Duffing(nonlinearity=1.0)
    x0 = [[0.1, 0.0], [0.2, 0.0], [1e60, 1e60], [0.3, 0.0]]
    results = nldyn.integrate_ensemble("ExplicitEuler", model, x0, (0.0, 2.0), dt=0.5, threads=2)
    assert [r.ok for r in results] == [True, True, False, True]
    for i, result in enumerate(results):
        assert_same_run(result, nldyn.integrate("ExplicitEuler", model, x0[i], (0.0, 2.0),
                                                dt=0.5))


def test_ensemble_arguments_raise_value_error():
    pendulum = nldyn.Pendulum()
    x0 = np.zeros((3, 2))
    with pytest.raises(ValueError, match="method 'RK45' is unknown"):
        nldyn.integrate_ensemble("RK45", pendulum, x0, (0.0, 1.0))
    # The lowest-indexed member whose arguments are refused is named, whatever the threads.
    spans = [(0.0, 1.0), (0.0, 0.5), (0.0, 0.2), (0.0, 1.0)]
    for threads in (1, 2, 4):
        with pytest.raises(ValueError, match="member 1: .*t_eval"):
            nldyn.integrate_ensemble("DormandPrince54", pendulum, np.zeros((4, 2)), spans,
                                     t_eval=[0.9], threads=threads)
    with pytest.raises(ValueError, match="member 0: .*x0 has 3 components"):
        nldyn.integrate_ensemble("DormandPrince54", pendulum, np.zeros((2, 3)), (0.0, 1.0))
    with pytest.raises(ValueError, match="disagree on the number of members"):
        nldyn.integrate_ensemble("DormandPrince54", [pendulum] * 2, x0, (0.0, 1.0))
    with pytest.raises(ValueError, match="give the members"):
        nldyn.integrate_ensemble("DormandPrince54", pendulum, [0.0, 0.0], (0.0, 1.0))
    with pytest.raises(ValueError, match="must be an nldyn model"):
        nldyn.integrate_ensemble("DormandPrince54", [lambda t, x: x] * 3, x0, (0.0, 1.0))
    with pytest.raises(ValueError, match="t_span must be"):
        nldyn.integrate_ensemble("DormandPrince54", pendulum, x0, (0.0, 1.0, 2.0))
    with pytest.raises(ValueError, match="thread count = -1 is invalid"):
        nldyn.integrate_ensemble("DormandPrince54", pendulum, x0, (0.0, 1.0), threads=-1)
    assert nldyn.integrate_ensemble("DormandPrince54", [], np.zeros((0, 2)), (0.0, 1.0)) == []
