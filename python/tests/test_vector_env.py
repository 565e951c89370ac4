# SPDX-License-Identifier: MIT
"""The vectorised environments against gymnasium's documented semantics: one step against an
independent numpy re-implementation of Pendulum-v1's and CartPole-v1's equations, seeded
resets, the reward and termination rules, both autoreset modes (each checked against the
other), shapes, dtypes, views, bounds, bad actions, and the guarded gymnasium registration."""
import math
import sys
import types

import numpy as np
import pytest

import nldyn

pytestmark = pytest.mark.skipif(not hasattr(nldyn, "PendulumVectorEnv"),
                                reason="the module was built without the batch layer (xsimd)")

# Pendulum-v1 (gymnasium/envs/classic_control/pendulum.py).
G, M, L, DT, MAX_SPEED, MAX_TORQUE = 10.0, 1.0, 1.0, 0.05, 8.0, 2.0
# CartPole-v1 (gymnasium/envs/classic_control/cartpole.py).
GRAVITY, MASSCART, MASSPOLE, LENGTH, FORCE, TAU = 9.8, 1.0, 0.1, 0.5, 10.0, 0.02
X_THRESHOLD, THETA_THRESHOLD = 2.4, 12 * 2 * math.pi / 360


def angle_normalize(x):
    return ((x + np.pi) % (2 * np.pi)) - np.pi


def pendulum_reference(obs, torque, kinematics):
    """gym's step from the observation (cos th, sin th, thdot): (new obs, reward)."""
    th = np.arctan2(obs[:, 1], obs[:, 0])
    thdot = obs[:, 2]
    u = np.clip(torque, -MAX_TORQUE, MAX_TORQUE)
    reward = -(angle_normalize(th) ** 2 + 0.1 * thdot ** 2 + 0.001 * u ** 2)
    if kinematics == "euler":
        newthdot = thdot + (3 * G / (2 * L) * np.sin(th) + 3.0 / (M * L ** 2) * u) * DT
        newthdot = np.clip(newthdot, -MAX_SPEED, MAX_SPEED)
        newth = th + newthdot * DT
    else:  # classic RK4 of th'' = 3 g / (2 l) sin th + 3 / (m l^2) u, then the speed clipped
        def f(y):
            return np.array([y[1], 3 * G / (2 * L) * np.sin(y[0]) + 3.0 / (M * L ** 2) * u])
        y = np.array([th, thdot])
        k1 = f(y)
        k2 = f(y + DT / 2 * k1)
        k3 = f(y + DT / 2 * k2)
        k4 = f(y + DT * k3)
        y = y + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        newth, newthdot = y[0], np.clip(y[1], -MAX_SPEED, MAX_SPEED)
    return np.column_stack([np.cos(newth), np.sin(newth), newthdot]), reward


def cart_pole_reference(obs, action, kinematics):
    """gym's step from the observation (x, x_dot, theta, theta_dot): (new obs, terminated)."""
    x, x_dot, theta, theta_dot = obs.T
    force = np.where(action == 1, FORCE, -FORCE)
    total_mass = MASSPOLE + MASSCART
    polemass_length = MASSPOLE * LENGTH
    costheta, sintheta = np.cos(theta), np.sin(theta)
    temp = (force + polemass_length * theta_dot ** 2 * sintheta) / total_mass
    thetaacc = (GRAVITY * sintheta - costheta * temp) / (
        LENGTH * (4.0 / 3.0 - MASSPOLE * costheta ** 2 / total_mass))
    xacc = temp - polemass_length * thetaacc * costheta / total_mass
    if kinematics == "euler":
        x, x_dot = x + TAU * x_dot, x_dot + TAU * xacc
        theta, theta_dot = theta + TAU * theta_dot, theta_dot + TAU * thetaacc
    else:  # "semi-implicit euler"
        x_dot = x_dot + TAU * xacc
        x = x + TAU * x_dot
        theta_dot = theta_dot + TAU * thetaacc
        theta = theta + TAU * theta_dot
    terminated = (x < -X_THRESHOLD) | (x > X_THRESHOLD) | (theta < -THETA_THRESHOLD) | (
        theta > THETA_THRESHOLD)
    return np.column_stack([x, x_dot, theta, theta_dot]), terminated


