r"""The first-order slow flow at either resonance, in polar and Cartesian form.

The slow flow of Eqs. (9)-(10) and (12)-(13) of [1]_ (corrected, see
``docs/errata.md``) is *linear* in the Cartesian amplitudes
:math:`p = a\cos\gamma`, :math:`q = a\sin\gamma`, because Eq. (7) is linear:

.. math::

    \frac{d}{dT_1}\begin{pmatrix}p\\ q\end{pmatrix}
    = M\begin{pmatrix}p\\ q\end{pmatrix} + b, \qquad T_1 = \varepsilon\tau .

The polar form (:math:`a, \gamma`) is singular at :math:`a = 0`; integration is
therefore done in Cartesian form, exactly, with the matrix exponential of the
augmented matrix :math:`\begin{pmatrix}M & b\\ 0 & 0\end{pmatrix}`.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (9), (10), (12), (13).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pamdyn.mms import principal, simple
from pamdyn.mms._common import (
    EffectiveForcing,
    FloatArray,
    broadcast,
    check_resonance,
    check_variant,
    detuning,
    effective_forcing,
    warn_validity,
)
from pamdyn.oscillator import NondimensionalOscillator

__all__ = ["SlowFlow", "slow_flow"]

_MODULES = {"simple": simple, "principal": principal}


@dataclass(frozen=True, slots=True, kw_only=True)
class SlowFlow:
    r"""The first-order slow flow :math:`(p, q)' = M(p, q) + b` of one resonance.

    Derivatives are with respect to the slow time :math:`T_1 = \varepsilon\tau`.

    Attributes
    ----------
    resonance : {"simple", "principal"}
        :math:`\Omega = 1+\varepsilon\sigma` (Eqs. 9-10) or :math:`2+\varepsilon\sigma`
        (Eqs. 12-13).
    variant : {"paper", "offset"}
        Treatment of the static offset (`pamdyn.mms._common`).
    order : int
        Order of the approximation (1).
    sigma : ndarray
        Detuning :math:`\sigma = (\Omega-\Omega_r)/\varepsilon`, broadcast shape.
    m11, m12, m21, m22 : ndarray
        Entries of :math:`M` (per unit :math:`T_1`).
    b1, b2 : ndarray
        Entries of :math:`b`.
    forcing : EffectiveForcing
        Reference position and effective forcing of the variant.
    oscillator : NondimensionalOscillator
        The Eq. (7) coefficients.
    """

    resonance: str
    variant: str
    order: int
    sigma: FloatArray
    m11: FloatArray
    m12: FloatArray
    m21: FloatArray
    m22: FloatArray
    b1: FloatArray
    b2: FloatArray
    forcing: EffectiveForcing
    oscillator: NondimensionalOscillator

    def __post_init__(self) -> None:
        check_resonance(self.resonance)
        check_variant(self.variant)

    def cartesian(self, p: ArrayLike, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        r"""Return :math:`(dp/dT_1, dq/dT_1)` at the Cartesian state `(p, q)`.

        Eqs. (9)-(10) or (12)-(13) in Cartesian form: :math:`M(p, q) + b`.

        Parameters
        ----------
        p, q : array_like
            Cartesian amplitudes of :math:`x_0 = p\cos\theta + q\sin\theta`
            (units of the length scale); broadcast against the oscillator shape.

        Returns
        -------
        dp, dq : ndarray
            The derivatives per unit slow time :math:`T_1 = \varepsilon\tau`,
            with the broadcast shape.
        """
        p_, q_ = np.asarray(p, dtype=np.float64), np.asarray(q, dtype=np.float64)
        return (
            np.asarray(self.m11 * p_ + self.m12 * q_ + self.b1),
            np.asarray(self.m21 * p_ + self.m22 * q_ + self.b2),
        )

    def polar(self, a: ArrayLike, gamma: ArrayLike) -> tuple[FloatArray, FloatArray]:
        r"""Return :math:`(da/dT_1, d\gamma/dT_1)` at the polar state, Eqs. (9)-(10), (12)-(13).

        Singular at :math:`a = 0` when the resonance is forced (use `cartesian`).

        Parameters
        ----------
        a : array_like
            Amplitude :math:`a` of :math:`x_0 = a\cos(\theta - \gamma)` (units of
            the length scale, >= 0).
        gamma : array_like
            Phase :math:`\gamma` in rad; broadcasts against `a`.

        Returns
        -------
        da, dgamma : ndarray
            :math:`da/dT_1` (length scale per unit :math:`T_1`) and
            :math:`d\gamma/dT_1` (rad per unit :math:`T_1`); `dgamma` is inf or
            NaN where ``a == 0`` (no warning is raised).
        """
        a_, g = np.asarray(a, dtype=np.float64), np.asarray(gamma, dtype=np.float64)
        c, s = np.cos(g), np.sin(g)
        dp, dq = self.cartesian(a_ * c, a_ * s)
        da = dp * c + dq * s
        with np.errstate(divide="ignore", invalid="ignore"):
            dg = (dq * c - dp * s) / a_
        return np.asarray(da), np.asarray(dg)

    @property
    def eigenvalues(self) -> FloatArray:
        r"""Eigenvalues of :math:`M` (per unit :math:`T_1`), complex, shape (..., 2).

        The slow flow is linear, so these are the Jacobian eigenvalues at every
        fixed point; the growth rate in τ is :math:`\varepsilon\,\mathrm{Re}\,\lambda`.
        """
        half_tr = 0.5 * (self.m11 + self.m22)
        det = self.m11 * self.m22 - self.m12 * self.m21
        root = np.sqrt((half_tr**2 - det).astype(np.complex128))
        return np.stack((half_tr - root, half_tr + root), axis=-1)

    def solve(self, tau: ArrayLike, p0: ArrayLike, q0: ArrayLike) -> tuple[FloatArray, FloatArray]:
        r"""Integrate the slow flow exactly from :math:`(p_0, q_0)` at τ = 0.

        Parameters
        ----------
        tau : array_like, shape (n,)
            Fast times τ (the slow time is :math:`\varepsilon\tau`).
        p0, q0 : array_like
            Initial Cartesian amplitudes, broadcast to the oscillator shape.

        Returns
        -------
        p, q : ndarray, shape (..., n)
            The Cartesian amplitudes at `tau`.
        """
        from scipy.linalg import expm

        t = np.asarray(tau, dtype=np.float64).reshape(-1)
        eps = np.asarray(self.oscillator.eps)
        m11, m12, m21, m22, b1, b2, e, pp, qq = np.broadcast_arrays(
            self.m11, self.m12, self.m21, self.m22, self.b1, self.b2, eps, p0, q0
        )
        shape = m11.shape
        A = np.zeros((*shape, 3, 3))
        A[..., 0, 0], A[..., 0, 1], A[..., 0, 2] = m11, m12, b1
        A[..., 1, 0], A[..., 1, 1], A[..., 1, 2] = m21, m22, b2
        A = A * e[..., None, None]
        z0 = np.stack((pp, qq, np.ones(shape)), axis=-1)
        z = np.empty((*shape, t.size, 3))
        steps = np.diff(t)
        if t.size > 2 and np.allclose(steps, steps[0], rtol=1e-12, atol=0.0):
            # uniform grid: one exact step matrix, applied repeatedly
            step = expm(A * steps[0])
            z[..., 0, :] = np.einsum("...ij,...j->...i", expm(A * t[0]), z0)
            for k in range(1, t.size):
                z[..., k, :] = np.einsum("...ij,...j->...i", step, z[..., k - 1, :])
        else:
            E = expm(A[..., None, :, :] * t[:, None, None])  # shape (..., n, 3, 3)
            z = (E @ z0[..., None, :, None])[..., 0]
        return np.asarray(z[..., 0]), np.asarray(z[..., 1])


def slow_flow(
    oscillator: NondimensionalOscillator,
    resonance: str,
    *,
    variant: str = "offset",
) -> SlowFlow:
    r"""Return the first-order slow flow of Eq. (7) at a resonance, Eqs. (9)-(10), (12)-(13).

    Simple resonance (:math:`\Omega = 1+\varepsilon\sigma`):

    .. math::

        a' = -\mu a - \tfrac{p_2}{4}a\sin 2\gamma - \tfrac{c_1}{2}\cos\gamma,\quad
        \gamma' = \sigma - \tfrac{p_2}{4}\cos 2\gamma + \tfrac{c_1}{2a}\sin\gamma .

    Principal parametric resonance (:math:`\Omega = 2+\varepsilon\sigma`):

    .. math::

        a' = -\mu a + \tfrac{p_1}{4}a\cos 2\gamma,\quad
        \gamma' = \tfrac{\sigma}{2} - \tfrac{p_1}{4}\sin 2\gamma .

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Eq. (7); array coefficients broadcast.
    resonance : {"simple", "principal"}
        Which resonance to expand about.
    variant : {"offset", "paper"}, optional
        ``"offset"`` (default) expands about the static position
        :math:`\varepsilon f_1`, so that :math:`c_1 = f_2 - \varepsilon p_1 f_1`;
        ``"paper"`` keeps :math:`c_1 = f_2` (Eq. 9 as printed).

    Returns
    -------
    SlowFlow
        Polar and Cartesian right-hand sides, eigenvalues, exact solution.

    Warns
    -----
    ModelValidityWarning
        If :math:`\varepsilon|p_i|` exceeds `EXPANSION_LIMIT` or the detuning
        exceeds `DETUNING_LIMIT`.

    Notes
    -----
    First-order multiple scales: the slow flow is exact to :math:`O(\varepsilon)`
    in :math:`d/dT_1`; the reconstructed response has an error :math:`O(\varepsilon)`
    over times :math:`\tau = O(1/\varepsilon)`.

    Examples
    --------
    >>> from pamdyn import NondimensionalOscillator
    >>> osc = NondimensionalOscillator(eps=0.1, mu=0.02, p1=0.18, p2=0.001,
    ...                                f1=0.13, f2=-0.007, Omega=2.0)
    >>> flow = slow_flow(osc, "principal")
    >>> bool(flow.eigenvalues.real.max() > 0)  # inside the principal tongue
    True
    """
    check_resonance(resonance)
    check_variant(variant)
    warn_validity(oscillator, resonance)
    osc = oscillator
    module = _MODULES[resonance]
    fo = effective_forcing(osc, variant)
    sigma = detuning(osc, resonance)
    mu, p1, p2, c1, s = broadcast(osc, osc.mu, osc.p1, osc.p2, fo.c1, sigma)
    m11, m12, m21, m22 = (
        np.broadcast_to(m, osc.shape).copy() for m in module.matrix(mu, p1, p2, s)
    )
    b1, b2 = module.forcing(c1)
    return SlowFlow(
        resonance=resonance,
        variant=variant,
        order=1,
        sigma=s,
        m11=m11,
        m12=m12,
        m21=m21,
        m22=m22,
        b1=np.asarray(b1),
        b2=np.asarray(b2),
        forcing=fo,
        oscillator=osc,
    )
