r"""Shared pieces of the multiple-scales analysis: resonances, variants, validity.

Both resonances reduce Eq. (7) of [1]_ to the same first-order problem for a
displacement :math:`y` about a reference position :math:`x_r`,

.. math::

    \ddot y + 2\varepsilon\mu\dot y
    + \left[1 + \varepsilon(p_1\sin\Omega\tau + p_2\cos 2\Omega\tau)\right]y
    = \varepsilon\left(c_0 + c_1\sin\Omega\tau + c_2\cos 2\Omega\tau\right),
    \qquad x = x_r + y,

with two *variants* of the effective forcing (``docs/theory/mms.md``):

``"paper"``
    the paper's treatment: :math:`x_r = 0`, :math:`c_0 = f_1`,
    :math:`c_1 = f_2`, :math:`c_2 = 0` (Eq. 7 as it stands).
``"offset"``
    expansion about the static position :math:`x_r = \varepsilon f_1`; the
    parametric terms then act on the offset, which adds the exact forcing
    :math:`c_1 = f_2 - \varepsilon p_1 f_1`, :math:`c_2 = -\varepsilon p_2 f_1`
    and leaves :math:`c_0 = 0`.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (7)-(14).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Literal, TypeAlias

import numpy as np
from numpy.typing import NDArray

from pamdyn import _validate
from pamdyn._validate import ModelValidityWarning
from pamdyn.oscillator import NondimensionalOscillator

__all__ = [
    "DETUNING_LIMIT",
    "EXPANSION_LIMIT",
    "RESONANCES",
    "VARIANTS",
    "EffectiveForcing",
    "Resonance",
    "Variant",
]

FloatArray: TypeAlias = NDArray[np.float64]
#: The slow-flow matrix :math:`(m_{11}, m_{12}, m_{21}, m_{22})` of one resonance
#: (per :math:`T_1`), as returned by ``matrix`` of `pamdyn.mms.simple` and
#: `pamdyn.mms.principal`.
SlowFlowMatrix: TypeAlias = tuple[FloatArray, FloatArray, FloatArray, FloatArray]
#: :math:`P, Q, R` and their τ-derivatives with :math:`x_0 + \varepsilon x_1 = Pp + Qq + R`,
#: as returned by ``basis`` of `pamdyn.mms.simple` and `pamdyn.mms.principal`.
ResponseBasis: TypeAlias = tuple[
    FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray
]

#: The two resonances: ``"simple"`` (:math:`\Omega = 1 + \varepsilon\sigma`,
#: Eqs. 9-11) and ``"principal"`` parametric (:math:`\Omega = 2 + \varepsilon\sigma`,
#: Eqs. 12-14).
Resonance: TypeAlias = Literal["simple", "principal"]
#: The two treatments of the static offset (see the module docstring).
Variant: TypeAlias = Literal["paper", "offset"]

RESONANCES: tuple[Resonance, ...] = ("simple", "principal")
VARIANTS: tuple[str, ...] = ("paper", "offset")

#: Centre :math:`\Omega_r` of each resonance and the ratio n of the response
#: frequency :math:`\Omega/n` to the excitation frequency.
CENTRE: dict[str, float] = {"simple": 1.0, "principal": 2.0}
RATIO: dict[str, int] = {"simple": 1, "principal": 2}

#: Above this value of :math:`\varepsilon|p_1|` or :math:`\varepsilon|p_2|` the
#: first-order expansion is not trusted: its relative error is
#: :math:`O(\varepsilon^2p^2)`, a few per cent here, and the neglected harmonics
#: of the excitation begin to couple resonantly.
EXPANSION_LIMIT = 0.2
#: Above this relative detuning :math:`\varepsilon|\sigma|/\Omega_r =
#: |\Omega-\Omega_r|/\Omega_r` a ``ModelValidityWarning`` is issued: the
#: expansion assumes :math:`\sigma = O(1)`, and the correction :math:`x_1` is
#: built with the harmonic denominators evaluated at :math:`\Omega_r`.
DETUNING_LIMIT = 0.1


@dataclass(frozen=True, slots=True, kw_only=True)
class EffectiveForcing:
    r"""Reference position and effective forcing of the first-order problem.

    Attributes
    ----------
    offset : float or ndarray
        Reference position :math:`x_r` (units of the length scale).
    c0, c1, c2 : float or ndarray
        Constant, :math:`\sin\Omega\tau` and :math:`\cos 2\Omega\tau` forcing
        coefficients (the right-hand side is :math:`\varepsilon(c_0 + \dots)`).
    variant : {"paper", "offset"}
        The treatment that produced them.
    """

    offset: _validate.Real
    c0: _validate.Real
    c1: _validate.Real
    c2: _validate.Real
    variant: str

    def __post_init__(self) -> None:
        _validate.choice("variant", self.variant, VARIANTS)


def slow_flow_matrix(m11: object, m12: object, m21: object, m22: object) -> SlowFlowMatrix:
    """Return the four slow-flow matrix entries as arrays (the ``matrix`` of a resonance)."""
    return (np.asarray(m11), np.asarray(m12), np.asarray(m21), np.asarray(m22))


def response_basis(
    P: FloatArray, Q: FloatArray, R: FloatArray, dP: FloatArray, dQ: FloatArray, dR: FloatArray
) -> ResponseBasis:
    """Return the basis of a resonance as arrays, `R` and `dR` broadcast to the shape of `P`."""
    return (
        np.asarray(P),
        np.asarray(Q),
        np.asarray(R + 0.0 * P),
        np.asarray(dP),
        np.asarray(dQ),
        np.asarray(dR + 0.0 * P),
    )


def check_resonance(resonance: str) -> str:
    """Return `resonance` after checking it is ``"simple"`` or ``"principal"``."""
    return _validate.choice("resonance", resonance, RESONANCES)


def check_variant(variant: str) -> str:
    """Return `variant` after checking it is ``"paper"`` or ``"offset"``."""
    return _validate.choice("variant", variant, VARIANTS)


def check_order(order: int, allowed: tuple[int, ...] = (1, 2)) -> int:
    """Return `order` after checking it is one of `allowed`."""
    if isinstance(order, bool) or order not in allowed:
        options = ", ".join(str(a) for a in allowed)
        raise ValueError(f"`order` must be one of {options}; got {order!r}.")
    return int(order)


def effective_forcing(osc: NondimensionalOscillator, variant: str) -> EffectiveForcing:
    r"""Return :math:`x_r, c_0, c_1, c_2` of the first-order problem for `variant`.

    ``"offset"``: substituting :math:`x = \varepsilon f_1 + y` in Eq. (7) gives,
    exactly, :math:`\ddot y + 2\varepsilon\mu\dot y + [1+\varepsilon(\dots)]y =
    \varepsilon[(f_2 - \varepsilon p_1 f_1)\sin\Omega\tau - \varepsilon p_2 f_1
    \cos 2\Omega\tau]` (derived in `pamdyn.mms.symbolic`).

    ``"paper"``: :math:`x_r = 0`, :math:`c_0 = f_1`, :math:`c_1 = f_2`,
    :math:`c_2 = 0` (Eq. 7 as it stands).

    Parameters
    ----------
    osc : NondimensionalOscillator
        The Eq. (7) coefficients; array fields broadcast.
    variant : {"offset", "paper"}
        The treatment of the static offset (see the module docstring).

    Returns
    -------
    EffectiveForcing
        :math:`x_r, c_0, c_1, c_2` in units of the oscillator's length scale,
        with the broadcast shape of the fields of `osc`.

    Raises
    ------
    ValueError
        If `variant` is not ``"offset"`` or ``"paper"``.
    """
    check_variant(variant)
    e = np.asarray(osc.eps)
    f1, f2 = np.asarray(osc.f1), np.asarray(osc.f2)
    p1, p2 = np.asarray(osc.p1), np.asarray(osc.p2)
    if variant == "paper":
        zero = np.zeros_like(f1 * e)
        return EffectiveForcing(
            offset=_validate.as_real(zero),
            c0=_validate.as_real(f1 + 0.0 * e),
            c1=_validate.as_real(f2 + 0.0 * e),
            c2=_validate.as_real(zero),
            variant=variant,
        )
    return EffectiveForcing(
        offset=_validate.as_real(e * f1),
        c0=_validate.as_real(np.zeros_like(e * f1)),
        c1=_validate.as_real(f2 - e * p1 * f1),  # offset variant, docs/theory/mms.md
        c2=_validate.as_real(-e * p2 * f1),  # offset variant, docs/theory/mms.md
        variant=variant,
    )


def detuning(osc: NondimensionalOscillator, resonance: str) -> FloatArray:
    r"""Return :math:`\sigma = (\Omega - \Omega_r)/\varepsilon` (array, broadcast shape)."""
    return np.asarray((np.asarray(osc.Omega) - CENTRE[resonance]) / np.asarray(osc.eps))


def validity_messages(osc: NondimensionalOscillator, resonance: str) -> list[str]:
    """Return the reasons why the first-order expansion at `resonance` may fail."""
    e = np.asarray(osc.eps)
    out = []
    for name in ("p1", "p2"):
        val = np.max(np.abs(e * np.asarray(getattr(osc, name))))
        if val > EXPANSION_LIMIT:
            out.append(
                f"eps*|{name}| = {val:.3g} exceeds {EXPANSION_LIMIT} (EXPANSION_LIMIT): the "
                f"multiple-scales expansion at the {resonance} resonance is not reliable; "
                "check against pamdyn.simulate."
            )
    rel = np.max(np.abs(np.asarray(osc.Omega) / CENTRE[resonance] - 1.0))
    if rel > DETUNING_LIMIT:
        out.append(
            f"|Omega/{CENTRE[resonance]:g} - 1| = {rel:.3g} exceeds {DETUNING_LIMIT} "
            f"(DETUNING_LIMIT): Omega is too far from the {resonance} resonance for the "
            "expansion (sigma = O(1) assumed)."
        )
    return out


def warn_validity(osc: NondimensionalOscillator, resonance: str, stacklevel: int = 3) -> None:
    """Issue a `ModelValidityWarning` for each of `validity_messages`."""
    for message in validity_messages(osc, resonance):
        warnings.warn(message, ModelValidityWarning, stacklevel=stacklevel)


def broadcast(osc: NondimensionalOscillator, *values: object) -> list[FloatArray]:
    """Return `values` as float arrays broadcast to the oscillator's shape."""
    shape = osc.shape
    return [
        np.broadcast_to(np.asarray(v, dtype=np.float64), shape).astype(np.float64) for v in values
    ]
