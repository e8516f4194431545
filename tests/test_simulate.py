"""Tests of the numerical time responses of Eq. (7) and Eq. (3)."""

import contextlib

import numpy as np
import pytest

from pamdyn import (
    HarmonicPressure,
    ModelValidityWarning,
    NondimensionalDamping,
    NondimensionalOscillator,
    PAMSystem,
    QuadraticPressureMuscle,
    ViscousDamping,
    simulate,
    simulate_physical,
)


def _system(k=12e3, damping=None):
    return PAMSystem(
        mass=6.0,
        stiffness=k,
        muscle=QuadraticPressureMuscle.from_paper(),
        damping=damping or NondimensionalDamping(mu=0.02, eps=0.1),
    )


@pytest.mark.parametrize(
    ("Pm", "P0", "ratio", "initial", "damping"),
    [
        (30e3, 7e3, 1.0, "equilibrium", None),
        (30e3, 7e3, 2.0, "rest", None),
        (50e3, 7e3, 1.37, "rest", ViscousDamping(coefficient=4.0)),
        (30e3, 70e3, 1.0, "equilibrium", None),  # case 3: large P0, negative pressure
        (30e3, 70e3, 0.5, (0.02, -0.1), NondimensionalDamping(mu=0.1)),
    ],
)
def test_eq3_and_eq7_integrations_agree_over_50_periods(Pm, P0, ratio, initial, damping):
    # Source: a second, independent route. simulate_physical integrates Eq. (3) with the
    # muscle force of Eq. (2) at the instantaneous pressure; simulate integrates Eq. (7)
    # built from the harmonic expansion. Agreement tests the nondimensionalisation.
    system = _system(damping=damping)
    with pytest.warns(ModelValidityWarning) if Pm < P0 else contextlib.nullcontext():
        p = system.tuned_pressure(mean=Pm, amplitude=P0, frequency_ratio=ratio)
    osc = NondimensionalOscillator.from_system(system, p)
    r7 = simulate(osc, periods=50, initial=initial)
    r3 = simulate_physical(system, p, periods=50, initial=initial)
    np.testing.assert_allclose(r3.t, r7.t, rtol=1e-13)
    scale = np.max(np.abs(r7.x))
    assert np.max(np.abs(r7.x - r3.x)) <= 1e-8 * scale
    assert np.max(np.abs(r7.v - r3.v)) <= 1e-8 * np.max(np.abs(r7.v))


@pytest.mark.parametrize("route", ["Eq. (7)", "Eq. (3)"])
@pytest.mark.parametrize("c", [0.0, 4.0, 60.0])
def test_constant_pressure_gives_the_closed_form_step_response(route, c):
    # Source: closed form of a damped linear oscillator released from rest at x = 0 with a
    # constant load: x(t) = xs [1 - exp(-zeta w0 t) (cos wd t + zeta w0 / wd sin wd t)],
    # wd = w0 sqrt(1 - zeta^2), zeta = c / (2 m w0).
    system = _system(damping=ViscousDamping(coefficient=c))
    p = HarmonicPressure(mean=30e3, amplitude=0.0, angular_frequency=40.0)
    if route == "Eq. (7)":
        r = simulate(NondimensionalOscillator.from_system(system, p), periods=20, initial="rest")
    else:
        r = simulate_physical(system, p, periods=20, initial="rest")
    w0 = system.natural_frequency(p)
    xs = system.static_equilibrium(p)
    zeta = c / (2 * 6.0 * w0)
    wd = w0 * np.sqrt(1 - zeta**2)
    x = xs * (
        1 - np.exp(-zeta * w0 * r.t) * (np.cos(wd * r.t) + zeta * w0 / wd * np.sin(wd * r.t))
    )
    assert r.equation == route
    assert np.max(np.abs(r.x - x)) <= 1e-9 * xs


def test_starting_at_equilibrium_with_constant_pressure_stays_there():
    system = _system()
    p = HarmonicPressure(mean=30e3, amplitude=0.0, angular_frequency=40.0)
    r = simulate_physical(system, p, periods=5)
    # to the integration tolerance (rtol 1e-11)
    np.testing.assert_allclose(r.x, system.static_equilibrium(p), rtol=1e-10)
    assert r.initial == "equilibrium"


def test_family_integration_equals_one_by_one():
    osc = NondimensionalOscillator(
        eps=0.1,
        mu=0.02,
        p1=np.array([0.0, 0.17, 0.5]),
        p2=0.001,
        f1=0.13,
        f2=-0.007,
        Omega=1.0,
        omega0=40.0,
    )
    family = simulate(osc, periods=10, initial="rest")
    assert family.x.shape == (3, family.t.size)
    for i, p1 in enumerate([0.0, 0.17, 0.5]):
        one = simulate(
            NondimensionalOscillator(
                eps=0.1, mu=0.02, p1=p1, p2=0.001, f1=0.13, f2=-0.007, Omega=1.0, omega0=40.0
            ),
            periods=10,
            initial="rest",
        )
        np.testing.assert_allclose(family.x[i], one.x, rtol=0, atol=1e-9 * 0.13)


