"""What a loop reads from and writes to MuJoCo's biped (:mod:`runlab.biped.mjcf`), in runlab's
terms: the state, the feet and their ground forces.

Conventions (MuJoCo's x-z plane is runlab's x-y plane, z up):

- **State.** runlab's ``q = [x, y, th, a1, b1, a2, b2]`` (:mod:`runlab.biped.model`: hip
  position [m], trunk pitch [rad], the four upper links' angles relative to the trunk [rad])
  is seven of MuJoCo's eleven ``qpos``: the slides ``x`` and ``z`` (``z`` is runlab's ``y``),
  the hinge ``pitch`` about ``-y`` (counter-clockwise as runlab's ``th``) and the hips
  ``a_i``, ``b_i``. The other four are the knees, which follow the parallelogram:
  ``knee_a_i = b_i - a_i`` and ``knee_b_i = a_i - b_i`` [rad] (each lower link parallel to
  the other upper link). Velocities map the same way (``qvel``, [m/s, rad/s]).
- **Feet.** A foot is the centre of its sphere, the end of lower link A (site ``foot_a_i``):
  ``(x, height)`` [m], height 0 where it touches flat ground.
- **Ground forces.** The force of the ground on each foot, ``(horizontal, vertical)`` [N],
  summed over the foot's contacts (zero without one); a foot is loaded when the vertical
  force is positive.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from runlab.biped.coordinates import A1, A2, B1, B2, LEG_JOINTS, NQ, TH, X, Y
from runlab.biped.mjcf import JOINTS

#: runlab's coordinate of each MuJoCo joint that is one of them (the knees are not).
OWN = {"x": X, "z": Y, "pitch": TH, "a1": A1, "b1": B1, "a2": A2, "b2": B2}


def coordinate_map(model: Any) -> np.ndarray:
    """``G`` (11, 7) with MuJoCo's ``qpos = G q`` (and ``qvel = G v``) for runlab's ``q``.

    The knee of link A turns by ``b - a`` relative to A, the knee of B by ``a - b``
    (:mod:`runlab.biped.model`); MuJoCo's joint order is read from the model.
    """
    G = np.zeros((model.nq, NQ))
    adr = {n: int(model.joint(n).qposadr[0]) for n in JOINTS}
    for name, col in OWN.items():
        G[adr[name], col] = 1.0
    for i, (ia, ib) in enumerate(LEG_JOINTS, start=1):
        G[adr[f"knee_a{i}"], ib], G[adr[f"knee_a{i}"], ia] = 1.0, -1.0
        G[adr[f"knee_b{i}"], ia], G[adr[f"knee_b{i}"], ib] = 1.0, -1.0
    return G


def knee_angles(q: np.ndarray) -> np.ndarray:
    """The knees ``[knee_a1, knee_b1, knee_a2, knee_b2]`` (4,) [rad] of runlab's ``q``."""
    return np.array([q[B1] - q[A1], q[A1] - q[B1], q[B2] - q[A2], q[A2] - q[B2]])


class MujocoMap:
    """runlab's state, feet and foot forces read from a MuJoCo model of the biped.

    Parameters
    ----------
    model
        MuJoCo's ``MjModel`` of :func:`~runlab.biped.mjcf.mjcf_xml`.

    Attributes
    ----------
    G : ndarray (11, 7)
        :func:`coordinate_map`.
    own : ndarray (7,)
        The ``qpos`` (and ``qvel``) index of each of runlab's coordinates.
    x_dof : int
        The ``qvel`` index of the hip's horizontal slide (where a horizontal force on the
        hip enters ``qfrc_applied``).
    """

    def __init__(self, model: Any) -> None:
        import mujoco

        self.G = coordinate_map(model)
        self.own = np.array([int(model.joint(n).qposadr[0]) for n in OWN])
        self.x_dof = int(model.joint("x").dofadr[0])
        self._model = model
        self._geoms = tuple(int(model.geom(f"foot{i}").id) for i in (1, 2))
        site = model.site
        self._a = np.array([int(site(f"foot_a{i}").id) for i in (1, 2)])
        self._ab = np.concatenate([self._a, [int(site(f"foot_b{i}").id) for i in (1, 2)]])
        self._force6 = np.zeros(6)
        self._contact_force = mujoco.mj_contactForce

    # ---------------------------------------------------------------- coordinates
    def to_mujoco(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo's ``qpos, qvel`` (11,) of runlab's ``q, v`` (the knees closing the loop)."""
        return self.G @ q, self.G @ v

    def from_mujoco(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """runlab's ``q, v`` (7,), new arrays: the root and the four hips (the knees follow)."""
        return qpos[self.own], qvel[self.own]

    def state(self, data: Any) -> tuple[np.ndarray, np.ndarray]:
        """runlab's ``q, v`` in MuJoCo's ``MjData`` now."""
        return data.qpos[self.own], data.qvel[self.own]

    # ---------------------------------------------------------------- feet
    def feet(self, data: Any) -> np.ndarray:
        """Foot positions (2, 2), one row ``(x, height)`` per leg [m] (after ``mj_forward``
        or a step)."""
        return data.site_xpos[self._a, ::2]

    def foot_forces(self, data: Any) -> tuple[np.ndarray, float]:
        """The ground force on each foot (2, 2) ``(horizontal, vertical)`` [N], and the
        deepest penetration [m] of a loaded contact (0 without one)."""
        force = np.zeros((2, 2))
        depth = 0.0
        ncon = data.ncon
        if ncon == 0:
            return force, depth
        con = data.contact
        geoms, frames, dist = con.geom, con.frame, con.dist
        f6 = self._force6
        for k in range(ncon):
            g1, g2 = geoms[k]
            for leg, g in enumerate(self._geoms):
                if g == g1 or g == g2:
                    self._contact_force(self._model, data, k, f6)
                    # Contact frame: rows of frame are the normal and two tangents; the force
                    # acts on geom2 (the foot when the foot is geom2).
                    f = f6[:3] @ frames[k].reshape(3, 3)
                    if g2 == g:
                        force[leg, 0] += f[0]
                        force[leg, 1] += f[2]
                    else:
                        force[leg, 0] -= f[0]
                        force[leg, 1] -= f[2]
                    if f6[0] > 0.0:
                        depth = max(depth, -float(dist[k]))
        return force, depth

    def loop_error(self, data: Any) -> float:
        """Largest distance between the two lower links' ends of a leg [m]: how far the soft
        loop closure lets the parallelogram open."""
        x = data.site_xpos[self._ab]
        d = x[:2] - x[2:]
        # np.linalg.norm's sqrt(d . d), once: sqrt is monotone.
        return math.sqrt(max(float(d[0].dot(d[0])), float(d[1].dot(d[1]))))
