"""Independent references for the MMS tests (monodromy, Fourier fits), and checks of them.

Nothing here calls pamdyn.mms: the monodromy integrates the homogeneous Eq. (7)
over one excitation period with scipy's solve_ivp (DOP853, rtol 1e-12).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


def monodromy(eps: float, mu: float, p1: float, p2: float, Omega: float) -> np.ndarray:
    """Monodromy matrix of x'' + 2 eps mu x' + [1 + eps(p1 sin Wt + p2 cos 2Wt)] x = 0."""
    T = 2 * np.pi / Omega

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        x, v = y[:2], y[2:]
        k = 1 + eps * (p1 * np.sin(Omega * t) + p2 * np.cos(2 * Omega * t))
        return np.concatenate((v, -2 * eps * mu * v - k * x))

    sol = solve_ivp(rhs, (0, T), [1.0, 0.0, 0.0, 1.0], rtol=1e-12, atol=1e-14, method="DOP853")
    y = sol.y[:, -1]
    return np.array([[y[0], y[1]], [y[2], y[3]]])


def spectral_radius(eps: float, mu: float, p1: float, p2: float, Omega: float) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(monodromy(eps, mu, p1, p2, Omega)))))


def _boundary_function(
    Omega: float, eps: float, mu: float, p1: float, p2: float, sign: int
) -> float:
    """1 -+ tr M + det M: zero when a multiplier is +-1, negative inside the tongue."""
    M = monodromy(eps, mu, p1, p2, Omega)
    return float(1 - sign * np.trace(M) + np.linalg.det(M))


def exact_transition(
    resonance: str, eps: float, mu: float, p1: float, p2: float, centre: float, width: float
) -> tuple[float, float]:
    """Tongue bounds by root finding on the multiplier condition, bracketed around `centre`."""
    sign = 1 if resonance == "simple" else -1  # T-periodic (+1) or 2T-periodic (-1)
    args = (eps, mu, p1, p2, sign)
    lo = brentq(_boundary_function, centre - 3 * width, centre, args=args, xtol=1e-13)
    hi = brentq(_boundary_function, centre, centre + 3 * width, args=args, xtol=1e-13)
    return lo, hi


def harmonic(
    tau: np.ndarray, x: np.ndarray, Omega: float, k: float, periods: int = 10
) -> tuple[float, float]:
    """Amplitude of the k*Omega harmonic and the mean of x over the last `periods` periods."""
    T = 2 * np.pi / Omega
    m = tau >= tau[-1] - periods * T - 1e-9
    t, xx = tau[m], x[m]
    span = t[-1] - t[0]
    c = np.trapezoid(xx * np.exp(-1j * k * Omega * t), t) * 2 / span
    return float(np.abs(c)), float(np.trapezoid(xx, t) / span)


# --------------------------------------------------------------- checks of the reference
import pytest  # noqa: E402


@pytest.mark.parametrize(("eps", "mu", "Omega"), [(0.1, 0.3, 1.0), (0.05, 0.02, 2.1)])
def test_monodromy_obeys_liouville(eps: float, mu: float, Omega: float) -> None:
    """det M = exp(-2 eps mu T) (Liouville's formula), independent of p1, p2."""
    M = monodromy(eps, mu, 0.7, -0.4, Omega)
    assert np.linalg.det(M) == pytest.approx(np.exp(-2 * eps * mu * 2 * np.pi / Omega), rel=1e-10)


def test_monodromy_of_undamped_constant_oscillator_is_a_rotation() -> None:
    """p1 = p2 = mu = 0: M is the rotation by the angle T = 2 pi / Omega (closed form)."""
    T = 2 * np.pi / 1.3
    expected = np.array([[np.cos(T), np.sin(T)], [-np.sin(T), np.cos(T)]])
    np.testing.assert_allclose(monodromy(0.1, 0.0, 0.0, 0.0, 1.3), expected, atol=1e-11)