def test_result_records_units_and_inputs():
    system = _system()
    p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=1.0)
    r = simulate_physical(system, p, t_end=0.5, samples_per_period=32)
    assert r.success
    assert r.status == 0
    assert r.t[-1] == pytest.approx(0.5)
    np.testing.assert_allclose(r.tau, r.t * r.oscillator.omega0, rtol=1e-14)
    np.testing.assert_allclose(r.x_nd, r.x / r.oscillator.length)
    assert r.system is system
    assert r.pressure is p
    with pytest.raises(ValueError, match="read-only"):
        r.x[0] = 1.0


def test_explicit_initial_state_is_used():
    osc = NondimensionalOscillator(
        eps=0.1, mu=0.02, p1=0.1, p2=0.0, f1=0.1, f2=0.0, Omega=1.0, omega0=40.0
    )
    r = simulate(osc, periods=1, initial=(0.003, 0.2))
    assert r.x[0] == pytest.approx(0.003)
    assert r.v[0] == pytest.approx(0.2)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({}, "give exactly one of `tau_end` and `periods`"),
        ({"periods": 2, "tau_end": 3.0}, "give exactly one of `tau_end` and `periods`"),
        ({"periods": -2}, r"`periods` must be > 0; got -2.0"),
        ({"tau_end": 0.0}, r"`tau_end` must be > 0; got 0.0"),
        (
            {"periods": 2, "initial": "unstressed"},
            r"`initial` must be one of 'equilibrium', 'rest'",
        ),
        ({"periods": 2, "initial": (0.0,)}, r"`initial` must be 'equilibrium', 'rest' or a pair"),
        (
            {"periods": 2, "initial": (0.0, float("nan"))},
            r"`initial v0` must be a finite number m/s",
        ),
        ({"periods": 2, "samples_per_period": 0}, r"`samples_per_period` must be > 0"),
        ({"periods": 2, "rtol": 0.0}, r"`rtol` must be > 0"),
        # atol = 0 or NaN used to hang solve_ivp (0/0 in its error scale)
        ({"periods": 2, "atol": 0.0}, r"`atol` must be > 0 m; got 0.0"),
        ({"periods": 2, "atol": float("nan")}, r"`atol` must be a finite number"),
        ({"periods": 2, "samples_per_period": 0.5}, r"`samples_per_period` must be a whole"),
    ],
)
def test_invalid_simulation_options_are_rejected(kwargs, match):
    osc = NondimensionalOscillator(eps=0.1, mu=0.02, p1=0.1, p2=0.0, f1=0.1, f2=0.0, Omega=1.0)
    with pytest.raises(ValueError, match=match):
        simulate(osc, **kwargs)


def test_family_with_several_periods_needs_an_explicit_end():
    osc = NondimensionalOscillator(
        eps=0.1, mu=0.02, p1=0.1, p2=0.0, f1=0.1, f2=0.0, Omega=np.array([1.0, 2.0])
    )
    with pytest.raises(ValueError, match="pass `tau_end` instead"):
        simulate(osc, periods=3)
    assert simulate(osc, tau_end=10.0).x.shape[0] == 2


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"periods": 2, "atol": 0.0}, r"`atol` must be > 0 m; got 0.0"),
        ({"periods": 2, "method": "monodromy"}, r"`method='monodromy'` integrates Eq. \(7\)"),
    ],
)
def test_invalid_physical_simulation_options_are_rejected(kwargs, match):
    system = _system()
    p = HarmonicPressure(mean=30e3, amplitude=7e3, angular_frequency=40.0)
    with pytest.raises(ValueError, match=match):
        simulate_physical(system, p, **kwargs)


@pytest.mark.parametrize("n_members", [1, 400])
def test_each_family_member_is_as_accurate_as_alone(n_members):
    # Source: closed form. With p1 = p2 = f2 = 0 and a start from rest at x = 0,
    # x = F0 [1 - e^{-zeta tau} (cos wd tau + zeta / wd sin wd tau)], wd = sqrt(1 - zeta^2).
    # Member 0 moves; the others have f1 = 0 and stay exactly at rest. solve_ivp's error
    # norm is an RMS over all components, so without a per-member tolerance the quiet
    # members dilute the moving one's error (it grew ~20x for 400 members). Bound: 5 rtol,
    # the accuracy a single oscillator reaches over this span at rtol 1e-8 (1.7 rtol).
    eps, mu, f1, rtol = 0.1, 0.3, 0.134, 1e-8
    f = np.zeros(n_members)
    f[0] = f1
    osc = NondimensionalOscillator(eps=eps, mu=mu, p1=0.0, p2=0.0, f1=f, f2=0.0, Omega=1.3)
    r = simulate(osc, tau_end=300.0, initial="rest", rtol=rtol, atol=1e-12)
    zeta = eps * mu
    wd = np.sqrt(1 - zeta**2)
    tau = r.tau
    ref = eps * f1 * (1 - np.exp(-zeta * tau) * (np.cos(wd * tau) + zeta / wd * np.sin(wd * tau)))
    assert np.max(np.abs(r.x_nd[0] - ref)) <= 5 * rtol * eps * f1
    assert np.all(r.x_nd[1:] == 0.0)
