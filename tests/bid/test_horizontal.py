"""Horizontal plan, Eqs. (18)-(27): boundary conditions and force focusing."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from runlab.bid import BIDParams, plan_horizontal, plan_vertical
from runlab.bid.horizontal import cmp_at, cmp_limit, horizontal_boundary_matrix

from .reference import rows

CASES = [  # chi_td, chidot_td, chi_td2_des, T_f, (z_td, zdot_td)
    (0.0, 2.0, 0.8, 0.35, (1.0, -1.4)),
    (0.0, 0.0, -0.06, 0.2856, (1.0, -1.4)),
    (1.0, 5.0, 2.5, 0.29, (1.0, -1.5)),
    (-0.3, -1.0, 0.1, 0.4, (0.9, -2.0)),
]


def literal(p, chi_td, chidot_td, chi2, Tf, pz, zf, n):
    """Paper-literal reference: B (19), p0 (10), r (11), d (21), eps at -1, 0, 1, Eq. (27)."""
    T = p.T_s
    pT, vT, aT = rows(T, 5)
    p0r, v0r, a0r = rows(0.0, 5)
    B = np.array([p0r, v0r, a0r, aT, pT + Tf * vT])
    b = np.array([chi_td, chidot_td, 0.0, 0.0, chi2])
    q0 = B.T @ np.linalg.solve(B @ B.T, b)
    r = np.append(-np.linalg.solve(B[:, :5], B[:, 5]), 1.0)
    ts = (np.arange(n) + 0.5) * T / n
    D = []
    for t in ts:
        pc, _, ac = rows(t, 5)
        pzr, _, azr = rows(t, 4)
        D.append(pc - (pzr @ pz - zf) * ac / (azr @ pz + p.g))
    D = np.array(D)

    def eps(s):
        c = D @ (q0 + r * s)
        return np.mean((c - c.mean()) ** 2)

    return B, b, q0, r, eps


@pytest.mark.parametrize("case", CASES)
def test_five_conditions(case):
    chi, chid, chi2, Tf, (z_td, zd_td) = case
    p = BIDParams()
    pz = plan_vertical(p, z_td, zd_td, 0.0)
    px = plan_horizontal(p, chi, chid, chi2, Tf, pz, 0.0)
    assert px.shape == (6,)
    B = horizontal_boundary_matrix(p.T_s, Tf)
    np.testing.assert_allclose(B @ px, [chi, chid, 0.0, 0.0, chi2], atol=1e-9)


def test_public_api_example():
    p = BIDParams()
    pz = plan_vertical(p, z_td=1.0, zdot_td=-1.4, z_floor=0.0)
    px = plan_horizontal(p, chi_td=0.0, chidot_td=2.0, chi_td2_des=0.8, flight_time=0.35,
                         pz=pz, z_floor=0.0)  # fmt: skip
    B = horizontal_boundary_matrix(p.T_s, 0.35)
    np.testing.assert_allclose(B @ px, [0, 2, 0, 0, 0.8], atol=1e-9)


@pytest.mark.parametrize("case", CASES)
def test_free_parameter_is_brute_force_minimiser(case):
    chi, chid, chi2, Tf, (z_td, zd_td) = case
    p = BIDParams()
    pz = plan_vertical(p, z_td, zd_td, 0.0)
    px = plan_horizontal(p, chi, chid, chi2, Tf, pz, 0.0)
    _, _, q0, r, eps = literal(p, chi, chid, chi2, Tf, pz, 0.0, p.n_cmp)
    # brute force: a dense grid, refined by a bounded scalar search
    grid = np.linspace(-2000, 2000, 40001)
    s0 = grid[np.argmin([eps(s) for s in grid])]
    res = minimize_scalar(eps, bounds=(s0 - 0.2, s0 + 0.2), method="bounded",
                          options={"xatol": 1e-10})  # fmt: skip
    p_brute = q0 + r * res.x
    np.testing.assert_allclose(px, p_brute, rtol=1e-6, atol=1e-6 * np.abs(px).max())
    # the paper's three-point fit (26)-(27) gives the same p~
    e_m, e_0, e_p = eps(-1.0), eps(0.0), eps(1.0)
    s27 = (e_m - e_p) / (2 * (e_m + e_p - 2 * e_0))
    np.testing.assert_allclose(px, q0 + r * s27, rtol=1e-7, atol=1e-7 * np.abs(px).max())
    assert eps(s27) <= eps(s27 + 1e-3) and eps(s27) <= eps(s27 - 1e-3)


def test_rms_cmp_deviation_converges_with_n():
    p = BIDParams()
    pz = plan_vertical(p, 1.0, -1.4, 0.0)
    dense = (np.arange(4000) + 0.5) * p.T_s / 4000

    def rms_cont(px):  # continuous RMS deviation of the CMP (Eqs. 22-25 as integrals)
        c = np.array([cmp_at(t, px, pz, 0.0, p.g) for t in dense])
        return np.sqrt(np.mean((c - c.mean()) ** 2))

    best = rms_cont(plan_horizontal(p, 0.0, 2.0, 0.8, 0.35, pz, 0.0, n=4000))
    errs = [rms_cont(plan_horizontal(p, 0.0, 2.0, 0.8, 0.35, pz, 0.0, n=n)) / best - 1
            for n in (3, 5, 10, 20, 40)]  # fmt: skip
    assert all(e >= -1e-9 for e in errs)
    assert errs[2] < 0.10  # n = 10 within 10 % of the continuous optimum (reading notes 6)
    assert errs[-1] < errs[2] < errs[0]


def test_cmp_limit_is_finite_and_continuous_at_touchdown_and_takeoff():
    p = BIDParams()
    pz = plan_vertical(p, 1.0, -1.4, 0.0)
    px = plan_horizontal(p, 0.0, 2.0, 0.8, 0.35, pz, 0.0)
    for t in (0.0, p.T_s):
        v = cmp_limit(t, p.T_s, px, pz, 0.0)
        assert np.isfinite(v)
        near = cmp_at(t + (1e-6 if t == 0 else -1e-6), px, pz, 0.0, p.g)
        assert v == pytest.approx(near, abs=1e-6)
    t = 0.37 * p.T_s
    assert cmp_limit(t, p.T_s, px, pz, 0.0) == pytest.approx(cmp_at(t, px, pz, 0.0, p.g))
