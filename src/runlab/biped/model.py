"""Rigid-body model of the planar biped, with dynamics from Pinocchio (Eq. 6).

Generalised coordinates (7): ``q = [x, y, th, a1, b1, a2, b2]``.

- ``(x, y)``: hip position in the world, x forward, y up [m].
- ``th``: trunk pitch, counter-clockwise positive, 0 with the trunk COM straight above the
  hip [rad].
- ``a_i, b_i``: angles of leg i's two upper links relative to the trunk; a link's direction
  is ``th + a_i`` from +x, counter-clockwise [rad]. A leg pointing straight down has
  ``a = -pi/2 + phi``, ``b = -pi/2 - phi``.

Each leg is a parallelogram of four links of length ``d_l``:
``foot_i = hip + d_l (e(th + a_i) + e(th + b_i))`` with ``e(t) = [cos t, sin t]``.
The URDF (``assets/planar_biped.urdf``) is the kinematic tree cut at the foot; the loop
closes through the linear map ``q_tree = G q`` (the lower link on A's knee turns by
``b - a`` relative to A, and the one on B's knee by ``a - b``), so
``M = G^T M_tree G`` and ``h = G^T h_tree`` (``G`` is constant).
The four hip torques act on ``a1, b1, a2, b2``: ``S = [0_{4x3}, I_4]``.
"""

from __future__ import annotations

from importlib import resources
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from runlab.biped.coordinates import A1, A2, B1, B2, LEG_JOINTS, NQ, TH, X, Y  # noqa: F401
from runlab.biped.params import BipedParams
from runlab.errors import InvalidParameter
from runlab.parameters import real

S = np.hstack([np.zeros((4, 3)), np.eye(4)])
"""Actuation selection matrix of Eq. (6): torques on ``a1, b1, a2, b2``."""


class Terms(NamedTuple):
    """The model terms at one state, from either backend (Pinocchio or the closed form).

    Attributes
    ----------
    M : (7, 7)
        Mass matrix of Eq. (6) [kg, kg m, kg m^2].
    h : (7,)
        ``C(q, v) v + G(q)`` of Eq. (6) [N, N m].
    com, vcom : (2,)
        Whole-body COM position [m] and velocity [m/s].
    Jcom : (2, 7)
        COM Jacobian.
    dJcom_v : (2,)
        ``Jdot_com v`` [m/s^2].
    feet : (2, 2)
        Foot positions, one row per leg [m].
    Jfeet : (2, 2, 7)
        Foot Jacobians.
    dJfeet_v : (2, 2)
        ``Jdot_foot v`` per leg [m/s^2].
    """

    M: np.ndarray
    h: np.ndarray
    com: np.ndarray
    vcom: np.ndarray
    Jcom: np.ndarray
    dJcom_v: np.ndarray
    feet: np.ndarray
    Jfeet: np.ndarray
    dJfeet_v: np.ndarray


def _urdf_text() -> str:
    return resources.files("runlab.assets").joinpath("planar_biped.urdf").read_text()


#: Largest magnitude of a state entry the model takes (positions [m], angles [rad] and
#: rates): far beyond any motion, and well inside the range where ``v^2`` terms stay finite.
STATE_LIMIT = 1e6


