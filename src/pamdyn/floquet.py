r"""Exact Floquet stability of the homogeneous Eq. (7) of [1]_.

The trivial solution of

.. math::

    x'' + 2\varepsilon\mu x'
    + \left[1 + \varepsilon\left(p_1\sin\Omega\tau + p_2\cos 2\Omega\tau\right)\right]x = 0

is stable when both eigenvalues (Floquet multipliers) of its monodromy matrix --
the map of the state :math:`(x, dx/d\tau)` over one period :math:`T = 2\pi/\Omega`
-- lie in the closed unit disc.  The forcing of Eq. (7) does not change this: the
forced response of a linear equation is bounded exactly when the homogeneous one
is (away from the measure-zero set of multipliers on the unit circle).

Everything here is a special case of the damped Hill equation

.. math::

    x'' + 2c\,x' + \left(\alpha + \beta_1\sin\Omega\tau + \beta_2\cos 2\Omega\tau\right)x = 0,

with :math:`\alpha = 1`, :math:`\beta_1 = \varepsilon p_1`,
:math:`\beta_2 = \varepsilon p_2`, :math:`c = \varepsilon\mu` for Eq. (7).  The
substitution :math:`x = e^{-c\tau}y` removes the damping exactly
(:math:`y'' + (\alpha - c^2 + \dots)y = 0`), and the undamped equation is
integrated over the period with a sixth-order Magnus method with the exact 2x2
exponential, so that :math:`\det M = e^{-2cT}` holds to rounding (Liouville).
The trace needs only half a period, because the quarter-period shift makes the
coefficient even.  See ``docs/theory/floquet.md`` for the derivation, the step
size rule and the measured accuracy.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eq. (7) and the "parametric instability
   regions" of the Introduction.
.. [2] S. Blanes, F. Casas, J. Ros, "Improved high order integrators based on the
   Magnus expansion", BIT 40 (2000) 434-450 (the sixth-order scheme).
.. [3] W. Magnus and S. Winkler, *Hill's Equation*, Dover (1979), §1.1-1.3
   (even coefficients, the discriminant).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pamdyn import _validate
from pamdyn.oscillator import NondimensionalOscillator

__all__ = [
    "DEFAULT_STABILITY_RTOL",
    "FloquetResult",
    "Method",
    "floquet_analysis",
    "hill_monodromy",
    "hill_trace",
    "monodromy",
    "steps_per_period",
]

#: Default relative tolerance of the stability classification: a point is
#: stable when ``max|rho| <= 1 + DEFAULT_STABILITY_RTOL``.
DEFAULT_STABILITY_RTOL = 1e-6

#: ``"auto"`` (numba if it imports, else numpy), ``"numba"``, ``"numpy"`` (the
#: same Magnus scheme in pure numpy) or ``"solve_ivp"`` (a reference: one
#: DOP853 integration per point at rtol 1e-12, slow).
Method: TypeAlias = Literal["auto", "numba", "numpy", "solve_ivp"]
_METHODS = ("auto", "numba", "numpy", "solve_ivp")

_FloatArray: TypeAlias = NDArray[np.float64]

#: Step size constant of the rule h = KAPPA g / (sqrt(max|w|) + 0.7 m Omega) (see
#: `steps_per_period`); calibrated so that the trace error stays below ~4e-10 of
#: max(1, |tr M|) on Eq. (7) and Mathieu test sets (docs/theory/floquet.md).
_KAPPA = 0.17
#: Weight of the excitation frequency in the step rule (see `steps_per_period`).
_OMEGA_WEIGHT = 0.7
#: Modulation depth (|beta1| + |beta2|)/max(|alpha|, 1) at which the step gain is 1.
_MODULATION_REF = 0.35
#: Quadrature nodes of the growth exponent G (only where w < 0 somewhere).
_GROWTH_NODES = 32
#: Cap on G: beyond exp(30) the trace is far from +-2 and needs no extra steps.
_GROWTH_CAP = 30.0
#: Largest |h^2 w| the truncated exponential series is exact for (see kernels).
_MAX_PHASE_SQ = 0.2
#: Points per structure-of-arrays chunk in the compiled kernels.
_CHUNK = 256

_S15 = math.sqrt(15.0)
_NODES = (0.5 - _S15 / 10.0, 0.5, 0.5 + _S15 / 10.0)
_K1 = _S15 / 36.0
_K2 = 1.0 / 180.0
_K3 = 1.0 / 54.0
_K4 = 1.0 / 2160.0
_K5 = 1.0 / 18.0
_K6 = 1.0 / 648.0
_CC = tuple(1.0 / math.factorial(2 * k) for k in range(9))
_SC = tuple(1.0 / math.factorial(2 * k + 1) for k in range(9))


# ----------------------------------------------------------------------------- steps
def _steps(
    w0: _FloatArray, b1: _FloatArray, b2: _FloatArray, W: _FloatArray, method: str
) -> NDArray[np.int64]:
    """`steps_per_period`, compiled for the numba backend (same rule, same ladder)."""
    if method != "numba":
        return steps_per_period(w0, b1, b2, W)
    from pamdyn import _floquet_kernels

    kern: Any = _floquet_kernels
    return np.asarray(
        kern.steps_per_period(
            w0, b1, b2, W, _KAPPA, _OMEGA_WEIGHT, _MODULATION_REF, _MAX_PHASE_SQ,
            _GROWTH_NODES, _GROWTH_CAP,
        )
    )  # fmt: skip


def _quantise(n: NDArray[np.int64]) -> NDArray[np.int64]:
    """Round step counts up to a ladder with 16 values per octave (<= 6.25 % extra).

    Few distinct step counts let many points share one chunk and one cosine table.
    """
    n = np.maximum(np.asarray(n, dtype=np.int64), 1)
    shift = np.maximum(np.floor(np.log2(n)).astype(np.int64) - 4, 0)
    unit = np.left_shift(np.int64(1), shift)
    return np.asarray(-(-n // unit) * unit, dtype=np.int64)


def steps_per_period(
    stiffness: ArrayLike, sin_coeff: ArrayLike, cos2_coeff: ArrayLike, Omega: ArrayLike
) -> NDArray[np.int64]:
    r"""Return the number of Magnus steps per period used for Hill's equation.

    The step is :math:`h = \kappa g/(\sqrt{w_{max}} + 0.7\,m\Omega)` with
    :math:`w_{max} = |\alpha| + |\beta_1| + |\beta_2|`, :math:`\kappa = 0.17`, the
    harmonic mix :math:`m = (|\beta_1| + 2|\beta_2|)/(|\beta_1| + |\beta_2|)` (the
    :math:`\cos 2\Omega\tau` term varies twice as fast) and a
    gain :math:`g = \min(2, \max(1, (0.35/r)^{1/3}))` for the modulation depth
    :math:`r = (|\beta_1| + |\beta_2|)/\max(|\alpha|, 1)` (the Magnus error
    vanishes with the modulation, at least like :math:`r^2`), further reduced by
    :math:`e^{-G/6}` where :math:`w < 0` during part of the period (G: growth
    exponent over half a period, capped at 30), and capped so that
    :math:`h^2 w_{max} \le 0.2`.  The step resolves both the fastest free
    oscillation and the excitation, and because it does not grow with the period, the number of
    steps grows like :math:`1/\Omega` -- the long periods of the high-order tongues
    at small :math:`\Omega` get proportionally more steps.  The count is rounded
    up to an even number on a ladder of 16 values per octave.

    Parameters
    ----------
    stiffness, sin_coeff, cos2_coeff : array_like
        :math:`\alpha - c^2`, :math:`\beta_1`, :math:`\beta_2` of the undamped
        equation (see `hill_monodromy`).
    Omega : array_like
        Excitation frequency (> 0).

    Returns
    -------
    ndarray of int64
        Steps per full period (even); the trace uses half of them over half a period.
    """
    a0 = np.abs(np.asarray(stiffness, dtype=np.float64))
    beta = np.abs(np.asarray(sin_coeff, dtype=np.float64)) + np.abs(cos2_coeff)
    w = a0 + beta
    W = np.asarray(Omega, dtype=np.float64)
    # weak modulation: larger steps (the Magnus error vanishes with the modulation)
    relative = beta / np.maximum(a0, 1.0)
    gain = np.clip((_MODULATION_REF / np.maximum(relative, 1e-300)) ** (1.0 / 3.0), 1.0, 2.0)
    # the cos 2 Omega tau term varies twice as fast: weight Omega by the harmonic mix
    mix = np.where(
        beta > 0.0,
        (np.abs(sin_coeff) + 2.0 * np.abs(cos2_coeff)) / np.where(beta > 0.0, beta, 1.0),
        1.0,
    )
    h = _KAPPA * gain / (np.sqrt(w) + _OMEGA_WEIGHT * mix * W)
    h = np.minimum(h, math.sqrt(_MAX_PHASE_SQ) / np.sqrt(np.maximum(w, 1e-300)))
    # Where w < 0 during part of the period the solutions grow like exp(G) inside it,
    # G = int sqrt(max(0, -w)) ds over half a period, and the trace (which stays O(1)
    # near a transition) is a difference of O(exp(G)) terms: shrink h by exp(-G/6).
    signed = np.asarray(stiffness, dtype=np.float64)
    negative = np.broadcast_to(signed - beta < 0.0, h.shape)
    if np.any(negative):
        h = np.array(h, dtype=np.float64, copy=True)
        idx = np.flatnonzero(negative.reshape(-1))
        k = (np.arange(_GROWTH_NODES) + 0.5) * (math.pi / _GROWTH_NODES)
        flat = [
            np.broadcast_to(v, h.shape).reshape(-1)[idx]
            for v in (signed, sin_coeff, cos2_coeff, W)
        ]
        ws = flat[0][:, None] + flat[1][:, None] * np.cos(k) - flat[2][:, None] * np.cos(2.0 * k)
        G = np.sqrt(np.maximum(-ws, 0.0)).mean(axis=1) * (math.pi / flat[3])
        h.reshape(-1)[idx] *= np.exp(-np.minimum(G, _GROWTH_CAP) / 6.0)
    half = np.ceil(np.pi / (W * h)).astype(np.int64)
    return np.asarray(2 * _quantise(np.maximum(half, 2)), dtype=np.int64)


# --------------------------------------------------------------- numpy Magnus scheme
def _exp_step(
    w1: _FloatArray, w2: _FloatArray, w3: _FloatArray, h: _FloatArray
) -> tuple[_FloatArray, _FloatArray, _FloatArray, _FloatArray]:
    """Sixth-order Magnus step exp(Omega6) for y'' + w y = 0 (numpy twin of the kernel)."""
    d = w3 - w1
    s = w1 + w3
    m = w2
    h2 = h * h
    a = _K1 * h2 * d * (1.0 + h2 * (s + 10.0 * m) * _K2)
    b = h * (1.0 + h2 * (s - 2.0 * m) * _K3 + h2 * h2 * d * d * _K4)
    c = -h * (
        (5.0 * s + 8.0 * m) * _K5
        - h2 * (2.0 * s * s - 9.0 * d * d + 4.0 * m * s - 16.0 * m * m) * _K6
        + h2 * h2 * m * d * d * _K4
    )
    dd = a * a + b * c
    C = np.full_like(dd, _CC[8])
    S = np.full_like(dd, _SC[8])
    for k in range(7, -1, -1):
        C = C * dd + _CC[k]
        S = S * dd + _SC[k]
    return C + S * a, S * b, S * c, C - S * a


def _magnus_numpy(
    w0: _FloatArray,
    b1: _FloatArray,
    b2: _FloatArray,
    Omega: _FloatArray,
    N: int,
    *,
    half: bool,
) -> tuple[_FloatArray, _FloatArray, _FloatArray, _FloatArray]:
    """Product of N Magnus steps over half (even-shifted) or a full period."""
    span = math.pi if half else 2.0 * math.pi
    h = span / (Omega * N)
    h11 = np.ones_like(w0)
    h12 = np.zeros_like(w0)
    h21 = np.zeros_like(w0)
    h22 = np.ones_like(w0)
    for j in range(N):
        ws = []
        for node in _NODES:
            t = span * (j + node) / N
            if half:  # w(s) with s = tau - T/4: b1 cos(Omega s) - b2 cos(2 Omega s)
                ws.append(w0 + b1 * math.cos(t) - b2 * math.cos(2.0 * t))
            else:
                ws.append(w0 + b1 * math.sin(t) + b2 * math.cos(2.0 * t))
        e11, e12, e21, e22 = _exp_step(ws[0], ws[1], ws[2], h)
        h11, h12, h21, h22 = (
            e11 * h11 + e12 * h21,
            e11 * h12 + e12 * h22,
            e21 * h11 + e22 * h21,
            e21 * h12 + e22 * h22,
        )
    return h11, h12, h21, h22


def _resolve_method(method: str) -> str:
    _validate.choice("method", method, _METHODS)
    if method != "auto":
        return method
    try:
        import numba  # noqa: F401
    except ImportError:  # pragma: no cover - numba is a dependency
        return "numpy"
    return "numba"


def _undamped(
    w0: _FloatArray,
    b1: _FloatArray,
    b2: _FloatArray,
    Omega: _FloatArray,
    nsteps: NDArray[np.int64],
    *,
    half: bool,
    method: str,
) -> tuple[_FloatArray, ...]:
    """Half-period products (P, Q) or full-period entries of the undamped equation."""
    n = w0.size
    steps = nsteps // 2 if half else nsteps
    if method == "numba":
        from pamdyn import _floquet_kernels

        kern: Any = _floquet_kernels
        order, starts = kern.chunk_plan(np.ascontiguousarray(steps), _CHUNK)
        args = (w0, b1, b2, Omega, np.ascontiguousarray(steps), order, starts)
        if half:
            P, Q = kern.half_period_products(*args)
            return np.asarray(P), np.asarray(Q)
        out = np.asarray(kern.full_period_monodromy(*args))
        return out[:, 0], out[:, 1], out[:, 2], out[:, 3]
    results = [np.empty(n) for _ in range(2 if half else 4)]
    for N in np.unique(steps):
        idx = np.flatnonzero(steps == N)
        hs = _magnus_numpy(w0[idx], b1[idx], b2[idx], Omega[idx], int(N), half=half)
        if half:
            results[0][idx] = hs[0] * hs[3]
            results[1][idx] = hs[1] * hs[2]
        else:
            for r, v in zip(results, hs, strict=True):
                r[idx] = v
    return tuple(results)


def _solve_ivp_monodromy(
    alpha: _FloatArray, b1: _FloatArray, b2: _FloatArray, Omega: _FloatArray, c: _FloatArray
) -> _FloatArray:
    """Return reference monodromy matrices, one DOP853 run per point (rtol 1e-12)."""
    from scipy.integrate import solve_ivp

    out = np.empty((alpha.size, 2, 2))
    for i in range(alpha.size):
        a_, p_, q_, W_, c_ = (float(v[i]) for v in (alpha, b1, b2, Omega, c))

        def rhs(
            t: float, y: _FloatArray, a_: float = a_, p_: float = p_, q_: float = q_,
            W_: float = W_, c_: float = c_,
        ) -> list[float]:  # fmt: skip
            w = a_ + p_ * math.sin(W_ * t) + q_ * math.cos(2.0 * W_ * t)
            return [y[1], -2.0 * c_ * y[1] - w * y[0], y[3], -2.0 * c_ * y[3] - w * y[2]]

        sol = solve_ivp(
            rhs, (0.0, 2.0 * math.pi / W_), [1.0, 0.0, 0.0, 1.0], method="DOP853",
            rtol=1e-12, atol=1e-14,
        )  # fmt: skip
        y = sol.y[:, -1]
        out[i] = [[y[0], y[2]], [y[1], y[3]]]
    return out


# ----------------------------------------------------------------- Hill's equation
def _hill_arrays(
    stiffness: ArrayLike,
    sin_coeff: ArrayLike,
    cos2_coeff: ArrayLike,
    Omega: ArrayLike,
    damping: ArrayLike,
) -> tuple[tuple[int, ...], tuple[_FloatArray, ...]]:
    alpha = np.asarray(_validate.finite("stiffness", stiffness), dtype=np.float64)
    b1 = np.asarray(_validate.finite("sin_coeff", sin_coeff), dtype=np.float64)
    b2 = np.asarray(_validate.finite("cos2_coeff", cos2_coeff), dtype=np.float64)
    W = np.asarray(_validate.positive("Omega", Omega), dtype=np.float64)
    c = np.asarray(_validate.nonnegative("damping", damping), dtype=np.float64)
    shape = np.broadcast_shapes(alpha.shape, b1.shape, b2.shape, W.shape, c.shape)
    flat = tuple(
        np.ascontiguousarray(np.broadcast_to(a, shape).reshape(-1)) for a in (alpha, b1, b2, W, c)
    )
    return shape, flat


def hill_monodromy(
    *,
    stiffness: ArrayLike,
    sin_coeff: ArrayLike,
    cos2_coeff: ArrayLike,
    Omega: ArrayLike,
    damping: ArrayLike = 0.0,
    method: Method = "auto",
) -> _FloatArray:
    r"""Return the monodromy matrix of the damped Hill equation over one period.

    .. math::

        x'' + 2c\,x' + \left(\alpha + \beta_1\sin\Omega\tau + \beta_2\cos 2\Omega\tau\right)x = 0,
        \qquad T = 2\pi/\Omega .

    Eq. (7) of [1]_ is :math:`\alpha = 1`, :math:`\beta_1 = \varepsilon p_1`,
    :math:`\beta_2 = \varepsilon p_2`, :math:`c = \varepsilon\mu`.  The Mathieu
    equation :math:`x'' + (a - 2q\cos 2t)x = 0` is, after the shift
    :math:`t = s + \pi/4` (which conjugates the monodromy matrix and keeps its
    trace), :math:`\alpha = a`, :math:`\beta_1 = 2q`, :math:`\beta_2 = 0`,
    :math:`\Omega = 2`.

    Parameters
    ----------
    stiffness : array_like
        :math:`\alpha` (any sign).
    sin_coeff, cos2_coeff : array_like
        :math:`\beta_1` and :math:`\beta_2`.
    Omega : array_like
        :math:`\Omega` (> 0).
    damping : array_like, optional
        :math:`c` (>= 0); default 0.
    method : {"auto", "numba", "numpy", "solve_ivp"}, optional
        See `Method`.

    Returns
    -------
    ndarray, shape (..., 2, 2)
        Broadcast shape of the inputs followed by the 2x2 matrix that maps
        :math:`(x, x')` at :math:`\tau = 0` to :math:`\tau = T`.

    Raises
    ------
    ValueError
        If an input is not finite or out of range, or `method` is unknown.

    Examples
    --------
    >>> import numpy as np
    >>> M = hill_monodromy(stiffness=1.0, sin_coeff=0.0, cos2_coeff=0.0, Omega=1.0)
    >>> bool(np.allclose(M, np.eye(2)))  # free oscillation over 2 pi
    True
    """
    shape, (alpha, b1, b2, W, c) = _hill_arrays(stiffness, sin_coeff, cos2_coeff, Omega, damping)
    how = _resolve_method(method)
    if how == "solve_ivp":
        return _solve_ivp_monodromy(alpha, b1, b2, W, c).reshape((*shape, 2, 2))
    w0 = alpha - c * c  # x = exp(-c tau) y: y'' + (alpha - c^2 + ...) y = 0
    nsteps = _steps(w0, b1, b2, W, how)
    y11, y12, y21, y22 = _undamped(w0, b1, b2, W, nsteps, half=False, method=how)
    # (x, x') = exp(-c tau) S (y, y'), S = [[1, 0], [-c, 1]]:  M = exp(-cT) S M_y S^-1
    g = np.exp(-2.0 * math.pi * c / W)
    u = y11 + c * y12
    out = np.empty((alpha.size, 2, 2))
    out[:, 0, 0] = g * u
    out[:, 0, 1] = g * y12
    out[:, 1, 0] = g * (y21 + c * y22 - c * u)
    out[:, 1, 1] = g * (y22 - c * y12)
    return out.reshape((*shape, 2, 2))


@dataclass(frozen=True, slots=True, kw_only=True)
class _Discriminant:
    """P = h11 h22, Q = h12 h21 of the half-period map and the damping factor."""

    P: _FloatArray
    Q: _FloatArray
    c: _FloatArray
    T: _FloatArray
    nsteps: NDArray[np.int64]


def _discriminant(
    alpha: _FloatArray,
    b1: _FloatArray,
    b2: _FloatArray,
    W: _FloatArray,
    c: _FloatArray,
    method: str,
) -> _Discriminant:
    how = _resolve_method(method)
    T = 2.0 * math.pi / W
    w0 = alpha - c * c
    nsteps = _steps(w0, b1, b2, W, how)
    if how == "solve_ivp":
        M = _solve_ivp_monodromy(alpha, b1, b2, W, c)
        tr_y = (M[:, 0, 0] + M[:, 1, 1]) * np.exp(c * T)
        P, Q = (tr_y + 2.0) / 4.0, (tr_y - 2.0) / 4.0
    else:
        P, Q = _undamped(w0, b1, b2, W, nsteps, half=True, method=how)
    return _Discriminant(P=P, Q=Q, c=c, T=T, nsteps=nsteps)


def hill_trace(
    *,
    stiffness: ArrayLike,
    sin_coeff: ArrayLike,
    cos2_coeff: ArrayLike,
    Omega: ArrayLike,
    damping: ArrayLike = 0.0,
    method: Method = "auto",
) -> _FloatArray:
    r"""Return :math:`\operatorname{tr} M` of the damped Hill equation (half-period route).

    Same equation and parameters as `hill_monodromy`.  The quarter-period shift
    :math:`s = \tau - T/4` makes the coefficient even,
    :math:`w(s) = \alpha - c^2 + \beta_1\cos\Omega s - \beta_2\cos 2\Omega s`;
    then, with :math:`H` the map from s = 0 to s = T/2 of the undamped equation,
    :math:`\operatorname{tr}M = e^{-cT}\,2(h_{11}h_{22} + h_{12}h_{21})` [3]_, which
    costs half a period.

    Parameters
    ----------
    stiffness : array_like
        :math:`\alpha` (any sign, dimensionless).
    sin_coeff, cos2_coeff : array_like
        :math:`\beta_1` and :math:`\beta_2` (dimensionless, any sign); for
        Eq. (7) of [1]_, :math:`\varepsilon p_1` and :math:`\varepsilon p_2`.
    Omega : array_like
        :math:`\Omega` (> 0), the dimensionless excitation frequency; the period
        is :math:`T = 2\pi/\Omega`.
    damping : array_like, optional
        :math:`c` (>= 0), :math:`\varepsilon\mu` for Eq. (7); default 0.
    method : {"auto", "numba", "numpy", "solve_ivp"}, optional
        See `Method`.

    Returns
    -------
    ndarray
        The trace, with the broadcast shape of the inputs (which broadcast
        against each other).  The motion is
        stable where :math:`|\operatorname{tr} M| < 1 + e^{-2cT}`.

    Raises
    ------
    ValueError
        If an input is not finite or out of range, or `method` is unknown.
    """
    shape, (alpha, b1, b2, W, c) = _hill_arrays(stiffness, sin_coeff, cos2_coeff, Omega, damping)
    d = _discriminant(alpha, b1, b2, W, c, method)
    return np.asarray(2.0 * (d.P + d.Q) * np.exp(-d.c * d.T)).reshape(shape)


# ------------------------------------------------------------------------- Eq. (7)
def _eq7_arrays(osc: NondimensionalOscillator) -> tuple[tuple[int, ...], tuple[_FloatArray, ...]]:
    if not isinstance(osc, NondimensionalOscillator):
        raise TypeError(
            f"`oscillator` must be a NondimensionalOscillator; got {type(osc).__name__}. "
            "Build one with NondimensionalOscillator.from_system(system, pressure)."
        )
    e = np.asarray(osc.eps)
    return _hill_arrays(
        1.0, e * np.asarray(osc.p1), e * np.asarray(osc.p2), osc.Omega, e * np.asarray(osc.mu)
    )  # Eq. (7): alpha = 1, beta1 = eps p1, beta2 = eps p2, c = eps mu


def monodromy(oscillator: NondimensionalOscillator, *, method: Method = "auto") -> _FloatArray:
    r"""Return the monodromy matrix of the homogeneous Eq. (7) of [1]_ over one period.

    .. math::

        x'' + 2\varepsilon\mu x'
        + \left[1 + \varepsilon(p_1\sin\Omega\tau + p_2\cos 2\Omega\tau)\right]x = 0,
        \qquad M:\ (x, x')(0) \mapsto (x, x')(2\pi/\Omega).

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Coefficients of Eq. (7); array fields broadcast (the forcing f1, f2 is ignored).
    method : {"auto", "numba", "numpy", "solve_ivp"}, optional
        Backend (see `Method`); the default uses the compiled kernels.

    Returns
    -------
    ndarray, shape ``oscillator.shape + (2, 2)``
        State :math:`(x, dx/d\tau)`; :math:`\det M = e^{-2\varepsilon\mu T}` to rounding.

    Notes
    -----
    Sixth-order Magnus integration of the undamped equation for
    :math:`y = e^{\varepsilon\mu\tau}x` over the full period with the step rule of
    `steps_per_period`; the trace agrees with a DOP853 integration at rtol 1e-12 to
    better than 1e-9 of max(1, |tr M|) (``tests/test_floquet.py``).

    Examples
    --------
    >>> import numpy as np
    >>> from pamdyn import NondimensionalOscillator
    >>> osc = NondimensionalOscillator(eps=0.1, mu=0.02, p1=0.18, p2=0.001, f1=0.13,
    ...                                f2=-0.007, Omega=2.0)
    >>> M = monodromy(osc)
    >>> bool(np.isclose(np.linalg.det(M), np.exp(-2 * 0.1 * 0.02 * np.pi), rtol=1e-13))
    True
    """
    _, (alpha, b1, b2, W, c) = _eq7_arrays(oscillator)
    M = hill_monodromy(
        stiffness=alpha, sin_coeff=b1, cos2_coeff=b2, Omega=W, damping=c, method=method
    )
    return M.reshape((*oscillator.shape, 2, 2))


@dataclass(frozen=True, slots=True, kw_only=True)
class FloquetResult:
    r"""Floquet multipliers and stability of the homogeneous Eq. (7) of [1]_.

    All arrays have the broadcast shape of the oscillator's parameters (``shape``),
    with a trailing axis of 2 for the multipliers and exponents.

    Attributes
    ----------
    multipliers : ndarray of complex, shape (..., 2)
        Eigenvalues :math:`\rho` of the monodromy matrix, largest modulus first.
        A complex pair has :math:`|\rho| = e^{-\varepsilon\mu T}` exactly (it is
        normalised to that modulus, which it has up to rounding).
    trace : ndarray
        :math:`\operatorname{tr}M`.
    determinant : ndarray
        :math:`\det M = e^{-2\varepsilon\mu T}` (Liouville, exact).
    exponents : ndarray of complex, shape (..., 2)
        Floquet exponents :math:`\lambda = \ln\rho/T` per unit τ (principal
        logarithm; the imaginary part is defined modulo Ω).
    max_abs_multiplier : ndarray
        :math:`\max|\rho|`.
    stable : ndarray of bool
        ``max_abs_multiplier <= 1 + tolerance``.
    growth_rate : ndarray
        :math:`\ln\max|\rho|/T` in 1/τ: > 0 grows, < 0 decays.
    growth_rate_per_s : ndarray
        The same in 1/s, :math:`\omega_0\ln\max|\rho|/T`.
    multiplier_sign : ndarray of int8
        +1 where the multipliers are real and positive (tongues at
        :math:`\Omega \approx 2/n`, n even: solutions of period T), -1 where real and
        negative (n odd, period 2T), 0 for a complex pair (inside the unit circle).
    period : ndarray
        :math:`T = 2\pi/\Omega` in τ.
    steps_per_period : ndarray of int
        Magnus steps per period used (the trace route integrates half of them).
    oscillator : NondimensionalOscillator
        The input.
    tolerance : float
        Relative tolerance of the classification.
    method : str
        The backend that computed it.
    status : int
        0 if every point gave finite multipliers, 1 otherwise.
    message : str
        A plain-language summary.

    Notes
    -----
    **Boundary cases.**  A point is classified stable when
    :math:`\max|\rho| \le 1 + \text{tolerance}`, so a point on a transition curve
    (a multiplier on the unit circle, :math:`\mu = 0` or exactly at the threshold)
    counts as stable, although at an exact double multiplier :math:`\pm 1` the
    motion can grow linearly.  With damping, :math:`\max|\rho| - 1` is a smooth
    function across the boundary and the tolerance only absorbs rounding.  Without
    damping, :math:`|\rho| - 1 \approx \sqrt{|\operatorname{tr}M| - 2}` outside the
    elliptic region, so a trace error δ moves :math:`|\rho|` by about
    :math:`\sqrt\delta`; the default tolerance 1e-6 therefore classifies points
    within :math:`\sim10^{-12}` in trace of an undamped boundary as stable.
    """

    multipliers: NDArray[np.complex128]
    trace: _FloatArray
    determinant: _FloatArray
    exponents: NDArray[np.complex128]
    max_abs_multiplier: _FloatArray
    stable: NDArray[np.bool_]
    growth_rate: _FloatArray
    growth_rate_per_s: _FloatArray
    multiplier_sign: NDArray[np.int8]
    period: _FloatArray
    steps_per_period: NDArray[np.int64]
    oscillator: NondimensionalOscillator
    tolerance: float
    method: str
    status: int
    message: str

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the parameters."""
        return tuple(self.trace.shape)

    @property
    def success(self) -> bool:
        """True when every point gave finite multipliers."""
        return self.status == 0


