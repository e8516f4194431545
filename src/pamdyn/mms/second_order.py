r"""Second-order transition curves from an expansion of Hill's determinant.

Near :math:`\Omega \approx 1` the :math:`p_1\sin\Omega\tau` term of Eq. (7)
of [1]_ is not resonant at first order but acts at second order, and since
:math:`p_1 \propto P_0` and :math:`p_2 \propto P_0^2`, :math:`(\varepsilon p_1)^2`
and :math:`\varepsilon p_2` are of the same order in the pressure amplitude.

On a transition curve Eq. (7) has a periodic solution
:math:`x = \sum_k c_k e^{ik\Omega\tau/n}` (k integer for n = 1, odd for n = 2).
Its harmonic balance is :math:`D_k c_k + \varepsilon\sum_j C_{kj}c_j = 0` with
:math:`D_k = 1 - (k\Omega/n)^2 + 2i\varepsilon\mu k\Omega/n`.  Eliminating the
non-resonant harmonics (Schur complement onto :math:`k = \pm 1`) to
:math:`O(\varepsilon^2)`, with their :math:`D_k` at :math:`\Omega = \Omega_r`,
leaves the 2x2 determinant

.. math::

    (L - u)^2 + 4\varepsilon^2\mu^2u - K^2 = 0, \qquad u = (\Omega/n)^2,

simple (n = 1):
:math:`L = 1 - \varepsilon^2\left(\tfrac{p_1^2}{6} - \tfrac{p_2^2}{32}\right)`,
:math:`K = \tfrac{\varepsilon p_2}{2} + \tfrac{\varepsilon^2p_1^2}{4}`;

principal (n = 2):
:math:`L = 1 + \varepsilon^2\left(\tfrac{p_1^2 + p_2^2}{32} + \tfrac{p_2^2}{96}\right)`,
:math:`K = \tfrac{\varepsilon p_1}{2}\left(1 - \tfrac{\varepsilon p_2}{8}\right)`.

The quadratic in u is solved without re-expanding in ε, so that the result
stays uniform when the first-order tongue closes (e.g. :math:`p_2 = 0` near
:math:`\Omega = 1`, where the whole tongue is of second order).  Derived in
`pamdyn.mms.symbolic` (``derive(resonance, order=2)``).

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eq. (7).
"""

from __future__ import annotations

import numpy as np

from pamdyn.mms._common import FloatArray

__all__ = ["hill_coefficients", "transition_u"]


def hill_coefficients(
    resonance: str, eps: FloatArray, p1: FloatArray, p2: FloatArray
) -> tuple[FloatArray, FloatArray]:
    r"""Return :math:`(L, K^2)` of the second-order reduced Hill determinant.

    See the module docstring for the formulas of each resonance (from Eq. (7)).

    Parameters
    ----------
    resonance : {"simple", "principal"}
        Ω near 1 or near 2.  Any value other than ``"simple"`` is treated as
        ``"principal"`` (not checked here; callers check it).
    eps : ndarray
        Bookkeeping parameter ε of Eq. (7) (> 0, small).
    p1, p2 : ndarray
        Parametric coefficients of Eq. (7) (dimensionless); broadcast with `eps`.

    Returns
    -------
    L, K2 : ndarray
        The shifted centre :math:`L` and the squared coupling :math:`K^2` of
        :math:`(L - u)^2 + 4\varepsilon^2\mu^2u - K^2 = 0`, dimensionless, with
        the broadcast shape of the inputs.
    """
    if resonance == "simple":
        s = p1**2 / 6.0 - p2**2 / 32.0  # second-order frequency shift, Omega ~ 1
        K = eps * p2 / 2.0 + eps**2 * p1**2 / 4.0  # p2 direct + p1 through k = 0, +-2
        return np.asarray(1.0 - eps**2 * s), np.asarray(K**2)
    s = -(p1**2 + p2**2) / 32.0 - p2**2 / 96.0  # second-order shift, Omega ~ 2
    K = eps * p1 / 2.0 * (1.0 - eps * p2 / 8.0)
    return np.asarray(1.0 - eps**2 * s), np.asarray(K**2)


def transition_u(
    resonance: str, eps: FloatArray, mu: FloatArray, p1: FloatArray, p2: FloatArray
) -> tuple[FloatArray, FloatArray]:
    r"""Return the roots :math:`u_- \le u_+` of the reduced determinant (NaN: no tongue).

    The roots of :math:`(L - u)^2 + 4\varepsilon^2\mu^2u - K^2 = 0` with
    :math:`u = (\Omega/n)^2` (`hill_coefficients`); the transition curves are
    :math:`\Omega = n\sqrt{u_\pm}`.

    Parameters
    ----------
    resonance : {"simple", "principal"}
        Ω near 1 (n = 1) or near 2 (n = 2).  Any value other than ``"simple"``
        is treated as ``"principal"`` (not checked here).
    eps : ndarray
        Bookkeeping parameter ε of Eq. (7) (> 0, small).
    mu : ndarray
        Damping ratio μ of Eq. (7) (>= 0).
    p1, p2 : ndarray
        Parametric coefficients of Eq. (7) (dimensionless).

    Returns
    -------
    u_lo, u_hi : ndarray
        :math:`u_- \le u_+` (dimensionless, > 0), with the broadcast shape of
        the inputs; NaN where the discriminant is negative (damping closes the
        tongue) or a root is not positive.
    """
    L, K2 = hill_coefficients(resonance, eps, p1, p2)
    em2 = (eps * mu) ** 2
    disc = K2 - 4.0 * em2 * L + 4.0 * em2**2
    with np.errstate(invalid="ignore"):
        root = np.where(disc >= 0.0, np.sqrt(np.maximum(disc, 0.0)), np.nan)
    centre = L - 2.0 * em2
    lo, hi = centre - root, centre + root
    lo = np.where(lo > 0.0, lo, np.nan)
    hi = np.where(hi > 0.0, hi, np.nan)
    return np.asarray(lo), np.asarray(hi)
