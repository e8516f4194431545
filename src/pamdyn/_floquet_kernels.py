r"""Numba kernels for the Floquet analysis of Hill's equation (imported lazily).

The kernels integrate the undamped Hill equation

.. math::

    y'' + w(\tau)\,y = 0,\qquad
    w(\tau) = w_0 + \beta_1\sin\Omega\tau + \beta_2\cos 2\Omega\tau,

with the sixth-order Magnus method of Blanes, Casas & Ros (three Gauss-Legendre
nodes per step) and the exact exponential of the traceless 2x2 Magnus exponent,
so every step matrix has determinant 1 to rounding.  They are the compiled twins
of the numpy functions in `pamdyn.floquet` (same nodes, same formulas, same
number of steps), which test them.

Points arrive as flat arrays with a permutation ``order`` (from `chunk_plan`)
that makes points with the same number of steps contiguous, cut into chunks
(``starts``) that never mix step counts; each chunk copies its points into local
arrays.  In
a chunk, all points share the step nodes in units of the period, so the cosine
and sine tables are computed once per step for the whole chunk; the inner loop
runs over the points of the chunk (structure of arrays) and vectorises.  Chunks
run in parallel (``prange``).

This module is private: use `pamdyn.floquet`.  It imports numba at load, so
`pamdyn.floquet` imports it only inside functions.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pamdyn.floquet import _CC, _K1, _K2, _K3, _K4, _K5, _K6, _NODES, _SC

# The Magnus constants are those of the numpy twin, so both paths share them:
# Gauss-Legendre nodes (fractions of the step), the coefficients K1..K6 of the
# exponent and the Horner coefficients of C(d) = sum d^k/(2k)! (cos/cosh) and
# S(d) = sum d^k/(2k+1)! (sinc/sinhc), k = 0..8: exact to rounding for |d| <= 0.25
# (first neglected term 0.25^9/18! < 1e-21).  pamdyn.floquet guarantees
# |d| <= 0.25 via the step size.  Numba freezes them into the cached machine
# code, and its cache does not see edits to pamdyn.floquet: after changing them
# there, delete this module's __pycache__ entries.
_C1, _, _C3 = _NODES


@nb.njit(inline="always", cache=True, fastmath={"contract"}, error_model="numpy")
def _step(
    w1: float, w2: float, w3: float, h: float
) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """Return the sixth-order Magnus step matrix exp(Omega6) for y'' + w y = 0."""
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
    dd = a * a + b * c  # exponent squared = dd * I
    C = _CC[8]
    S = _SC[8]
    C = C * dd + _CC[7]
    S = S * dd + _SC[7]
    C = C * dd + _CC[6]
    S = S * dd + _SC[6]
    C = C * dd + _CC[5]
    S = S * dd + _SC[5]
    C = C * dd + _CC[4]
    S = S * dd + _SC[4]
    C = C * dd + _CC[3]
    S = S * dd + _SC[3]
    C = C * dd + _CC[2]
    S = S * dd + _SC[2]
    C = C * dd + _CC[1]
    S = S * dd + _SC[1]
    C = C * dd + _CC[0]
    S = S * dd + _SC[0]
    return C + S * a, S * b, S * c, C - S * a


@nb.njit(inline="always", cache=True, fastmath={"contract"}, error_model="numpy")
def _chunk_map(
    w0: np.ndarray,
    b1: np.ndarray,
    b2: np.ndarray,
    Omega: np.ndarray,
    nsteps: np.ndarray,
    order: np.ndarray,
    lo: int,
    hi: int,
    half: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    r"""Return the entries (h11, h12, h21, h22) of the step product of one chunk.

    Points ``order[lo:hi]`` share the step count ``N``.  With `half`, the map
    over half a period of the even-shifted coefficient :math:`w_0 + \beta_1\cos t
    - \beta_2\cos 2t`; otherwise over the full period of :math:`w_0 + \beta_1\sin t
    + \beta_2\cos 2t` (:math:`t = \Omega\tau`).
    """
    m = hi - lo
    N = nsteps[order[lo]]
    span = math.pi if half else 2.0 * math.pi
    # Sign of the cos 2t term: the quarter-period shift flips it (exact in IEEE).
    sgn = -1.0 if half else 1.0
    lw0 = np.empty(m)
    lb1 = np.empty(m)
    lb2 = np.empty(m)
    hs = np.empty(m)
    for k in range(m):
        i = order[lo + k]
        lw0[k] = w0[i]
        lb1[k] = b1[i]
        lb2[k] = b2[i]
        hs[k] = span / (Omega[i] * N)
    h11 = np.ones(m)
    h12 = np.zeros(m)
    h21 = np.zeros(m)
    h22 = np.ones(m)
    for j in range(N):
        t1 = span * (j + _C1) / N
        t2 = span * (j + 0.5) / N
        t3 = span * (j + _C3) / N
        if half:
            a1 = math.cos(t1)
            a2 = math.cos(t2)
            a3 = math.cos(t3)
        else:
            a1 = math.sin(t1)
            a2 = math.sin(t2)
            a3 = math.sin(t3)
        c1 = sgn * math.cos(2.0 * t1)
        c2 = sgn * math.cos(2.0 * t2)
        c3 = sgn * math.cos(2.0 * t3)
        for k in range(m):
            w1 = lw0[k] + lb1[k] * a1 + lb2[k] * c1
            w2 = lw0[k] + lb1[k] * a2 + lb2[k] * c2
            w3 = lw0[k] + lb1[k] * a3 + lb2[k] * c3
            e11, e12, e21, e22 = _step(w1, w2, w3, hs[k])
            x11 = e11 * h11[k] + e12 * h21[k]
            x12 = e11 * h12[k] + e12 * h22[k]
            x21 = e21 * h11[k] + e22 * h21[k]
            x22 = e21 * h12[k] + e22 * h22[k]
            h11[k] = x11
            h12[k] = x12
            h21[k] = x21
            h22[k] = x22
    return h11, h12, h21, h22


@nb.njit(parallel=True, cache=True, fastmath={"contract"}, error_model="numpy")
def half_period_products(
    w0: np.ndarray,
    b1: np.ndarray,
    b2: np.ndarray,
    Omega: np.ndarray,
    nsteps: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    r"""Return :math:`P = h_{11}h_{22}` and :math:`Q = h_{12}h_{21}` of the half-period map.

    The equation is shifted by a quarter period, :math:`s = \tau - T/4`, which
    makes its coefficient even, :math:`w(s) = w_0 + \beta_1\cos\Omega s
    - \beta_2\cos 2\Omega s`; ``H`` maps the state at s = 0 to s = T/2 in
    ``nsteps`` steps, and the trace of the monodromy matrix is 2(P + Q).
    """
    n = w0.size
    P = np.empty(n)
    Q = np.empty(n)
    for ci in nb.prange(starts.size - 1):
        lo = starts[ci]
        hi = starts[ci + 1]
        h11, h12, h21, h22 = _chunk_map(w0, b1, b2, Omega, nsteps, order, lo, hi, True)
        for k in range(hi - lo):
            P[order[lo + k]] = h11[k] * h22[k]
            Q[order[lo + k]] = h12[k] * h21[k]
    return P, Q


@nb.njit(parallel=True, cache=True, fastmath={"contract"}, error_model="numpy")
def full_period_monodromy(
    w0: np.ndarray,
    b1: np.ndarray,
    b2: np.ndarray,
    Omega: np.ndarray,
    nsteps: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
) -> np.ndarray:  # pragma: no cover - compiled
    """Return the (n, 4) entries (m11, m12, m21, m22) of the monodromy over [0, T]."""
    n = w0.size
    out = np.empty((n, 4))
    for ci in nb.prange(starts.size - 1):
        lo = starts[ci]
        hi = starts[ci + 1]
        h11, h12, h21, h22 = _chunk_map(w0, b1, b2, Omega, nsteps, order, lo, hi, False)
        for k in range(hi - lo):
            i = order[lo + k]
            out[i, 0] = h11[k]
            out[i, 1] = h12[k]
            out[i, 2] = h21[k]
            out[i, 3] = h22[k]
    return out


@nb.njit(inline="always", cache=True, fastmath={"contract"}, error_model="numpy")
def _multiplier_point(
    p: float,
    q: float,
    c: float,
    T: float,
    i: int,
    rho: np.ndarray,
    exps: np.ndarray,
    log_max: np.ndarray,
    sign: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Write the multipliers, exponents, ln max|rho| and sign of point i (see floquet)."""
    s = p + q
    pq = p * q
    root = math.sqrt(abs(pq))
    decay = math.exp(-c * T)
    if pq > 0.0:
        u = 2.0 * min(abs(p), abs(q)) + 2.0 * root
        lb = math.log1p(u)
        if s < 0.0:
            big = -(1.0 + u)
            theta = math.pi
            sign[i] = -1
        else:
            big = 1.0 + u
            theta = 0.0
            sign[i] = 1
        rho[i, 0] = complex(decay * big, 0.0)
        rho[i, 1] = complex(decay / big, 0.0)
        exps[i, 0] = complex(lb / T - c, theta / T)
        exps[i, 1] = complex(-lb / T - c, theta / T)
    else:
        lb = 0.0
        r = math.hypot(s, 2.0 * root)
        cs = s / r
        sn = 2.0 * root / r
        theta = math.atan2(2.0 * root, s)
        sign[i] = 0
        rho[i, 0] = complex(decay * cs, decay * sn)
        rho[i, 1] = complex(decay * cs, -decay * sn)
        exps[i, 0] = complex(-c, theta / T)
        exps[i, 1] = complex(-c, -theta / T)
    log_max[i] = lb - c * T


