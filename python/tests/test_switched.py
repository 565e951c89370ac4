# SPDX-License-Identifier: MIT
"""integrate_switched: the stick-slip closed forms of Khalil (A.6)."""
import math

import numpy as np
import pytest

import nldyn


def coulomb_model(mu_s=0.15, mu_k=0.1):
    return nldyn.StickSlipMassSpring(nldyn.LinearSpring(1.0),
                                     nldyn.StaticCoulombViscousFriction(mu_s, mu_k, 0.0),
                                     mass=1.0, gravity=9.81)


@pytest.mark.parametrize("method", ["DormandPrince54", "DormandPrince853", "Rodas4", "TrBdf2",
                                    "StiffnessSwitching"])
def test_turning_points_follow_the_closed_form_and_the_mass_sticks(method):
    # m = k = 1, mu_k = 0.1, g = 9.81: y_{n+1} = -y_n + 2 d sign(y_n), d = mu_k m g / k, half
    # periods of pi; it sticks for good at the first |k y_n| <= mu_s m g (MODELS.md).
    d = 0.1 * 9.81
    expected = [5.5]
    while abs(expected[-1]) > 0.15 * 9.81:
        expected.append(-expected[-1] + 2 * d * math.copysign(1.0, expected[-1]))
    # TR-BDF2 is second order: 1e-9 gives it ~1e-5 in the switch times, the others 1e-11 ~1e-8.
    tol, time_error = (1e-9, 2e-5) if method == "TrBdf2" else (1e-11, 1e-6)
    result = nldyn.integrate_switched(method, coulomb_model(), [5.5, 0.0], (0.0, 20.0),
                                      rtol=tol, atol=tol)
    assert result.status == nldyn.IntegrationStatus.success
    turning = [s for s in result.switches if s.to_mode != s.from_mode]
    positions = [s.x[0] for s in turning]
    np.testing.assert_allclose(positions[:len(expected) - 1], expected[1:], atol=1e-6)
    np.testing.assert_allclose([s.t for s in turning[:3]], [math.pi, 2 * math.pi, 3 * math.pi],
                               atol=time_error)
    assert turning[len(expected) - 2].to_mode == nldyn.FrictionMode.stuck
    assert result.mode == nldyn.FrictionMode.stuck
    np.testing.assert_allclose(result.x, [expected[-1], 0.0], atol=1e-6)
    assert result.x[1] == 0.0  # stuck exactly, no chatter


def test_forced_stick_slip_breaks_away_when_the_force_exceeds_static_friction():
    # From rest at y = 0 under u = A sin(w t): stuck until A sin(w t) = mu_s m g.
    model = coulomb_model()
    amplitude, omega = 3.0, 0.5
    limit = 0.15 * 9.81  # mu_s m g
    python = nldyn.integrate_switched(
        "DormandPrince54", model, [0.0, 0.0], (0.0, 10.0), rtol=1e-10, atol=1e-12,
        signal=lambda t: amplitude * math.sin(omega * t))
    first = python.switches[0]
    assert first.from_mode == nldyn.FrictionMode.stuck
    assert first.to_mode == nldyn.FrictionMode.slipping_forward
    assert first.t == pytest.approx(math.asin(limit / amplitude) / omega, abs=1e-6)
    cpp = nldyn.integrate_switched(
        "DormandPrince54", model, [0.0, 0.0], (0.0, 10.0), rtol=1e-10, atol=1e-12,
        u=nldyn.CosineSignal(amplitude, omega, -math.pi / 2))
    assert cpp.switches[0].t == pytest.approx(first.t, abs=1e-9)
    np.testing.assert_allclose(cpp.x, python.x, atol=1e-8)


def test_hybrid_runs_refuse_a_smooth_model_and_a_feedback():
    with pytest.raises(TypeError):
        nldyn.integrate_switched("DormandPrince54", nldyn.Pendulum(), [1.0, 0.0], (0, 1))
    with pytest.raises(ValueError, match="unknown"):
        nldyn.integrate_switched("Nope", coulomb_model(), [1.0, 0.0], (0, 1))


