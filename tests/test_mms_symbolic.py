"""The run-time MMS formulas equal the SymPy derivation from Eq. (7) (pamdyn.mms.symbolic).

Reference values: `pamdyn.mms.derive`, which starts from Eq. (7) and performs the
multiple-scales steps symbolically; the coded formulas are evaluated at random
parameter points (fixed seed) and must agree to rounding (rtol 1e-12).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
import sympy as sp

from pamdyn import NondimensionalOscillator
from pamdyn.mms import derive, effective_forcing, slow_flow
from pamdyn.mms import principal as principal_formulas
from pamdyn.mms import simple as simple_formulas
from pamdyn.mms.second_order import hill_coefficients

MODULES = {"simple": simple_formulas, "principal": principal_formulas}
CENTRE = {"simple": 1.0, "principal": 2.0}


@functools.cache
def derivation(resonance: str, variant: str, order: int = 1):  # type: ignore[no-untyped-def]
    return derive(resonance, order, variant=variant)


def random_points(seed: int, n: int = 5) -> list[dict[str, float]]:
    rng = np.random.default_rng(seed)
    return [
        {
            "eps": float(rng.uniform(0.01, 0.15)),
            "mu": float(rng.uniform(0.0, 1.0)),
            "p1": float(rng.uniform(-1.2, 1.2)),
            "p2": float(rng.uniform(-1.2, 1.2)),
            "f1": float(rng.uniform(-1.0, 1.0)),
            "f2": float(rng.uniform(-1.0, 1.0)),
            "sigma": float(rng.uniform(-0.6, 0.6)),
            "p": float(rng.normal()),
            "q": float(rng.normal()),
            "theta": float(rng.uniform(0.0, 2 * np.pi)),
        }
        for _ in range(n)
    ]


def subs_for(d, point: dict[str, float]) -> dict[sp.Symbol, float]:  # type: ignore[no-untyped-def]
    s = d.symbols
    out = {s[k]: v for k, v in point.items() if k in s}
    for name in ("c0", "c1", "c2"):
        out[s[name]] = float(d.forcing[name].subs(out))
    a = float(np.hypot(point["p"], point["q"]))
    out[s["a"]] = a
    out[s["gamma"]] = float(np.arctan2(point["q"], point["p"]))
    return out


def oscillator(resonance: str, point: dict[str, float]) -> NondimensionalOscillator:
    return NondimensionalOscillator(
        eps=point["eps"],
        mu=point["mu"],
        p1=point["p1"],
        p2=point["p2"],
        f1=point["f1"],
        f2=point["f2"],
        Omega=CENTRE[resonance] + point["eps"] * point["sigma"],
    )


def coded_basis(
    resonance: str, osc: NondimensionalOscillator, variant: str, tau: float
) -> tuple[np.ndarray, ...]:
    """The coded P, Q, R and their tau-derivatives of `resonance` at one instant."""
    fo = effective_forcing(osc, variant)
    return tuple(MODULES[resonance].basis(
        np.asarray(tau), np.asarray(osc.Omega), np.asarray(osc.eps), np.asarray(osc.p1),
        np.asarray(osc.p2), np.asarray(fo.c0), np.asarray(fo.c1), np.asarray(fo.c2),
    ))  # fmt: skip


CASES = [
    pytest.param(r, v, i, id=f"{r}-{v}-{i}")
    for r in ("simple", "principal")
    for v in ("paper", "offset")
    for i in range(5)
]


@pytest.mark.parametrize(("resonance", "variant", "index"), CASES)
def test_effective_forcing_equals_substitution_into_eq7(
    resonance: str, variant: str, index: int
) -> None:
    point = random_points(1)[index]
    d = derivation(resonance, variant)
    vals = subs_for(d, point)
    fo = effective_forcing(oscillator(resonance, point), variant)
    for name, coded in (("offset", fo.offset), ("c0", fo.c0), ("c1", fo.c1), ("c2", fo.c2)):
        assert float(coded) == pytest.approx(
            float(sp.sympify(d.forcing[name]).subs(vals)), abs=1e-14
        )


@pytest.mark.parametrize(("resonance", "variant", "index"), CASES)
def test_cartesian_and_polar_slow_flow_equal_derivation(
    resonance: str, variant: str, index: int
) -> None:
    point = random_points(2)[index]
    d = derivation(resonance, variant)
    vals = subs_for(d, point)
    flow = slow_flow(oscillator(resonance, point), resonance, variant=variant)
    dp, dq = flow.cartesian(point["p"], point["q"])
    assert float(dp) == pytest.approx(float(d.cartesian[0].subs(vals)), rel=1e-12, abs=1e-14)
    assert float(dq) == pytest.approx(float(d.cartesian[1].subs(vals)), rel=1e-12, abs=1e-14)
    da, dg = flow.polar(vals[d.symbols["a"]], vals[d.symbols["gamma"]])
    assert float(da) == pytest.approx(float(d.polar[0].subs(vals)), rel=1e-12, abs=1e-14)
    assert float(dg) == pytest.approx(float(d.polar[1].subs(vals)), rel=1e-12, abs=1e-14)


@pytest.mark.parametrize(("resonance", "variant", "index"), CASES)
def test_reconstruction_equals_derivation(resonance: str, variant: str, index: int) -> None:
    """x_r + x0 + eps*x1 at a random (p, q, theta): coded P p + Q q + R against SymPy."""
    point = random_points(3)[index]
    d = derivation(resonance, variant)
    vals = subs_for(d, point)
    osc = oscillator(resonance, point)
    fo = effective_forcing(osc, variant)
    n = 1 if resonance == "simple" else 2
    W = float(osc.Omega)
    tau = n * point["theta"] / W  # theta = Omega tau / n
    P, Q, R, *_ = coded_basis(resonance, osc, variant, tau)
    coded = float(fo.offset) + float(P) * point["p"] + float(Q) * point["q"] + float(R)
    assert coded == pytest.approx(float(d.x.subs(vals)), rel=1e-12, abs=1e-14)


@pytest.mark.parametrize(("resonance", "index"), [
    pytest.param(r, i, id=f"{r}-{i}") for r in ("simple", "principal") for i in range(5)
])  # fmt: skip
def test_basis_derivatives_equal_symbolic_derivative(resonance: str, index: int) -> None:
    """dP/dtau etc. used for the velocity equal the derivative of the SymPy x1."""
    point = random_points(4)[index]
    d = derivation(resonance, "offset")
    vals = subs_for(d, point)
    th = d.symbols["theta"]
    n = 1 if resonance == "simple" else 2
    osc = oscillator(resonance, point)
    W = float(osc.Omega)
    _, _, _, dP, dQ, dR = coded_basis(resonance, osc, "offset", n * point["theta"] / W)
    coded = float(dP) * point["p"] + float(dQ) * point["q"] + float(dR)
    reference = float(sp.diff(d.x, th).subs(vals)) * W / n  # d/dtau = (Omega/n) d/dtheta
    assert coded == pytest.approx(reference, rel=1e-12, abs=1e-14)


@pytest.mark.parametrize(("resonance", "index"), [
    pytest.param(r, i, id=f"{r}-{i}") for r in ("simple", "principal") for i in range(5)
])  # fmt: skip
def test_second_order_hill_block_equals_derivation(resonance: str, index: int) -> None:
    """(L - u)^2 + 4 eps^2 mu^2 u - K^2 (coded) equals det of SymPy's reduced Hill block."""
    point = random_points(5)[index]
    d = derivation(resonance, "paper", 2)
    s = d.symbols
    n = 1 if resonance == "simple" else 2
    W = CENTRE[resonance] + point["eps"] * point["sigma"]
    vals = {s[k]: point[k] for k in ("eps", "mu", "p1", "p2")} | {s["Omega"]: W}
    L, K2 = hill_coefficients(
        resonance, np.asarray(point["eps"]), np.asarray(point["p1"]), np.asarray(point["p2"])
    )
    u = (W / n) ** 2
    coded = (float(L) - u) ** 2 + 4 * point["eps"] ** 2 * point["mu"] ** 2 * u - float(K2)
    reference = complex(d.transition_condition.subs(vals))
    assert reference.imag == pytest.approx(0.0, abs=1e-14)
    assert coded == pytest.approx(reference.real, rel=1e-11, abs=1e-15)


