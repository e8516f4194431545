r"""The canonical nondimensional equation, Eq. (7) of [1]_, and its scales.

Every analysis in pamdyn consumes one `NondimensionalOscillator`:

.. math::

    \ddot x + 2\varepsilon\mu\dot x
    + \left[1 + \varepsilon\left(p_1\sin\Omega\tau + p_2\cos 2\Omega\tau\right)\right]x
    = \varepsilon\left(f_1 + f_2\sin\Omega\tau\right),

where dots are derivatives with respect to :math:`\tau = \omega_0 t` and
:math:`x` is the displacement in units of the length scale :math:`L` (1 m by
default, as in the paper, so that :math:`\varepsilon f_1` is the mean position in
metres).  The record keeps :math:`\omega_0` and :math:`L` so that results can be
turned back into seconds and metres.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (5)-(7).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pamdyn import _validate
from pamdyn._validate import ModelValidityWarning, Real, as_real
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import DimensionalEquation, NondimensionalDamping, PAMSystem

__all__ = ["SMALLNESS_LIMIT", "NondimensionalOscillator"]

#: Above this value of :math:`\varepsilon|p_1|`, :math:`\varepsilon|p_2|` or
#: :math:`\varepsilon\mu` the perturbation terms of Eq. (7) are not small and a
#: `ModelValidityWarning` is issued: the first-order multiple-scales error, of
#: relative size :math:`O(\varepsilon^2)`, may then reach about 10 %.
SMALLNESS_LIMIT = 0.3

_COEFFICIENTS = ("p1", "p2", "f1", "f2")


@dataclass(frozen=True, slots=True, kw_only=True)
class NondimensionalOscillator:
    r"""Coefficients of Eq. (7) of [1]_ and the scales back to physical units.

    Parameters
    ----------
    eps : float or ndarray
        Bookkeeping parameter :math:`\varepsilon` (> 0).  Only the products
        :math:`\varepsilon\mu`, :math:`\varepsilon p_i`, :math:`\varepsilon f_i`
        and :math:`\varepsilon\sigma` are physical.
    mu : float or ndarray
        Damping :math:`\mu` (>= 0); the damping term is :math:`2\varepsilon\mu\dot x`.
    p1, p2 : float or ndarray
        Parametric excitation at :math:`\Omega` (sine) and :math:`2\Omega` (cosine).
    f1, f2 : float or ndarray
        Constant and harmonic forcing, in units of the length scale.
    Omega : float or ndarray
        Excitation frequency ratio :math:`\Omega = \bar\Omega/\omega_0` (> 0).
    omega0 : float or ndarray, optional
        Time scale :math:`\omega_0` in rad/s (> 0), Eq. (5).  Default 1.
    length : float or ndarray, optional
        Length scale :math:`L` in m (> 0).  Default 1 m, the paper's choice.

    Raises
    ------
    ValueError
        If a coefficient is not finite or out of its range.

    Warns
    -----
    ModelValidityWarning
        If :math:`\varepsilon|p_1|`, :math:`\varepsilon|p_2|` or
        :math:`\varepsilon\mu` exceeds `SMALLNESS_LIMIT`.

    Examples
    --------
    >>> osc = NondimensionalOscillator(eps=0.1, mu=0.02, p1=0.2, p2=0.01, f1=0.1,
    ...                                f2=-0.007, Omega=1.0)
    >>> round(osc.static_offset, 4)
    0.01
    """

    eps: Real
    mu: Real
    p1: Real
    p2: Real
    f1: Real
    f2: Real
    Omega: Real
    omega0: Real = 1.0
    length: Real = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "eps", _validate.positive("eps", self.eps))
        object.__setattr__(self, "mu", _validate.nonnegative("mu", self.mu))
        for name in _COEFFICIENTS:
            object.__setattr__(self, name, _validate.finite(name, getattr(self, name)))
        object.__setattr__(self, "Omega", _validate.positive("Omega", self.Omega))
        object.__setattr__(self, "omega0", _validate.positive("omega0", self.omega0, "rad/s"))
        object.__setattr__(self, "length", _validate.positive("length", self.length, "m"))
        for message in self.validity_warnings():
            warnings.warn(message, ModelValidityWarning, stacklevel=3)

    # ------------------------------------------------------------------ builders
    @classmethod
    def from_equation(
        cls, equation: DimensionalEquation, *, eps: ArrayLike = 0.1, length: ArrayLike = 1.0
    ) -> NondimensionalOscillator:
        r"""Nondimensionalise Eq. (3) with :math:`\tau = \omega_0 t`, Eqs. (5)-(6).

        Dividing `DimensionalEquation` by :math:`\omega_0^2 = K_0` and writing
        :math:`x = L\xi` gives

        .. math::

            \varepsilon\mu = \frac{c/m}{2\omega_0},\quad
            \varepsilon p_1 = \frac{K_1}{\omega_0^2},\quad
            \varepsilon p_2 = \frac{K_2}{\omega_0^2},\quad
            \varepsilon f_1 = \frac{F_0}{\omega_0^2 L},\quad
            \varepsilon f_2 = \frac{F_1}{\omega_0^2 L},\quad
            \Omega = \frac{\bar\Omega}{\omega_0}.

        With the paper's :math:`F_0 = g - (d_1 + d_2P_m)/m` and
        :math:`F_1 = -d_2P_0/m` this gives :math:`f_1 = (mg - d_1 - d_2P_m)/
        (\varepsilon m\omega_0^2)` and :math:`f_2 = -d_2P_0/(\varepsilon m\omega_0^2)`:
        both of opposite sign to Eq. (6) of [1]_ (``docs/errata.md``, E3).

        Parameters
        ----------
        equation : DimensionalEquation
            Eq. (3) in harmonic form.
        eps : array_like, optional
            Bookkeeping parameter; default 0.1 (Table 1).
        length : array_like, optional
            Length scale in m; default 1 m.

        Returns
        -------
        NondimensionalOscillator
            The coefficients of Eq. (7).
        """
        e = np.asarray(_validate.positive("eps", eps))
        L = np.asarray(_validate.positive("length", length, "m"))
        w2 = np.asarray(equation.K0)
        w = np.sqrt(w2)
        return cls(
            eps=as_real(e),
            mu=as_real(np.asarray(equation.damping_rate) / (2.0 * w * e)),  # Eq. (6)
            p1=as_real(np.asarray(equation.K1) / (w2 * e)),  # Eq. (6)
            p2=as_real(np.asarray(equation.K2) / (w2 * e)),  # Eq. (6)
            f1=as_real(np.asarray(equation.F0) / (w2 * L * e)),  # Eq. (6), sign corrected
            f2=as_real(np.asarray(equation.F1) / (w2 * L * e)),  # Eq. (6), sign corrected
            Omega=as_real(np.asarray(equation.angular_frequency) / w),
            omega0=as_real(w),
            length=as_real(L),
        )

    @classmethod
    def from_system(
        cls,
        system: PAMSystem,
        pressure: HarmonicPressure,
        *,
        eps: ArrayLike | None = None,
        length: ArrayLike = 1.0,
    ) -> NondimensionalOscillator:
        r"""Build Eq. (7) for a physical system and pressure input, Eqs. (3)-(6).

        Parameters
        ----------
        system : PAMSystem
            The physical system.
        pressure : HarmonicPressure
            The pressure input.
        eps : array_like, optional
            Bookkeeping parameter.  Default: the ε of the system's
            `NondimensionalDamping`, else 0.1 (Table 1).
        length : array_like, optional
            Length scale in m; default 1 m.

        Returns
        -------
        NondimensionalOscillator
            The coefficients of Eq. (7) with the scales :math:`\omega_0` and L.

        Raises
        ------
        ValueError
            If the mean effective stiffness is not positive (no equilibrium).

        Examples
        --------
        >>> system = PAMSystem.from_paper()
        >>> p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=1.0)
        >>> osc = NondimensionalOscillator.from_system(system, p)
        >>> round(osc.static_offset * 1e3, 2)  # mm, the mean of Table 2, case 1
        13.43
        """
        if eps is None:
            eps = system.damping.eps if isinstance(system.damping, NondimensionalDamping) else 0.1
        return cls.from_equation(system.equation(pressure), eps=eps, length=length)

    def to_equation(self) -> DimensionalEquation:
        r"""Return the dimensional Eq. (3) that this oscillator nondimensionalises.

        The inverse of `from_equation`: ``from_equation(o.to_equation(), eps=o.eps,
        length=o.length)`` reproduces `o` to rounding.

        Returns
        -------
        DimensionalEquation
            The coefficients of Eq. (3) in SI: damping rate :math:`2\varepsilon\mu
            \omega_0` (1/s), stiffnesses per unit mass :math:`K_0 = \omega_0^2`,
            :math:`K_1 = \varepsilon p_1\omega_0^2`, :math:`K_2 = \varepsilon
            p_2\omega_0^2` (1/s²), forces per unit mass :math:`F_0 = \varepsilon
            f_1\omega_0^2L`, :math:`F_1 = \varepsilon f_2\omega_0^2L` (m/s²) and the
            excitation frequency :math:`\Omega\omega_0` (rad/s).
        """
        e = np.asarray(self.eps)
        w = np.asarray(self.omega0)
        w2 = w**2
        L = np.asarray(self.length)
        return DimensionalEquation(
            damping_rate=as_real(2.0 * e * np.asarray(self.mu) * w),
            K0=as_real(w2),
            K1=as_real(e * np.asarray(self.p1) * w2),
            K2=as_real(e * np.asarray(self.p2) * w2),
            F0=as_real(e * np.asarray(self.f1) * w2 * L),
            F1=as_real(e * np.asarray(self.f2) * w2 * L),
            angular_frequency=as_real(np.asarray(self.Omega) * w),
        )

    # --------------------------------------------------------------- properties
    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the coefficients and scales (``()`` for one oscillator)."""
        names = ("eps", "mu", *_COEFFICIENTS, "Omega", "omega0", "length")
        return np.broadcast_shapes(*(np.shape(getattr(self, n)) for n in names))

    @property
    def period(self) -> Real:
        r"""Excitation period :math:`2\pi/\Omega` in units of τ."""
        return as_real(2.0 * np.pi / np.asarray(self.Omega))

    @property
    def static_offset(self) -> Real:
        r""":math:`\varepsilon f_1`, the mean position of Eq. (7) without its harmonic terms."""
        return as_real(np.asarray(self.eps) * np.asarray(self.f1))

    @property
    def excitation_frequency(self) -> Real:
        r"""Excitation frequency :math:`\bar\Omega = \Omega\omega_0` in rad/s."""
        return as_real(np.asarray(self.Omega) * np.asarray(self.omega0))

    def stiffness(self, tau: ArrayLike) -> Real:
        r"""Return the time-varying stiffness :math:`1 + \varepsilon(p_1\sin\Omega\tau + p_2\cos 2\Omega\tau)`.

        The coefficient of :math:`x` in Eq. (7).

        Parameters
        ----------
        tau : array_like
            Nondimensional time :math:`\tau = \omega_0 t`; broadcasts against
            the oscillator's shape.

        Returns
        -------
        float or ndarray
            The dimensionless stiffness (in units of :math:`m\omega_0^2`), with
            the broadcast shape; negative where the muscle overcomes the spring.
        """  # noqa: E501
        t = np.asarray(tau, dtype=np.float64)
        W = np.asarray(self.Omega)
        return as_real(
            1.0
            + np.asarray(self.eps)
            * (np.asarray(self.p1) * np.sin(W * t) + np.asarray(self.p2) * np.cos(2.0 * W * t))
        )

    def forcing(self, tau: ArrayLike) -> Real:
        r"""Return the right-hand side :math:`\varepsilon(f_1 + f_2\sin\Omega\tau)` of Eq. (7).

        Parameters
        ----------
        tau : array_like
            Nondimensional time :math:`\tau = \omega_0 t`; broadcasts against
            the oscillator's shape.

        Returns
        -------
        float or ndarray
            The forcing in units of the length scale (per unit :math:`\tau^2`),
            with the broadcast shape.
        """
        t = np.asarray(tau, dtype=np.float64)
        return as_real(
            np.asarray(self.eps)
            * (np.asarray(self.f1) + np.asarray(self.f2) * np.sin(np.asarray(self.Omega) * t))
        )

    # ------------------------------------------------------------- conversions
    def to_time(self, tau: ArrayLike) -> Real:
        r"""Convert nondimensional time τ to seconds, :math:`t = \tau/\omega_0`.

        Parameters
        ----------
        tau : array_like
            Nondimensional time τ.

        Returns
        -------
        float or ndarray
            Time in s, broadcast against `omega0`.
        """
        return as_real(np.asarray(tau, dtype=np.float64) / np.asarray(self.omega0))

    def to_tau(self, t: ArrayLike) -> Real:
        r"""Convert time in seconds to τ, :math:`\tau = \omega_0 t`.

        Parameters
        ----------
        t : array_like
            Time in s.

        Returns
        -------
        float or ndarray
            Nondimensional time τ, broadcast against `omega0`.
        """
        return as_real(np.asarray(t, dtype=np.float64) * np.asarray(self.omega0))

    def to_displacement(self, x: ArrayLike) -> Real:
        """Convert nondimensional displacement to metres, :math:`L x`.

        Parameters
        ----------
        x : array_like
            Displacement in units of the length scale `length`.

        Returns
        -------
        float or ndarray
            Displacement in m, broadcast against `length`.
        """
        return as_real(np.asarray(x, dtype=np.float64) * np.asarray(self.length))

    def to_velocity(self, v: ArrayLike) -> Real:
        r"""Convert :math:`dx/d\tau` to m/s, :math:`L\omega_0\,dx/d\tau`.

        Parameters
        ----------
        v : array_like
            Nondimensional velocity :math:`dx/d\tau` (length scale per unit τ).

        Returns
        -------
        float or ndarray
            Velocity in m/s, broadcast against `length` and `omega0`.
        """
        return as_real(
            np.asarray(v, dtype=np.float64) * np.asarray(self.length) * np.asarray(self.omega0)
        )

    def from_displacement(self, x_m: ArrayLike) -> Real:
        """Convert a displacement in metres to units of the length scale.

        The inverse of `to_displacement`.

        Parameters
        ----------
        x_m : array_like
            Displacement in m.

        Returns
        -------
        float or ndarray
            Displacement :math:`x_m/L` (dimensionless), broadcast against `length`.
        """
        return as_real(np.asarray(x_m, dtype=np.float64) / np.asarray(self.length))

    # ---------------------------------------------------------------- validity
    def validity_warnings(self) -> tuple[str, ...]:
        r"""Return plain-language warnings where Eq. (7)'s small terms are not small.

        Returns
        -------
        tuple of str
            One message per violated condition (empty if none): ε|p1|, ε|p2| or εμ
            above `SMALLNESS_LIMIT`, and an instantaneous stiffness
            :math:`1 + \varepsilon(p_1\sin + p_2\cos)` that can become negative.
        """
        e = np.asarray(self.eps)
        out: list[str] = []
        for label, value in (
            ("eps*|p1|", e * np.abs(np.asarray(self.p1))),
            ("eps*|p2|", e * np.abs(np.asarray(self.p2))),
            ("eps*mu", e * np.asarray(self.mu)),
        ):
            if np.any(value > SMALLNESS_LIMIT):
                out.append(
                    f"{label} = {float(np.max(value)):.3g} exceeds {SMALLNESS_LIMIT}: the "
                    "perturbation terms of Eq. (7) are not small, so multiple-scales results "
                    "are not to be trusted (the exact Floquet and harmonic-balance results are)."
                )
        swing = e * (np.abs(np.asarray(self.p1)) + np.abs(np.asarray(self.p2)))
        if np.any(swing >= 1.0):
            out.append(
                "the stiffness 1 + eps*(p1 sin + p2 cos) becomes negative during part of "
                "each cycle: the muscle overcomes the spring for part of the time."
            )
        return tuple(out)
