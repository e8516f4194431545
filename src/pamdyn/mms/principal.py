r"""First-order multiple scales at principal parametric resonance, Ω = 2 + εσ.

Formulas of Eqs. (12)-(14) of [1]_, as corrected in ``docs/errata.md`` and
derived in `pamdyn.mms.symbolic` (``derive("principal")``), for the first-order
problem of `pamdyn.mms._common` (effective forcing :math:`c_0, c_1, c_2`).

With :math:`x_0 = p\cos\tfrac{\Omega\tau}{2} + q\sin\tfrac{\Omega\tau}{2}
= a\cos(\tfrac{\Omega\tau}{2}-\gamma)` the slow flow is (:math:`' = d/dT_1`)

.. math::

    p' = (-\mu + p_1/4)\,p - \tfrac{\sigma}{2}q, \qquad
    q' = \tfrac{\sigma}{2}p - (\mu + p_1/4)\,q,

    a' = -\mu a + \tfrac{p_1}{4}a\cos 2\gamma, \qquad
    \gamma' = \tfrac{\sigma}{2} - \tfrac{p_1}{4}\sin 2\gamma,

(the forcing is not resonant and does not enter) and, with
:math:`\theta = \Omega\tau/2`,

.. math::

    x_1 = c_0 - \tfrac{c_1}{3}\sin 2\theta - \tfrac{c_2}{15}\cos 4\theta
    + \tfrac{p_1}{16}a\sin(3\theta-\gamma) + \tfrac{p_2}{48}a\cos(5\theta-\gamma)
    + \tfrac{p_2}{16}a\cos(3\theta+\gamma).

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (12)-(14).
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

RATIO = _common.RATIO["principal"]


def matrix(mu: FloatArray, p1: FloatArray, p2: FloatArray, sigma: FloatArray) -> SlowFlowMatrix:
    r"""Return the slow-flow matrix :math:`(m_{11}, m_{12}, m_{21}, m_{22})` (per :math:`T_1`).

    Cartesian form of Eqs. (12)-(13); `p2` does not enter at first order.

    Parameters
    ----------
    mu : ndarray
        Damping ratio μ of Eq. (7) (>= 0).
    p1, p2 : ndarray
        Parametric coefficients of Eq. (7) (dimensionless); `p2` does not
        enter at first order and is accepted for a common signature.
    sigma : ndarray
        Detuning σ = (Ω - 2)/ε (dimensionless, any sign).

    Returns
    -------
    m11, m12, m21, m22 : ndarray
        The entries, in units of 1/:math:`T_1`, with the broadcast shape of the
        inputs (see `pamdyn.mms._common.SlowFlowMatrix`).
    """
    del p2  # p2 is not resonant near Omega = 2 at first order
    m11 = -mu + p1 / 4.0 + 0.0 * sigma  # Eq. (12)
    m12 = -sigma / 2.0 + 0.0 * mu  # Eq. (13)
    m21 = sigma / 2.0 + 0.0 * mu  # Eq. (13)
    m22 = -mu - p1 / 4.0 + 0.0 * sigma  # Eq. (12)
    return slow_flow_matrix(m11, m12, m21, m22)


def forcing(c1: FloatArray) -> tuple[FloatArray, FloatArray]:
    r"""Return the slow-flow forcing, zero at principal resonance (Eq. 12).

    Parameters
    ----------
    c1 : ndarray
        The :math:`\sin\Omega\tau` forcing coefficient (units of the length
        scale); it is not resonant near Ω = 2 and only sets the shape.

    Returns
    -------
    b1, b2 : ndarray
        Zeros with the shape of `c1` (two separate arrays).
    """
    z = np.zeros_like(np.asarray(c1, dtype=np.float64))
    return z, z.copy()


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

    Eq. (14), corrected (:math:`\theta = \Omega\tau/2`):
    :math:`P = \cos\theta + \varepsilon(\tfrac{p_1}{16}\sin 3\theta + \tfrac{p_2}{48}
    \cos 5\theta + \tfrac{p_2}{16}\cos 3\theta)`,
    :math:`Q = \sin\theta + \varepsilon(-\tfrac{p_1}{16}\cos 3\theta + \tfrac{p_2}{48}
    \sin 5\theta - \tfrac{p_2}{16}\sin 3\theta)`,
    :math:`R = \varepsilon(c_0 - \tfrac{c_1}{3}\sin 2\theta - \tfrac{c_2}{15}\cos 4\theta)`.

    Parameters
    ----------
    tau : ndarray
        Nondimensional time τ = ω0 t.
    Omega : ndarray
        Frequency ratio Ω = Ω̄/ω0 (> 0), near 2.
    eps : ndarray
        Bookkeeping parameter ε of Eq. (7) (> 0, small).
    p1, p2 : ndarray
        Parametric coefficients of Eq. (7) (dimensionless).
    c0, c1, c2 : ndarray
        Effective forcing of the first-order problem, in units of the length
        scale (see `pamdyn.mms._common.effective_forcing`).

    Returns
    -------
    P, Q, R, dP, dQ, dR : ndarray
        The basis functions and their derivatives d/dτ at fixed :math:`(p, q)`,
        all with the broadcast shape (see `pamdyn.mms._common.ResponseBasis`);
        `R` and `dR` are in units of the length scale, `P` and `Q` are
        dimensionless.
    """
    th = 0.5 * Omega * tau
    w = 0.5 * Omega
    c, s = np.cos(th), np.sin(th)
    c3t, s3t = np.cos(3 * th), np.sin(3 * th)
    c5t, s5t = np.cos(5 * th), np.sin(5 * th)
    c2t, s2t = np.cos(2 * th), np.sin(2 * th)
    c4t, s4t = np.cos(4 * th), np.sin(4 * th)
    P = c + eps * (p1 / 16.0 * s3t + p2 / 48.0 * c5t + p2 / 16.0 * c3t)  # Eq. (14), corrected
    Q = s + eps * (-p1 / 16.0 * c3t + p2 / 48.0 * s5t - p2 / 16.0 * s3t)  # Eq. (14), corrected
    R = eps * (c0 - c1 / 3.0 * s2t - c2 / 15.0 * c4t)  # Eq. (14), corrected: 1 - Omega^2
    dP = w * (-s + eps * (3.0 * p1 / 16.0 * c3t - 5.0 * p2 / 48.0 * s5t - 3.0 * p2 / 16.0 * s3t))
    dQ = w * (c + eps * (3.0 * p1 / 16.0 * s3t + 5.0 * p2 / 48.0 * c5t - 3.0 * p2 / 16.0 * c3t))
    dR = w * eps * (-2.0 * c1 / 3.0 * c2t + 4.0 * c2 / 15.0 * s4t)
    return response_basis(P, Q, R, dP, dQ, dR)
