"""Tests of the fast long time responses from the one-period map (pamdyn.propagate)."""

import warnings

import numpy as np
import pytest

from pamdyn import ModelValidityWarning, NondimensionalOscillator, PAMSystem, simulate
from pamdyn.floquet import monodromy
from pamdyn.propagate import period_map, propagate
from pamdyn.steady import periodic_steady_state


def _table1(Omega, *, P0=7e3, mu=0.02):
    system = PAMSystem.from_paper(mu=mu)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        p = system.tuned_pressure(mean=30e3, amplitude=P0, frequency_ratio=Omega)
        return NondimensionalOscillator.from_system(system, p)


@pytest.mark.parametrize(
    ("Omega", "initial", "tau_end"),
    [
        (1.0, "equilibrium", 2000.0),  # primary resonance, slow build-up
        (2.0, "rest", 2000.0),  # inside the principal tongue: the motion grows
        (0.5, (0.02, -0.1), 600.0),
        (1.37, "rest", 600.0),
    ],
)
def test_fast_response_matches_full_span_dop853(Omega, initial, tau_end):
    # Source: a second method, full-span solve_ivp DOP853 at rtol 1e-12 (simulate's
    # default method); required agreement 1e-9 relative to the largest value.
    osc = _table1(Omega)
    fast = simulate(osc, tau_end=tau_end, initial=initial, method="monodromy", rtol=1e-12)
    ref = simulate(osc, tau_end=tau_end, initial=initial, rtol=1e-12)
    np.testing.assert_array_equal(fast.tau, ref.tau)
    np.testing.assert_allclose(fast.t, ref.t, rtol=1e-15)
    assert fast.method == "monodromy"
    assert fast.success
    assert np.max(np.abs(fast.x - ref.x)) <= 1e-9 * np.max(np.abs(ref.x))
    assert np.max(np.abs(fast.v - ref.v)) <= 1e-9 * np.max(np.abs(ref.v))


def test_simple_step_response_closed_form():
    # Source: closed form. With p1 = p2 = f2 = 0 and a start from rest at x = 0,
    # x = F0 [1 - e^{-zeta tau} (cos wd tau + zeta / wd sin wd tau)], wd = sqrt(1 - zeta^2).
    eps, mu, f1 = 0.1, 0.3, 0.134
    osc = NondimensionalOscillator(eps=eps, mu=mu, p1=0.0, p2=0.0, f1=f1, f2=0.0, Omega=1.3)
    tau = np.linspace(0.0, 500.0, 3001)
    x, _v, status, _ = propagate(osc, tau)
    zeta = eps * mu
    wd = np.sqrt(1 - zeta**2)
    ref = eps * f1 * (1 - np.exp(-zeta * tau) * (np.cos(wd * tau) + zeta / wd * np.sin(wd * tau)))
    assert status == 0
    assert np.max(np.abs(x - ref)) <= 1e-11 * eps * f1


@pytest.mark.parametrize("Omega", [0.5, 1.0, 2.0, 3.1])
def test_monodromy_obeys_liouville_and_matches_floquet(Omega):
    # Sources: Liouville's formula det M = exp(-2 eps mu T) (closed form), and
    # pamdyn.floquet.monodromy (an independent Magnus integrator).
    osc = _table1(Omega)
    pm = period_map(osc)
    T = 2 * np.pi / Omega
    np.testing.assert_allclose(np.linalg.det(pm.monodromy), np.exp(-2 * 0.002 * T), rtol=1e-11)
    np.testing.assert_allclose(pm.monodromy, monodromy(osc), rtol=0, atol=1e-9)


@pytest.mark.parametrize("Omega", [0.6, 1.5])
def test_fixed_point_of_the_period_map_is_the_harmonic_balance_orbit(Omega):
    # Source: a second method. The periodic start (I - M)^-1 b of the affine period map
    # equals the harmonic-balance orbit at tau = 0 (x and dx/dtau).
    osc = _table1(Omega)
    pm = period_map(osc)
    y0 = np.linalg.solve(np.eye(2) - pm.monodromy, pm.particular_end)
    c = np.asarray(periodic_steady_state(osc).harmonics)
    k = np.arange(c.size)
    x0 = c[0].real + 2 * c[1:].real.sum()
    v0 = 2 * (1j * k[1:] * Omega * c[1:]).real.sum()
    np.testing.assert_allclose(y0, [x0, v0], rtol=1e-10, atol=1e-13)


def test_family_with_different_frequencies_matches_single_runs():
    osc = _table1(np.array([0.8, 1.6, 2.4]))
    tau = np.linspace(0.0, 300.0, 777)
    x, v, status, _ = propagate(osc, tau, (0.01, 0.0))
    assert status == 0
    assert x.shape == (3, tau.size)
    for j, W in enumerate((0.8, 1.6, 2.4)):
        xj, vj, _, _ = propagate(_table1(W), tau, (0.01, 0.0))
        np.testing.assert_allclose(x[j], xj, rtol=1e-13, atol=1e-16)
        np.testing.assert_allclose(v[j], vj, rtol=1e-13, atol=1e-16)


def test_samples_in_any_order_and_at_period_ends():
    osc = _table1(1.2)
    T = float(osc.period)
    tau = np.array([5 * T, 0.0, 3.5 * T, T, 2 * T - 1e-13])
    x, _, _, _ = propagate(osc, tau, (0.013, 0.0))
    order = np.argsort(tau)
    xs, _, _, _ = propagate(osc, tau[order], (0.013, 0.0))
    np.testing.assert_allclose(x[order], xs, rtol=1e-15)
    assert x[1] == 0.013


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"rtol": -1.0}, "rtol"), ({"atol": 0.0}, "atol")],
)
def test_bad_tolerances_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        period_map(_table1(1.2), **kwargs)


def test_period_map_rejects_several_periods_and_bad_phases():
    with pytest.raises(ValueError, match="one excitation period"):
        period_map(_table1(np.array([1.0, 2.0])))
    with pytest.raises(ValueError, match="phases"):
        period_map(_table1(1.0), [-1.0])
    with pytest.raises(ValueError, match="tau"):
        propagate(_table1(1.0), [-1.0])
