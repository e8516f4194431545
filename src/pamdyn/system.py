r"""The physical system of Fig. 2 of [1]_ and its equation of motion, Eqs. (1) and (3).

A mass :math:`m` hangs on a spring :math:`k`, a viscous damper :math:`c` and a
pneumatic artificial muscle (Eq. 2) driven by the pressure of Eq. (4).  The
displacement :math:`x` is measured downwards from the unstressed position of the
spring and muscle, so that Eq. (1) reads

.. math::

    m\ddot x + c\dot x + k x + F_{mus}(x, P(t)) - m g = 0 .

Everything here is SI: kg, N/m, N·s/m, Pa, m, s.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (1)-(5) and Table 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pamdyn import _validate
from pamdyn._validate import Real, as_real
from pamdyn.muscle import QuadraticPressureMuscle
from pamdyn.pressure import HarmonicPressure

__all__ = [
    "STANDARD_GRAVITY",
    "DimensionalEquation",
    "NondimensionalDamping",
    "PAMSystem",
    "ViscousDamping",
]

#: Standard acceleration of gravity in m/s² (the paper does not state its value).
STANDARD_GRAVITY = 9.80665


@dataclass(frozen=True, slots=True, kw_only=True)
class ViscousDamping:
    """Viscous damping given by its coefficient.

    Parameters
    ----------
    coefficient : float or ndarray
        Damping coefficient :math:`c` in N·s/m; must be >= 0.
    """

    coefficient: Real

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "coefficient", _validate.nonnegative("coefficient", self.coefficient, "N*s/m")
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class NondimensionalDamping:
    r"""Viscous damping given as the paper's :math:`\mu`, Eq. (6) of [1]_.

    The damping term of Eq. (7) is :math:`2\varepsilon\mu\dot x`, so the physical
    coefficient is :math:`c = 2\varepsilon\mu m\omega_0`.  Because :math:`\omega_0`
    depends on the pressure (Eq. 5), the same :math:`\mu` means a different
    :math:`c` at each operating point; this is how Table 2 of [1]_ varies the
    pressure at fixed :math:`\mu`.

    Parameters
    ----------
    mu : float or ndarray
        Nondimensional damping :math:`\mu`; must be >= 0.
    eps : float or ndarray
        Bookkeeping parameter :math:`\varepsilon` that multiplies it; must be > 0.
        Table 1 gives 0.1.
    """

    mu: Real
    eps: Real = 0.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "mu", _validate.nonnegative("mu", self.mu))
        object.__setattr__(self, "eps", _validate.positive("eps", self.eps))


@dataclass(frozen=True, slots=True, kw_only=True)
class DimensionalEquation:
    r"""Eq. (3) of [1]_ with the pressure of Eq. (4) expanded into harmonics.

    .. math::

        \ddot x + \frac{c}{m}\dot x
        + \left(K_0 + K_1\sin\bar\Omega t + K_2\cos 2\bar\Omega t\right)x
        = F_0 + F_1\sin\bar\Omega t

    with, from :math:`P^2 = P_m^2 + P_0^2/2 + 2P_mP_0\sin\bar\Omega t
    - (P_0^2/2)\cos 2\bar\Omega t`,

    .. math::

        K_0 &= \frac{k}{m} + \frac{c_1 + c_2P_m + c_3(P_m^2 + P_0^2/2)}{m\,l_{max}}
               = \omega_0^2, \qquad
        K_1 = \frac{(c_2 + 2c_3P_m)P_0}{m\,l_{max}}, \qquad
        K_2 = -\frac{c_3P_0^2}{2m\,l_{max}},\\
        F_0 &= g - \frac{d_1 + d_2P_m}{m}, \qquad F_1 = -\frac{d_2P_0}{m}.

    Parameters
    ----------
    damping_rate : float or ndarray
        :math:`c/m` in 1/s.
    K0, K1, K2 : float or ndarray
        Stiffness per unit mass, mean and harmonics, in 1/s².  `K0` must be > 0.
    F0, F1 : float or ndarray
        Force per unit mass, mean and harmonic, in m/s².
    angular_frequency : float or ndarray
        :math:`\bar\Omega` in rad/s.
    """

    damping_rate: Real
    K0: Real
    K1: Real
    K2: Real
    F0: Real
    F1: Real
    angular_frequency: Real

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "damping_rate", _validate.nonnegative("damping_rate", self.damping_rate, "1/s")
        )
        object.__setattr__(self, "K0", _validate.positive("K0", self.K0, "1/s^2"))
        for name, unit in (("K1", "1/s^2"), ("K2", "1/s^2"), ("F0", "m/s^2"), ("F1", "m/s^2")):
            object.__setattr__(self, name, _validate.finite(name, getattr(self, name), unit))
        object.__setattr__(
            self,
            "angular_frequency",
            _validate.positive("angular_frequency", self.angular_frequency, "rad/s"),
        )

    @property
    def natural_frequency(self) -> Real:
        r""":math:`\omega_0 = \sqrt{K_0}` in rad/s, Eq. (5)."""
        return as_real(np.sqrt(np.asarray(self.K0)))


@dataclass(frozen=True, slots=True, kw_only=True)
class PAMSystem:
    r"""Mass, spring, damper and muscle of Fig. 2 of [1]_ (Eqs. 1 and 3).

    Parameters
    ----------
    mass : float or ndarray
        :math:`m` in kg; must be > 0.
    stiffness : float or ndarray
        Spring stiffness :math:`k` in N/m; must be >= 0.
    muscle : QuadraticPressureMuscle
        The muscle force law, Eq. (2).
    damping : ViscousDamping or NondimensionalDamping
        The damper, as a coefficient :math:`c` or as the paper's :math:`\mu`.
    gravity : float or ndarray, optional
        :math:`g` in m/s², along +x (downwards).  Default `STANDARD_GRAVITY`.

    Raises
    ------
    ValueError
        If a field is out of range; the message names it.

    Notes
    -----
    The effective stiffness :math:`k + (c_1 + c_2P + c_3P^2)/l_{max}` must stay
    positive on average over a pressure cycle, otherwise the muscle has overcome
    the spring and there is no equilibrium to oscillate about; the methods that
    need it raise `ValueError` then.

    Examples
    --------
    >>> system = PAMSystem.from_paper()
    >>> p = HarmonicPressure(mean=30e3, amplitude=7e3, angular_frequency=40.0)
    >>> round(system.static_equilibrium(p) * 1e3, 2)  # mm
    13.43
    """

    mass: Real
    stiffness: Real
    muscle: QuadraticPressureMuscle
    damping: ViscousDamping | NondimensionalDamping
    gravity: Real = STANDARD_GRAVITY

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", _validate.positive("mass", self.mass, "kg"))
        object.__setattr__(
            self, "stiffness", _validate.nonnegative("stiffness", self.stiffness, "N/m")
        )
        object.__setattr__(self, "gravity", _validate.finite("gravity", self.gravity, "m/s^2"))
        if not isinstance(self.muscle, QuadraticPressureMuscle):
            raise TypeError(
                f"`muscle` must be a QuadraticPressureMuscle; got {type(self.muscle).__name__}."
            )
        if not isinstance(self.damping, ViscousDamping | NondimensionalDamping):
            raise TypeError(
                "`damping` must be ViscousDamping(coefficient=...) or "
                f"NondimensionalDamping(mu=..., eps=...); got {type(self.damping).__name__}."
            )

    @classmethod
    def from_paper(cls, *, mu: float = 0.02, eps: float = 0.1) -> PAMSystem:
        """Return the Table 1 system of [1]_ (case 1 of Table 2).

        ==========  ============  ==============  =====================================
        field       Table 1       SI value        note
        ==========  ============  ==============  =====================================
        mass        "6 N"         6 kg            a 6 kg mass reproduces the means of
                                                  Table 2; a 6 N weight does not
                                                  (``docs/errata.md``)
        stiffness   12 N/mm       12000 N/m
        damping     μ = 0.02      μ = 0.02        with ε = 0.1, as in Table 1
        gravity     (not given)   9.80665 m/s²    standard gravity
        muscle      c1..d2, lmax  see             :meth:`QuadraticPressureMuscle.from_paper`
        ==========  ============  ==============  =====================================

        Parameters
        ----------
        mu : float, optional
            Nondimensional damping (Table 2 uses 0.02 and 0.1).
        eps : float, optional
            Bookkeeping parameter of Eq. (7); Table 1 gives 0.1.

        Returns
        -------
        PAMSystem
            The published system.
        """
        return cls(
            mass=6.0,
            stiffness=12e3,
            muscle=QuadraticPressureMuscle.from_paper(),
            damping=NondimensionalDamping(mu=mu, eps=eps),
        )

    def effective_stiffness(self, pressure: ArrayLike) -> Real:
        """Return :math:`k + (c_1 + c_2P + c_3P^2)/l_{max}` in N/m at a constant pressure.

        Parameters
        ----------
        pressure : array_like
            Constant gauge pressure in Pa.

        Returns
        -------
        float or ndarray
            Stiffness in N/m (Eq. 3); non-positive where the muscle overcomes the spring.
        """
        return as_real(np.asarray(self.stiffness) + np.asarray(self.muscle.stiffness(pressure)))

    def mean_effective_stiffness(self, pressure: HarmonicPressure) -> Real:
        r"""Return the cycle-averaged stiffness :math:`m\omega_0^2` in N/m, Eq. (5).

        Averages :math:`P^2` over a cycle, :math:`\langle P^2\rangle = P_m^2 + P_0^2/2`.

        Parameters
        ----------
        pressure : HarmonicPressure
            The pressure input :math:`P = P_m + P_0\sin\bar\Omega t` of Eq. (4)
            (Pa, rad/s); its arrays broadcast against the system's.

        Returns
        -------
        float or ndarray
            :math:`k + (c_1 + c_2P_m + c_3(P_m^2 + P_0^2/2))/l_{max}` in N/m.  It
            is *not* checked for sign: a value <= 0 means the muscle has overcome
            the spring (`natural_frequency`, `equation` and `static_equilibrium`
            raise then).
        """
        return as_real(self._mean_stiffness(pressure.mean, pressure.amplitude))

    def _mean_stiffness(self, Pm: ArrayLike, P0: ArrayLike) -> np.ndarray:
        mus = self.muscle
        Pm_, P0_ = np.asarray(Pm), np.asarray(P0)
        stiffness_force = (
            np.asarray(mus.c1)
            + np.asarray(mus.c2) * Pm_
            + np.asarray(mus.c3) * (Pm_**2 + 0.5 * P0_**2)
        )
        return np.asarray(np.asarray(self.stiffness) + stiffness_force / np.asarray(mus.lmax))

    def _checked_mean_stiffness(self, Pm: ArrayLike, P0: ArrayLike) -> np.ndarray:
        K = self._mean_stiffness(Pm, P0)
        bad = K <= 0
        if np.any(bad):
            value = float(K.reshape(-1)[np.flatnonzero(bad.reshape(-1))[0]])
            raise ValueError(
                "`effective_stiffness` k + (c1 + c2 Pm + c3 (Pm^2 + P0^2/2))/lmax must be > 0 N/m;"
                f" got {value!r}: the muscle has overcome the spring and there is no "
                "equilibrium to oscillate about. Use a stiffer spring or other pressures."
            )
        return K

    def natural_frequency(self, pressure: HarmonicPressure) -> Real:
        r"""Return :math:`\omega_0` in rad/s, Eq. (5) of [1]_.

        Parameters
        ----------
        pressure : HarmonicPressure
            Only its mean and amplitude enter.

        Returns
        -------
        float or ndarray
            :math:`\omega_0 = \sqrt{(k + (c_1 + c_2P_m + c_3(P_m^2 + P_0^2/2))/l_{max})/m}`.

        Raises
        ------
        ValueError
            If the mean effective stiffness is not positive.
        """
        K = self._checked_mean_stiffness(pressure.mean, pressure.amplitude)
        return as_real(np.sqrt(K / np.asarray(self.mass)))

    def damping_coefficient(self, pressure: HarmonicPressure) -> Real:
        r"""Return the damping coefficient :math:`c` in N·s/m at this operating point.

        For `NondimensionalDamping` this is :math:`2\varepsilon\mu m\omega_0` (Eq. 6).

        Parameters
        ----------
        pressure : HarmonicPressure
            The pressure input :math:`P = P_m + P_0\sin\bar\Omega t` of Eq. (4)
            (Pa, rad/s); its arrays broadcast against the system's.
            Only used for `NondimensionalDamping`, through :math:`\omega_0`.

        Returns
        -------
        float or ndarray
            :math:`c` in N·s/m: the `ViscousDamping` coefficient as given, or
            :math:`2\varepsilon\mu m\omega_0`, which depends on the operating
            point through :math:`\omega_0`.

        Raises
        ------
        ValueError
            For `NondimensionalDamping`, if the mean effective stiffness is not
            positive (no :math:`\omega_0`).
        """
        if isinstance(self.damping, ViscousDamping):
            return self.damping.coefficient
        omega0 = np.asarray(self.natural_frequency(pressure))
        return as_real(
            2.0
            * np.asarray(self.damping.eps)
            * np.asarray(self.damping.mu)
            * np.asarray(self.mass)
            * omega0
        )

    def static_equilibrium(self, pressure: HarmonicPressure) -> Real:
        r"""Return the mean position :math:`(mg - d_1 - d_2P_m)/(m\omega_0^2)` in m.

        This is the equilibrium of Eq. (3) with the stiffness and the force
        averaged over a pressure cycle, i.e. the constant solution of Eq. (7)
        without its harmonic terms, :math:`x = \varepsilon f_1` (Eq. 6, with the
        sign of :math:`f_1` corrected: ``docs/errata.md``).  At :math:`P_0 = 0` it
        is the exact static equilibrium at pressure :math:`P_m`.

        Parameters
        ----------
        pressure : HarmonicPressure
            The pressure input :math:`P = P_m + P_0\sin\bar\Omega t` of Eq. (4)
            (Pa, rad/s); its arrays broadcast against the system's.

        Returns
        -------
        float or ndarray
            The mean position in m, measured from the unstressed position along
            +x (downwards), with the broadcast shape.

        Raises
        ------
        ValueError
            If the mean effective stiffness is not positive.
        """
        K = self._checked_mean_stiffness(pressure.mean, pressure.amplitude)
        W = np.asarray(self.mass) * np.asarray(self.gravity)
        return as_real((W - np.asarray(self.muscle.offset(pressure.mean))) / K)

    def equation(self, pressure: HarmonicPressure) -> DimensionalEquation:
        r"""Return Eq. (3) with Eq. (4) expanded in harmonics (see `DimensionalEquation`).

        Parameters
        ----------
        pressure : HarmonicPressure
            The pressure input :math:`P = P_m + P_0\sin\bar\Omega t` of Eq. (4)
            (Pa, rad/s); its arrays broadcast against the system's.

        Returns
        -------
        DimensionalEquation
            :math:`c/m` (1/s), :math:`K_0, K_1, K_2` (1/s²), :math:`F_0, F_1`
            (m/s²) and :math:`\bar\Omega` (rad/s), broadcast over the system and
            the pressure.

        Raises
        ------
        ValueError
            If the mean effective stiffness is not positive.
        """
        m = np.asarray(self.mass)
        Pm = np.asarray(pressure.mean)
        P0 = np.asarray(pressure.amplitude)
        mus = self.muscle
        c2, c3, lmax = np.asarray(mus.c2), np.asarray(mus.c3), np.asarray(mus.lmax)
        K0 = self._checked_mean_stiffness(Pm, P0) / m
        return DimensionalEquation(
            damping_rate=as_real(np.asarray(self.damping_coefficient(pressure)) / m),
            K0=as_real(K0),
            K1=as_real((c2 + 2.0 * c3 * Pm) * P0 / (m * lmax)),
            K2=as_real(-c3 * P0**2 / (2.0 * m * lmax)),
            F0=as_real(np.asarray(self.gravity) - np.asarray(mus.offset(Pm)) / m),
            F1=as_real(-np.asarray(mus.d2) * P0 / m),
            angular_frequency=pressure.angular_frequency,
        )

    def acceleration(
        self, t: ArrayLike, x: ArrayLike, v: ArrayLike, pressure: HarmonicPressure
    ) -> Real:
        r"""Return :math:`\ddot x` in m/s² from Eq. (1) with the muscle force of Eq. (2).

        Evaluates the muscle force at the instantaneous pressure :math:`P(t)`; it
        does not use the harmonic expansion of `equation`, so integrating it is an
        independent check of that expansion.

        Parameters
        ----------
        t : array_like
            Time in s.
        x, v : array_like
            Displacement in m and velocity in m/s.
        pressure : HarmonicPressure
            The pressure input.

        Returns
        -------
        float or ndarray
            :math:`(mg - kx - c\dot x - F_{mus}(x, P(t)))/m`.
        """
        m = np.asarray(self.mass)
        c = np.asarray(self.damping_coefficient(pressure))
        xx = np.asarray(x, dtype=np.float64)
        vv = np.asarray(v, dtype=np.float64)
        F = np.asarray(self.muscle.force(xx, pressure(t)))
        return as_real(
            (m * np.asarray(self.gravity) - np.asarray(self.stiffness) * xx - c * vv - F) / m
        )

    def tuned_pressure(
        self, *, mean: ArrayLike, amplitude: ArrayLike, frequency_ratio: ArrayLike
    ) -> HarmonicPressure:
        r"""Return the pressure whose frequency is `frequency_ratio` times :math:`\omega_0`.

        Parameters
        ----------
        mean, amplitude : array_like
            :math:`P_m` and :math:`P_0` in Pa.
        frequency_ratio : array_like
            :math:`\Omega = \bar\Omega/\omega_0` (Eq. 6); 1 for simple and 2 for
            principal parametric resonance.

        Returns
        -------
        HarmonicPressure
            With :math:`\bar\Omega = \Omega\,\omega_0(P_m, P_0)`.
        """
        ratio = _validate.positive("frequency_ratio", frequency_ratio)
        Pm = _validate.finite("mean", mean, "Pa")
        P0 = _validate.nonnegative("amplitude", amplitude, "Pa")
        omega0 = np.sqrt(self._checked_mean_stiffness(Pm, P0) / np.asarray(self.mass))
        return HarmonicPressure(
            mean=Pm, amplitude=P0, angular_frequency=as_real(np.asarray(ratio) * omega0)
        )
