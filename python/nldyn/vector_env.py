# SPDX-License-Identifier: MIT
"""The vectorised environments with gymnasium's vector API and their spaces.

``PendulumVectorEnv`` and ``CartPoleVectorEnv`` step ``num_envs`` sub-environments in C++
(nldyn::rl, on the batch engine)::

    env = nldyn.CartPoleVectorEnv(1024, seed=0)
    obs, info = env.reset(seed=42)                     # (1024, 4)
    obs, reward, terminated, truncated, info = env.step(np.ones(1024, dtype=int))

The spaces are gymnasium ``Box`` / ``Discrete`` / ``MultiDiscrete`` objects when gymnasium is
importable, else ``Bounds`` (plain numpy ``low`` and ``high`` arrays). With gymnasium, the
environments are registered as ``nldyn/Pendulum-v1`` and ``nldyn/CartPole-v1`` for
``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``.
"""
import numpy as np

from . import _nldyn


class Bounds:
    """A box of numpy bounds (the space when gymnasium is not installed): ``low <= x <= high``
    componentwise, ``shape`` and ``dtype`` as gymnasium's Box has them."""

    def __init__(self, low, high, dtype):
        self.dtype = np.dtype(dtype)
        self.low = np.asarray(low, dtype=self.dtype)
        self.high = np.asarray(high, dtype=self.dtype)
        if self.low.shape != self.high.shape:
            raise ValueError(f"nldyn.Bounds: low has shape {self.low.shape} and high "
                             f"{self.high.shape}; they must be equal")
        self.shape = self.low.shape

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Bounds(low={self.low}, high={self.high}, dtype={self.dtype})"


def _gymnasium_spaces():
    try:
        from gymnasium import spaces
    except ImportError:
        return None
    return spaces


def _box(low, high):
    spaces = _gymnasium_spaces()
    if spaces is None:
        return Bounds(low, high, np.float64)
    return spaces.Box(np.asarray(low, np.float64), np.asarray(high, np.float64),
                      dtype=np.float64)


def _discrete(n, count=None):
    """{0, ..., n-1}, or `count` of them side by side."""
    spaces = _gymnasium_spaces()
    if spaces is None:
        shape = () if count is None else (count,)
        return Bounds(np.zeros(shape, np.int64), np.full(shape, n - 1, np.int64), np.int64)
    return spaces.Discrete(n) if count is None else spaces.MultiDiscrete(np.full(count, n))


def _batched(low, high, num_envs):
    return np.tile(low, (num_envs, 1)), np.tile(high, (num_envs, 1))


class PendulumVectorEnv(_nldyn.PendulumVectorEnv):
    __doc__ = _nldyn.PendulumVectorEnv.__doc__
    # gymnasium's bounds of Pendulum-v1: |cos|, |sin| <= 1, |thdot| <= 8; |torque| <= 2.
    observation_high = np.array([1.0, 1.0, 8.0])
    action_high = np.array([2.0])

    @property
    def single_observation_space(self):
        return _box(-self.observation_high, self.observation_high)

    @property
    def observation_space(self):
        return _box(*_batched(-self.observation_high, self.observation_high, self.num_envs))

    @property
    def single_action_space(self):
        return _box(-self.action_high, self.action_high)

    @property
    def action_space(self):
        return _box(*_batched(-self.action_high, self.action_high, self.num_envs))

    def close(self):
        """Nothing to release (gymnasium's VectorEnv API)."""


class CartPoleVectorEnv(_nldyn.CartPoleVectorEnv):
    __doc__ = _nldyn.CartPoleVectorEnv.__doc__
    # gymnasium's bounds of CartPole-v1: twice the termination thresholds, and float32's
    # largest value for the speeds.
    observation_high = np.array([2 * 2.4, float(np.finfo(np.float32).max),
                                 2 * 12 * 2 * np.pi / 360, float(np.finfo(np.float32).max)])

    @property
    def single_observation_space(self):
        return _box(-self.observation_high, self.observation_high)

    @property
    def observation_space(self):
        return _box(*_batched(-self.observation_high, self.observation_high, self.num_envs))

    @property
    def single_action_space(self):
        return _discrete(2)

    @property
    def action_space(self):
        return _discrete(2, self.num_envs)

    def close(self):
        """Nothing to release (gymnasium's VectorEnv API)."""


def _make_vector(cls):
    def make(num_envs=1, **kwargs):
        return cls(num_envs, **kwargs)
    return make


def register_with_gymnasium():
    """Registers nldyn/Pendulum-v1 and nldyn/CartPole-v1 with gymnasium (vector entry points);
    returns False when gymnasium is not importable."""
    try:
        import gymnasium
    except ImportError:
        return False
    for name, cls in (("nldyn/Pendulum-v1", PendulumVectorEnv),
                      ("nldyn/CartPole-v1", CartPoleVectorEnv)):
        if name not in gymnasium.registry:
            gymnasium.register(id=name, vector_entry_point=_make_vector(cls))
    return True
