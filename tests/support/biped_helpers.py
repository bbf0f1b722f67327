"""Shared pieces of the biped tests: parameter sets, cached robots, random states."""

from __future__ import annotations

import functools
import math

import numpy as np
from hypothesis import strategies as st

from runlab.biped import BipedParams, PlanarBiped

PARAMS = {
    "paper": BipedParams(),
    "heavy_links": BipedParams(link_mass=2.5),
    "custom": BipedParams(
        trunk_mass=42.0,
        trunk_inertia=2.2,
        trunk_com_offset=0.31,
        link_length=0.43,
        link_mass=1.3,
        link_inertia=0.037,
        gravity=9.6,
    ),
    "hip_com": BipedParams(trunk_com_offset=0.0, link_mass=0.8, link_inertia=0.02),
}
PARAM_IDS = list(PARAMS)


@functools.cache
def robot(name: str) -> PlanarBiped:
    return PlanarBiped(PARAMS[name])


def _vec(lo: float, hi: float, n: int = 7) -> st.SearchStrategy[np.ndarray]:
    el = st.floats(lo, hi, allow_nan=False, allow_infinity=False)
    return st.lists(el, min_size=n, max_size=n).map(lambda x: np.array(x, dtype=float))


def configurations() -> st.SearchStrategy[np.ndarray]:
    """Any configuration: hip anywhere near the origin, every angle over a full turn or more."""
    return st.tuples(
        _vec(-3.0, 3.0, 2), _vec(-math.pi, math.pi, 1), _vec(-2 * math.pi, 2 * math.pi, 4)
    ).map(np.concatenate)


def velocities() -> st.SearchStrategy[np.ndarray]:
    return _vec(-6.0, 6.0)


def torques() -> st.SearchStrategy[np.ndarray]:
    return _vec(-200.0, 200.0, 4)


def close(a, b, rtol: float = 1e-9, atol_scale: float | None = None) -> None:
    """``a == b`` to ``rtol``, with an absolute floor of ``rtol`` times the size of ``b``."""
    b = np.asarray(b, dtype=float)
    scale = float(np.max(np.abs(b))) if b.size else 0.0
    atol = rtol * max(scale, 1.0) if atol_scale is None else rtol * atol_scale
    np.testing.assert_allclose(a, b, rtol=rtol, atol=atol)


def check_terms(t, p: BipedParams, q: np.ndarray, v: np.ndarray) -> None:
    """A ``terms()`` bundle against the hand-written reference model."""
    from support import biped_reference as ref

    scale = 1.0 + float(v @ v)
    close(t.M, ref.mass_matrix(p, q), rtol=1e-9)
    close(t.h, ref.bias(p, q, v), rtol=1e-9)
    close(t.com, ref.com(p, q), rtol=1e-12, atol_scale=1.0)
    close(t.vcom, ref.com_jacobian(p, q) @ v, rtol=1e-12, atol_scale=scale)
    close(t.Jcom, ref.com_jacobian(p, q), rtol=1e-12, atol_scale=1.0)
    close(t.dJcom_v, ref.com_dj_v(p, q, v), rtol=1e-11, atol_scale=scale)
    for leg in (0, 1):
        close(t.feet[leg], ref.foot(p, q, leg), rtol=1e-12, atol_scale=1.0)
        close(t.Jfeet[leg], ref.foot_jacobian(p, q, leg), rtol=1e-12, atol_scale=1.0)
        close(t.dJfeet_v[leg], ref.foot_dj_v(p, q, v, leg), rtol=1e-11, atol_scale=scale)