def coulomb_zero_crossings(y0=5.5):
    # The times of y = 0 from rest at y0 > 0 (m = k = 1, mu_k = 0.1, g = 9.81, mu_s = 0.15):
    # each slip is a half period pi of y(t) = s d + (y_n - s d) cos(t - t_n), s = sign(y_n),
    # d = mu_k m g / k, from the turning point y_n at t_n = n pi, until the mass sticks at the
    # first |k y_n| <= mu_s m g (Khalil (A.6), MODELS.md).
    d = 0.1 * 9.81
    times, y, start = [], y0, 0.0
    while abs(y) > 0.15 * 9.81:
        s = math.copysign(1.0, y)
        ratio = -s * d / (y - s * d)
        if abs(ratio) <= 1:  # this half period crosses y = 0
            times.append(start + math.acos(ratio))
        y, start = -y + 2 * d * s, start + math.pi
    return times


def test_events_record_zero_crossings_across_the_modes_without_moving_the_switches():
    crossings = coulomb_zero_crossings()
    assert len(crossings) == 2  # 5.5 -> -3.54 -> 1.58 -> 0.39 (stuck): the last slip stays > 0
    plain = nldyn.integrate_switched("DormandPrince54", coulomb_model(), [5.5, 0.0], (0.0, 20.0),
                                     rtol=1e-11, atol=1e-11)
    recorded = nldyn.integrate_switched("DormandPrince54", coulomb_model(), [5.5, 0.0],
                                        (0.0, 20.0), rtol=1e-11, atol=1e-11,
                                        events=[lambda t, x: x[0]])
    assert recorded.status == nldyn.IntegrationStatus.success
    times = [e.t for e in recorded.events]
    np.testing.assert_allclose(times, crossings, atol=1e-8)
    assert all(abs(e.x[0]) < 1e-9 for e in recorded.events)
    assert [e.rising for e in recorded.events] == [False, True]
    # Recording events end no step: the switches and the end state are those of the plain run.
    assert [s.t for s in recorded.switches] == [s.t for s in plain.switches]
    np.testing.assert_array_equal(recorded.x, plain.x)
    assert recorded.statistics.accepted_steps == plain.statistics.accepted_steps


def test_a_terminal_event_counts_its_occurrences_across_the_pieces_and_stops_the_run():
    crossings = coulomb_zero_crossings()
    # The second crossing of y = 0 lies in the second slip, a piece of its own.
    stop = nldyn.integrate_switched(
        "Rodas4", coulomb_model(), [5.5, 0.0], (0.0, 20.0), rtol=1e-10, atol=1e-10,
        events=[nldyn.Event(lambda t, x: x[0], stop_after=2)])
    assert stop.status == nldyn.IntegrationStatus.stopped_by_event
    assert stop.t == pytest.approx(crossings[1], abs=1e-7)
    assert len(stop.events) == 2 and stop.events[-1].t == stop.t
    assert stop.x[0] == pytest.approx(0.0, abs=1e-9)
    assert len(stop.switches) == 1  # the turning point at pi, not the ones after the stop
    # Only rising crossings count: the first is the second crossing of either direction.
    rising = nldyn.integrate_switched(
        "DormandPrince54", coulomb_model(), [5.5, 0.0], (0.0, 20.0), rtol=1e-10, atol=1e-10,
        events=[nldyn.Event(lambda t, x: x[0], direction=nldyn.EventDirection.rising,
                            stop_after=1)])
    assert rising.status == nldyn.IntegrationStatus.stopped_by_event
    assert rising.t == pytest.approx(crossings[1], abs=1e-7)


def test_hybrid_runs_refuse_an_event_with_a_reset_and_too_many_events():
    with pytest.raises(ValueError, match="reset"):
        nldyn.integrate_switched("DormandPrince54", coulomb_model(), [5.5, 0.0], (0.0, 5.0),
                                 events=[nldyn.Event(lambda t, x: x[0],
                                                     reset=lambda t, x: -x)])
    with pytest.raises(ValueError, match="at most 4"):
        nldyn.integrate_switched("DormandPrince54", coulomb_model(), [5.5, 0.0], (0.0, 5.0),
                                 events=[lambda t, x: x[0]] * 5)
