# SPDX-License-Identifier: MIT
"""nldyn: nonlinear dynamics models with analytic Jacobians, and their integrators.

The models of Khalil's *Nonlinear Systems*, Appendix A (Pendulum, SmoothMassSpring,
StickSlipMassSpring, Duffing, CartPole, CartPoleReduced) and every integration method of the
C++ library by its C++ name, over numpy arrays::

    import nldyn
    pendulum = nldyn.Pendulum(b=0.2)
    result = nldyn.integrate("DormandPrince54", pendulum, [2.5, 0.0], (0.0, 20.0),
                             rtol=1e-8, atol=1e-10, t_eval=numpy.linspace(0, 20, 201))
    result.times, result.states   # (201,), (201, 2)

Discretised models give the step map of a fixed-step method with its exact Jacobians, and
the vectorised environments (nldyn.vector_env) have gymnasium's vector API::

    plant = nldyn.DiscretizedModel("RungeKutta4", nldyn.CartPole(), 0.02)
    x_next, A, B, status = plant.step_and_jacobians(x, u)
    env = nldyn.CartPoleVectorEnv(1024, seed=0)
    obs, info = env.reset(seed=42)

C++ std::invalid_argument becomes ValueError with the same message; a numerical failure is
``result.status`` with the last good point in ``result.t``, ``result.x``.
"""

from . import _nldyn
from ._nldyn import *  # noqa: F401,F403
from ._nldyn import (  # noqa: F401
    CosineSignal,
    DiscretizedModel,
    Event,
    EventDirection,
    IntegrationResult,
    IntegrationStatus,
    Model,
    exact_discretization,
    integrate,
    integrate_sensitivities,
    integrate_switched,
    methods,
)

if hasattr(_nldyn, "PendulumVectorEnv"):  # the batch layer (xsimd) was found at build time
    from ._nldyn import BatchSystems  # noqa: F401
    from .vector_env import (  # noqa: F401
        Bounds, CartPoleVectorEnv, PendulumVectorEnv, register_with_gymnasium)
    register_with_gymnasium()


def MassSpring(spring=None, friction=None, mass=1.0, gravity=9.81):
    """The mass-spring m y'' + F_f(y') + g(y) = F (Khalil A.2), as C++'s ``MassSpring``:
    a StickSlipMassSpring for a dry friction law, else a SmoothMassSpring.

    spring: LinearSpring (default), HardeningSpring or SofteningSpring.
    friction: NoFriction (default), LinearViscousFriction, RegularizedFriction, or a dry law
    (CoulombFriction, CoulombViscousFriction, StaticCoulombViscousFriction, StribeckFriction,
    StribeckForceFriction).
    """
    spring = LinearSpring() if spring is None else spring  # noqa: F405
    friction = NoFriction() if friction is None else friction  # noqa: F405
    dry = (CoulombFriction, CoulombViscousFriction,  # noqa: F405
           StaticCoulombViscousFriction, StribeckFriction, StribeckForceFriction)  # noqa: F405
    if isinstance(friction, dry):
        return StickSlipMassSpring(spring, friction, mass=mass, gravity=gravity)  # noqa: F405
    return SmoothMassSpring(spring, friction, mass=mass, gravity=gravity)  # noqa: F405


def record_event(g, direction=EventDirection.both):
    """An event recorded in result.events at each zero crossing of g(t, x)."""
    return Event(g, direction, 0)


def terminal_event(g, direction=EventDirection.both, occurrences=1):
    """An event that stops the integration at its `occurrences`-th crossing."""
    return Event(g, direction, max(1, int(occurrences)))


def reset_event(g, reset, direction=EventDirection.both):
    """An event whose reset(t, x) returns the state the integration continues from at each
    zero crossing of g(t, x) (None stops it there), e.g. a bouncing ball's impact law."""
    return Event(g, direction, 0, reset)
