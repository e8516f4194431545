"""Muscle force models: the quadratic-in-pressure law of Eq. (2) of [1]_.

All quantities are SI: pressure in Pa, length and displacement in m, force in N.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, "Dynamic analysis of a parametrically excited
   golden Muga silk embedded pneumatic artificial muscle", Eq. (2) and Table 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pamdyn import _validate
from pamdyn._validate import Real, as_real

__all__ = ["QuadraticPressureMuscle"]


@dataclass(frozen=True, slots=True, kw_only=True)
class QuadraticPressureMuscle:
    r"""Muscle force quadratic in pressure and linear in displacement, Eq. (2) of [1]_.

    .. math::

        F_{mus}(x, P) = (c_1 + c_2 P + c_3 P^2)\,\frac{x}{l_{max}} + (d_1 + d_2 P)

    The force acts on the mass in the same sense as the spring force (it enters
    Eq. (1) as :math:`+F_{mus}`), so a positive ``force`` pulls the mass back
    towards the unstressed position.

    Parameters
    ----------
    c1 : float or ndarray
        Stiffness constant, N.
    c2 : float or ndarray
        Pressure-linear stiffness constant, N/Pa.
    c3 : float or ndarray
        Pressure-quadratic stiffness constant, N/Pa².
    d1 : float or ndarray
        Offset force constant, N.
    d2 : float or ndarray
        Pressure-linear offset force constant, N/Pa.
    lmax : float or ndarray
        Maximum possible muscle length, m; must be > 0.

    Raises
    ------
    ValueError
        If a constant is not finite or `lmax` is not positive.

    Notes
    -----
    Every constant may be an array; arrays broadcast against each other and
    against the pressure, so one object describes a family of muscles.

    The stiffness that the muscle adds to the spring, :math:`(c_1 + c_2 P +
    c_3 P^2)/l_{max}`, is *negative* for the Table 1 constants at every pressure
    of the paper's study (for example -2.41 N/mm at 30 kPa): the muscle softens
    the spring.  The oscillator has a restoring force only while the spring
    stiffness :math:`k` exceeds the muscle's softening; see
    :meth:`pamdyn.system.PAMSystem.effective_stiffness`.

    References
    ----------
    .. [1] B. Kalita and S. K. Dwivedy, Eq. (2) and Table 1.

    Examples
    --------
    >>> muscle = QuadraticPressureMuscle.from_paper()
    >>> round(muscle.stiffness(30e3), 2)  # N/m at 30 kPa
    -2407.43
    """

    c1: Real
    c2: Real
    c3: Real
    d1: Real
    d2: Real
    lmax: Real

    def __post_init__(self) -> None:
        for name, unit in (
            ("c1", "N"),
            ("c2", "N/Pa"),
            ("c3", "N/Pa^2"),
            ("d1", "N"),
            ("d2", "N/Pa"),
        ):
            object.__setattr__(self, name, _validate.finite(name, getattr(self, name), unit))
        object.__setattr__(self, "lmax", _validate.positive("lmax", self.lmax, "m"))

    @classmethod
    def from_paper(cls) -> QuadraticPressureMuscle:
        """Return the Table 1 muscle of [1]_ in SI units.

        ========  ==================  ================  ==========================
        constant  Table 1             SI value          note
        ========  ==================  ================  ==========================
        c1        -234.25 N           -234.25 N
        c2        1.96 N/kPa          1.96e-3 N/Pa
        c3        -0.003 N/kPa²       -3.0e-9 N/Pa²
        d1        -100 N              -100.0 N
        d2        1 N/kPa             1.0e-3 N/Pa
        lmax      74 mm               0.074 m           printed as "I_max"
        ========  ==================  ================  ==========================

        Returns
        -------
        QuadraticPressureMuscle
            The published muscle.
        """
        return cls(c1=-234.25, c2=1.96e-3, c3=-3.0e-9, d1=-100.0, d2=1.0e-3, lmax=0.074)

    def stiffness_force(self, pressure: ArrayLike) -> Real:
        """Return :math:`c_1 + c_2 P + c_3 P^2` in N (Eq. 2), for `pressure` in Pa.

        Parameters
        ----------
        pressure : array_like
            Gauge pressure P in Pa; broadcasts against the constants.

        Returns
        -------
        float or ndarray
            The pressure-dependent stiffness constant in N (the force per unit
            of :math:`x/l_{max}`); divide by `lmax` for N/m, see `stiffness`.
        """
        P = np.asarray(pressure, dtype=np.float64)
        return as_real(self.c1 + self.c2 * P + self.c3 * P**2)

    def stiffness(self, pressure: ArrayLike) -> Real:
        r"""Return the muscle stiffness :math:`\partial F/\partial x` in N/m (Eq. 2).

        Parameters
        ----------
        pressure : array_like
            Gauge pressure P in Pa.

        Returns
        -------
        float or ndarray
            :math:`(c_1 + c_2 P + c_3 P^2)/l_{max}` in N/m; negative where the
            muscle softens the spring.
        """
        return as_real(np.asarray(self.stiffness_force(pressure)) / np.asarray(self.lmax))

    def offset(self, pressure: ArrayLike) -> Real:
        """Return the displacement-independent force :math:`d_1 + d_2 P` in N (Eq. 2).

        Parameters
        ----------
        pressure : array_like
            Gauge pressure P in Pa; broadcasts against the constants.

        Returns
        -------
        float or ndarray
            The offset force in N (the muscle force at :math:`x = 0`).
        """
        P = np.asarray(pressure, dtype=np.float64)
        return as_real(self.d1 + self.d2 * P)

    def force(self, displacement: ArrayLike, pressure: ArrayLike) -> Real:
        """Return the muscle force :math:`F_{mus}(x, P)` in N, Eq. (2).

        Parameters
        ----------
        displacement : array_like
            x in m, measured from the unstressed position.
        pressure : array_like
            P in Pa; broadcasts against `displacement`.

        Returns
        -------
        float or ndarray
            The force in N.
        """
        x = np.asarray(displacement, dtype=np.float64)
        return as_real(
            np.asarray(self.stiffness(pressure)) * x + np.asarray(self.offset(pressure))
        )
