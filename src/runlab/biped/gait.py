"""Gaits the biped's actuators can carry: the planned strides' joint torques, and a designer.

Secer & Cinar leave the embedded SLIP's stiffness ``k``, rest length ``l0`` and the apex
height free. The paper's gait (runlab's ``k = 25 kN/m``, ``l0 = 0.65 m``, apex 0.8 m,
:meth:`runlab.slip.SlipParams.robot`) asks for about five body weights at mid-stance on a
leg bent to 0.38-0.52 m, which the five-bar legs turn into 1-2 kN m of hip torque: more than
ATRIAS's motors give. This module predicts, for any gait, the joint torques of its planned
strides on this robot, and chooses the free parameters that minimise them.

**Planned joint torques** (:func:`planned_load`). In stance the task-space embedding makes
the robot's COM follow the template, so the ground force on the stance foot is the
template's leg force, ``F = m (a_com + g)``, along foot to COM (Eq. 1). With the trunk
upright (the momentum controller's aim), the hip sits below the COM by the posture's
COM-to-hip offset (from the robot's own COM, iterated), the stance leg's two hip angles
follow from the hip-to-foot vector (``foot = hip + d_l (e(th + a) + e(th + b))``, so
``a, b = psi +- phi`` with ``cos phi = L / (2 d_l)``), and the quasi-static torques of the
(light) leg are ``tau = -J^T F`` with ``J = d_l [e_perp(a), e_perp(b)]``. The joint speeds
are ``J^-1 (-v_hip)``. Left out: the legs' own inertia (0.5 kg links) and the swing leg;
:func:`planned_load` is a prediction that the tests hold against simulated runs.

**The designer** (:func:`design_gait`) searches ``(apex height, k, l0)`` for a speed (or
``(k, l0)`` for a fixed list of strides, e.g. the Fig. 5 transient), each stride being the
SLIP's own dead-beat stride to its target (:func:`runlab.slip.deadbeat_step`), and keeps
the gait with the lowest peak joint torque among those that stay within the actuator
envelope (torque cap and motor line, :class:`~runlab.biped.actuators.ActuatorParams`) and
the robot's geometry (:class:`GaitDesign`). A coarse grid, then Nelder-Mead from its best
points: deterministic. It is a local search on a non-smooth landscape, so it finds a good
gait, not a proven optimum; the tests hold it against an independent brute-force grid.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from runlab.biped.actuators import ActuatorParams
from runlab.biped.params import BipedParams
from runlab.errors import InvalidParameter, RunlabError
from runlab.parameters import int_param, param, real, tuple_param, validate
from runlab.slip.options import StanceOptions
from runlab.slip.params import ApexState, SlipParams

if TYPE_CHECKING:  # the model imports Pinocchio, the SLIP's solvers numba: kept lazy for the CLI
    from runlab.biped.model import PlanarBiped

#: The gait names of ``--gait``.
GAITS = ("paper", "atrias")

_OPTIONS = StanceOptions(allow_reversal=True)


@dataclass(frozen=True)
class Gait:
    """A running gait: the embedded SLIP's leg and the apex it runs at.

    Attributes
    ----------
    name : str
        ``"paper"`` (runlab's reading of Secer & Cinar) or ``"atrias"`` (designed).
    stiffness : float
        SLIP leg stiffness ``k`` [N/m].
    rest_length : float
        SLIP rest length ``l0``, COM to foot [m].
    apex_height : float
        Apex COM height [m] of the constant-speed strides.
    """

    name: str
    stiffness: float = param(25_000.0, unit="N/m", lo=1_000.0, hi=200_000.0)
    rest_length: float = param(0.65, unit="m", lo=0.2, hi=2.0)
    apex_height: float = param(0.8, unit="m", lo=0.2, hi=2.0)

    def __post_init__(self) -> None:
        validate(self)

    def slip(self, robot: PlanarBiped) -> SlipParams:
        """The SLIP of this gait embedded in ``robot`` (its total mass and gravity)."""
        return SlipParams(mass=robot.total_mass, stiffness=self.stiffness,
                          rest_length=self.rest_length, gravity=robot.params.gravity)  # fmt: skip

    def as_dict(self) -> dict:
        return {"name": self.name, "stiffness_N_per_m": self.stiffness,
                "rest_length_m": self.rest_length, "apex_height_m": self.apex_height}  # fmt: skip


#: The paper's gait as runlab reads it (``SlipParams.robot()``, the Fig. 4 apex height).
PAPER_GAIT = Gait("paper")


@dataclass(frozen=True)
class GaitDesign:
    """The designer's search box and the robot's geometric limits.

    Attributes
    ----------
    apex_heights, stiffnesses, rest_lengths : tuple of float
        Search ranges ``(lo, hi)`` of the apex height [m], ``k`` [N/m] and ``l0`` [m].
    max_leg : float
        Longest hip-to-foot leg in stance, as a fraction of the reach ``2 d_l`` [-]: a
        straight five-bar leg is singular (and the simulator's ``leg_margin`` stops it).
    min_leg : float
        Shortest hip-to-foot leg in stance, as a fraction of the reach [-].
    min_fall : float
        Least COM fall from the apex to touchdown [m]: the flight the swing foot needs to
        clear the ground and the apex detector needs to see an apex.
    max_friction : float
        Largest tangential-to-normal ground force ratio in stance [-] (the plant's
        ``SimOptions.friction`` is 1).
    grid : int
        Points per searched parameter in the coarse grid.
    starts : int
        Local searches (Nelder-Mead), from the best grid points at least two cells apart.
    samples : int
        Stance samples per stride.
    """

    apex_heights: tuple[float, ...] = tuple_param((0.6, 1.2), unit="m", length=2, lo=0.2, hi=2.0)
    stiffnesses: tuple[float, ...] = tuple_param((4_000.0, 40_000.0), unit="N/m", length=2,
                                                 lo=1_000.0, hi=200_000.0)  # fmt: skip
    rest_lengths: tuple[float, ...] = tuple_param((0.55, 1.05), unit="m", length=2, lo=0.2,
                                                  hi=2.0)  # fmt: skip
    max_leg: float = param(0.9, unit="-", lo=0.1, hi=0.999)
    min_leg: float = param(0.3, unit="-", lo=0.05, hi=0.9)
    min_fall: float = param(0.02, unit="m", lo=0.0, hi=0.5)
    max_friction: float = param(0.7, unit="-", lo=0.0, lo_open=True, hi=5.0)
    grid: int = int_param(6, lo=2, hi=40)
    starts: int = int_param(3, lo=1, hi=20)
    samples: int = int_param(25, lo=5, hi=2001)

    def __post_init__(self) -> None:
        validate(self)
        for name in ("apex_heights", "stiffnesses", "rest_lengths"):
            lo, hi = getattr(self, name)
            if not lo < hi:
                raise InvalidParameter(f"GaitDesign.{name}", (lo, hi), "(lo, hi) with lo < hi")
        if self.min_leg >= self.max_leg:
            raise InvalidParameter("GaitDesign.min_leg", self.min_leg,
                                   f"below max_leg = {self.max_leg:g}")  # fmt: skip


@dataclass(frozen=True)
class StrideLoad:
    """The planned joint loads of one or more strides on the robot (:func:`planned_load`).

    Attributes
    ----------
    peak_torque : float
        Largest stance-leg joint torque ``|tau|`` [N m].
    utilisation : float
        Largest ``|tau| / limit`` over the joints and samples, the limit being the actuator
        envelope at the joint's speed [-] (0 with the limits off); above 1 the motors cannot
        give the plan.
    leg_range : tuple of float
        Shortest and longest hip-to-foot leg in stance [m].
    friction : float
        Largest tangential-to-normal ground force ratio in stance [-].
    fall : float
        Smallest COM fall from an apex to its touchdown [m].
    peak_force : float
        Largest leg force [N].
    command : tuple of float
        The last stride's dead-beat command ``(damping [N s/m], touchdown angle [rad])``.
    """

    peak_torque: float
    utilisation: float
    leg_range: tuple[float, float]
    friction: float
    fall: float
    peak_force: float
    command: tuple[float, float] = (0.0, 0.0)

    def feasible(self, robot: PlanarBiped, design: GaitDesign) -> bool:
        """Within the actuator envelope and the geometry of ``design``."""
        reach = 2.0 * robot.params.link_length
        return bool(self.utilisation <= 1.0 and self.leg_range[0] >= design.min_leg * reach
                    and self.leg_range[1] <= design.max_leg * reach
                    and self.friction <= design.max_friction
                    and self.fall >= design.min_fall)  # fmt: skip


@dataclass(frozen=True)
class DesignedGait:
    """What :func:`design_gait` chose and why.

    Attributes
    ----------
    gait : Gait
    load : StrideLoad
        The planned loads of its strides.
    feasible : bool
        Whether the gait meets the envelope and geometry; False: the least-torque gait
        found, which does not.
    evaluations : int
        Gaits evaluated.
    """

    gait: Gait
    load: StrideLoad
    feasible: bool
    evaluations: int = field(default=0, compare=False)


def _offset(tab: tuple, q: np.ndarray) -> np.ndarray:
    from runlab.biped.kernel import com

    return com(q, np.zeros(7), tab) - q[:2]


def _leg_angles(hip: np.ndarray, foot: np.ndarray, dl: float) -> tuple[float, float, float]:
    r = foot - hip
    L = float(math.hypot(r[0], r[1]))
    psi = math.atan2(r[1], r[0])
    phi = math.acos(min(1.0, L / (2.0 * dl)))
    return psi + phi, psi - phi, L


def stance_torques(robot: PlanarBiped, t: np.ndarray, com: np.ndarray, vcom: np.ndarray,
                   force: np.ndarray, foot_x: float) -> dict[str, np.ndarray]:  # fmt: skip
    """Quasi-static stance-leg joint torques and speeds along a planned COM path.

    Parameters
    ----------
    robot
        The biped.
    t : ndarray, shape (n,)
        Stance times [s] (for the record only).
    com, vcom : ndarray, shape (n, 2)
        COM position [m] and velocity [m/s].
    force : ndarray, shape (n, 2)
        Ground force on the stance foot [N].
    foot_x : float
        The foothold [m] (ground at ``y = 0``).

    Returns
    -------
    dict
        ``tau`` (n, 2) [N m] and ``w`` (n, 2) [rad/s] of the stance leg's ``(a, b)``,
        ``leg`` (n,) hip-to-foot length [m], ``q`` (n, 7) the postures used.
    """
    from runlab.biped.kernel import tables

    dl = robot.params.link_length
    tab = tables(robot.params)  # the compiled closed form's COM (the model's, to rounding)
    foot = np.array([foot_x, 0.0])
    n = len(t)
    tau, w, leg, qs = np.empty((n, 2)), np.empty((n, 2)), np.empty(n), np.empty((n, 7))
    q = np.zeros(7)
    for i in range(n):
        hip = com[i] - np.array([0.0, 0.13])
        for _ in range(3):  # the COM offset depends on the posture, weakly
            a, b, L = _leg_angles(hip, foot, dl)
            # The swing leg mirrors the stance leg about the vertical: a near-nominal posture.
            q[:] = (hip[0], hip[1], 0.0, a, b, -math.pi - b, -math.pi - a)
            hip = com[i] - _offset(tab, q)
        a, b, L = _leg_angles(hip, foot, dl)
        q[:] = (hip[0], hip[1], 0.0, a, b, -math.pi - b, -math.pi - a)
        J = dl * np.array([[-math.sin(a), -math.sin(b)], [math.cos(a), math.cos(b)]])
        tau[i] = -J.T @ force[i]
        w[i] = np.linalg.solve(J, -vcom[i])  # the foot is still: J qdot = -v_hip ~ -v_com
        leg[i], qs[i] = L, q
    return {"tau": tau, "w": w, "leg": leg, "q": qs}


def _stride(slip: SlipParams, apex: ApexState, target: ApexState):
    from runlab.slip.deadbeat import deadbeat_step
    from runlab.slip.return_map import simulate_step

    cmd = deadbeat_step(slip, apex, target, options=_OPTIONS)
    return simulate_step(slip, apex, cmd.damping, cmd.touchdown_angle, options=_OPTIONS)


def planned_load(robot: PlanarBiped, slip: SlipParams,
                 strides: Sequence[tuple[ApexState, ApexState]],
                 actuators: ActuatorParams | None = None,
                 samples: int = 25) -> StrideLoad:  # fmt: skip
    """The planned joint loads of the SLIP's dead-beat strides ``apex -> target`` on ``robot``.

    Raises :class:`~runlab.errors.RunlabError` (e.g. an unreachable target) when a stride
    cannot be planned.
    """
    act = actuators or ActuatorParams(enabled=False)
    peak = util = fric = pf = 0.0
    lo, hi, fall = math.inf, 0.0, math.inf
    step = None
    for apex, target in dict.fromkeys(strides):
        step = _stride(slip, apex, target)
        fall = min(fall, apex.height - step.touchdown_state[1])
        t = np.linspace(step.t_touchdown, step.t_liftoff, samples)
        pos, vel, acc = step.com_state(t)
        f = slip.mass * (acc + np.array([0.0, slip.gravity]))
        s = stance_torques(robot, t, pos, vel, f, step.foot_x)
        tau = s["tau"]
        peak = max(peak, float(np.max(np.abs(tau))))
        if act.enabled:
            with np.errstate(divide="ignore"):  # a zero limit (past no-load speed): inf
                util = max(util, float(np.max(np.abs(tau) / act.limit(tau, s["w"]))))
        normal = np.maximum(f[:, 1], 1e-9)
        loaded = f[:, 1] > 0.05 * slip.mass * slip.gravity
        if np.any(loaded):
            fric = max(fric, float(np.max(np.abs(f[loaded, 0]) / normal[loaded])))
        lo, hi = min(lo, float(s["leg"].min())), max(hi, float(s["leg"].max()))
        pf = max(pf, float(np.max(np.hypot(f[:, 0], f[:, 1]))))
    return StrideLoad(peak, util, (lo, hi), fric, float(fall), pf,
                      (step.damping, step.touchdown_angle))  # fmt: skip


def gait_load(robot: PlanarBiped, gait: Gait, speed: float,
              actuators: ActuatorParams | None = None,
              samples: int = 25) -> StrideLoad:  # fmt: skip
    """:func:`planned_load` of ``gait``'s steady stride at ``speed`` [m/s]."""
    apex = ApexState(gait.apex_height, real("speed", speed, 0.0, 10.0))
    return planned_load(robot, gait.slip(robot), [(apex, apex)], actuators, samples)


def _score(load: StrideLoad | None, robot: PlanarBiped, design: GaitDesign) -> float:
    """Peak torque if feasible; otherwise a penalty above every feasible score."""
    if load is None or not math.isfinite(load.peak_torque):
        return 1e12
    if load.feasible(robot, design):
        return load.peak_torque
    reach = 2.0 * robot.params.link_length
    miss = (min(max(0.0, load.utilisation - 1.0), 1e3)
            + max(0.0, design.min_leg * reach - load.leg_range[0])
            + max(0.0, load.leg_range[1] - design.max_leg * reach)
            + max(0.0, load.friction - design.max_friction)
            + max(0.0, design.min_fall - load.fall))  # fmt: skip
    return 1e6 * (1.0 + miss) + load.peak_torque


def design_gait(robot: PlanarBiped, speed: float | None = None, *,
                strides: Sequence[tuple[ApexState, ApexState]] | None = None,
                actuators: ActuatorParams | None = None,
                design: GaitDesign | None = None,
                guess: Gait | None = None) -> DesignedGait:  # fmt: skip
    """The gait of least planned peak joint torque within the envelope and the geometry.

    Parameters
    ----------
    robot
        The biped.
    speed
        A constant running speed [m/s]: the apex height, ``k`` and ``l0`` are designed for
        its steady stride.
    strides
        Instead of ``speed``: the ``(apex, target)`` strides to carry (e.g. a transient's);
        their heights are kept and ``k``, ``l0`` are designed (the gait's ``apex_height``
        is then the first stride's).
    actuators
        The envelope (default :class:`~runlab.biped.actuators.ActuatorParams`, ATRIAS's
        600 N m clamp).
    design
        Search box and geometry.
    guess
        A gait to start one more local search from (e.g. the design for a neighbouring
        speed, as :func:`envelope` does).
    """
    from scipy.optimize import minimize

    from runlab.biped.model import PlanarBiped

    if (speed is None) == (strides is None):
        raise InvalidParameter("speed", speed, "exactly one of speed and strides")
    if not isinstance(robot, PlanarBiped):
        raise TypeError(f"robot must be a PlanarBiped, got {type(robot).__name__}")
    act = actuators if actuators is not None else ActuatorParams()
    d = design or GaitDesign()
    if speed is not None:
        speed = real("speed", speed, 0.0, 10.0)
        boxes = [d.apex_heights, d.stiffnesses, d.rest_lengths]
    else:
        strides = list(strides)
        if not strides:
            raise InvalidParameter("strides", "[]", "a non-empty list of (apex, target)")
        boxes = [d.stiffnesses, d.rest_lengths]
    lo = np.array([b[0] for b in boxes])
    span = np.array([b[1] - b[0] for b in boxes])
    seen: dict[tuple, tuple[float, Gait, StrideLoad | None]] = {}

    def evaluate(u: np.ndarray) -> float:
        x = lo + span * np.clip(u, 0.0, 1.0)
        key = tuple(np.round(x, 9))
        if key in seen:
            return seen[key][0]
        if speed is not None:
            h, k, l0 = x
            todo = [(ApexState(float(h), speed),) * 2]
        else:
            k, l0 = x
            h, todo = strides[0][0].height, strides
        gait = Gait("atrias", float(k), float(l0), float(h))
        try:
            load = planned_load(robot, gait.slip(robot), todo, act, d.samples)
        except (RunlabError, ValueError, ZeroDivisionError):
            load = None
        score = _score(load, robot, d)
        seen[key] = (score, gait, load)
        return score

    axes = [np.linspace(0.0, 1.0, d.grid)] * len(boxes)
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(boxes))
    scores = np.array([evaluate(u) for u in grid])
    # Nelder-Mead from the best grid points at least two cells apart: the feasible set is a
    # thin band (the leg's reach against the flight), so one start often ends in a corner.
    cell = 1.0 / (d.grid - 1)
    starts: list[np.ndarray] = []
    for i in np.argsort(scores, kind="stable"):
        if len(starts) == d.starts:
            break
        if all(np.max(np.abs(grid[i] - u)) >= 2 * cell - 1e-12 for u in starts):
            starts.append(grid[i])
    if guess is not None:
        x = [guess.apex_height, guess.stiffness, guess.rest_length][-len(boxes):]
        starts.append(np.clip((np.array(x) - lo) / span, 0.0, 1.0))
    for u in starts:
        minimize(evaluate, u, method="Nelder-Mead",
                 options={"xatol": 1e-3, "fatol": 0.5, "maxfev": 150,
                          "initial_simplex": _simplex(u, 0.5 * cell)})  # fmt: skip
    _, gait, load = min(seen.values(), key=lambda s: s[0])
    if load is None:
        raise InvalidParameter("speed" if speed is not None else "strides",
                               speed if speed is not None else "the strides",
                               "a gait the SLIP can run within the design box")  # fmt: skip
    return DesignedGait(gait, load, load.feasible(robot, d), len(seen))


def start_leg_length(robot: PlanarBiped, gait: Gait, clearance: float = 0.02) -> float:
    """Hip-to-foot length [m] of legs hanging straight down at ``gait``'s apex with the feet
    ``clearance`` [m] above the ground: the start posture of a long-legged gait, whose short
    first flight leaves no time to stretch a leg from the default 0.5 m to its touchdown
    length. Never below 0.5 m (the default start) nor above the legs' reach."""
    from runlab.biped.initial import initial_state

    reach = 2.0 * robot.params.link_length
    leg = 0.5
    for _ in range(30):  # the COM offset moves with the legs' length: a contraction
        q, _ = initial_state(robot, ApexState(gait.apex_height, 0.0), leg)
        new = float(np.clip(q[1] - clearance, 0.5, GaitDesign().max_leg * reach))
        if abs(new - leg) < 1e-12:
            break
        leg = new
    return leg


@functools.lru_cache(maxsize=256)
def designed(robot: BipedParams, speed: float | None = None,
             strides: tuple[tuple[ApexState, ApexState], ...] | None = None,
             actuators: ActuatorParams | None = None, design: GaitDesign | None = None,
             guess: Gait | None = None) -> DesignedGait:  # fmt: skip
    """:func:`design_gait` for ``PlanarBiped(robot)``, remembered (a study designs its gait
    once, not once per seed; the arguments are frozen values, so this is a pure cache)."""
    from runlab.biped.model import PlanarBiped

    return design_gait(PlanarBiped(robot), speed, strides=strides, actuators=actuators,
                       design=design, guess=guess)  # fmt: skip


def run_gait(name: str, robot: BipedParams, speed: float, apex_height: float,
             strides: Sequence[tuple[ApexState, ApexState]] | None = None,
             actuators: ActuatorParams | None = None) -> Gait:  # fmt: skip
    """The gait ``--gait NAME`` runs: the paper's at ``apex_height``, or the designed gait
    for ``speed`` (or for ``strides``, e.g. a transient's, keeping their heights) within
    ``actuators`` (default :class:`~runlab.biped.actuators.ActuatorParams`)."""
    if name not in GAITS:
        raise InvalidParameter("gait", name, f"one of {', '.join(GAITS)}")
    if name == "paper":
        return Gait("paper", PAPER_GAIT.stiffness, PAPER_GAIT.rest_length, apex_height)
    act = actuators if actuators is not None and actuators.enabled else ActuatorParams()
    if strides is not None:
        return designed(robot, None, tuple(strides), act).gait
    return designed(robot, float(speed), None, act).gait


def gait_controller(robot: PlanarBiped, targets: Sequence[ApexState], gait: Gait,
                    strategy: str = "momentum", params=None, dynamics: str = "compiled",
                    vpp_above: bool = False, apex_replan: bool = True,
                    actuators: ActuatorParams | None = None):  # fmt: skip
    """The controller of ``strategy`` (``"momentum"`` or ``"tslip-vppc"``) embedding ``gait``:
    the paper's gait gives runlab's default templates, a designed one its ``k`` and ``l0``
    (``actuators``: the limits the controller solves within, :mod:`runlab.biped.priority`;
    default none, the plant clips)."""
    from runlab.biped.run import default_controller
    from runlab.biped.tslip_vppc import biped_tslip_params, tslip_vppc_controller

    paper = gait.name == "paper"
    if strategy == "momentum":
        return default_controller(robot, targets, params, dynamics=dynamics,
                                  slip=None if paper else gait.slip(robot),
                                  actuators=actuators)  # fmt: skip
    tslip = None if paper else biped_tslip_params(robot, gait.stiffness, gait.rest_length)
    return tslip_vppc_controller(robot, targets, params, tslip=tslip, dynamics=dynamics,
                                 vpp_above=vpp_above, apex_replan=apex_replan,
                                 actuators=actuators)  # fmt: skip


#: A designed gait's run starts this far above its apex [m] (:func:`start_apex`).
START_RISE = 0.03


def start_apex(gait: Gait, target: ApexState) -> ApexState:
    """The apex a run on ``gait`` starts from, toward ``target``: the target itself for the
    paper's gait; :data:`START_RISE` above it for a designed gait, whose legs start straight
    down (:func:`start_leg_length`) and must swing to the touchdown angle within the first
    flight. Measured at 2 m/s (a 2 cm fall from the gait's own apex, 64 ms): a +-10% model
    error falls at the first touchdown (friction) for seeds 0 and 1 from the apex, for seed
    1 from 1 cm above, for neither from 1.5 cm; 3 cm costs the first stride at 2.5 m/s the
    600 N m clamp."""
    if gait.name == "paper":
        return target
    return ApexState(target.height + START_RISE, target.speed)


def start_legs(robot: PlanarBiped, gait: Gait) -> float:
    """The start's leg length [m]: the default 0.5 m for the paper's gait, else
    :func:`start_leg_length`."""
    return 0.5 if gait.name == "paper" else start_leg_length(robot, gait)


def _simplex(u: np.ndarray, h: float) -> np.ndarray:
    pts = [u.copy()]
    for i in range(len(u)):
        p = u.copy()
        p[i] = p[i] + h if p[i] + h <= 1.0 else p[i] - h
        pts.append(p)
    return np.array(pts)


def envelope(robot: PlanarBiped, speeds: Sequence[float], *,
             actuators: ActuatorParams | None = None, design: GaitDesign | None = None,
             progress: Callable[[int], None] | None = None) -> dict:  # fmt: skip
    """Planned peak joint torque against speed for the paper's gait and the designed gaits.

    Returns a JSON-ready dict: ``speeds`` [m/s], ``peak_torque_Nm`` (per gait name: one
    value per speed, None where the gait cannot run that speed), ``gaits`` (the designed
    gait per speed with its loads and feasibility) and ``limit_Nm`` (the envelope's cap).
    """
    act = actuators if actuators is not None else ActuatorParams()
    speeds = [real("speeds", s, 0.0, 10.0) for s in speeds]
    paper, peaks, rows = [], [], []
    prev = None  # the last speed's design: one more start for the next
    for i, v in enumerate(speeds):
        try:
            paper.append(gait_load(robot, PAPER_GAIT, v, act).peak_torque)
        except RunlabError:
            paper.append(None)
        g = designed(robot.params, v, None, act, design, prev)
        prev = g.gait
        peaks.append(g.load.peak_torque)
        rows.append({"speed_m_per_s": v, **g.gait.as_dict(), "feasible": g.feasible,
                     "peak_torque_Nm": g.load.peak_torque,
                     "utilisation": g.load.utilisation, "leg_range_m": list(g.load.leg_range),
                     "peak_force_N": g.load.peak_force, "friction_ratio": g.load.friction,
                     "touchdown_angle_rad": g.load.command[1],
                     "evaluations": g.evaluations})  # fmt: skip
        if progress:
            progress(i + 1)
    return {"speeds": speeds, "peak_torque_Nm": {"paper": paper, "atrias": peaks},
            "gaits": rows, "limit_Nm": act.peak_torque if act.enabled else None}


__all__ = ["GAITS", "PAPER_GAIT", "DesignedGait", "Gait", "GaitDesign", "StrideLoad",
           "design_gait", "designed", "envelope", "gait_controller", "gait_load", "planned_load",
           "run_gait", "stance_torques", "start_apex", "start_leg_length",
           "start_legs"]  # fmt: skip
