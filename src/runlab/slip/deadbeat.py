"""Shifted-damping dead-beat step-to-step control of the extended SLIP (Eq. 5).

At each apex the policy picks the leg damping ``d`` and the touchdown angle so that the
next apex equals the target: ``(d, a) = argmin ||Z_d - R(Z_i)||``. With two unknowns and
two targets this is a square root-finding problem through the exact return map, solved
here by a damped Newton method with finite-difference Jacobians, started from an
energy-based guess, with a multi-start fallback and, for unreachable targets, a bounded
least-squares search for the closest command. Starts, in order: the caller's guess (e.g. the
previous step's command), the energy-based guess, a fan of angles around it, and the three
best points of a coarse grid over the whole command box.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from runlab.errors import InvalidParameter, UnreachableTarget
from runlab.slip import _stance
from runlab.slip.model import travel_direction
from runlab.slip.options import DEFAULT_OPTIONS, StanceOptions
from runlab.slip.params import ApexState, SlipParams

# Bounds of the dimensionless damping zeta = d / sqrt(k m) (critical damping is zeta = 2).
ZETA_BOUNDS = (-4.0, 4.0)
# Smallest leg angle from the ground [rad]; flatter legs are not SLIP running.
MIN_ANGLE = 0.1


@dataclass(frozen=True)
class DeadbeatCommand:
    """Step command of the shifted-damping dead-beat policy.

    Attributes
    ----------
    damping : float
        Leg damping ``d`` of Eq. (1) [N s/m].
    touchdown_angle : float
        Leg angle from the ground at touchdown, foot ahead [rad].
    exact : bool
        True when the predicted next apex meets the target to the solver tolerance.
    predicted : ApexState or None
        Next apex that the command produces on the SLIP (None if the step fails).
    residual : tuple of float
        ``(height error [m], speed error [m/s])`` of ``predicted`` against the target.
    iterations : int
        Return-map evaluations spent.
    """

    damping: float
    touchdown_angle: float
    exact: bool
    predicted: ApexState | None
    residual: tuple[float, float]
    iterations: int


class _Problem:
    """Scaled residual of Eq. (5) on raw floats, counting evaluations."""

    def __init__(
        self, p: SlipParams, apex: ApexState, target: ApexState, options: StanceOptions
    ) -> None:
        self.p, self.apex, self.target = p, apex, target
        self.d_scale = math.sqrt(p.stiffness * p.mass)
        self.y_scale = p.rest_length
        self.v_scale = math.sqrt(p.gravity * p.rest_length)
        self.tmax = options.max_stance_scale * p.time_scale
        self.hmax = options.max_step_scale * p.time_scale
        self.rtol, self.atol = options.rtol, options.atol
        self.nfev = 0
        self.best: tuple[float, np.ndarray] | None = None  # best successful (norm, u)
        self._last = None
        # Forward running uses the branch a <= pi/2 of sin(a) <= y0 / l0.
        ratio = apex.height / p.rest_length
        a_top = math.asin(ratio) if ratio < 1.0 else math.pi / 2 + 0.5
        self.sign = travel_direction(apex.speed)
        self.a_bounds = (MIN_ANGLE, a_top - 1e-12)

    def angle(self, u1: float) -> float:
        """Touchdown angle from the solver variable (mirrored for backward running)."""
        return u1 if self.sign > 0 else math.pi - u1

    def clip(self, u: np.ndarray) -> np.ndarray:
        lo, hi = self.a_bounds
        return np.array([min(max(u[0], ZETA_BOUNDS[0]), ZETA_BOUNDS[1]),
                         min(max(u[1], lo), hi)], dtype=float)  # fmt: skip

    def evaluate(self, u: np.ndarray) -> tuple[np.ndarray | None, tuple[float, float]]:
        """Scaled residual (None if the step fails) and the raw next apex.

        The last evaluation is kept: the answer re-evaluates the converged command.
        """
        key = (float(u[0]), float(u[1]))
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        out = self._evaluate(u)
        self._last = (key, out)
        return out

    def _evaluate(self, u: np.ndarray) -> tuple[np.ndarray | None, tuple[float, float]]:
        self.nfev += 1
        p = self.p
        status, y1, v1, _, _, _ = _stance.apex_map(
            p.mass, p.stiffness, p.rest_length, p.gravity, self.apex.height, self.apex.speed,
            u[0] * self.d_scale, self.angle(u[1]), self.tmax, self.rtol, self.atol, self.hmax,
        )  # fmt: skip
        if status != _stance.OK:
            return None, (math.nan, math.nan)
        res = np.array(
            [(y1 - self.target.height) / self.y_scale, (v1 - self.target.speed) / self.v_scale]
        )
        norm = _norm(res)
        if self.best is None or norm < self.best[0]:
            self.best = (norm, np.array(u, dtype=float))
        return res, (y1, v1)

    def initial_guess(self) -> np.ndarray:
        """Energy-balance damping and a symmetric-stance touchdown angle.

        The foot goes half a stance ahead, ``l0 cos(a) = v T_st / 2`` with the vertical
        spring-mass stance time ``T_st = pi sqrt(m/k)`` and the mean of the current and
        target speeds. The damping then supplies the energy change through the shifted
        damper's work ``-d int (r' - r'_td) r' dt ~ -d r'_td^2 T_st / 2`` (a cosine
        leg-length rate).
        """
        p, apex, target = self.p, self.apex, self.target
        t_st = math.pi * p.time_scale
        v_mean = 0.5 * (abs(apex.speed) + abs(target.speed))
        c = min(0.95, v_mean * t_st / (2.0 * p.rest_length))
        a = float(np.clip(math.acos(c), *self.a_bounds))
        drop = max(apex.height - p.rest_length * math.sin(a), 0.0)
        vy = -math.sqrt(2.0 * p.gravity * drop)
        rdot = -math.cos(a) * abs(apex.speed) + math.sin(a) * vy
        de = p.mass * (
            p.gravity * (target.height - apex.height) + 0.5 * (target.speed**2 - apex.speed**2)
        )
        work_per_d = max(rdot * rdot * t_st / 2.0, 1e-6)
        zeta = float(np.clip(-de / work_per_d / self.d_scale, *ZETA_BOUNDS))
        return np.array([zeta, a])


def _norm(r: np.ndarray) -> float:
    """``np.linalg.norm`` of a 2-vector (``sqrt(r . r)``: two products, one addition, so
    the same bits) without its call overhead."""
    return math.sqrt(r[0] * r[0] + r[1] * r[1])


def _newton(
    prob: _Problem, u: np.ndarray, tol: float, max_iter: int
) -> tuple[np.ndarray, np.ndarray | None]:
    """Damped Newton iteration with forward-difference Jacobians, kept inside the bounds."""
    res, _ = prob.evaluate(u)
    if res is None:
        return u, None
    for _ in range(max_iter):
        if max(abs(res[0]), abs(res[1])) < tol:
            return u, res
        J = np.empty((2, 2))
        ok = True
        for j in range(2):
            h = 1e-7 * max(1.0, abs(u[j]))
            du = np.zeros(2)
            du[j] = h if u[j] + h <= (ZETA_BOUNDS[1], prob.a_bounds[1])[j] else -h
            rj, _ = prob.evaluate(u + du)
            if rj is None:
                ok = False
                break
            J[:, j] = (rj - res) / du[j]
        if not ok:
            return u, res
        try:
            step = -np.linalg.solve(J, res)
        except np.linalg.LinAlgError:
            return u, res
        norm0 = _norm(res)
        lam = 1.0
        for _ in range(12):
            trial = prob.clip(u + lam * step)
            rt, _ = prob.evaluate(trial)
            if rt is not None and _norm(rt) < norm0:
                u, res = trial, rt
                break
            lam *= 0.5
        else:
            return u, res
    return u, res


def _command(prob: _Problem, u: np.ndarray, exact: bool) -> DeadbeatCommand:
    res, (y1, v1) = prob.evaluate(u)
    predicted = None if res is None else ApexState(height=y1, speed=v1)
    residual = (
        (math.nan, math.nan)
        if res is None
        else (y1 - prob.target.height, v1 - prob.target.speed)
    )
    return DeadbeatCommand(
        damping=float(u[0] * prob.d_scale),
        touchdown_angle=float(prob.angle(u[1])),
        exact=exact,
        predicted=predicted,
        residual=residual,
        iterations=prob.nfev,
    )


def deadbeat_step(
    p: SlipParams,
    apex: ApexState,
    target: ApexState,
    *,
    strict: bool = True,
    tol: float = 1e-11,
    max_iter: int = 40,
    guess: tuple[float, float] | None = None,
    options: StanceOptions = DEFAULT_OPTIONS,
) -> DeadbeatCommand:
    """Dead-beat command ``(d, a)`` that takes the SLIP from ``apex`` to ``target`` in one step.

    Solves Eq. (5), ``(d, alpha_td) = argmin ||Z_d - R(Z_i)||``, as the square system
    ``R(Z_i; d, a) = Z_d`` on the exact return map (:func:`runlab.slip.return_map`).

    Parameters
    ----------
    p
        SLIP parameters.
    apex
        Current apex state.
    target
        Desired next apex state.
    strict
        If True (default), an unreachable target raises :class:`UnreachableTarget`
        with the closest command attached as ``err.closest``. If False, the closest
        command is returned with ``exact=False``.
    tol
        Solver tolerance on the residual, scaled by ``l0`` (height) and ``sqrt(g l0)``
        (speed).
    max_iter
        Newton iterations per start.
    guess
        Optional starting command ``(damping [N s/m], touchdown_angle [rad])``, e.g. the
        previous step's command in a closed loop.
    options
        Integrator options (those of the plant the command will be applied to).

    Returns
    -------
    DeadbeatCommand
        ``damping`` [N s/m], ``touchdown_angle`` [rad] and the predicted apex.

    Notes
    -----
    The touchdown angle stays on the forward branch ``a < pi/2 + 0.5`` (mirrored for
    backward running) and ``l0 sin(a) <= y0``; the dimensionless damping
    ``d / sqrt(k m)`` stays in ``[-4, 4]``.
    """
    if not (tol > 0 and math.isfinite(tol)):
        raise InvalidParameter("tol", tol, "a finite number > 0")
    if not options.allow_reversal and travel_direction(target.speed) != travel_direction(
        apex.speed
    ):
        raise InvalidParameter(
            "target.speed",
            target.speed,
            f"of the same sign as the apex speed {apex.speed:g} m/s "
            "(or StanceOptions(allow_reversal=True)) [m/s]",
        )
    prob = _Problem(p, apex, target, options)
    starts = []
    if guess is not None:
        d_g, a_g = float(guess[0]), float(guess[1])
        if math.isfinite(d_g) and math.isfinite(a_g):
            starts.append(prob.clip(np.array([d_g / prob.d_scale, prob.angle(a_g)])))
    u0 = prob.initial_guess()
    starts.append(u0)
    # Multi-start fallback: a fan of angles around the guess, energy-based damping.
    lo, hi = prob.a_bounds
    for a in np.linspace(max(lo, u0[1] - 0.35), min(hi, u0[1] + 0.35), 8):
        starts.append(np.array([u0[0], a]))
    for u_start in starts:
        u, res = _newton(prob, u_start, tol, max_iter)
        if res is not None and np.max(np.abs(res)) < tol:
            return _command(prob, u, exact=True)
    # Second stage: Newton from the best points of a coarse grid over the whole box.
    grid = []
    for z in np.linspace(*ZETA_BOUNDS, 9):
        for a in np.linspace(lo, hi, 11):
            res, _ = prob.evaluate(np.array([z, a]))
            if res is not None:
                grid.append((float(np.linalg.norm(res)), z, a))
    for _, z, a in sorted(grid)[:3]:
        u, res = _newton(prob, np.array([z, a]), tol, max_iter)
        if res is not None and np.max(np.abs(res)) < tol:
            return _command(prob, u, exact=True)
    closest = _closest(prob, prob.best[1] if prob.best is not None else u0)
    res, _ = prob.evaluate(closest)
    if res is not None and np.max(np.abs(res)) < tol:
        return _command(prob, closest, exact=True)
    cmd = _command(prob, closest, exact=False)
    if strict:
        raise UnreachableTarget(
            f"no command reaches apex height {target.height:.6g} m and speed "
            f"{target.speed:.6g} m/s from height {apex.height:.6g} m and speed "
            f"{apex.speed:.6g} m/s (closest: {cmd.predicted})",
            closest=cmd,
        )
    return cmd


def _closest(prob: _Problem, u0: np.ndarray) -> np.ndarray:
    """Bounded least-squares command nearest to the target; failing steps are penalised."""

    def fun(u: np.ndarray) -> np.ndarray:
        res, _ = prob.evaluate(u)
        return np.array([10.0, 10.0]) if res is None else res

    lo = [ZETA_BOUNDS[0], prob.a_bounds[0]]
    hi = [ZETA_BOUNDS[1], prob.a_bounds[1]]
    least_squares(fun, prob.clip(u0), bounds=(lo, hi), diff_step=1e-6, max_nfev=200)
    # The best successful step seen, so that the closest command is a valid step if any is.
    return prob.best[1] if prob.best is not None else prob.clip(u0)
