"""Self-stability of the conservative SLIP (Seyfarth et al. 2002 human model).

m = 80 kg, k = 20 kN/m, l0 = 1 m at the energy of a 1 m apex at 5 m/s. The lower-height
periodic gait is stable for touchdown angles (from the ground) of about 67-68.5 degrees and
loses stability by period doubling (eigenvalue through -1) near 69 degrees. The test checks
the library's eigenvalues and, independently, iterates the return map from a perturbed apex.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.errors import InvalidParameter
from runlab.slip import ApexState, SlipParams, return_map
from runlab.slip.model import apex_energy
from runlab.slip.stability import height_map, periodic_gaits

P = SlipParams.human()
E = apex_energy(P, ApexState(1.0, 5.0))


def speed_at(y: float) -> float:
    return math.sqrt(2 * (E / P.mass - P.gravity * y))


def lower_gait(deg: float):
    gaits = periodic_gaits(P, E, math.radians(deg))
    assert gaits, f"no periodic gait at {deg} deg"
    heights = [g.apex.height for g in gaits]
    assert heights == sorted(heights)
    return gaits[0]


def my_slope(a: float, y: float, h: float = 1e-6) -> float:
    """Slope of the fixed-energy height map y -> y', by central differences of return_map."""

    def ynext(yy):
        return return_map(P, ApexState(yy, speed_at(yy)), 0.0, a).height

    return (ynext(y + h) - ynext(y - h)) / (2 * h)


def iterate(a: float, y: float, n: int) -> np.ndarray:
    ys = [y]
    apex = ApexState(y, speed_at(y))
    for _ in range(n):
        apex = return_map(P, apex, 0.0, a)
        ys.append(apex.height)
    return np.array(ys)


@pytest.mark.parametrize("deg", [67.0, 67.5, 68.0, 68.5])
def test_lower_gait_is_stable(deg: float) -> None:
    g = lower_gait(deg)
    a = math.radians(deg)
    assert g.stable
    assert abs(g.eigenvalue) < 1
    assert g.touchdown_angle == a
    assert g.energy == E
    assert apex_energy(P, g.apex) == pytest.approx(E, rel=1e-12)
    assert g.eigenvalue == pytest.approx(my_slope(a, g.apex.height), abs=1e-4)
    # A perturbation of 5 mm at fixed energy decays.
    ys = iterate(a, g.apex.height + 5e-3, 12)
    dev = np.abs(ys - g.apex.height)
    assert dev[-1] < 0.3 * dev[0]
    assert dev[-1] < dev[0] * (abs(g.eigenvalue) + 0.2) ** 6


@pytest.mark.parametrize("deg", [69.0, 69.5, 70.0])
def test_lower_gait_unstable_by_period_doubling(deg: float) -> None:
    g = lower_gait(deg)
    a = math.radians(deg)
    assert not g.stable
    assert g.eigenvalue < -1
    assert g.eigenvalue == pytest.approx(my_slope(a, g.apex.height), rel=1e-3)
    # A tiny perturbation grows, flipping side every step (negative eigenvalue). At 70 deg
    # the gait is only 0.6 mm above the touchdown height l0 sin(a), so keep it small.
    eps = 1e-7
    ys = iterate(a, g.apex.height + eps, 5)
    dev = ys - g.apex.height
    assert np.all(np.sign(dev[1:]) == -np.sign(dev[:-1]))
    assert abs(dev[-1]) > 2 * eps


def test_stability_boundary_between_68_5_and_69_degrees() -> None:
    lam = [lower_gait(d).eigenvalue for d in (67.0, 67.5, 68.0, 68.5, 69.0)]
    assert np.all(np.diff(lam) < 0)  # the eigenvalue falls monotonically through -1
    assert lam[-2] > -1 > lam[-1]


@pytest.mark.parametrize("deg", [67.0, 68.0, 69.0])
def test_jacobian_eigenvalues_contain_one_and_the_scalar_eigenvalue(deg: float) -> None:
    a = math.radians(deg)
    for g in periodic_gaits(P, E, a):
        ev = np.sort_complex(np.asarray(g.jacobian_eigenvalues, dtype=complex))
        assert np.all(np.abs(ev.imag) < 1e-6)
        ev = np.sort(ev.real)
        # One eigenvalue is 1 (the neutral energy direction), the other the scalar slope.
        i_one = int(np.argmin(np.abs(ev - 1.0)))
        assert ev[i_one] == pytest.approx(1.0, abs=1e-5)
        assert ev[1 - i_one] == pytest.approx(g.eigenvalue, abs=1e-5)
        # Independent 2D Jacobian by central differences.
        x = np.array(g.apex.as_tuple())
        J = np.empty((2, 2))
        for j in range(2):
            h = np.zeros(2)
            h[j] = 1e-6
            fp = np.array(return_map(P, ApexState(*(x + h)), 0.0, a).as_tuple())
            fm = np.array(return_map(P, ApexState(*(x - h)), 0.0, a).as_tuple())
            J[:, j] = (fp - fm) / 2e-6
        assert np.trace(J) == pytest.approx(1.0 + g.eigenvalue, abs=1e-5)
        assert np.linalg.det(J) == pytest.approx(g.eigenvalue, abs=1e-5)
        # The energy gradient is a left eigenvector with eigenvalue 1: E(R(z)) = E(z).
        grad_e = np.array([P.mass * P.gravity, P.mass * x[1]])
        np.testing.assert_allclose(grad_e @ J, grad_e, rtol=1e-6)


@pytest.mark.parametrize("deg", [67.0, 68.0, 69.5])
def test_found_gaits_are_fixed_points(deg: float) -> None:
    a = math.radians(deg)
    gaits = periodic_gaits(P, E, a)
    assert len(gaits) == 2  # the stable (lower) and the unstable (upper) branch
    for g in gaits:
        nxt = return_map(P, g.apex, 0.0, a)
        assert nxt.height == pytest.approx(g.apex.height, rel=1e-9)
        assert nxt.speed == pytest.approx(g.apex.speed, rel=1e-9)
        assert height_map(P, E, a, g.apex.height) == pytest.approx(g.apex.height, rel=1e-9)
        assert g.apex.speed == pytest.approx(speed_at(g.apex.height), rel=1e-12)
    # The upper branch is unstable with a positive eigenvalue (saddle-node partner).
    assert gaits[1].eigenvalue > 1


def test_no_gait_at_too_flat_angle() -> None:
    """Below about 66.5 degrees the two branches have merged and vanished."""
    assert periodic_gaits(P, E, math.radians(66.0)) == []


def test_periodic_gaits_validate_inputs() -> None:
    with pytest.raises(InvalidParameter) as info:
        periodic_gaits(P, E, 0.0)
    assert info.value.name == "touchdown_angle"
    with pytest.raises(InvalidParameter) as info:
        periodic_gaits(P, 0.5 * P.mass * P.gravity, 1.2)  # below m g l0 sin(a)
    assert info.value.name == "energy"
    with pytest.raises(InvalidParameter) as info:
        periodic_gaits(P, math.nan, 1.2)
    assert info.value.name == "energy"