def test_derivation_prints_and_gives_latex() -> None:
    d = derivation("principal", "offset")
    text = str(d)
    tex = d.latex()
    assert "dgamma/dT1" in text
    assert r"\cos{\left(2 \gamma \right)}" in tex


def test_paper_slow_flow_eq12_is_reproduced_symbolically() -> None:
    """Eq. (12) of the paper, a' = -mu a + (p1/4) a cos 2 gamma, is confirmed by the derivation."""
    d = derivation("principal", "paper")
    s = d.symbols
    eq12 = -s["mu"] * s["a"] + s["p1"] / 4 * s["a"] * sp.cos(2 * s["gamma"])
    assert sp.simplify(d.polar[0] - eq12) == 0


def test_paper_eq10_lacks_eps_on_p2_term() -> None:
    """Erratum: in Eq. (10) the p2 cos 2 gamma term must carry the same factor eps as sigma."""
    d = derivation("simple", "paper")
    s = d.symbols
    corrected = (
        s["sigma"]
        - s["p2"] / 4 * sp.cos(2 * s["gamma"])
        + s["c1"] / (2 * s["a"]) * sp.sin(s["gamma"])
    )
    assert sp.simplify(d.polar[1] - corrected) == 0


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"resonance": "double"}, "resonance"),
    ({"resonance": "simple", "order": 3}, "order"),
    ({"resonance": "simple", "variant": "exact"}, "variant"),
])  # fmt: skip
def test_derive_rejects_bad_arguments(kwargs: dict[str, object], match: str) -> None:
    resonance = kwargs.pop("resonance")
    with pytest.raises(ValueError, match=match):
        derive(resonance, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(("resonance", "index"), [
    pytest.param(r, i, id=f"{r}-{i}") for r in ("simple", "principal") for i in range(3)
])  # fmt: skip
def test_polar_x1_equals_cartesian_x1(resonance: str, index: int) -> None:
    point = random_points(6)[index]
    d = derivation(resonance, "paper")
    vals = subs_for(d, point)
    assert float(d.x1_polar.subs(vals)) == pytest.approx(float(d.x1.subs(vals)), rel=1e-12)
