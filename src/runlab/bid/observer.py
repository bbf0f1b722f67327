"""A disturbance observer from what a robot measures (BID beyond the paper).

The robot knows two things: the CoM velocity, sampled at its control ticks (with sensor
noise, optionally), and the leg force it commanded (its own force law, Eq. 28, less its
estimate). It does not know the force the leg applied (after the point foot's projection,
Eq. 29, and any saturation) nor the integrator's internals. The observer is the momentum
observer: with the measured momentum ``p_k = m v_k`` and ``J_k`` the commanded impulse
``int (F_cmd - m g e_z) dt`` over tick ``k``,

    I_k = I_{k-1} + J_{k-1} + f_hat_{k-1} dt,    f_hat_k = (p_k - p_0 - I_k) / tau,

which is ``f_hat_k = (1 - dt / tau) f_hat_{k-1} + (dt / tau) d_{k-1}``: a first-order filter
of time constant ``tau`` of ``d``, the momentum the command does not explain per second (the
external force, and the difference between the applied and the commanded leg force). It never
differentiates the measured velocity, so noise of ``sigma`` [m/s] reaches the estimate as
``m sigma / tau`` [N], not ``m sigma / dt``.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit_inline
from runlab.layout import layout

# Layout of the observer state ``ob`` (a flat array, so that a compiled loop carries it).
#: The observer's state: 1 once the first sample set p_0; the first measured momentum p_0
#: [N s]; the integral I_k [N s]; the estimate f_hat_k [N].
OB = layout("Observer", started=1, p0=3, integral=3, f_hat=3)


@jit_inline
def observer_update(ob: np.ndarray, m: float, g: float, tau: float, dt: float, vx: float,
                    vy: float, vz: float, impulse: np.ndarray) -> None:  # fmt: skip
    """One tick of the momentum observer in place on ``ob`` (layout :data:`OB`): the measured
    velocity ``(vx, vy, vz)`` [m/s] and the commanded leg-force impulse (3,) [N s] over the
    last tick; ``m`` [kg], ``g`` [m/s^2], ``tau``, ``dt`` [s]. The first sample sets ``p_0``."""
    px = m * vx
    py = m * vy
    pz = m * vz
    if ob[OB.started] == 0.0:
        ob[OB.started] = 1.0
        ob[OB.p0] = px
        ob[OB.p0 + 1] = py
        ob[OB.p0 + 2] = pz
        return
    w = m * g  # the weight, along z only
    ob[OB.integral] += impulse[0] - 0.0 * dt + ob[OB.f_hat] * dt
    ob[OB.integral + 1] += impulse[1] - 0.0 * dt + ob[OB.f_hat + 1] * dt
    ob[OB.integral + 2] += impulse[2] - w * dt + ob[OB.f_hat + 2] * dt
    ob[OB.f_hat] = (px - ob[OB.p0] - ob[OB.integral]) / tau
    ob[OB.f_hat + 1] = (py - ob[OB.p0 + 1] - ob[OB.integral + 1]) / tau
    ob[OB.f_hat + 2] = (pz - ob[OB.p0 + 2] - ob[OB.integral + 2]) / tau


@jit_inline
def observe_tick(ob: np.ndarray, s: np.ndarray, noise: np.ndarray, k: int, m: float, g: float,
                 tau: float, dt: float, impulse: np.ndarray) -> None:  # fmt: skip
    """:func:`observer_update` at control tick ``k`` of a loop: the CoM velocity of the state
    ``s`` as the robot measures it (plus row ``k`` of ``noise`` [m/s], when there is any)."""
    vx, vy, vz = s[3], s[4], s[5]
    if noise.shape[0] > 0:
        vx += noise[k, 0]
        vy += noise[k, 1]
        vz += noise[k, 2]
    observer_update(ob, m, g, tau, dt, vx, vy, vz, impulse)


class MomentumObserver:
    """The force estimate ``f_hat`` [N] from sampled velocities and commanded impulses
    (:func:`observer_update` on its own state).

    Parameters
    ----------
    m, g
        Mass [kg] and gravitational acceleration [m/s^2] (the robot's model).
    tau
        Time constant [s] (> 0).
    dt
        Control period [s].
    noise
        Standard deviation of the velocity samples' noise [m/s], per axis (0: exact).
    seed
        Seed of the noise (``numpy.random.default_rng``).
    """

    def __init__(self, m: float, g: float, tau: float, dt: float, noise: float = 0.0,
                 seed: int = 0) -> None:  # fmt: skip
        self.m, self.g, self.tau, self.dt, self.noise = m, g, tau, dt, noise
        self.rng = np.random.default_rng(seed)
        self.ob = np.zeros(OB.size)

    @property
    def f_hat(self) -> np.ndarray:
        """The estimate [N] (3,)."""
        return self.ob[OB.f_hat : OB.f_hat + 3].copy()

    def measure(self, v: np.ndarray) -> np.ndarray:
        """One velocity sample [m/s] of the true ``v`` (3,), with the sensor's noise."""
        if self.noise > 0.0:
            return v + self.noise * self.rng.standard_normal(3)
        return np.array(v, dtype=float)

    def update(self, v: np.ndarray, impulse: np.ndarray) -> np.ndarray:
        """The estimate at a tick from the true velocity ``v`` (3,) [m/s] (sampled here) and
        the leg-force impulse [N s] (3,) the controller commanded over the last tick."""
        u = self.measure(v)
        observer_update(self.ob, self.m, self.g, self.tau, self.dt, float(u[0]), float(u[1]),
                        float(u[2]), np.asarray(impulse, dtype=float))  # fmt: skip
        return self.f_hat
