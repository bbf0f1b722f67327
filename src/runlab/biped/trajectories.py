"""Smooth point-to-point trajectories (quintic polynomials) for the task references."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab._jit import jit


@dataclass(frozen=True)
class Quintic:
    """Vector quintic ``p(t)`` on ``[t0, t1]`` meeting position, velocity and acceleration at
    both ends; held constant (with zero rates) outside the interval.

    Attributes
    ----------
    t0, t1 : float
        Start and end times [s].
    coeffs : ndarray, shape (6, n)
        Coefficients in ascending powers of ``t - t0``.
    """

    t0: float
    t1: float
    coeffs: np.ndarray

    @classmethod
    def fit(cls, t0: float, t1: float, p0, v0, a0, p1, v1, a1) -> Quintic:
        """Quintic from the boundary values (arrays of equal shape)."""
        p0, v0, a0, p1, v1, a1 = (np.atleast_1d(np.asarray(x, dtype=float))
                                  for x in (p0, v0, a0, p1, v1, a1))  # fmt: skip
        T = max(t1 - t0, 1e-9)
        T2, T3, T4, T5 = T**2, T**3, T**4, T**5
        c2 = a0 / 2
        # Solve the three end conditions for c3, c4, c5 (filled in place: a fit is made at
        # every reference switch, so its Python overhead counts).
        A = np.empty((3, 3))
        A[0, 0], A[0, 1], A[0, 2] = T3, T4, T5
        A[1, 0], A[1, 1], A[1, 2] = 3 * T2, 4 * T3, 5 * T4
        A[2, 0], A[2, 1], A[2, 2] = 6 * T, 12 * T2, 20 * T3
        out = np.empty((6, p0.size))
        out[0], out[1], out[2] = p0, v0, c2
        rhs = out[3:]  # the solve's right-hand side, then (below) its solution
        rhs[0] = p1 - (p0 + v0 * T + c2 * T2)
        rhs[1] = v1 - (v0 + 2 * c2 * T)
        rhs[2] = a1 - 2 * c2
        out[3:] = np.linalg.solve(A, rhs)
        return cls(t0, t0 + T, out)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at time ``t``."""
        return _eval(self.coeffs, self.t0, self.t1, float(t))


@jit
def _eval(c, t0, t1, t):
    n = c.shape[1]
    p, v, a = np.empty(n), np.zeros(n), np.zeros(n)
    held = t >= t1
    s = t1 - t0 if held else max(t - t0, 0.0)
    for j in range(n):
        c0, c1, c2, c3, c4, c5 = c[0, j], c[1, j], c[2, j], c[3, j], c[4, j], c[5, j]
        p[j] = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        if not held:
            v[j] = c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))
            a[j] = 2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))
    return p, v, a


class Blend:
    """Decaying correction from a measured task state onto a new reference.

    At ``t0`` the offset is ``(e0, de0, 0)``; it decays to zero over ``duration`` along a
    quintic, so switching references never steps the commanded task state.
    """

    def __init__(self, t0: float, duration: float, e0, de0) -> None:
        e0 = np.asarray(e0, dtype=float)
        self._q = Quintic.fit(t0, t0 + duration, e0, de0, np.zeros_like(e0),
                              np.zeros_like(e0), np.zeros_like(e0), np.zeros_like(e0))  # fmt: skip

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._q(t)


class SwingPath:
    """Horizontal swing-foot offset: one quintic, or brake, hover and retract quintics.

    The foot starts with rate ``du0`` and must end with ``du1`` (opposite signs when the
    foot swings forward and then matches the ground speed); one quintic between them
    overshoots by about a quarter of ``|du| T``: 0.5 m at 4 m/s and 0.35 s of flight, which
    puts the leg at full extension. When the quintic would leave ``|u| <= reach``, the rate
    is instead brought to zero within ``tau`` (covering ``du0 tau / 2``), the foot hovers,
    and it retracts to ``du1`` over the last ``tau`` (covering ``du1 tau / 2``), with the
    longest ``tau`` (at most a third of the time) that keeps the hover points within reach.
    Every junction matches position, rate and acceleration.
    """

    def __init__(self, segments: list[Quintic]) -> None:
        self.segments = segments
        self.t0, self.t1 = segments[0].t0, segments[-1].t1

    @classmethod
    def fit(cls, t0: float, t1: float, u0: float, du0: float, ddu0: float, u1: float,
            du1: float, reach: float, min_shaping: float = 0.02) -> SwingPath:  # fmt: skip
        """Path from ``(u0, du0, ddu0)`` at ``t0`` to ``(u1, du1, 0)`` at ``t1``."""
        single = Quintic.fit(t0, t1, u0, du0, ddu0, u1, du1, 0.0)
        T = t1 - t0
        s = np.linspace(0.0, T, 65)
        c = single.coeffs[:, 0]
        peak = float(np.max(np.abs(np.polyval(c[::-1], s))))
        if peak <= reach or T < 3.0 * min_shaping:
            return cls([single])
        tau = T / 3.0
        for u, du in ((u0, du0), (u1, -du1)):
            if du * u > 0.0 or abs(u) < reach:  # moving out, or room to move
                tau = min(tau, 2.0 * max(reach - abs(u), 0.0) / max(abs(du), 1e-9))
        tau = max(tau, min_shaping)
        tb, tr = t0 + tau, t1 - tau
        u_hold = u0 + 0.5 * du0 * tau
        u_pre = u1 - 0.5 * du1 * tau
        return cls([
            Quintic.fit(t0, tb, u0, du0, ddu0, u_hold, 0.0, 0.0),
            Quintic.fit(tb, tr, u_hold, 0.0, 0.0, u_pre, 0.0, 0.0),
            Quintic.fit(tr, t1, u_pre, 0.0, 0.0, u1, du1, 0.0),
        ])  # fmt: skip

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        for seg in self.segments[:-1]:
            if t < seg.t1:
                return seg(t)
        return self.segments[-1](t)