def _multipliers(
    d: _Discriminant, method: str
) -> tuple[NDArray[np.complex128], _FloatArray, NDArray[np.complex128], NDArray[np.int8]]:
    r"""Multipliers, ln max|rho|, exponents and sign from P, Q (no cancellation).

    With :math:`S = P + Q = \operatorname{tr}M_y/2` and
    :math:`S^2 - 1 = 4PQ`: hyperbolic where PQ > 0, with
    :math:`|S| - 1 = 2\min(|P|, |Q|)` because :math:`P - Q = \det H = 1`;
    elliptic (a pair :math:`e^{\pm i\theta}`, normalised to modulus 1) otherwise.
    """
    if method == "numba":
        from pamdyn import _floquet_kernels

        kern: Any = _floquet_kernels
        out = kern.multipliers_from_products(d.P, d.Q, d.c, d.T)
        return tuple(np.asarray(a) for a in out)  # type: ignore[return-value]
    P, Q, c, T = d.P, d.Q, d.c, d.T
    S = P + Q
    PQ = P * Q
    hyper = PQ > 0.0
    root = np.sqrt(np.abs(PQ))
    decay = np.exp(-c * T)
    u = np.where(hyper, 2.0 * np.minimum(np.abs(P), np.abs(Q)) + 2.0 * root, 0.0)
    log_big = np.log1p(u)
    negative = hyper & (S < 0.0)
    sign = np.where(hyper, np.where(negative, -1, 1), 0).astype(np.int8)
    r = np.hypot(S, 2.0 * root)
    theta = np.where(hyper, np.where(negative, math.pi, 0.0), np.arctan2(2.0 * root, S))
    big = np.where(negative, -(1.0 + u), 1.0 + u)
    rho = np.empty((*P.shape, 2), dtype=np.complex128)
    rho.real[..., 0] = decay * np.where(hyper, big, S / r)
    rho.imag[..., 0] = np.where(hyper, 0.0, decay * 2.0 * root / r)
    rho.real[..., 1] = np.where(hyper, decay / big, decay * S / r)
    rho.imag[..., 1] = np.where(hyper, 0.0, -decay * 2.0 * root / r)
    exps = np.empty((*P.shape, 2), dtype=np.complex128)
    exps.real[..., 0] = log_big / T - c
    exps.imag[..., 0] = theta / T
    exps.real[..., 1] = -log_big / T - c
    exps.imag[..., 1] = np.where(hyper, theta, -theta) / T
    return rho, log_big - c * T, exps, sign