@pytest.mark.parametrize("kinematics", ["euler", "rk4"])
def test_pendulum_step_matches_a_numpy_reimplementation_of_gyms_equations(kinematics, rng):
    env = nldyn.PendulumVectorEnv(64, seed=3, kinematics=kinematics)
    obs, info = env.reset(seed=11)
    assert info == {}
    for _ in range(30):
        # Torques beyond the limits check the clipping, fast states the speed clipping.
        torque = rng.uniform(-3.0, 3.0, 64)
        expected, expected_reward = pendulum_reference(obs, torque, kinematics)
        obs, reward, terminated, truncated, _ = env.step(torque.reshape(64, 1))
        # Rounding only: the C++ model steps th + pi, gym th.
        np.testing.assert_allclose(obs, expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(reward, expected_reward, rtol=0, atol=1e-12)
        assert not terminated.any() and not truncated.any()
    clipped = 0
    for _ in range(150):  # pumping energy in until the speed limit clips
        torque = np.where(obs[:, 2] >= 0, 2.5, -2.5)
        expected, expected_reward = pendulum_reference(obs, torque, kinematics)
        obs, reward, _, truncated, _ = env.step(torque)
        if truncated.any():
            break
        np.testing.assert_allclose(obs, expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(reward, expected_reward, rtol=0, atol=1e-12)
        clipped += int(np.sum(np.abs(obs[:, 2]) == MAX_SPEED))
    assert clipped > 0


@pytest.mark.parametrize("kinematics", ["euler", "semi-implicit euler"])
def test_cart_pole_step_matches_a_numpy_reimplementation_of_gyms_equations(kinematics, rng):
    env = nldyn.CartPoleVectorEnv(50, seed=5, kinematics=kinematics, max_episode_steps=10 ** 6)
    obs, _ = env.reset(seed=8)
    ended = 0
    stepped = np.ones(50, bool)  # the next-step autoreset skips those that just ended
    for _ in range(60):
        action = rng.integers(0, 2, 50)
        expected, expected_terminated = cart_pole_reference(obs, action, kinematics)
        obs_next, reward, terminated, truncated, _ = env.step(action)
        # The reformulated equations of motion (A.42)-(A.44) round differently from gym's.
        np.testing.assert_allclose(obs_next[stepped], expected[stepped], rtol=0, atol=1e-12)
        np.testing.assert_array_equal(terminated[stepped], expected_terminated[stepped])
        np.testing.assert_array_equal(reward, np.where(stepped, 1.0, 0.0))
        assert not truncated.any()
        ended += int(terminated.sum())
        stepped = ~(terminated | truncated)
        obs = obs_next
    assert ended > 0  # random pushes end some episodes: the termination rule was exercised


def test_cart_pole_rk4_kinematics_is_classic_rk4_of_the_continuous_model():
    # A numpy RK4 of the CartPole model's f (tested against closed forms in test_models.py),
    # and a tight integration of the same model as a check of the flow.
    env = nldyn.CartPoleVectorEnv(1, seed=2, kinematics="rk4")
    obs, _ = env.reset(seed=2)
    model = nldyn.CartPole.classic_benchmark()
    u = np.array([FORCE])

    def f(y):
        return model.f(y, u)

    x = np.array([obs[0, 2], obs[0, 3], obs[0, 0], obs[0, 1]])  # nldyn's (theta, theta', y, y')
    exact = x.copy()
    for _ in range(6):  # before the pole passes 12 degrees
        obs, _, terminated, _, _ = env.step(np.array([1]))
        assert not terminated[0]
        k1 = f(x)
        k2 = f(x + TAU / 2 * k1)
        k3 = f(x + TAU / 2 * k2)
        k4 = f(x + TAU * k3)
        x = x + TAU / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        exact = nldyn.integrate("DormandPrince853", model, exact, (0.0, TAU), u=FORCE,
                                rtol=1e-13, atol=1e-13).x
        np.testing.assert_allclose(obs[0], [x[2], x[3], x[0], x[1]], rtol=0, atol=1e-12)
    # RK4's global error after 6 steps of 0.02 with theta'' ~ 15 rad/s^2 is ~1e-6.
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-5)


def test_seeded_resets_are_reproducible_and_per_sub_environment():
    a = nldyn.PendulumVectorEnv(5, seed=1)
    b = nldyn.PendulumVectorEnv(3, seed=2)
    obs_a, _ = a.reset(seed=123)
    obs_b, _ = b.reset(seed=123)
    np.testing.assert_array_equal(obs_a[:3], obs_b)  # sub-environment i draws from (seed, i)
    np.testing.assert_array_equal(a.reset(seed=123)[0], obs_a)
    assert not np.array_equal(a.reset(seed=124)[0], obs_a)
    assert len({tuple(row) for row in obs_a}) == 5  # distinct streams
    # The constructor's seed is a reset with that seed.
    a.reset(seed=123)
    np.testing.assert_array_equal(nldyn.PendulumVectorEnv(5, seed=123).states, a.states)
    c = nldyn.CartPoleVectorEnv(4000, seed=9)
    obs, _ = c.reset(seed=9)
    assert obs.min() >= -0.05 and obs.max() < 0.05  # gym's uniform(-0.05, 0.05)
    assert obs.min() < -0.049 and obs.max() > 0.049
    # A None seed is fresh entropy: two resets differ.
    assert not np.array_equal(c.reset()[0], c.reset()[0])


def test_pendulum_reset_distribution_is_gyms():
    env = nldyn.PendulumVectorEnv(4000, seed=4)
    obs, _ = env.reset(seed=4)
    th = np.arctan2(obs[:, 1], obs[:, 0])
    assert th.min() >= -np.pi and th.max() <= np.pi and obs[:, 2].min() >= -1.0
    assert obs[:, 2].max() < 1.0
    # Uniform: the mean of 4000 draws of U(-1, 1) is within 4 sigma = 4 / sqrt(3 * 4000).
    assert abs(obs[:, 2].mean()) < 4 / math.sqrt(3 * 4000)
    np.testing.assert_allclose(np.hypot(obs[:, 0], obs[:, 1]), 1.0, rtol=0, atol=1e-15)


def run_truncating(mode, steps):
    env = nldyn.PendulumVectorEnv(4, seed=0, max_episode_steps=3, autoreset_mode=mode)
    env.reset(seed=31)
    results = []
    for k in range(steps):
        actions = np.full((4, 1), 0.5 if k % 2 else -0.5)
        results.append(env.step(actions))
    return results


def test_next_step_autoreset_resets_on_the_step_after_the_episode_ends():
    r = run_truncating("next_step", 5)
    for k in (0, 1):
        assert not r[k][3].any()
    assert r[2][3].all() and not r[2][2].any()  # step 3: truncated by the time limit
    obs, reward, terminated, truncated, info = r[3]
    # The reset step: reward 0, no flags, the new episode's first observation.
    np.testing.assert_array_equal(reward, 0.0)
    assert not terminated.any() and not truncated.any() and info == {}
    assert np.all(np.abs(obs[:, 2]) < 1.0)
    # The reset step ignores the actions: other actions give the same observations.
    env = nldyn.PendulumVectorEnv(4, seed=0, max_episode_steps=3)
    env.reset(seed=31)
    for k in range(3):
        env.step(np.full((4, 1), 0.5 if k % 2 else -0.5))
    np.testing.assert_array_equal(env.step(np.full(4, 2.0))[0], obs)
    assert (r[4][1] != 0).all()  # stepping again


def test_same_step_autoreset_matches_next_step_one_step_earlier():
    nxt = run_truncating("next_step", 4)
    same = run_truncating("same_step", 3)
    obs, reward, terminated, truncated, info = same[2]
    assert truncated.all()
    np.testing.assert_array_equal(reward, nxt[2][1])
    # The episode's last observation is the final_obs; the observation is the next episode's.
    assert info["_final_obs"].all() and info["_final_info"].all()
    np.testing.assert_array_equal(np.stack(info["final_obs"]), nxt[2][0])
    np.testing.assert_array_equal(obs, nxt[3][0])
    assert same[1][4] == {}  # no episode ended: no final_obs


def test_cart_pole_termination_and_the_reward_of_the_terminating_step():
    env = nldyn.CartPoleVectorEnv(3, seed=1, autoreset_mode="same_step")
    env.reset(seed=1)
    ones = np.ones(3, dtype=np.int64)
    for step in range(1, 200):
        obs, reward, terminated, truncated, info = env.step(ones)
        np.testing.assert_array_equal(reward, 1.0)  # the terminating step is rewarded too
        if terminated.any():
            break
    final = np.stack([info["final_obs"][i] for i in np.flatnonzero(terminated)])
    assert np.all((np.abs(final[:, 0]) > X_THRESHOLD) | (np.abs(final[:, 2]) > THETA_THRESHOLD))
    assert np.all(np.abs(obs[terminated]) <= 0.05)  # reset at once in the same-step mode
    assert 5 < step < 100


def test_shapes_dtypes_views_and_copies():
    env = nldyn.PendulumVectorEnv(6, seed=0)
    obs, _ = env.reset(seed=0)
    result = env.step(np.zeros(6))
    obs1, reward, terminated, truncated, info = result
    assert obs1.shape == (6, 3) and obs1.dtype == np.float64
    assert reward.shape == (6,) and reward.dtype == np.float64
    assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert terminated.shape == truncated.shape == (6,)
    kept = obs1.copy()
    env.step(np.ones(6))
    np.testing.assert_array_equal(obs1, kept)  # copy=True: a later step leaves it alone
    states = env.states
    assert states.shape == (2, 6) and not states.flags.writeable
    obs2 = env.step(np.ones(6))[0]
    # The view follows the environment: nldyn's x1 = th + pi.
    np.testing.assert_allclose(np.cos(states[0] - np.pi), obs2[:, 0], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(states[1], obs2[:, 2])

    view = nldyn.CartPoleVectorEnv(5, seed=0, copy=False)
    first = view.step(np.zeros(5, dtype=int))
    second = view.step(np.ones(5, dtype=int))
    for a, b in zip(first[:4], second[:4]):
        assert a is not None and np.shares_memory(a, b)  # the same buffers, refilled
    assert not second[1].flags.writeable
    assert view.copy is False and view.kinematics == "euler"
    assert view.autoreset_mode == "next_step" and view.max_episode_steps == 500


def test_spaces_bound_the_observations_and_actions():
    env = nldyn.PendulumVectorEnv(8, seed=0)
    obs, _ = env.reset(seed=0)
    space = env.observation_space
    np.testing.assert_array_equal(space.high[0], [1.0, 1.0, 8.0])
    np.testing.assert_array_equal(space.low, -space.high)
    assert space.shape == (8, 3) and env.single_observation_space.shape == (3,)
    assert env.action_space.shape == (8, 1)
    np.testing.assert_array_equal(env.single_action_space.high, [2.0])
    for _ in range(50):
        assert space.contains(obs)
        obs = env.step(np.full(8, 2.0))[0]
    cart = nldyn.CartPoleVectorEnv(2, seed=0)
    high = cart.single_observation_space.high
    np.testing.assert_allclose(high[[0, 2]], [4.8, 2 * THETA_THRESHOLD], rtol=1e-15)
    assert high[1] == high[3] == np.finfo(np.float32).max
    if "gymnasium" not in sys.modules:
        try:
            import gymnasium  # noqa: F401
        except ImportError:
            assert isinstance(space, nldyn.Bounds)
            actions = cart.action_space
            np.testing.assert_array_equal(actions.low, [0, 0])
            np.testing.assert_array_equal(actions.high, [1, 1])
            assert actions.dtype == np.int64 and cart.single_action_space.shape == ()


def test_bad_actions_and_arguments_raise_value_error():
    pendulum = nldyn.PendulumVectorEnv(3, seed=0)
    with pytest.raises(ValueError, match=r"torque 1 = nan is invalid: it must be a number"):
        pendulum.step([0.0, math.nan, 0.0])
    with pytest.raises(ValueError, match=r"shape \(3, 1\) or \(3,\)"):
        pendulum.step(np.zeros(4))
    with pytest.raises(ValueError, match=r"shape \(3, 1\) or \(3,\)"):
        pendulum.step(np.zeros((3, 2)))
    cart = nldyn.CartPoleVectorEnv(3, seed=0)
    before = cart.states.copy()
    with pytest.raises(ValueError, match=r"action 2 = 2.0* is invalid: it must be 0"):
        cart.step([0, 1, 2])
    with pytest.raises(ValueError, match=r"action 0 = 0.50* is invalid"):
        cart.step([0.5, 1, 1])
    with pytest.raises(ValueError, match=r"action 1 = -1.0* is invalid"):
        cart.step(np.array([0, -1, 1]))
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        cart.step(np.zeros((3, 1)))
    np.testing.assert_array_equal(cart.states, before)  # a refused step changes nothing
    with pytest.raises(ValueError, match="kinematics 'rk45' is invalid"):
        nldyn.CartPoleVectorEnv(2, kinematics="rk45")
    with pytest.raises(ValueError, match="autoreset_mode 'disabled' is invalid"):
        nldyn.PendulumVectorEnv(2, autoreset_mode="disabled")
    with pytest.raises(ValueError, match=r"the number of environments = 0 is invalid: it must be"):
        nldyn.PendulumVectorEnv(0)
    with pytest.raises(ValueError, match="max_episode_steps = 0 is invalid"):
        nldyn.CartPoleVectorEnv(2, max_episode_steps=0)
    with pytest.raises(ValueError, match="seed = -1 is invalid"):
        cart.reset(seed=-1)
    with pytest.raises(ValueError, match="options are not supported"):
        cart.reset(seed=1, options={"low": 0.1})
    assert cart.reset(seed=1, options={})[1] == {}


def test_gymnasium_registration_is_guarded_and_registers_vector_entry_points(monkeypatch):
    calls = {}
    fake = types.ModuleType("gymnasium")
    fake.registry = {}

    def register(id, vector_entry_point):
        calls[id] = vector_entry_point
        fake.registry[id] = vector_entry_point

    fake.register = register
    spaces = types.ModuleType("gymnasium.spaces")
    spaces.Box = lambda low, high, dtype: ("Box", low.shape, dtype)
    spaces.Discrete = lambda n: ("Discrete", n)
    spaces.MultiDiscrete = lambda nvec: ("MultiDiscrete", tuple(nvec))
    fake.spaces = spaces
    monkeypatch.setitem(sys.modules, "gymnasium", fake)
    monkeypatch.setitem(sys.modules, "gymnasium.spaces", spaces)
    assert nldyn.register_with_gymnasium()
    assert set(calls) == {"nldyn/Pendulum-v1", "nldyn/CartPole-v1"}
    env = calls["nldyn/CartPole-v1"](num_envs=3, seed=0)
    assert isinstance(env, nldyn.CartPoleVectorEnv) and env.num_envs == 3
    assert env.single_action_space == ("Discrete", 2)
    assert env.action_space == ("MultiDiscrete", (2, 2, 2))
    assert env.observation_space == ("Box", (3, 4), np.float64)
    nldyn.register_with_gymnasium()  # registered ids are left alone
    assert len(calls) == 2
    monkeypatch.setitem(sys.modules, "gymnasium", None)  # import gymnasium raises ImportError
    assert nldyn.register_with_gymnasium() is False
