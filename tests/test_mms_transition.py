"""Transition curves (pamdyn.mms.transition_frequencies) against exact stability computations.

References: (1) an independent monodromy over one period with scipy's solve_ivp and
root finding on the multiplier condition (tests/test_mms_reference.py); (2) the
Mathieu characteristic values scipy.special.mathieu_a / mathieu_b (undamped, p2 = 0).
First order (multiple scales) has error O(eps^2) in Omega, second order (Hill
expansion) O(eps^3): both are checked with stated constants and as fitted slopes.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

from pamdyn import HarmonicPressure, ModelValidityWarning, NondimensionalOscillator, PAMSystem
from pamdyn.mms import transition_curves, transition_frequencies
from test_mms_reference import exact_transition

CENTRE = {"simple": 1.0, "principal": 2.0}


def oscillator(
    eps: float, mu: float, p1: float, p2: float, resonance: str
) -> NondimensionalOscillator:
    return NondimensionalOscillator(
        eps=eps, mu=mu, p1=p1, p2=p2, f1=0.0, f2=0.0, Omega=CENTRE[resonance]
    )


def bounds(resonance: str, order: int, eps: float, mu: float, p1: float, p2: float) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)  # order 1 near Omega=1 warns
        lo, hi = transition_frequencies(oscillator(eps, mu, p1, p2, resonance), resonance, order)
    return np.array([float(lo), float(hi)])


@functools.cache
def exact(resonance: str, eps: float, mu: float, p1: float, p2: float) -> np.ndarray:
    guess = bounds(resonance, 2, eps, mu, p1, p2)
    return np.array(
        exact_transition(resonance, eps, mu, p1, p2, guess.mean(), guess[1] - guess[0])
    )


# (resonance, mu, p1, p2): tongues open at eps = 0.1; the last two are Table 1 (P0 = 7 kPa)
# and, near Omega = 1, Table 1 with the pressure amplitude tripled and no damping.
CASES = [
    ("principal", 0.05, 1.0, 0.5),
    ("principal", 0.0, 0.8, -0.6),
    ("simple", 0.01, 1.5, 0.4),
    ("simple", 0.0, 1.2, 0.0),
    ("principal", 0.02, 0.17554821834760662, 0.0010355372430617244),
    ("simple", 0.0, 0.5266, 0.009320),
]


@pytest.mark.parametrize(("resonance", "mu", "p1", "p2"), CASES)
def test_first_order_error_is_order_eps_squared(
    resonance: str, mu: float, p1: float, p2: float
) -> None:
    eps = 0.1
    err = np.max(np.abs(bounds(resonance, 1, eps, mu, p1, p2) - exact(resonance, eps, mu, p1, p2)))
    assert err <= 0.5 * (eps * max(abs(p1), abs(p2))) ** 2


@pytest.mark.parametrize(("resonance", "mu", "p1", "p2"), CASES)
def test_second_order_error_is_order_eps_cubed_and_smaller(
    resonance: str, mu: float, p1: float, p2: float
) -> None:
    eps = 0.1
    ref = exact(resonance, eps, mu, p1, p2)
    err1 = np.max(np.abs(bounds(resonance, 1, eps, mu, p1, p2) - ref))
    err2 = np.max(np.abs(bounds(resonance, 2, eps, mu, p1, p2) - ref))
    assert err2 <= 0.1 * (eps * max(abs(p1), abs(p2))) ** 3
    assert err2 < err1


@pytest.mark.parametrize(("order", "expected_slope"), [(1, 2.0), (2, 3.0)])
@pytest.mark.parametrize(("resonance", "mu", "p1", "p2"), [CASES[0], CASES[2]])
def test_fitted_convergence_order(
    resonance: str, mu: float, p1: float, p2: float, order: int, expected_slope: float
) -> None:
    eps = np.array([0.1, 0.05, 0.025])
    err = [
        np.max(np.abs(bounds(resonance, order, e, mu, p1, p2) - exact(resonance, e, mu, p1, p2)))
        for e in eps
    ]
    slope = np.polyfit(np.log(eps), np.log(err), 1)[0]
    assert slope >= expected_slope - 0.3, f"slope {slope:.2f}, errors {err}"


def mathieu_bounds(resonance: str, eps: float, p1: float) -> tuple[float, float]:
    """Undamped, p2 = 0: x'' + (1 + eps p1 sin W tau) x = 0 is Mathieu's equation with
    t = (W tau + pi/2)/2, a = 4/W^2, q = 2 eps p1/W^2; the tongue m = 1 (W ~ 2) or 2 (W ~ 1)
    is bounded by b_m(q) and a_m(q)."""
    m = 1 if resonance == "principal" else 2
    W0 = CENTRE[resonance]

    def root(char) -> float:  # type: ignore[no-untyped-def]
        return brentq(
            lambda W: 4 / W**2 - char(m, 2 * eps * p1 / W**2), 0.8 * W0, 1.2 * W0, xtol=1e-14
        )

    lo, hi = sorted((root(mathieu_a), root(mathieu_b)))
    return lo, hi


@pytest.mark.parametrize("resonance", ["principal", "simple"])
@pytest.mark.parametrize("eps", [0.1, 0.05])
def test_against_mathieu_characteristic_values(resonance: str, eps: float) -> None:
    p1 = 1.0
    ref = np.array(mathieu_bounds(resonance, eps, p1))
    err2 = np.max(np.abs(bounds(resonance, 2, eps, 0.0, p1, 0.0) - ref))
    assert err2 <= 0.1 * (eps * p1) ** 3
    if resonance == "simple":  # first order: the tongue has zero width, the error is its size
        assert np.allclose(bounds(resonance, 1, eps, 0.0, p1, 0.0), 1.0)
        assert err2 < 0.1 * (ref[1] - ref[0])


def table1(ratio: float) -> NondimensionalOscillator:
    system = PAMSystem.from_paper()
    p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=ratio)
    return NondimensionalOscillator.from_system(system, p)


def test_table1_has_no_tongue_at_simple_resonance() -> None:
    """mu = 0.02 exceeds |p2|/4 + eps p1^2/8: the damping closes the tongue near Omega = 1."""
    lo, hi = transition_frequencies(table1(1.0), "simple", 2)
    assert np.isnan(lo)
    assert np.isnan(hi)


def test_table1_first_order_simple_warns_that_p1_dominates() -> None:
    """For Table 1, eps p1^2/2 = 1.5 p2: the first-order curves near Omega = 1 are unreliable."""
    with pytest.warns(ModelValidityWarning, match="order=2"):
        lo, hi = transition_frequencies(table1(1.0), "simple", 1)
    assert np.isnan(lo)
    assert np.isnan(hi)


@pytest.mark.parametrize("order", [1, 2])
def test_table1_principal_tongue(order: int) -> None:
    """Against the monodromy reference: the tongue of Table 1 is 2 +- 0.0078 (Omega)."""
    osc = table1(2.0)
    lo, hi = transition_frequencies(osc, "principal", order)
    ref = exact("principal", 0.1, 0.02, float(osc.p1), float(osc.p2))
    np.testing.assert_allclose([lo, hi], ref, atol=2e-5 if order == 1 else 2e-7)


def test_vectorised_family_over_pressure_amplitude() -> None:
    system = PAMSystem.from_paper()
    P0 = np.linspace(1e3, 20e3, 7)
    pressure = HarmonicPressure(mean=30e3, amplitude=P0, angular_frequency=80.0)
    osc = NondimensionalOscillator.from_system(system, pressure)
    lo, hi = transition_frequencies(osc, "principal", order=2)
    assert lo.shape == hi.shape == (7,)
    assert np.isnan(lo[0])  # at 1 kPa the damping closes the tongue (p1/4 < mu)
    open_ = ~np.isnan(lo)
    assert np.all(np.diff((hi - lo)[open_]) > 0)  # the tongue widens with P0
    curves = transition_curves(osc, "principal", order=2)
    np.testing.assert_allclose(curves.frequency_lower_hz, lo * osc.omega0 / (2 * np.pi))


def test_first_order_near_omega_1_warns_when_p1_dominates() -> None:
    osc = oscillator(0.1, 0.0, 1.2, 0.01, "simple")
    with pytest.warns(ModelValidityWarning, match="order=2"):
        transition_frequencies(osc, "simple", 1)


@pytest.mark.parametrize(
    ("args", "match"), [(("double", 1), "resonance"), (("simple", 3), "order")]
)
def test_bad_arguments(args: tuple[str, int], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        transition_frequencies(oscillator(0.1, 0.0, 1.0, 0.0, "simple"), *args)


@pytest.mark.parametrize(("resonance", "mu", "p1", "p2"), [CASES[0], CASES[2], CASES[4]])
def test_second_order_bounds_agree_with_pamdyn_floquet(
    resonance: str, mu: float, p1: float, p2: float
) -> None:
    """Cross-check with the other engineer's pamdyn.floquet: unstable just inside each bound,
    stable just outside (offset 5 x the O(eps^3) error bound 0.1 (eps p)^3)."""
    floquet = pytest.importorskip("pamdyn.floquet")
    eps = 0.1
    lo, hi = bounds(resonance, 2, eps, mu, p1, p2)
    d = 0.5 * (eps * max(abs(p1), abs(p2))) ** 3
    W = np.array([lo - d, lo + d, hi - d, hi + d])
    osc = NondimensionalOscillator(eps=eps, mu=mu, p1=p1, p2=p2, f1=0.0, f2=0.0, Omega=W)
    result = floquet.floquet_analysis(osc)
    assert np.asarray(result.stable).tolist() == [True, False, False, True]


@pytest.mark.parametrize("entry", [transition_frequencies, transition_curves])
def test_validity_warning_points_at_the_callers_line(entry: Callable[..., object]) -> None:
    """The warning is attributed to this file (the user's call), not to pamdyn or pytest."""
    osc = oscillator(0.1, 0.0, 1.2, 0.01, "simple")
    with pytest.warns(ModelValidityWarning, match="not reliable") as record:
        entry(osc, "simple", 1)
    assert record[0].filename == __file__