def floquet_analysis(
    oscillator: NondimensionalOscillator,
    *,
    rtol: float = DEFAULT_STABILITY_RTOL,
    method: Method = "auto",
) -> FloquetResult:
    r"""Floquet multipliers, exponents and stability of the homogeneous Eq. (7) of [1]_.

    .. math::

        \rho_{1,2} = \tfrac12\operatorname{tr}M
        \pm\sqrt{\tfrac14(\operatorname{tr}M)^2 - \det M},\qquad
        \det M = e^{-2\varepsilon\mu T},\qquad \lambda = \frac{\ln\rho}{T}.

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Coefficients of Eq. (7) (forcing ignored); array fields broadcast, so a whole
        stability chart is one call.
    rtol : float, optional
        Relative tolerance of the classification: stable where
        :math:`\max|\rho| \le 1 + \text{rtol}` (see `FloquetResult`, Notes).
        Default `DEFAULT_STABILITY_RTOL` (1e-6).
    method : {"auto", "numba", "numpy", "solve_ivp"}, optional
        Backend (see `Method`).

    Returns
    -------
    FloquetResult
        Multipliers, exponents, stability and growth rates (1/τ and 1/s).

    Raises
    ------
    ValueError
        If `rtol` is negative or not finite, or `method` is unknown.

    Notes
    -----
    The multipliers come from the trace, computed over half a period (see
    `hill_trace`), and the exact determinant; the distances :math:`\operatorname{tr}
    \mp 2` are formed from products of the half-period map without cancellation, so
    growth rates just inside a tongue keep their relative accuracy.

    Examples
    --------
    >>> from pamdyn import PAMSystem, NondimensionalOscillator
    >>> system = PAMSystem.from_paper()
    >>> p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=2.0)
    >>> r = floquet_analysis(NondimensionalOscillator.from_system(system, p))
    >>> bool(r.stable), round(float(r.growth_rate_per_s), 4)  # 1/s: principal tongue
    (False, 0.0955)
    """
    tol = float(_validate.nonnegative("rtol", rtol))
    how = _resolve_method(method)
    shape, (alpha, b1, b2, W, c) = _eq7_arrays(oscillator)
    d = _discriminant(alpha, b1, b2, W, c, how)
    rho, log_max, exps, sign = _multipliers(d, how)
    trace = 2.0 * (d.P + d.Q) * np.exp(-c * d.T)
    max_abs = np.exp(log_max)
    finite = np.isfinite(log_max) & np.isfinite(trace)
    stable = max_abs <= 1.0 + tol
    w0 = np.broadcast_to(np.asarray(oscillator.omega0, dtype=np.float64), shape).reshape(-1)
    growth = log_max / d.T
    n_bad = int(np.count_nonzero(~finite))
    n_unstable = int(np.count_nonzero(~stable & finite))
    message = (
        f"{stable.size - n_unstable - n_bad} of {stable.size} points stable "
        f"(max|rho| <= 1 + {tol:g}); {n_unstable} unstable"
        + (f"; {n_bad} gave non-finite multipliers (overflow)" if n_bad else "")
        + "."
    )

    def sh(a: np.ndarray, extra: tuple[int, ...] = ()) -> np.ndarray:
        out = np.asarray(a).reshape((*shape, *extra))
        out.setflags(write=False)
        return out

    return FloquetResult(
        multipliers=sh(rho, (2,)),
        trace=sh(trace),
        determinant=sh(np.exp(-2.0 * c * d.T)),  # Liouville
        exponents=sh(exps, (2,)),
        max_abs_multiplier=sh(max_abs),
        stable=sh(stable),
        growth_rate=sh(growth),
        growth_rate_per_s=sh(growth * w0),
        multiplier_sign=sh(sign),
        period=sh(d.T),
        steps_per_period=sh(d.nsteps),
        oscillator=oscillator,
        tolerance=tol,
        method=how,
        status=0 if n_bad == 0 else 1,
        message=message,
    )
