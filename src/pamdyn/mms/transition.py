r"""Transition curves bounding the instability of the trivial state, Eqs. (9)-(13).

First order (multiple scales, ``order=1``): the trivial state of the slow
flow loses stability where :math:`\det M = 0`,

.. math::

    \Omega \approx 1:\ \Omega = 1 \pm \varepsilon\sqrt{p_2^2/16 - \mu^2}, \qquad
    \Omega \approx 2:\ \Omega = 2 \pm \varepsilon\sqrt{p_1^2/4 - 4\mu^2}.

Second order (``order=2``): the reduced Hill determinant of
`pamdyn.mms.second_order`, which adds the :math:`p_1^2` coupling near
:math:`\Omega \approx 1` (there of the same order in :math:`P_0` as the
:math:`p_2` term) and the second-order frequency shifts.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (7), (9)-(13).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from pamdyn._validate import ModelValidityWarning
from pamdyn.mms._common import (
    CENTRE,
    RATIO,
    FloatArray,
    broadcast,
    check_order,
    check_resonance,
    validity_messages,
)
from pamdyn.mms.second_order import transition_u
from pamdyn.oscillator import NondimensionalOscillator

__all__ = ["TransitionCurves", "transition_curves", "transition_frequencies"]


def _bounds(
    oscillator: NondimensionalOscillator, resonance: str, order: int
) -> tuple[FloatArray, FloatArray]:
    osc = oscillator
    eps, mu, p1, p2 = broadcast(osc, osc.eps, osc.mu, osc.p1, osc.p2)
    if order == 1:
        simple_rad = p2**2 / 16.0 - mu**2  # det M = 0, Eqs. (9)-(10) corrected
        principal_rad = p1**2 / 4.0 - 4.0 * mu**2  # det M = 0, Eqs. (12)-(13)
        rad = simple_rad if resonance == "simple" else principal_rad
        with np.errstate(invalid="ignore"):
            half = np.where(rad >= 0.0, eps * np.sqrt(np.maximum(rad, 0.0)), np.nan)
        c = CENTRE[resonance]
        return np.asarray(c - half), np.asarray(c + half)
    lo, hi = transition_u(resonance, eps, mu, p1, p2)
    n = RATIO[resonance]
    return np.asarray(n * np.sqrt(lo)), np.asarray(n * np.sqrt(hi))


def _warn(
    oscillator: NondimensionalOscillator, resonance: str, order: int, stacklevel: int
) -> None:
    """Issue the validity warnings; `stacklevel` counts from the public entry point's caller.

    ``stacklevel=1`` would point at this function, so the public function calling `_warn`
    directly passes 3 (this function, itself, its caller).
    """
    msgs = [m for m in validity_messages(oscillator, resonance) if "DETUNING" not in m]
    if resonance == "simple" and order == 1:
        e = np.asarray(oscillator.eps)
        second = e * np.asarray(oscillator.p1) ** 2 / 2.0
        ratio = second / np.maximum(np.abs(np.asarray(oscillator.p2)), 1e-300)
        if np.any(ratio > 0.3):
            msgs.append(
                f"near Omega = 1 the second-order p1 coupling eps*p1**2/2 reaches "
                f"{float(np.max(ratio)):.3g} times p2, so first-order transition curves "
                "are not reliable; pass order=2."
            )
    for m in msgs:
        warnings.warn(m, ModelValidityWarning, stacklevel=stacklevel)


def transition_frequencies(
    oscillator: NondimensionalOscillator,
    resonance: str = "principal",
    order: int = 1,
) -> tuple[FloatArray, FloatArray]:
    r"""Return the Ω bounds of the instability tongue at a resonance, per oscillator.

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Eq. (7); a broadcast family gives one tongue per member.  Its own
        `Omega` is ignored.
    resonance : {"principal", "simple"}, optional
        Tongue near :math:`\Omega = 2` (default) or :math:`\Omega = 1`.
    order : {1, 2}, optional
        First-order multiple scales (default) or the second-order Hill
        expansion (`pamdyn.mms.second_order`).

    Returns
    -------
    Omega_lower, Omega_upper : ndarray
        Nondimensional bounds, broadcast shape of the oscillator; NaN where the
        damping closes the tongue.

    Warns
    -----
    ModelValidityWarning
        If :math:`\varepsilon|p_i|` is too large, or (``order=1``, simple) if the
        second-order :math:`p_1` coupling is not negligible against :math:`p_2`.

    Notes
    -----
    The error of the bounds is :math:`O(\varepsilon^2)` for ``order=1`` and
    :math:`O(\varepsilon^3)` for ``order=2`` (``tests/test_mms_transition.py``
    measures both against a monodromy computation).

    Examples
    --------
    >>> from pamdyn import NondimensionalOscillator
    >>> osc = NondimensionalOscillator(eps=0.1, mu=0.0, p1=1.0, p2=0.0, f1=0.0,
    ...                                f2=0.0, Omega=2.0)
    >>> lo, hi = transition_frequencies(osc)
    >>> round(float(lo), 3), round(float(hi), 3)
    (1.95, 2.05)
    """
    check_resonance(resonance)
    check_order(order)
    _warn(oscillator, resonance, order, stacklevel=3)  # points at the caller
    return _bounds(oscillator, resonance, order)


@dataclass(frozen=True, slots=True, kw_only=True)
class TransitionCurves:
    r"""Transition curves of the trivial state, as data.

    Attributes
    ----------
    Omega_lower, Omega_upper : ndarray
        Nondimensional bounds (NaN: no tongue).
    resonance : str
        ``"simple"`` or ``"principal"``.
    order : int
        1 (multiple scales) or 2 (Hill expansion).
    oscillator : NondimensionalOscillator
        The family of oscillators (e.g. over the pressure amplitude).
    """

    Omega_lower: FloatArray
    Omega_upper: FloatArray
    resonance: str
    order: int
    oscillator: NondimensionalOscillator

    @property
    def frequency_lower_hz(self) -> FloatArray:
        """Lower bound in Hz."""
        return np.asarray(self.Omega_lower * np.asarray(self.oscillator.omega0) / (2 * np.pi))

    @property
    def frequency_upper_hz(self) -> FloatArray:
        """Upper bound in Hz."""
        return np.asarray(self.Omega_upper * np.asarray(self.oscillator.omega0) / (2 * np.pi))


def transition_curves(
    oscillator: NondimensionalOscillator, resonance: str = "principal", order: int = 1
) -> TransitionCurves:
    r"""Return `transition_frequencies` as a `TransitionCurves` record (Hz via properties).

    Build `oscillator` as a family over the swept parameter (e.g.
    ``NondimensionalOscillator.from_system(system, HarmonicPressure(mean=..,
    amplitude=P0_array, ...))``) to get the curves in the (frequency, parameter) plane.

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Eq. (7); a broadcast family gives one pair of bounds per member.  Its own
        `Omega` is ignored; its `omega0` (rad/s) converts the bounds to Hz.
    resonance : {"principal", "simple"}, optional
        Tongue near :math:`\Omega = 2` (default, Eqs. 12-13) or
        :math:`\Omega = 1` (Eqs. 9-10).
    order : {1, 2}, optional
        First-order multiple scales (default) or the second-order Hill
        expansion (`pamdyn.mms.second_order`).

    Returns
    -------
    TransitionCurves
        The nondimensional bounds (NaN where damping closes the tongue), with
        `TransitionCurves.frequency_lower_hz` and
        `TransitionCurves.frequency_upper_hz` in Hz.

    Raises
    ------
    ValueError
        If `resonance` or `order` is not one of the allowed values.

    Warns
    -----
    ModelValidityWarning
        As `transition_frequencies`.
    """
    check_resonance(resonance)
    check_order(order)
    _warn(oscillator, resonance, order, stacklevel=3)  # points at the caller
    lo, hi = _bounds(oscillator, resonance, order)
    return TransitionCurves(
        Omega_lower=lo, Omega_upper=hi, resonance=resonance, order=order, oscillator=oscillator
    )
