"""Tests of the canonical nondimensional equation, Eqs. (5)-(7) of the paper."""

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pamdyn import (
    SMALLNESS_LIMIT,
    HarmonicPressure,
    ModelValidityWarning,
    NondimensionalOscillator,
    PAMSystem,
    QuadraticPressureMuscle,
    ViscousDamping,
)

EQUATION_FIELDS = ("damping_rate", "K0", "K1", "K2", "F0", "F1", "angular_frequency")
OSC_FIELDS = ("eps", "mu", "p1", "p2", "f1", "f2", "Omega", "omega0", "length")


def test_case1_coefficients_follow_eq6_with_signs_from_eq3():
    # Source: Eq. (6) by hand with m = 6 kg, omega0^2 m = keff, for case 1; the signs of
    # f1 and f2 follow from moving the constant and harmonic forces of Eq. (3) to the
    # right-hand side (the paper's Eq. 6 has them reversed: docs/errata.md E3).
    system = PAMSystem.from_paper()
    p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=2.0)
    osc = NondimensionalOscillator.from_system(system, p)
    eps, lmax, m = 0.1, 0.074, 6.0
    keff = 12e3 + (-234.25 + 1.96e-3 * 30e3 - 3e-9 * (30e3**2 + 0.5 * 7e3**2)) / lmax
    assert osc.omega0 == pytest.approx(np.sqrt(keff / m), rel=1e-14)
    assert osc.p1 == pytest.approx(
        (1.96e-3 * 7e3 + 2 * -3e-9 * 7e3 * 30e3) / (eps * keff * lmax), rel=1e-13
    )
    c3 = -3e-9
    assert osc.p2 == pytest.approx(-c3 * 7e3**2 / (2 * eps * keff * lmax), rel=1e-13)
    assert osc.f1 == pytest.approx(
        (m * system.gravity - (-100.0) - 1e-3 * 30e3) / (eps * keff), rel=1e-13
    )
    assert osc.f2 == pytest.approx(-1e-3 * 7e3 / (eps * keff), rel=1e-13)
    assert osc.mu == pytest.approx(0.02, rel=1e-14)
    assert osc.Omega == pytest.approx(2.0, rel=1e-15)
    assert osc.f1 > 0 > osc.f2


physical = st.fixed_dictionaries(
    {
        "mass": st.floats(0.1, 100.0),
        "stiffness": st.floats(4e3, 1e5),  # above the muscle softening (<= 3.4 N/mm),
        "mean": st.floats(0.0, 100e3),
        "fraction": st.floats(0.0, 1.0),
        "frequency": st.floats(1.0, 500.0),
        "damping": st.floats(0.0, 50.0),
        "eps": st.floats(0.01, 1.0),
        "length": st.floats(1e-3, 10.0),
    }
)


def _build(d):
    system = PAMSystem(
        mass=d["mass"],
        stiffness=d["stiffness"],
        muscle=QuadraticPressureMuscle.from_paper(),
        damping=ViscousDamping(coefficient=d["damping"]),
    )
    p = HarmonicPressure(
        mean=d["mean"], amplitude=d["fraction"] * d["mean"], angular_frequency=d["frequency"]
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        osc = NondimensionalOscillator.from_system(system, p, eps=d["eps"], length=d["length"])
    return system, p, osc


@given(physical)
def test_round_trip_physical_to_nondimensional_to_physical(d):
    # Property: Eq. (3) -> Eq. (7) -> Eq. (3) reproduces the harmonic coefficients of
    # the system's equation of motion, and Eq. (7) -> Eq. (3) -> Eq. (7) the coefficients.
    system, p, osc = _build(d)
    direct = system.equation(p)
    back = osc.to_equation()
    for name in EQUATION_FIELDS:
        assert getattr(back, name) == pytest.approx(getattr(direct, name), rel=1e-12, abs=1e-300)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        again = NondimensionalOscillator.from_equation(back, eps=osc.eps, length=osc.length)
    for name in OSC_FIELDS:
        assert getattr(again, name) == pytest.approx(getattr(osc, name), rel=1e-12, abs=1e-300)


@given(physical, st.floats(0.0, 1e3), st.floats(-1.0, 1.0))
def test_round_trip_of_time_and_displacement(d, t, x):
    _, _, osc = _build(d)
    assert osc.to_time(osc.to_tau(t)) == pytest.approx(t, rel=1e-14, abs=1e-300)
    assert osc.to_displacement(osc.from_displacement(x)) == pytest.approx(x, rel=1e-14, abs=1e-300)


def test_stiffness_and_forcing_are_eq7():
    osc = NondimensionalOscillator(eps=0.1, mu=0.02, p1=0.3, p2=0.2, f1=0.5, f2=-0.4, Omega=2.0)
    tau = np.pi / 4  # sin(Omega tau) = 1, cos(2 Omega tau) = -1
    assert osc.stiffness(tau) == pytest.approx(1 + 0.1 * (0.3 - 0.2), rel=1e-14)
    assert osc.forcing(tau) == pytest.approx(0.1 * (0.5 - 0.4), rel=1e-14)


BASE = {"eps": 0.1, "mu": 0.02, "p1": 0.2, "p2": 0.01, "f1": 0.1, "f2": -0.007, "Omega": 1.0}


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"eps": 0.0}, r"`eps` must be > 0; got 0.0"),
        ({"mu": -0.01}, r"`mu` must be >= 0; got -0.01"),
        ({"Omega": 0.0}, r"`Omega` must be > 0; got 0.0"),
        ({"Omega": -1.0}, r"`Omega` must be > 0; got -1.0"),
        ({"omega0": 0.0}, r"`omega0` must be > 0 rad/s; got 0.0"),
        ({"length": -1.0}, r"`length` must be > 0 m; got -1.0"),
        ({"p1": float("nan")}, r"`p1` must be a finite number; got nan"),
        ({"f2": float("-inf")}, r"`f2` must be a finite number; got -inf"),
    ],
)
def test_invalid_coefficients_are_rejected(changes, match):
    with pytest.raises(ValueError, match=match):
        NondimensionalOscillator(**(BASE | changes))


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"p1": 4.0}, r"eps\*\|p1\| = 0.4 exceeds"),
        ({"p2": -5.0}, r"eps\*\|p2\| = 0.5 exceeds"),
        ({"mu": 3.5}, r"eps\*mu = 0.35 exceeds"),
    ],
)
def test_large_perturbations_warn(changes, match):
    assert max(abs(v) * 0.1 for v in changes.values()) > SMALLNESS_LIMIT
    with pytest.warns(ModelValidityWarning, match=match):
        NondimensionalOscillator(**(BASE | changes))


def test_negative_instantaneous_stiffness_warns():
    with pytest.warns(ModelValidityWarning) as record:
        NondimensionalOscillator(**(BASE | {"eps": 0.5, "p1": 1.5, "p2": 0.6}))
    assert any("becomes negative" in str(w.message) for w in record)


def test_small_perturbations_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        NondimensionalOscillator(**BASE)


def test_shape_includes_the_scales():
    osc = NondimensionalOscillator(**BASE, omega0=np.array([30.0, 40.0]), length=1.0)
    assert osc.shape == (2,)
