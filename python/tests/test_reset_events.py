# SPDX-License-Identifier: MIT
"""Reset events from Python: a bouncing ball and an oscillator with an impact law against
their closed-form impact times and speeds."""
import math

import numpy as np
import pytest

import nldyn

GRAVITY = 9.81


def ball(t, x):
    return np.array([x[1], -GRAVITY])


def bounce_times(height, restitution, count):
    """Impact times of a ball dropped from rest at `height`: the first after sqrt(2 h / g), then
    flights of 2 e^k v1 / g with v1 = g t1."""
    t1 = math.sqrt(2 * height / GRAVITY)
    v1 = GRAVITY * t1
    times = [t1]
    for k in range(1, count):
        times.append(times[-1] + 2 * restitution ** k * v1 / GRAVITY)
    return np.array(times), v1


@pytest.mark.parametrize("method", ["DormandPrince54", "Tsitouras54", "RungeKutta4"])
def test_bouncing_ball_impacts_at_the_closed_form_times(method):
    e, height = 0.8, 2.0
    expected, v1 = bounce_times(height, e, 6)
    ground = nldyn.reset_event(lambda t, x: x[0],
                               lambda t, x: np.array([0.0, -e * x[1]]),
                               nldyn.EventDirection.falling)
    t_end = expected[-1] + 0.5 * (expected[-1] - expected[-2])  # before the seventh impact
    options = {"dt": 1e-2} if method == "RungeKutta4" else {"rtol": 1e-10, "atol": 1e-12}
    result = nldyn.integrate(method, ball, [height, 0.0], (0.0, t_end), events=[ground],
                             **options)
    assert result.status == nldyn.IntegrationStatus.success
    times = np.array([r.t for r in result.events])
    # The flight is a parabola, which these methods of order >= 3 integrate exactly: the
    # impacts are located to the root finder's few ulps.
    np.testing.assert_allclose(times, expected, rtol=0, atol=1e-12)
    speeds = np.array([r.x[1] for r in result.events])  # recorded before the reset
    np.testing.assert_allclose(speeds, -v1 * e ** np.arange(6), rtol=1e-12)
    assert all(r.index == 0 and not r.rising for r in result.events)
    # After the last impact the ball rises at e^6 v1 from the ground; each impact time's
    # rounding (~1e-13) moves the later speeds by g times it, over six impacts.
    dt = t_end - expected[-1]
    v = e ** 6 * v1
    np.testing.assert_allclose(result.x, [v * dt - GRAVITY * dt ** 2 / 2, v - GRAVITY * dt],
                               rtol=0, atol=3e-11)


def test_an_impact_law_on_a_model_restarts_each_half_period():
    # y'' = -k y (Duffing without damping or cubic term) released from y0 at rest; at each
    # downward crossing of y = 0 the speed is reversed and scaled by e: crossings at
    # pi / (2 w) + k pi / w, the amplitude shrinking by e per impact.
    k, e, y0 = 4.0, 0.5, 1.0
    w = math.sqrt(k)
    model = nldyn.Duffing(mass=1.0, damping=0.0, stiffness=k, nonlinearity=0.0)
    wall = nldyn.Event(lambda t, x: x[0], nldyn.EventDirection.falling,
                       reset=lambda t, x: np.array([x[0], -e * x[1]]))
    peaks = nldyn.record_event(lambda t, x: x[1], nldyn.EventDirection.falling)
    result = nldyn.integrate("DormandPrince853", model, [y0, 0.0], (0.0, 3.2 * math.pi / w),
                             rtol=1e-12, atol=1e-13, events=[wall, peaks])
    impacts = [r for r in result.events if r.index == 0]
    maxima = [r for r in result.events if r.index == 1]
    expected = math.pi / (2 * w) + np.arange(3) * math.pi / w
    # rtol = 1e-12 on a harmonic oscillator: the crossings to ~1e-11.
    np.testing.assert_allclose([r.t for r in impacts], expected, rtol=0, atol=1e-10)
    np.testing.assert_allclose([r.x[1] for r in impacts], -w * y0 * e ** np.arange(3),
                               rtol=1e-10)
    # Between impacts the mass rises to e^k y0, a quarter period after each impact.
    np.testing.assert_allclose([r.t for r in maxima], expected[:3] + math.pi / (2 * w),
                               rtol=0, atol=1e-10)
    np.testing.assert_allclose([r.x[0] for r in maxima], y0 * e ** np.arange(1, 4), rtol=1e-10)


def test_a_reset_returning_none_stops_at_the_event():
    stop = nldyn.reset_event(lambda t, x: x[0], lambda t, x: None, nldyn.EventDirection.falling)
    result = nldyn.integrate("DormandPrince54", ball, [2.0, 0.0], (0.0, 5.0), rtol=1e-10,
                             atol=1e-12, events=[stop])
    assert result.status == nldyn.IntegrationStatus.stopped_by_event and result.ok
    np.testing.assert_allclose(result.t, math.sqrt(4.0 / GRAVITY), rtol=1e-12)
    np.testing.assert_allclose(result.x[0], 0.0, atol=1e-12)


def test_a_non_finite_reset_ends_the_run_at_the_event_with_the_state_before_it():
    bad = nldyn.reset_event(lambda t, x: x[0], lambda t, x: np.array([0.0, math.nan]))
    result = nldyn.integrate("DormandPrince54", ball, [2.0, 0.0], (0.0, 5.0), rtol=1e-10,
                             atol=1e-12, events=[bad])
    assert not result.ok and np.all(np.isfinite(result.x))
    np.testing.assert_allclose(result.t, math.sqrt(4.0 / GRAVITY), rtol=1e-12)


def test_bad_resets_raise_value_error():
    wrong_size = nldyn.reset_event(lambda t, x: x[0], lambda t, x: np.zeros(3))
    with pytest.raises(ValueError, match=r"reset\(t, x\) must return None or a 1-d array of 2"):
        nldyn.integrate("DormandPrince54", ball, [2.0, 0.0], (0.0, 5.0), events=[wrong_size])
    with pytest.raises(ValueError, match="reset must be None or a callable"):
        nldyn.Event(lambda t, x: x[0], reset=3.0)
    event = nldyn.reset_event(lambda t, x: x[0], ball)
    assert event.reset is ball and nldyn.record_event(lambda t, x: x[0]).reset is None
