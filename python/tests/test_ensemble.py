# SPDX-License-Identifier: MIT
"""integrate_ensemble: every member, on any number of C++ threads, is bit for bit the single
integrate of that member, Python events and inputs included; failures stay with their member;
bad arguments raise ValueError and a callable's exception ends the ensemble."""
import math

import numpy as np
import pytest

import nldyn


def assert_same_run(member, single):
    assert member.status == single.status
    assert member.t == single.t
    assert [(e.index, e.t, tuple(e.x), e.rising) for e in member.events] == \
        [(e.index, e.t, tuple(e.x), e.rising) for e in single.events]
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


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_python_events_with_resets_and_terminal_events_per_member(threads):
    # y'' = -k y released at rest from y0: y = y0 cos(w t) falls through 0 at pi / (2 w) for
    # every amplitude. A wall there reverses and halves the speed; the speed's falling zeros
    # (the maxima of y) are recorded; a terminal event stops the run at the second impact.
    k, e = 4.0, 0.5
    w = math.sqrt(k)
    model = nldyn.Duffing(mass=1.0, damping=0.0, stiffness=k, nonlinearity=0.0)
    x0 = np.column_stack([np.linspace(0.5, 2.0, 7), np.zeros(7)])
    wall = nldyn.Event(lambda t, x: x[0], nldyn.EventDirection.falling,
                       reset=lambda t, x: np.array([x[0], -e * x[1]]))
    peaks = nldyn.record_event(lambda t, x: x[1], nldyn.EventDirection.falling)
    second_impact = nldyn.terminal_event(lambda t, x: x[0], nldyn.EventDirection.falling,
                                         occurrences=2)
    events = [wall, peaks, second_impact]
    options = dict(rtol=1e-12, atol=1e-13)
    results = nldyn.integrate_ensemble("DormandPrince853", model, x0, (0.0, 10.0),
                                       events=events, threads=threads, **options)
    impact = math.pi / (2 * w)
    for i, result in enumerate(results):
        assert_same_run(result, nldyn.integrate("DormandPrince853", model, x0[i], (0.0, 10.0),
                                                events=events, **options))
        # Against the closed form: impacts at pi/(2w) and 3 pi/(2w), the peak between them
        # at pi/w with height e y0.
        assert result.status == nldyn.IntegrationStatus.stopped_by_event
        assert result.t == pytest.approx(3 * impact, abs=1e-10)
        peak = [r for r in result.events if r.index == 1]
        assert len(peak) == 1
        assert peak[0].t == pytest.approx(2 * impact, abs=1e-10)
        assert peak[0].x[0] == pytest.approx(e * x0[i, 0], rel=1e-10)


def test_python_feedback_and_signal_are_the_single_runs_on_two_threads():
    # The same Python law closes every member: u = -K x with its exact gain (Rodas4), and a
    # signal u(t) = 0.3 sin t (RK4).
    K = np.array([[2.0, 1.5]])
    models = [nldyn.Pendulum(a=a, b=0.0) for a in (0.5, 1.0, 1.5, 2.0, 2.5)]
    x0 = [[0.5, 0.0], [1.0, 0.2], [-0.8, 0.1], [2.0, -0.5], [0.1, 0.0]]
    law = lambda t, x: float(-K @ x)  # noqa: E731
    gain = lambda t, x: -K  # noqa: E731
    closed = nldyn.integrate_ensemble("Rodas4", models, x0, (0.0, 5.0), rtol=1e-8, atol=1e-10,
                                      feedback=law, feedback_gain=gain, threads=2)
    driven = nldyn.integrate_ensemble("RungeKutta4", models, x0, (0.0, 5.0), dt=0.01,
                                      signal=lambda t: 0.3 * math.sin(t), threads=2)
    for i in range(len(models)):
        single = nldyn.integrate("Rodas4", models[i], x0[i], (0.0, 5.0), rtol=1e-8, atol=1e-10,
                                 feedback=law, feedback_gain=gain)
        assert_same_run(closed[i], single)
        assert closed[i].statistics.finite_difference_jacobians == 0
        assert_same_run(driven[i], nldyn.integrate("RungeKutta4", models[i], x0[i], (0.0, 5.0),
                                                   dt=0.01, signal=lambda t: 0.3 * math.sin(t)))
    # The frictionless pendulum keeps its energy; only the feedback's damping (1.5 theta')
    # brings every member to a tenth of its initial size by t = 5.
    for i, result in enumerate(closed):
        assert np.max(np.abs(result.x)) < 0.1 * np.max(np.abs(x0[i]))


def test_events_given_as_a_generator_reach_every_member():
    x0 = np.column_stack([np.linspace(0.5, 1.5, 4), np.zeros(4)])
    results = nldyn.integrate_ensemble(
        "DormandPrince54", nldyn.Pendulum(b=0.0), x0, (0.0, 10.0), rtol=1e-10, atol=1e-12,
        events=(g for g in [lambda t, x: x[0]]), threads=2)
    assert all(len(r.events) >= 3 for r in results)


def test_a_callables_exception_ends_the_ensemble_with_that_exception():
    x0 = np.zeros((6, 2))
    for threads in (1, 2):
        with pytest.raises(KeyError):
            nldyn.integrate_ensemble("RungeKutta4", nldyn.Pendulum(), x0, (0.0, 1.0), dt=0.1,
                                     feedback=lambda t, x: {}["missing"], threads=threads)

        def failing(t, x):
            if t > 0.5:
                raise ZeroDivisionError("from an event")
            return x[0] - 1.0
        with pytest.raises(ZeroDivisionError, match="from an event"):
            nldyn.integrate_ensemble("DormandPrince54", nldyn.Pendulum(), x0, (0.0, 1.0),
                                     events=[failing], threads=threads)
    with pytest.raises(ValueError, match="member 0: .*at most 4"):
        nldyn.integrate_ensemble("DormandPrince54", nldyn.Pendulum(), x0, (0.0, 1.0),
                                 events=[lambda t, x: x[0]] * 5)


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
