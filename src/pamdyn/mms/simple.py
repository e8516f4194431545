r"""First-order multiple scales at simple resonance, :math:`\Omega = 1 + \varepsilon\sigma`.

Formulas of Eqs. (9)-(11) of [1]_, as corrected in ``docs/errata.md`` and
derived in `pamdyn.mms.symbolic` (``derive("simple")``), for the first-order
problem of `pamdyn.mms._common` (effective forcing :math:`c_0, c_1, c_2`).

With :math:`x_0 = p\cos\Omega\tau + q\sin\Omega\tau = a\cos(\Omega\tau-\gamma)`
(:math:`p = a\cos\gamma`, :math:`q = a\sin\gamma`) the slow flow is, with
:math:`' = d/dT_1`, :math:`T_1 = \varepsilon\tau`,

.. math::

    p' = -\mu p - (\sigma + p_2/4)\,q - c_1/2, \qquad
    q' = (\sigma - p_2/4)\,p - \mu q,

    a' = -\mu a - \tfrac{p_2}{4}a\sin 2\gamma - \tfrac{c_1}{2}\cos\gamma, \qquad
    \gamma' = \sigma - \tfrac{p_2}{4}\cos 2\gamma + \tfrac{c_1}{2a}\sin\gamma,

and the first-order correction is

.. math::

    x_1 = c_0 - \tfrac{p_1}{2}a\sin\gamma + \tfrac{p_1}{6}a\sin(2\Omega\tau-\gamma)
    + \tfrac{p_2}{16}a\cos(3\Omega\tau-\gamma) - \tfrac{c_2}{3}\cos 2\Omega\tau .

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (9)-(11).
"""

from __future__ import annotations

import numpy as np

from pamdyn.mms import _common
from pamdyn.mms._common import (
    FloatArray,
    ResponseBasis,
    SlowFlowMatrix,
    response_basis,
    slow_flow_matrix,
)

__all__ = ["basis", "forcing", "matrix"]

RATIO = _common.RATIO["simple"]


def matrix(mu: FloatArray, p1: FloatArray, p2: FloatArray, sigma: FloatArray) -> SlowFlowMatrix:
    r"""Return the slow-flow matrix :math:`(m_{11}, m_{12}, m_{21}, m_{22})` (per :math:`T_1`).

    The Cartesian slow flow is :math:`(p, q)' = M(p, q) + b`, Eqs. (9)-(10)
    corrected.  `p1` does not enter at first order.

    Parameters
    ----------
    mu : ndarray
        Damping ratio μ of Eq. (7) (>= 0).
    p1, p2 : ndarray
        Parametric coefficients of Eq. (7) (dimensionless); `p1` does not
        enter at first order and is accepted for a common signature.
    sigma : ndarray
        Detuning σ = (Ω - 1)/ε (dimensionless, any sign).

    Returns
    -------
    m11, m12, m21, m22 : ndarray
        The entries, in units of 1/:math:`T_1`, with the broadcast shape of the
        inputs (see `pamdyn.mms._common.SlowFlowMatrix`).
    """
    del p1  # p1 acts only at second order near Omega = 1
    m11 = -mu + 0.0 * sigma  # Eq. (9)
    m12 = -(sigma + p2 / 4.0)  # Eq. (10), corrected: eps on the p2 term
    m21 = sigma - p2 / 4.0  # Eq. (10), corrected
    m22 = -mu + 0.0 * sigma  # Eq. (9)
    return slow_flow_matrix(m11, m12, m21, m22)


def forcing(c1: FloatArray) -> tuple[FloatArray, FloatArray]:
    r"""Return the slow-flow forcing :math:`b = (-c_1/2, 0)`, Eq. (9).

    Parameters
    ----------
    c1 : ndarray
        The resonant :math:`\sin\Omega\tau` forcing coefficient, in units of
        the length scale (see `pamdyn.mms._common.effective_forcing`).

    Returns
    -------
    b1, b2 : ndarray
        :math:`-c_1/2` and zeros of the same shape, per :math:`T_1`.
    """
    return np.asarray(-c1 / 2.0), np.zeros_like(np.asarray(c1))  # Eq. (9)


def basis(
    tau: FloatArray,
    Omega: FloatArray,
    eps: FloatArray,
    p1: FloatArray,
    p2: FloatArray,
    c0: FloatArray,
    c1: FloatArray,
    c2: FloatArray,
) -> ResponseBasis:
    r"""Return :math:`P, Q, R` and their τ-derivatives with :math:`x_0+\varepsilon x_1 = Pp+Qq+R`.

    Eq. (11), corrected: :math:`P = \cos\theta + \varepsilon(\tfrac{p_1}{6}\sin 2\theta
    + \tfrac{p_2}{16}\cos 3\theta)`, :math:`Q = \sin\theta + \varepsilon(-\tfrac{p_1}{2}
    - \tfrac{p_1}{6}\cos 2\theta + \tfrac{p_2}{16}\sin 3\theta)`,
    :math:`R = \varepsilon(c_0 - \tfrac{c_2}{3}\cos 2\theta)`, :math:`\theta = \Omega\tau`.
    All arguments broadcast; the derivatives are taken at fixed :math:`(p, q)`.

    Parameters
    ----------
    tau : ndarray
        Nondimensional time τ = ω0 t.
    Omega : ndarray
        Frequency ratio Ω = Ω̄/ω0 (> 0), near 1.
    eps : ndarray
        Bookkeeping parameter ε of Eq. (7) (> 0, small).
    p1, p2 : ndarray
        Parametric coefficients of Eq. (7) (dimensionless).
    c0, c1, c2 : ndarray
        Effective forcing of the first-order problem, in units of the length
        scale (see `pamdyn.mms._common.effective_forcing`).  `c1` is
        resonant: it enters the slow flow (`forcing`), not :math:`x_1`, and is
        not used here.

    Returns
    -------
    P, Q, R, dP, dQ, dR : ndarray
        The basis functions and their derivatives d/dτ at fixed :math:`(p, q)`,
        all with the broadcast shape (see `pamdyn.mms._common.ResponseBasis`);
        `R` and `dR` are in units of the length scale, `P` and `Q` are
        dimensionless.
    """
    del c1  # resonant: enters the slow flow, not x1
    th = Omega * tau
    w = Omega
    c, s = np.cos(th), np.sin(th)
    c2t, s2t = np.cos(2 * th), np.sin(2 * th)
    c3t, s3t = np.cos(3 * th), np.sin(3 * th)
    P = c + eps * (p1 / 6.0 * s2t + p2 / 16.0 * c3t)  # Eq. (11), corrected
    Q = s + eps * (-p1 / 2.0 - p1 / 6.0 * c2t + p2 / 16.0 * s3t)  # Eq. (11), corrected
    R = eps * (c0 - c2 / 3.0 * c2t)  # Eq. (11) with the offset forcing
    dP = w * (-s + eps * (p1 / 3.0 * c2t - 3.0 * p2 / 16.0 * s3t))
    dQ = w * (c + eps * (p1 / 3.0 * s2t + 3.0 * p2 / 16.0 * c3t))
    dR = w * eps * (2.0 * c2 / 3.0 * s2t)
    return response_basis(P, Q, R, dP, dQ, dR)