def check_state(name: str, arr: np.ndarray, n: int = NQ) -> np.ndarray:
    """A finite float vector of length ``n`` within +-:data:`STATE_LIMIT`, else
    :class:`InvalidParameter`."""
    try:
        a = np.asarray(arr, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter(name, f"{arr!r:.80}", "an array of numbers") from None
    if a.shape != (n,):
        raise InvalidParameter(name, f"array of shape {a.shape}", f"an array of shape ({n},)")
    if not (np.all(np.isfinite(a)) and np.all(np.abs(a) <= STATE_LIMIT)):
        raise InvalidParameter(name, a.tolist(), f"finite and within +-{STATE_LIMIT:g} in "
                               "every entry")  # fmt: skip
    return a


def _check_leg(leg: int) -> int:
    if leg not in (0, 1):
        raise InvalidParameter("leg", leg, "0 or 1")
    return int(leg)


class PlanarBiped:
    """The planar biped of Secer & Cinar (Sec. III-A, V): trunk + two parallelogram legs.

    Parameters
    ----------
    params
        Masses and lengths; defaults are the paper's.

    Notes
    -----
    The Pinocchio model and its data are held privately; all public methods take and
    return quantities in the 7 generalised coordinates.
    """

    def __init__(self, params: BipedParams | None = None) -> None:
        self.params = params if params is not None else BipedParams()
        p = self.params
        self.model = pin.buildModelFromXML(_urdf_text())
        m = self.model
        m.gravity.linear = np.array([0.0, -p.gravity, 0.0])
        dl = p.link_length
        link = pin.Inertia(
            p.link_mass, np.array([dl / 2, 0.0, 0.0]), np.diag([p.link_inertia] * 3)
        )
        trunk = pin.Inertia(
            p.trunk_mass, np.array([0.0, p.trunk_com_offset, 0.0]), np.diag([p.trunk_inertia] * 3)
        )
        m.inertias[m.getJointId("pitch")] = trunk
        G = np.zeros((m.nq, NQ))
        for col, name in ((X, "base_x"), (Y, "base_y"), (TH, "pitch")):
            G[m.joints[m.getJointId(name)].idx_q, col] = 1.0
        self._foot_frames = []
        for i, (ia, ib) in enumerate(LEG_JOINTS, start=1):
            for upper, knee, own, other in ((f"a{i}", f"knee_a{i}", ia, ib),
                                            (f"b{i}", f"knee_b{i}", ib, ia)):  # fmt: skip
                ju, jk = m.getJointId(upper), m.getJointId(knee)
                m.inertias[ju] = link
                m.inertias[jk] = link
                m.jointPlacements[jk] = pin.SE3(np.eye(3), np.array([dl, 0.0, 0.0]))
                G[m.joints[ju].idx_q, own] = 1.0
                G[m.joints[jk].idx_q, other] = 1.0
                G[m.joints[jk].idx_q, own] = -1.0
            fid = m.getFrameId(f"foot{i}")
            m.frames[fid].placement = pin.SE3(np.eye(3), np.array([dl, 0.0, 0.0]))
            self._foot_frames.append(fid)
        self.G = G
        self.data = m.createData()
        self._upper = np.triu(np.ones((m.nv, m.nv), dtype=bool))

    def _symmetric(self, M_upper: np.ndarray) -> np.ndarray:
        """The full mass matrix from Pinocchio's upper triangle (``crba`` fills only that)."""
        return np.where(self._upper, M_upper, M_upper.T)

    # ------------------------------------------------------------------ helpers
    @property
    def total_mass(self) -> float:
        """Total mass [kg]."""
        return self.params.total_mass

    # ------------------------------------------------------------------ dynamics
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Joint-space mass matrix ``M(q)`` of Eq. (6), shape (7, 7)."""
        q = check_state("q", q)
        pin.crba(self.model, self.data, self.G @ q)
        Mt = self._symmetric(self.data.M)
        return self.G.T @ Mt @ self.G

    def bias_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``C(q, v) v + G(q)`` of Eq. (6), shape (7,) [N, N m]."""
        q, v = check_state("q", q), check_state("v", v)
        return self.G.T @ pin.nonLinearEffects(self.model, self.data, self.G @ q, self.G @ v)

    def gravity_forces(self, q: np.ndarray) -> np.ndarray:
        """``G(q)`` of Eq. (6), shape (7,)."""
        q = check_state("q", q)
        return self.G.T @ pin.computeGeneralizedGravity(self.model, self.data, self.G @ q)

    # ------------------------------------------------------------------ kinematics
    def com(self, q: np.ndarray) -> np.ndarray:
        """Whole-body COM position [m], shape (2,)."""
        q = check_state("q", q)
        return pin.centerOfMass(self.model, self.data, self.G @ q)[:2].copy()

    def com_velocity(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Whole-body COM velocity [m/s], shape (2,)."""
        q, v = check_state("q", q), check_state("v", v)
        pin.centerOfMass(self.model, self.data, self.G @ q, self.G @ v)
        return self.data.vcom[0][:2].copy()

    def com_jacobian(self, q: np.ndarray) -> np.ndarray:
        """COM Jacobian, shape (2, 7)."""
        q = check_state("q", q)
        return pin.jacobianCenterOfMass(self.model, self.data, self.G @ q)[:2] @ self.G

    def com_jacobian_dot_v(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``Jdot_com v`` [m/s^2], shape (2,)."""
        q, v = check_state("q", q), check_state("v", v)
        pin.centerOfMass(self.model, self.data, self.G @ q, self.G @ v, np.zeros(self.model.nv))
        return self.data.acom[0][:2].copy()

    def foot_position(self, q: np.ndarray, leg: int) -> np.ndarray:
        """Position of foot ``leg`` (0 or 1) [m], shape (2,)."""
        q, leg = check_state("q", q), _check_leg(leg)
        pin.framesForwardKinematics(self.model, self.data, self.G @ q)
        return self.data.oMf[self._foot_frames[leg]].translation[:2].copy()

    def foot_jacobian(self, q: np.ndarray, leg: int) -> np.ndarray:
        """Jacobian of foot ``leg``'s position, shape (2, 7)."""
        q, leg = check_state("q", q), _check_leg(leg)
        J = pin.computeFrameJacobian(
            self.model, self.data, self.G @ q, self._foot_frames[leg], pin.LOCAL_WORLD_ALIGNED
        )
        return J[:2] @ self.G

    def foot_jacobian_dot_v(self, q: np.ndarray, v: np.ndarray, leg: int) -> np.ndarray:
        """``Jdot v`` of foot ``leg`` [m/s^2], shape (2,)."""
        q, v, leg = check_state("q", q), check_state("v", v), _check_leg(leg)
        pin.forwardKinematics(self.model, self.data, self.G @ q, self.G @ v,
                              np.zeros(self.model.nv))  # fmt: skip
        a = pin.getFrameClassicalAcceleration(
            self.model, self.data, self._foot_frames[leg], pin.LOCAL_WORLD_ALIGNED
        )
        return a.linear[:2].copy()

    def centroidal_angular_momentum(self, q: np.ndarray, v: np.ndarray) -> float:
        """Total angular momentum about the COM (z, counter-clockwise) [kg m^2/s]."""
        q, v = check_state("q", q), check_state("v", v)
        pin.computeCentroidalMomentum(self.model, self.data, self.G @ q, self.G @ v)
        return float(self.data.hg.angular[2])

    def energy(self, q: np.ndarray, v: np.ndarray) -> float:
        """Kinetic plus gravitational energy (zero at y = 0) [J]."""
        q, v = check_state("q", q), check_state("v", v)
        M = self.mass_matrix(q)
        return 0.5 * float(v @ M @ v) + self.total_mass * self.params.gravity * self.com(q)[1]

    # ------------------------------------------------------------------ fast bundle
    def terms(self, q: np.ndarray, v: np.ndarray) -> Terms:
        """Everything the simulator and controller need at one state, in one pass.

        The same :class:`Terms` as the compiled closed form
        (:func:`runlab.biped.kernel.all_terms`). Inputs are not validated (hot path).
        """
        m, d, G = self.model, self.data, self.G
        qt, vt = G @ q, G @ v
        pin.computeAllTerms(m, d, qt, vt)
        Mt = self._symmetric(d.M)
        com = d.com[0][:2].copy()
        vcom = d.vcom[0][:2].copy()
        Jcom = d.Jcom[:2] @ G
        pin.forwardKinematics(m, d, qt, vt, np.zeros(m.nv))
        pin.updateFramePlacements(m, d)
        feet = np.empty((2, 2))
        Jf = np.empty((2, 2, NQ))
        dJf = np.empty((2, 2))
        for leg, fid in enumerate(self._foot_frames):
            feet[leg] = d.oMf[fid].translation[:2]
            Jf[leg] = pin.getFrameJacobian(m, d, fid, pin.LOCAL_WORLD_ALIGNED)[:2] @ G
            acc = pin.getFrameClassicalAcceleration(m, d, fid, pin.LOCAL_WORLD_ALIGNED)
            dJf[leg] = acc.linear[:2]
        pin.centerOfMass(m, d, qt, vt, np.zeros(m.nv))
        return Terms(G.T @ Mt @ G, G.T @ d.nle, com, vcom, Jcom, d.acom[0][:2].copy(), feet,
                     Jf, dJf)  # fmt: skip

    def leg_points(self, q: np.ndarray) -> list[np.ndarray]:
        """Each leg's parallelogram as a closed polygon ``[hip, knee A, foot, knee B, hip]``
        [m], one (5, 2) array per leg (for drawing)."""
        q = check_state("q", q)
        pin.framesForwardKinematics(self.model, self.data, self.G @ q)
        d, m = self.data, self.model
        out = []
        for i, fid in enumerate(self._foot_frames, start=1):
            hip = d.oMi[m.getJointId(f"a{i}")].translation[:2]
            ka = d.oMi[m.getJointId(f"knee_a{i}")].translation[:2]
            kb = d.oMi[m.getJointId(f"knee_b{i}")].translation[:2]
            out.append(np.array([hip, ka, d.oMf[fid].translation[:2], kb, hip]))
        return out

    def feet(self, q: np.ndarray) -> np.ndarray:
        """Positions of both feet [m], shape (2, 2) (not validated: hot path)."""
        pin.framesForwardKinematics(self.model, self.data, self.G @ q)
        return np.array([self.data.oMf[f].translation[:2] for f in self._foot_frames])


def standing_configuration(
    params: BipedParams, hip_height: float, leg_length: float, x: float = 0.0, pitch: float = 0.0
) -> np.ndarray:
    """Configuration with both legs straight down (in the world) at the given hip-to-foot length.

    Parameters
    ----------
    hip_height
        ``y`` of the hip [m].
    leg_length
        Hip-to-foot distance, in ``(0, 2 d_l)`` [m].
    """
    if not isinstance(params, BipedParams):
        raise TypeError(f"params must be a BipedParams, got {type(params).__name__}")
    dl = params.link_length
    hip_height, x, pitch = (real(name, val, -STATE_LIMIT, STATE_LIMIT) for name, val in
                            (("hip_height", hip_height), ("x", x), ("pitch", pitch)))  # fmt: skip
    leg_length = real("leg_length", leg_length)
    if not (0.0 < leg_length < 2 * dl):
        raise InvalidParameter("leg_length", leg_length, f"in (0, {2 * dl:g}) [m]")
    phi = float(np.arccos(leg_length / (2 * dl)))
    a = -np.pi / 2 + phi - pitch
    b = -np.pi / 2 - phi - pitch
    return np.array([x, hip_height, pitch, a, b, a, b])