@nb.njit(parallel=True, cache=True, fastmath={"contract"}, error_model="numpy")
def multipliers_from_products(
    P: np.ndarray, Q: np.ndarray, c: np.ndarray, T: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """Return multipliers, ln max|rho|, exponents and sign (twin of floquet._multipliers)."""
    n = P.size
    rho = np.empty((n, 2), dtype=np.complex128)
    exps = np.empty((n, 2), dtype=np.complex128)
    log_max = np.empty(n)
    sign = np.empty(n, dtype=np.int8)
    for i in nb.prange(n):
        _multiplier_point(P[i], Q[i], c[i], T[i], i, rho, exps, log_max, sign)
    return rho, log_max, exps, sign


@nb.njit(parallel=True, cache=True, error_model="numpy")
def steps_per_period(
    w0: np.ndarray,
    b1: np.ndarray,
    b2: np.ndarray,
    Omega: np.ndarray,
    kappa: float,
    omega_weight: float,
    modulation_ref: float,
    max_phase_sq: float,
    growth_nodes: int,
    growth_cap: float,
) -> np.ndarray:  # pragma: no cover - compiled
    """Return steps per period (even, on the ladder): twin of `floquet.steps_per_period`."""
    n = w0.size
    out = np.empty(n, dtype=np.int64)
    for i in nb.prange(n):
        a0 = abs(w0[i])
        beta = abs(b1[i]) + abs(b2[i])
        w = a0 + beta
        W = Omega[i]
        relative = beta / max(a0, 1.0)
        gain = (modulation_ref / max(relative, 1e-300)) ** (1.0 / 3.0)
        gain = min(max(gain, 1.0), 2.0)
        mix = (abs(b1[i]) + 2.0 * abs(b2[i])) / beta if beta > 0.0 else 1.0
        h = kappa * gain / (math.sqrt(w) + omega_weight * mix * W)
        h = min(h, math.sqrt(max_phase_sq) / math.sqrt(max(w, 1e-300)))
        if w0[i] - beta < 0.0:
            G = 0.0
            for k in range(growth_nodes):
                t = (k + 0.5) * (math.pi / growth_nodes)
                ws = w0[i] + b1[i] * math.cos(t) - b2[i] * math.cos(2.0 * t)
                G += math.sqrt(max(-ws, 0.0))
            G = G / growth_nodes * (math.pi / W)
            h *= math.exp(-min(G, growth_cap) / 6.0)
        half = max(math.ceil(math.pi / (W * h)), 2.0)
        m = np.int64(half)
        shift = 0
        while (m >> (shift + 5)) > 0:
            shift += 1
        unit = np.int64(1) << shift
        out[i] = 2 * (-(-m // unit) * unit)
    return out


@nb.njit(cache=True)
def chunk_plan(steps: np.ndarray, chunk: int) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover
    """Sort points by step count (counting sort) and cut chunks that never mix counts."""
    n = steps.size
    top = 0
    for i in range(n):
        top = max(top, steps[i])
    counts = np.zeros(top + 2, dtype=np.int64)
    for i in range(n):
        counts[steps[i] + 1] += 1
    for v in range(1, top + 2):
        counts[v] += counts[v - 1]
    order = np.empty(n, dtype=np.int64)
    fill = counts[:-1].copy()
    for i in range(n):
        s = steps[i]
        order[fill[s]] = i
        fill[s] += 1
    nchunks = 0
    for v in range(top + 1):
        size = counts[v + 1] - counts[v]
        nchunks += (size + chunk - 1) // chunk
    starts = np.empty(nchunks + 1, dtype=np.int64)
    j = 0
    for v in range(top + 1):
        lo = counts[v]
        hi = counts[v + 1]
        while lo < hi:
            starts[j] = lo
            j += 1
            lo += chunk
    starts[nchunks] = n
    return order, starts
