"""Smooth point-to-point trajectories (quintic polynomials) for the task references."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
        c0, c1, c2 = p0, v0, a0 / 2
        # Solve the three end conditions for c3, c4, c5.
        A = np.array([[T**3, T**4, T**5], [3 * T**2, 4 * T**3, 5 * T**4],
                      [6 * T, 12 * T**2, 20 * T**3]])  # fmt: skip
        rhs = np.stack([p1 - (c0 + c1 * T + c2 * T**2), v1 - (c1 + 2 * c2 * T), a1 - 2 * c2])
        c345 = np.linalg.solve(A, rhs)
        return cls(t0, t0 + T, np.vstack([c0, c1, c2, c345]))

    @classmethod
    def hold(cls, t0: float, p) -> Quintic:
        """A constant trajectory."""
        p = np.atleast_1d(np.asarray(p, dtype=float))
        c = np.zeros((6, p.size))
        c[0] = p
        return cls(t0, t0, c)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at time ``t``."""
        c = self.coeffs
        if t >= self.t1:
            s = self.t1 - self.t0
            p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
            return p, np.zeros_like(p), np.zeros_like(p)
        s = max(t - self.t0, 0.0)
        p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
        v = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])))
        a = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]))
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
