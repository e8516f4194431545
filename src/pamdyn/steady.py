r"""Exact periodic steady state of Eq. (7) of [1]_ by harmonic balance.

Eq. (7) is *linear* in :math:`x` with :math:`T`-periodic coefficients,
:math:`T = 2\pi/\Omega`:

.. math::

    \ddot x + 2\zeta\dot x + \left[1 + a\sin\Omega\tau + b\cos 2\Omega\tau\right]x
    = F_0 + F_1\sin\Omega\tau,
    \qquad \zeta = \varepsilon\mu,\ a = \varepsilon p_1,\ b = \varepsilon p_2,\
    F_0 = \varepsilon f_1,\ F_1 = \varepsilon f_2 .

Where the trivial state of the homogeneous equation is asymptotically stable
(all Floquet multipliers inside the unit circle) every motion tends to the
unique :math:`T`-periodic solution.  Writing it as
:math:`x = \sum_{k=-N}^{N} c_k e^{ik\Omega\tau}` with :math:`c_{-k} = \bar c_k`
and balancing each harmonic gives the banded (pentadiagonal) linear system

.. math::

    \left(1 - k^2\Omega^2 + 2i\zeta k\Omega\right)c_k
    + \frac{a}{2i}\left(c_{k-1} - c_{k+1}\right)
    + \frac{b}{2}\left(c_{k-2} + c_{k+2}\right)
    = F_0\,\delta_{k,0} + \frac{F_1}{2i}\left(\delta_{k,1} - \delta_{k,-1}\right),

which is solved for all parameter sets at once with numpy's batched `solve`.
The truncation order is chosen automatically: :math:`N` is doubled until the
change of the solution meets the tolerance (see `periodic_steady_state` and
``docs/theory/steady.md``).  The result is exact up to that stated tolerance —
it is not an :math:`O(\varepsilon)` approximation.

Stability of the trivial state comes from `pamdyn.floquet.floquet_analysis`;
where it is unstable no steady state exists and the result carries NaN and a
status saying so.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (2), (4)-(7).
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pamdyn import _validate
from pamdyn.metrics import fourier_extrema, fourier_series
from pamdyn.oscillator import NondimensionalOscillator
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import PAMSystem

__all__ = [
    "DEFAULT_TOLERANCE",
    "LINEAR_RANGE_FRACTION",
    "STATUS_MESSAGES",
    "STATUS_NOT_CONVERGED",
    "STATUS_OK",
    "STATUS_SINGULAR",
    "STATUS_UNCHECKED",
    "STATUS_UNSTABLE",
    "ShootingSteadyState",
    "SteadyState",
    "harmonic_balance",
    "periodic_steady_state",
    "shooting_steady_state",
    "steady_state_physical",
]

_FloatArray = NDArray[np.float64]
_ComplexArray = NDArray[np.complex128]
_BoolArray = NDArray[np.bool_]
_IntArray = NDArray[np.int64]

#: Default relative tolerance on the mean and on the amplitude.
DEFAULT_TOLERANCE = 1e-10

#: A steady swing (max - min) larger than this fraction of the muscle length
#: :math:`l_{max}` leaves the range where the force law of Eq. (2), linear in
#: :math:`x/l_{max}`, is plausible (see ``docs/theory/steady.md``).
LINEAR_RANGE_FRACTION = 0.1

#: Converged, and the trivial state is stable (Floquet): an exact steady state.
STATUS_OK = 0
#: The trivial state is unstable (a Floquet multiplier outside the unit circle):
#: the motion grows, there is no steady state; values are NaN.
STATUS_UNSTABLE = 1
#: `max_harmonics` was reached before the tolerance was met; values are the best
#: estimate.
STATUS_NOT_CONVERGED = 2
#: The harmonic-balance system is singular (a Floquet multiplier at +1, on the
#: boundary of a T-periodic instability tongue); values are NaN.
STATUS_SINGULAR = 3
#: Converged, but stability was not checked (``check_stability=False`` or
#: `pamdyn.floquet` unavailable).
STATUS_UNCHECKED = 4

#: One-line explanation of each status code.
STATUS_MESSAGES = {
    STATUS_OK: "converged; trivial state stable (Floquet): exact periodic steady state",
    STATUS_UNSTABLE: "trivial state unstable (Floquet multiplier outside the unit circle): "
    "the motion grows, there is no periodic steady state",
    STATUS_NOT_CONVERGED: "harmonic balance did not reach the tolerance within max_harmonics",
    STATUS_SINGULAR: "harmonic-balance system singular: a Floquet multiplier at +1 "
    "(boundary of an instability tongue)",
    STATUS_UNCHECKED: "converged; stability NOT checked",
}

_ROUNDOFF_FLOOR = 256.0 * np.finfo(np.float64).eps


# ------------------------------------------------------------------------ the linear core
def _bands(
    zeta: _FloatArray, a: _FloatArray, b: _FloatArray, W: _FloatArray, N: int
) -> tuple[_ComplexArray, _ComplexArray, _ComplexArray, _ComplexArray]:
    """Bands of the HB matrix: diagonal (n, B) and constant sub/super diagonals (B,)."""
    k = np.arange(-N, N + 1, dtype=np.float64)
    kW = k[:, None] * W[None, :]
    d = (1.0 - kW**2) + 2j * zeta[None, :] * kW  # x'' + 2 zeta x' + x, Eq. (7)
    lo1 = -0.5j * a  # (a/2i) c_{k-1}: the p1 sin term
    up1 = 0.5j * a  # -(a/2i) c_{k+1}
    off2 = (0.5 * b).astype(np.complex128)  # (b/2) c_{k+-2}: the p2 cos 2 term
    return d, lo1.astype(np.complex128), up1.astype(np.complex128), off2


def _rhs(F0: _FloatArray, F1: _FloatArray, N: int) -> _ComplexArray:
    r = np.zeros((2 * N + 1, F0.shape[0]), dtype=np.complex128)
    r[N] = F0  # eps f1
    r[N + 1] = -0.5j * F1  # eps f2 sin = eps f2 (e^{i} - e^{-i}) / 2i
    r[N - 1] = 0.5j * F1
    return r


def _band_matvec(
    d: _ComplexArray,
    lo1: _ComplexArray,
    up1: _ComplexArray,
    off2: _ComplexArray,
    c: _ComplexArray,
) -> _ComplexArray:
    """Product of the pentadiagonal HB matrix with c (shape (n, B))."""
    out = d * c
    out[1:] += lo1 * c[:-1]
    out[:-1] += up1 * c[1:]
    out[2:] += off2 * c[:-2]
    out[:-2] += off2 * c[2:]
    return out


def _band_factor(
    d: _ComplexArray, lo1: _ComplexArray, up1: _ComplexArray, off2: _ComplexArray
) -> tuple[_ComplexArray, _ComplexArray, _ComplexArray, _ComplexArray]:
    """LU factors of the pentadiagonal HB matrix without pivoting, batched over columns.

    Rows are eliminated from k = -N upwards: the outer harmonics have dominant
    diagonals (k^2 Omega^2 >> 1), so pivot growth stays small; the solution is
    checked by its residual in `_hill_solve`, with a pivoted dense fallback.
    """
    n = d.shape[0]
    u0 = np.empty_like(d)
    u1 = np.empty_like(d)
    m1 = np.zeros_like(d)
    m2 = np.zeros_like(d)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for j in range(n):
            dj = d[j]
            e1 = lo1
            f1 = up1
            if j >= 2:
                m2[j] = off2 / u0[j - 2]
                e1 = e1 - m2[j] * u1[j - 2]
                dj = dj - m2[j] * off2
            if j >= 1:
                m1[j] = e1 / u0[j - 1]
                dj = dj - m1[j] * u1[j - 1]
                f1 = f1 - m1[j] * off2
            u0[j] = dj
            u1[j] = f1
    return u0, u1, m1, m2


def _band_substitute(
    factors: tuple[_ComplexArray, _ComplexArray, _ComplexArray, _ComplexArray],
    off2: _ComplexArray,
    r: _ComplexArray,
) -> _ComplexArray:
    """Forward and back substitution with the factors of `_band_factor`."""
    u0, u1, m1, m2 = factors
    n = u0.shape[0]
    y = r.copy()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for j in range(1, n):
            y[j] -= m1[j] * y[j - 1]
            if j >= 2:
                y[j] -= m2[j] * y[j - 2]
        c = np.empty_like(r)
        c[n - 1] = y[n - 1] / u0[n - 1]
        if n >= 2:
            c[n - 2] = (y[n - 2] - u1[n - 2] * c[n - 1]) / u0[n - 2]
        for j in range(n - 3, -1, -1):
            c[j] = (y[j] - u1[j] * c[j + 1] - off2 * c[j + 2]) / u0[j]
    return c


def _hill_solve(params: tuple[_FloatArray, ...], N: int) -> tuple[_ComplexArray, _BoolArray]:
    """Solve the truncated HB system for 1-d parameter arrays; return c_0..c_N, singular.

    A batched banded elimination, one step of iterative refinement, and a
    check of the backward error; points that fail the check are re-solved by
    LAPACK's pivoted dense solver.
    """
    zeta, a, b, F0, F1, W = params
    d, lo1, up1, off2 = _bands(zeta, a, b, W, N)
    r = _rhs(F0, F1, N)
    factors = _band_factor(d, lo1, up1, off2)
    c = _band_substitute(factors, off2, r)
    with np.errstate(invalid="ignore", over="ignore"):
        res = r - _band_matvec(d, lo1, up1, off2, c)
        c = c + _band_substitute(factors, off2, res)  # iterative refinement
        res = r - _band_matvec(d, lo1, up1, off2, c)
        scale = (np.abs(d) + 2.0 * (np.abs(a) + np.abs(b))[None, :]) * np.abs(c)
        backward = np.max(np.abs(res), axis=0) / (
            np.max(scale, axis=0) + np.max(np.abs(r), axis=0) + 1e-300
        )
    bad = ~(backward <= 1e-14)
    singular = np.zeros(W.shape[0], dtype=bool)
    for j in np.flatnonzero(bad):  # rare: small pivots; LAPACK with partial pivoting
        n = 2 * N + 1
        A = np.diag(d[:, j])
        A += np.diag(np.full(n - 1, lo1[j]), -1) + np.diag(np.full(n - 1, up1[j]), 1)
        A += np.diag(np.full(n - 2, off2[j]), -2) + np.diag(np.full(n - 2, off2[j]), 2)
        try:
            c[:, j] = np.linalg.solve(A, r[:, j])
        except np.linalg.LinAlgError:
            c[:, j] = np.nan
            singular[j] = True
    singular |= ~np.all(np.isfinite(c), axis=0)
    return np.ascontiguousarray(c[N:].T), singular


def _flat_parameters(osc: NondimensionalOscillator) -> tuple[_FloatArray, ...]:
    shape = osc.shape
    e = np.asarray(osc.eps)

    def flat(v: Any) -> _FloatArray:
        return np.broadcast_to(np.asarray(v, dtype=np.float64), shape).reshape(-1).copy()

    return (
        flat(e * np.asarray(osc.mu)),
        flat(e * np.asarray(osc.p1)),
        flat(e * np.asarray(osc.p2)),
        flat(e * np.asarray(osc.f1)),
        flat(e * np.asarray(osc.f2)),
        flat(osc.Omega),
    )


def harmonic_balance(oscillator: NondimensionalOscillator, n_harmonics: int) -> _ComplexArray:
    r"""Solve the harmonic-balance system of Eq. (7) of [1]_ at a fixed truncation.

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Coefficients of Eq. (7); arrays broadcast.
    n_harmonics : int
        Truncation order :math:`N` (>= 2); harmonics :math:`-N \dots N` are kept.

    Returns
    -------
    ndarray of complex, shape ``oscillator.shape + (N + 1,)``
        :math:`c_0 \dots c_N` of :math:`x = \sum c_k e^{ik\Omega\tau}` in units of
        the length scale; NaN where the system is singular.

    Notes
    -----
    No stability check and no convergence check: use `periodic_steady_state`.

    Examples
    --------
    >>> osc = NondimensionalOscillator(eps=0.1, mu=0.1, p1=0.0, p2=0.0, f1=1.0,
    ...                                f2=1.0, Omega=0.5)
    >>> c = harmonic_balance(osc, 4)
    >>> float(c[0].real), round(float(abs(2 * c[1])), 12)  # eps f1, eps f2/|1 - W^2 + i W/10|
    (0.1, 0.133321483061)
    """
    N = int(n_harmonics)
    if N < 2:
        raise ValueError(f"`n_harmonics` must be >= 2; got {n_harmonics!r}.")
    params = _flat_parameters(oscillator)
    c, _ = _hill_solve(params, N)
    return np.asarray(c.reshape((*oscillator.shape, N + 1)))


def _converged(
    c_lo: _ComplexArray, c_hi: _ComplexArray, tol: float
) -> tuple[_BoolArray, _FloatArray]:
    """Doubling test: the change in mean and oscillating part relative to each."""
    K_lo = c_lo.shape[-1]
    diff = c_hi.copy()
    diff[:, :K_lo] -= c_lo
    d_mean = np.abs(diff[:, 0])
    d_osc = 2.0 * np.sum(np.abs(diff[:, 1:]), axis=-1)  # bounds the sup-norm change
    mean = np.abs(c_hi[:, 0].real)
    rms = np.sqrt(2.0 * np.sum(np.abs(c_hi[:, 1:]) ** 2, axis=-1))  # amplitude >= rms / 2
    total = mean + 2.0 * np.sum(np.abs(c_hi[:, 1:]), axis=-1)
    floor = _ROUNDOFF_FLOOR * total
    ok = (d_mean <= tol * mean + floor) & (d_osc <= tol * 0.5 * rms + floor)
    with np.errstate(divide="ignore", invalid="ignore"):
        err = np.maximum(
            np.where(mean > 0, d_mean / mean, 0.0), np.where(rms > 0, d_osc / (0.5 * rms), 0.0)
        )
    return ok, err


def _initial_order(W: _FloatArray, a: _FloatArray, b: _FloatArray) -> _IntArray:
    """Return a starting truncation, a power of two, from the frequency and coupling."""
    # Harmonics decay once k W >> 1; below that, more are needed at small W and
    # strong coupling.  The doubling test decides; this only saves work.
    need = np.maximum(4.0, (2.5 + 20.0 * (np.abs(a) + np.abs(b))) / W)
    return np.asarray(2 ** np.ceil(np.log2(need)), dtype=np.int64)


def _solve_converged(
    params: tuple[_FloatArray, ...], tol: float, max_harmonics: int
) -> tuple[list[tuple[NDArray[np.intp], _ComplexArray]], _IntArray, _IntArray, _FloatArray]:
    """Doubling loop, grouped by starting order; returns per-group coefficients."""
    a, b, W = params[1], params[2], params[5]
    size = W.shape[0]
    N0 = np.minimum(_initial_order(W, a, b), max(2, max_harmonics // 2))
    status = np.full(size, STATUS_OK, dtype=np.int64)
    n_used = np.zeros(size, dtype=np.int64)
    err = np.zeros(size)
    groups: list[tuple[NDArray[np.intp], _ComplexArray]] = []
    for start in np.unique(N0):
        active = np.flatnonzero(start == N0)
        N = int(start)
        c_lo, sing = _hill_solve(tuple(p[active] for p in params), N)
        while active.size:
            sub = tuple(p[active] for p in params)
            N2 = min(2 * N, max_harmonics)
            c_hi, sing2 = _hill_solve(sub, N2)
            sing = sing | sing2
            ok, e = _converged(c_lo, c_hi, tol)
            last = max_harmonics <= N2
            done = ok | sing | last
            idx = active[done]
            status[idx] = np.where(sing[done], STATUS_SINGULAR, status[idx])
            status[idx] = np.where(~sing[done] & ~ok[done], STATUS_NOT_CONVERGED, status[idx])
            n_used[idx] = N2
            err[idx] = e[done]
            groups.append((idx, c_hi[done]))
            keep = ~done
            active, c_lo, sing, N = active[keep], c_hi[keep], sing[keep], N2
    return groups, status, n_used, err


# --------------------------------------------------------------------------- stability
def _stability(
    osc: NondimensionalOscillator, check: bool
) -> tuple[_BoolArray | None, _FloatArray | None, str]:
    """Floquet verdict from `pamdyn.floquet` (imported lazily), or None if unavailable."""
    if not check:
        return None, None, "stability not checked (check_stability=False)"
    if importlib.util.find_spec("pamdyn.floquet") is None:
        return None, None, "stability not checked: pamdyn.floquet is not available"
    from pamdyn import floquet

    result = floquet.floquet_analysis(osc)
    stable = np.broadcast_to(np.asarray(result.stable, dtype=bool), osc.shape).reshape(-1)
    mult = getattr(result, "max_abs_multiplier", None)
    m = (
        None
        if mult is None
        else np.broadcast_to(np.asarray(mult, dtype=np.float64), osc.shape).reshape(-1)
    )
    return stable.copy(), None if m is None else m.copy(), "stability from Floquet analysis"


# ------------------------------------------------------------------------------ result
@dataclass(frozen=True, slots=True, kw_only=True)
class SteadyState:
    r"""The exact periodic steady state of Eq. (7) of [1]_, with its inputs and status.

    Nondimensional values are in units of the length scale :math:`L` (the x of
    Eq. 7); the ``*_mm`` properties give millimetres.  Arrays have the shape of
    the oscillator's parameters, ``shape``.

    Attributes
    ----------
    oscillator : NondimensionalOscillator
        The inputs.
    harmonics : ndarray of complex, shape ``shape + (K + 1,)``
        :math:`c_0 \dots c_K` of :math:`x = c_0 + 2\,\mathrm{Re}\sum c_k e^{ik\Omega\tau}`
        (zero-padded beyond each point's own `n_harmonics`; NaN where unstable).
    n_harmonics : ndarray of int
        Truncation order :math:`N` used at each point.
    error_estimate : ndarray
        Relative change of mean/amplitude at the last doubling (an upper
        estimate of the error of the returned values).
    mean, amplitude, peak_to_peak, maximum, minimum : ndarray
        Time average, :math:`(\max-\min)/2`, :math:`\max-\min` and the extremes
        over one period, nondimensional; NaN where there is no steady state.
    phase_max, phase_min : ndarray
        :math:`\Omega\tau \bmod 2\pi` at the extremes.
    status : ndarray of int
        Per point: `STATUS_OK`, `STATUS_UNSTABLE`, `STATUS_NOT_CONVERGED`,
        `STATUS_SINGULAR` or `STATUS_UNCHECKED` (see `STATUS_MESSAGES`).
    message : str
        A summary of the statuses and of the validity flags.
    stable : ndarray of bool or None
        Floquet verdict on the trivial state (None if not checked).
    max_abs_multiplier : ndarray or None
        Largest Floquet multiplier modulus, if the Floquet analysis gave it.
    tol, max_harmonics : float, int
        The options used.
    system, pressure : PAMSystem or None, HarmonicPressure or None
        Physical inputs, when built by `steady_state_physical`.
    lmax : ndarray or None
        Muscle length in m used by the validity flags (None if not known).
    linear_fraction : float
        The swing fraction of :math:`l_{max}` beyond which the linear force law
        is flagged.
    swing_exceeds_lmax, negative_pressure, beyond_linear_range : ndarray of bool or None
        Validity flags (None where the physical input needed is unknown):
        peak-to-peak swing above :math:`l_{max}`; :math:`P_0 > P_m` so that P(t)
        goes negative; peak-to-peak swing above `linear_fraction`
        :math:`\cdot l_{max}`.
    """

    oscillator: NondimensionalOscillator
    harmonics: _ComplexArray
    n_harmonics: _IntArray
    error_estimate: _FloatArray
    mean: _FloatArray
    amplitude: _FloatArray
    peak_to_peak: _FloatArray
    maximum: _FloatArray
    minimum: _FloatArray
    phase_max: _FloatArray
    phase_min: _FloatArray
    status: _IntArray
    message: str
    stable: _BoolArray | None
    max_abs_multiplier: _FloatArray | None
    tol: float
    max_harmonics: int
    system: PAMSystem | None = field(default=None)
    pressure: HarmonicPressure | None = field(default=None)
    lmax: _FloatArray | None = field(default=None)
    linear_fraction: float = LINEAR_RANGE_FRACTION
    swing_exceeds_lmax: _BoolArray | None = field(default=None)
    negative_pressure: _BoolArray | None = field(default=None)
    beyond_linear_range: _BoolArray | None = field(default=None)

    # ---------------------------------------------------------------- status
    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the parameter arrays."""
        return tuple(self.status.shape)

    @property
    def ok(self) -> _BoolArray:
        """True where an exact steady state was found and shown stable."""
        return np.asarray(self.status == STATUS_OK)

    @property
    def has_value(self) -> _BoolArray:
        """True where the values are numbers (OK, unchecked or not converged)."""
        return np.asarray(np.isfinite(self.mean))

    @property
    def success(self) -> bool:
        """True if every point has status `STATUS_OK`."""
        return bool(np.all(self.ok))

    @property
    def valid(self) -> _BoolArray:
        """True where no validity flag is raised (an unknown flag, None, counts as raised)."""
        out = np.ones(self.shape, dtype=bool)
        for flag in (self.swing_exceeds_lmax, self.negative_pressure, self.beyond_linear_range):
            out = out & (np.zeros(self.shape, dtype=bool) if flag is None else ~flag)
        return np.asarray(out)

    # ----------------------------------------------------------- physical units
    def _mm(self, value: _FloatArray) -> _FloatArray:
        return np.asarray(value * np.asarray(self.oscillator.length) * 1e3)

    @property
    def mean_mm(self) -> _FloatArray:
        """Time-averaged position over a period, in mm from the unstressed position."""
        return self._mm(self.mean)

    @property
    def amplitude_mm(self) -> _FloatArray:
        r"""Amplitude :math:`(\max - \min)/2` in mm."""
        return self._mm(self.amplitude)

    @property
    def peak_to_peak_mm(self) -> _FloatArray:
        """Peak-to-peak swing in mm."""
        return self._mm(self.peak_to_peak)

    @property
    def maximum_mm(self) -> _FloatArray:
        """Largest displacement over a period, in mm."""
        return self._mm(self.maximum)

    @property
    def minimum_mm(self) -> _FloatArray:
        """Smallest displacement over a period, in mm."""
        return self._mm(self.minimum)

    @property
    def coefficients(self) -> _ComplexArray:
        r"""Alias of `harmonics`: :math:`c_0 \dots c_K` (for `pamdyn.metrics.fourier_measures`)."""
        return self.harmonics

    @property
    def harmonic_amplitudes(self) -> _FloatArray:
        r"""Amplitude of each harmonic: :math:`c_0` for k = 0, :math:`2|c_k|` for k >= 1.

        :math:`x = c_0 + \sum_{k\ge1} 2|c_k|\cos(k\Omega\tau + \arg c_k)`; nondimensional.
        """
        out = 2.0 * np.abs(self.harmonics)
        out[..., 0] = self.harmonics[..., 0].real
        return out

    @property
    def harmonic_amplitudes_mm(self) -> _FloatArray:
        """`harmonic_amplitudes` in mm."""
        return np.asarray(
            self.harmonic_amplitudes * (np.asarray(self.oscillator.length) * 1e3)[..., None]
        )

    @property
    def harmonic_phases(self) -> _FloatArray:
        r"""Phase :math:`\arg c_k` in rad of each harmonic (cosine convention)."""
        return np.asarray(np.angle(self.harmonics))

    @property
    def frequency_hz(self) -> _FloatArray:
        r"""Excitation frequency :math:`\Omega\omega_0/2\pi` in Hz."""
        osc = self.oscillator
        return np.asarray(
            np.broadcast_to(np.asarray(osc.excitation_frequency) / (2.0 * np.pi), self.shape)
        )

    # ------------------------------------------------------------------ evaluation
    def displacement(self, tau: ArrayLike) -> _FloatArray:
        r"""Evaluate the steady orbit :math:`x(\tau)` (nondimensional) at times `tau`.

        Parameters
        ----------
        tau : array_like, shape (m,)
            Nondimensional times.

        Returns
        -------
        ndarray, shape ``shape + (m,)``
            The periodic solution (NaN where there is no steady state).
        """
        t = np.asarray(tau, dtype=np.float64)
        W = np.broadcast_to(np.asarray(self.oscillator.Omega), self.shape)
        return fourier_series(self.harmonics, W[..., None] * t)

    def displacement_mm(self, t: ArrayLike) -> _FloatArray:
        r"""Evaluate the steady orbit in mm at physical times `t` in s (shape ``shape + (m,)``).

        The Fourier series of `harmonics` at :math:`\Omega\tau = \bar\Omega t`,
        times the length scale: the displacement :math:`Lx` of Eq. (7), mean
        included, with the phase of the pressure :math:`P_m + P_0\sin\bar\Omega t`.

        Parameters
        ----------
        t : array_like, shape (m,)
            Times in s (any values: the orbit is periodic).

        Returns
        -------
        ndarray, shape ``shape + (m,)``
            Displacement in mm at each point and time; NaN where there is no
            steady state.
        """
        osc = self.oscillator
        tt = np.asarray(t, dtype=np.float64)
        W = np.broadcast_to(np.asarray(osc.excitation_frequency), self.shape)
        return np.asarray(
            fourier_series(self.harmonics, W[..., None] * tt)
            * (np.broadcast_to(np.asarray(osc.length), self.shape) * 1e3)[..., None]
        )

    def summary(self) -> str:
        """Return a plain-text summary with units (of the first point of an array).

        Returns
        -------
        str
            Mean, amplitude and peak-to-peak in mm at the frequency in Hz (and
            Ω), the Floquet verdict on the trivial state and the status message,
            for the first point only (index ``(0, ...)``); see `message` for all
            points.
        """
        j = (0,) * len(self.shape)
        st = int(self.status[j])
        if self.stable is None:
            verdict = "not checked"
        else:
            verdict = "stable" if bool(self.stable[j]) else "UNSTABLE"
        return (
            f"mean {float(self.mean_mm[j]):.6g} mm, "
            f"amplitude {float(self.amplitude_mm[j]):.6g} mm, "
            f"peak-to-peak {float(self.peak_to_peak_mm[j]):.6g} mm at "
            f"{float(self.frequency_hz[j]):.6g} Hz (Omega = "
            f"{float(np.broadcast_to(self.oscillator.Omega, self.shape)[j]):.6g}); "
            f"trivial state {verdict}; {STATUS_MESSAGES[st]}."
        )


def _freeze(*arrays: NDArray[Any]) -> None:
    for arr in arrays:
        arr.setflags(write=False)


def _summary_message(
    status: _IntArray, stability_note: str, flags: dict[str, _BoolArray | None]
) -> str:
    size = status.size
    parts = []
    for code, text in STATUS_MESSAGES.items():
        n = int(np.count_nonzero(status == code))
        if n:
            parts.append(f"{n} of {size}: {text}")
    for name, flag in flags.items():
        if flag is not None and np.any(flag):
            parts.append(f"{int(np.count_nonzero(flag))} of {size}: {name}")
    return "; ".join(parts) + f" ({stability_note})."


# ---------------------------------------------------------------------- public solvers
def periodic_steady_state(
    oscillator: NondimensionalOscillator,
    *,
    tol: float = DEFAULT_TOLERANCE,
    max_harmonics: int = 512,
    check_stability: bool = True,
    lmax: ArrayLike | None = None,
    pressure: HarmonicPressure | None = None,
    system: PAMSystem | None = None,
    linear_fraction: float = LINEAR_RANGE_FRACTION,
) -> SteadyState:
    r"""Return the exact periodic steady state of Eq. (7) of [1]_ by harmonic balance.

    .. math::

        x(\tau) = \sum_{k=-N}^{N} c_k e^{ik\Omega\tau},\qquad
        \left(1 - k^2\Omega^2 + 2i\varepsilon\mu k\Omega\right)c_k
        + \frac{\varepsilon p_1}{2i}(c_{k-1} - c_{k+1})
        + \frac{\varepsilon p_2}{2}(c_{k-2} + c_{k+2}) = \text{forcing}_k .

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Coefficients of Eq. (7); arrays broadcast, so a whole sweep is one call.
    tol : float, optional
        Relative tolerance on the mean and on the amplitude (default 1e-10),
        with a floor at rounding level relative to the whole solution.
    max_harmonics : int, optional
        Largest truncation order :math:`N` tried (default 512).
    check_stability : bool, optional
        Ask `pamdyn.floquet.floquet_analysis` whether the trivial state is
        stable (default True); where it is not, values are NaN.
    lmax : array_like, optional
        Muscle length in m for the swing flags.
    pressure : HarmonicPressure, optional
        The pressure input, for the negative-pressure flag.
    system : PAMSystem, optional
        Stored with the result; its muscle supplies `lmax` if not given.
    linear_fraction : float, optional
        Flag swings (max - min) above this fraction of `lmax` as beyond the
        linear force law (default `LINEAR_RANGE_FRACTION` = 0.1).

    Returns
    -------
    SteadyState
        Frozen record; failures are data (``status`` per point, ``message``).

    Raises
    ------
    ValueError
        If `tol`, `max_harmonics` or `linear_fraction` is out of range.

    Notes
    -----
    Convergence: with :math:`c^{(N)}` and :math:`c^{(2N)}` the solutions at
    :math:`N` and :math:`2N`, a point is accepted (with the :math:`2N`
    solution) when :math:`|\Delta c_0| \le \text{tol}\,|c_0|` and
    :math:`2\sum_{k\ge1}|\Delta c_k| \le \text{tol}\cdot\text{rms}/2`, where
    :math:`\text{rms} = (2\sum_{k\ge1}|c_k|^2)^{1/2}`.  The left side bounds the
    change of the oscillating part in the sup norm and rms/2 bounds the
    amplitude from below, so the test is one on the relative change of the
    amplitude; both sides have a floor of 256 machine epsilons times the sum of
    :math:`|c_0|` and :math:`2\sum|c_k|`.  The extremes are then found by
    `pamdyn.metrics.fourier_extrema` (grid + Newton), exact to rounding.

    Examples
    --------
    >>> from pamdyn import PAMSystem
    >>> system = PAMSystem.from_paper()
    >>> p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=1.5)
    >>> s = steady_state_physical(system, p, check_stability=False)
    >>> round(float(s.mean_mm), 3), round(float(s.amplitude_mm), 4)
    (13.426, 0.7724)
    """
    tol_ = float(_validate.positive("tol", tol))
    if tol_ >= 1.0:
        raise ValueError(f"`tol` must be in (0, 1); got {tol!r}.")
    if int(max_harmonics) < 4:
        raise ValueError(f"`max_harmonics` must be >= 4; got {max_harmonics!r}.")
    frac = float(_validate.positive("linear_fraction", linear_fraction))
    osc = oscillator
    shape = osc.shape
    params = _flat_parameters(osc)
    size = params[0].shape[0]
    groups, status, n_used, err = _solve_converged(params, tol_, int(max_harmonics))
    K = int(n_used.max()) if size else 2
    coeffs = np.zeros((size, K + 1), dtype=np.complex128)
    for idx, c in groups:
        coeffs[idx, : c.shape[-1]] = c

    stable, mult, note = _stability(osc, check_stability)
    if stable is None:
        status = np.where(status == STATUS_OK, STATUS_UNCHECKED, status)
    else:
        status = np.where(~stable, STATUS_UNSTABLE, status)
    no_value = (status == STATUS_UNSTABLE) | (status == STATUS_SINGULAR)
    coeffs[no_value] = np.nan

    mean = coeffs[:, 0].real.copy()
    mx = np.full(size, np.nan)
    mn = np.full(size, np.nan)
    thmx = np.full(size, np.nan)
    thmn = np.full(size, np.nan)
    for idx, c in groups:  # extremes with each group's own truncation (cheaper)
        keep = idx[~no_value[idx]]
        if keep.size:
            ext = fourier_extrema(coeffs[keep, : c.shape[-1]])
            mx[keep], mn[keep] = ext.maximum, ext.minimum
            thmx[keep], thmn[keep] = ext.phase_max, ext.phase_min
    amp = 0.5 * (mx - mn)
    ptp = mx - mn

    # ------------------------------------------------------------ validity flags
    if lmax is None and system is not None:
        lmax = system.muscle.lmax
    L = np.broadcast_to(np.asarray(osc.length, dtype=np.float64), shape).reshape(-1)
    lmax_arr: _FloatArray | None = None
    swing_flag: _BoolArray | None = None
    linear_flag: _BoolArray | None = None
    if lmax is not None:
        lmax_arr = np.broadcast_to(
            np.asarray(_validate.positive("lmax", lmax, "m"), dtype=np.float64), shape
        ).copy()
        swing_m = ptp * L
        lm = lmax_arr.reshape(-1)
        swing_flag = np.asarray(swing_m > lm)  # Eq. (2): the muscle cannot swing beyond lmax
        linear_flag = np.asarray(swing_m > frac * lm)
    neg_flag: _BoolArray | None = None
    if pressure is not None:
        neg_flag = np.broadcast_to(
            np.asarray(pressure.amplitude) > np.asarray(pressure.mean), shape
        ).reshape(-1)

    def shaped(v: NDArray[Any] | None) -> Any:
        return None if v is None else v.reshape(shape).copy()

    flags = {
        "steady swing (max - min) exceeds the muscle length lmax": swing_flag,
        "pressure P(t) goes negative (P0 > Pm)": neg_flag,
        f"swing exceeds {frac:g} lmax, beyond the linear force law of Eq. (2)": linear_flag,
    }
    out = SteadyState(
        oscillator=osc,
        harmonics=coeffs.reshape((*shape, K + 1)),
        n_harmonics=n_used.reshape(shape),
        error_estimate=np.where(no_value, np.nan, err).reshape(shape),
        mean=np.where(no_value, np.nan, mean).reshape(shape),
        amplitude=amp.reshape(shape),
        peak_to_peak=ptp.reshape(shape),
        maximum=mx.reshape(shape),
        minimum=mn.reshape(shape),
        phase_max=thmx.reshape(shape),
        phase_min=thmn.reshape(shape),
        status=status.reshape(shape),
        message=_summary_message(status, note, flags),
        stable=shaped(stable),
        max_abs_multiplier=shaped(mult),
        tol=tol_,
        max_harmonics=int(max_harmonics),
        system=system,
        pressure=pressure,
        lmax=lmax_arr,
        linear_fraction=frac,
        swing_exceeds_lmax=shaped(swing_flag),
        negative_pressure=shaped(neg_flag),
        beyond_linear_range=shaped(linear_flag),
    )
    _freeze(
        *(
            a
            for a in (
                out.harmonics,
                out.n_harmonics,
                out.error_estimate,
                out.mean,
                out.amplitude,
                out.peak_to_peak,
                out.maximum,
                out.minimum,
                out.phase_max,
                out.phase_min,
                out.status,
                out.stable,
                out.max_abs_multiplier,
                out.swing_exceeds_lmax,
                out.negative_pressure,
                out.beyond_linear_range,
                out.lmax,
            )
            if a is not None
        )
    )
    return out


def steady_state_physical(
    system: PAMSystem,
    pressure: HarmonicPressure,
    *,
    eps: ArrayLike | None = None,
    length: ArrayLike = 1.0,
    **options: Any,
) -> SteadyState:
    """Return the periodic steady state of a physical system, with validity flags.

    Builds Eq. (7) with `NondimensionalOscillator.from_system` (Eqs. 3-6 of
    [1]_) and calls `periodic_steady_state` with the muscle length
    :math:`l_{max}` and the pressure, so that the result carries all three
    validity flags.

    Parameters
    ----------
    system : PAMSystem
        The physical system.
    pressure : HarmonicPressure
        The pressure input; arrays (e.g. of frequency) broadcast.
    eps, length : array_like, optional
        As in `NondimensionalOscillator.from_system`.
    **options
        Passed to `periodic_steady_state` (`tol`, `max_harmonics`,
        `check_stability`, `linear_fraction`).

    Returns
    -------
    SteadyState
        With `system` and `pressure` kept.
    """
    osc = NondimensionalOscillator.from_system(system, pressure, eps=eps, length=length)
    return periodic_steady_state(
        osc, system=system, pressure=pressure, lmax=system.muscle.lmax, **options
    )


# ------------------------------------------------------- independent cross-check
@dataclass(frozen=True, slots=True, kw_only=True)
class ShootingSteadyState:
    r"""The periodic orbit of Eq. (7) of [1]_ found by shooting (`shooting_steady_state`).

    Arrays have the shape of the oscillator's parameters; values are
    nondimensional (units of the length scale, the x of Eq. 7).

    Attributes
    ----------
    oscillator : NondimensionalOscillator
        The inputs.
    mean : ndarray
        Time average over one period (exact quadrature :math:`q' = x`, q(T)/T).
    amplitude : ndarray
        :math:`(\max - \min)/2` over one period (extremes located as events
        :math:`\dot x = 0`).
    x0, v0 : ndarray
        The periodic start :math:`x(0)`, :math:`dx/d\tau(0)`.
    residual : ndarray
        :math:`\max|y(T) - y(0)|` of the second integration (periodicity check).
    rtol : float
        Relative tolerance of the DOP853 integrations.
    """

    oscillator: NondimensionalOscillator
    mean: _FloatArray
    amplitude: _FloatArray
    x0: _FloatArray
    v0: _FloatArray
    residual: _FloatArray
    rtol: float


def _shoot_one(point: tuple[float, ...], rtol: float) -> tuple[float, float, float, float, float]:
    """Shoot one point ``(zeta, a, b, F0, F1, Omega)``: mean, amplitude, x0, v0, residual."""
    from scipy.integrate import solve_ivp

    z, a, b, F0, F1, W = point

    T = 2 * np.pi / W

    def flow(t: float, y: _FloatArray) -> _FloatArray:
        k = 1 + a * np.sin(W * t) + b * np.cos(2 * W * t)  # Eq. (7)
        Y = y.reshape(3, 2)
        out = np.empty_like(Y)
        out[:, 0] = Y[:, 1]
        out[:, 1] = -2 * z * Y[:, 1] - k * Y[:, 0]
        out[2, 1] += F0 + F1 * np.sin(W * t)  # Eq. (7)
        return out.ravel()

    sol = solve_ivp(flow, (0, T), [1, 0, 0, 1, 0, 0], method="DOP853", rtol=rtol, atol=1e-15)
    Y = sol.y[:, -1].reshape(3, 2)
    y0 = np.linalg.solve(np.eye(2) - Y[:2].T, Y[2])  # periodic start (I - M)^-1 b

    def rhs(t: float, y: _FloatArray) -> list[float]:
        k = 1 + a * np.sin(W * t) + b * np.cos(2 * W * t)  # Eq. (7)
        return [y[1], F0 + F1 * np.sin(W * t) - 2 * z * y[1] - k * y[0], y[0]]

    sol = solve_ivp(
        rhs,
        (0, T),
        [y0[0], y0[1], 0.0],
        method="DOP853",
        rtol=rtol,
        atol=1e-15,
        events=lambda t, y: y[1],
    )
    xs = np.concatenate([sol.y_events[0][:, 0], [y0[0]]])
    residual = float(np.max(np.abs(sol.y[:2, -1] - y0)))
    mean = float(sol.y[2, -1] / T)
    return mean, float(0.5 * (xs.max() - xs.min())), float(y0[0]), float(y0[1]), residual


def shooting_steady_state(
    oscillator: NondimensionalOscillator, *, rtol: float = 1e-12
) -> ShootingSteadyState:
    r"""Periodic orbit of Eq. (7) of [1]_ by shooting: the cross-check of harmonic balance.

    An independent second method for `periodic_steady_state`, with nothing in
    common with it but Eq. (7):

    .. math::

        \ddot x + 2\zeta\dot x + \left[1 + a\sin\Omega\tau + b\cos 2\Omega\tau\right]x
        = F_0 + F_1\sin\Omega\tau .

    Per point, one DOP853 integration (`scipy.integrate.solve_ivp`) over a
    period :math:`T = 2\pi/\Omega` of the fundamental matrix and of the
    particular solution from rest gives the monodromy matrix M and b; Eq. (7)
    is linear, so the periodic start is the solution of the 2x2 linear system
    :math:`(I - M)\,y_0 = b`.  A second integration from :math:`y_0` carries the
    quadrature :math:`q' = x` (mean :math:`q(T)/T`) and finds the extremes as
    events :math:`\dot x = 0`.  Slow (a Python loop over points): for tests and
    benchmarks, not for sweeps.

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Coefficients; arrays broadcast (each point is shot separately).  The
        stability of the orbit is not checked: where the trivial state is
        unstable the orbit exists but is not reached.
    rtol : float, optional
        Relative tolerance of both integrations (absolute tolerance 1e-15);
        default 1e-12.

    Returns
    -------
    ShootingSteadyState
        Mean, amplitude, periodic start and periodicity residual.

    Examples
    --------
    >>> from pamdyn.steady import periodic_steady_state
    >>> osc = NondimensionalOscillator(eps=0.1, mu=0.2, p1=0.5, p2=0.1, f1=1.0,
    ...                                f2=0.5, Omega=1.3)
    >>> shot = shooting_steady_state(osc)
    >>> hb = periodic_steady_state(osc)
    >>> bool(abs(shot.amplitude - hb.amplitude) < 1e-10 * hb.amplitude)
    True
    """
    r = float(_validate.positive("rtol", rtol))
    osc = oscillator
    shape = osc.shape
    e = np.broadcast_to(np.asarray(osc.eps, dtype=np.float64), shape)

    def flat(v: Any) -> _FloatArray:
        return np.broadcast_to(np.asarray(v, dtype=np.float64), shape).reshape(-1)

    params = [
        flat(v) for v in (e * osc.mu, e * osc.p1, e * osc.p2, e * osc.f1, e * osc.f2, osc.Omega)
    ]
    rows = [_shoot_one(tuple(float(p[j]) for p in params), r) for j in range(params[0].size)]
    out = np.array(rows, dtype=np.float64).reshape((*shape, 5))
    fields = [np.array(out[..., i]) for i in range(5)]  # copies, shape `shape`
    _freeze(*fields)
    mean, amplitude, x0, v0, residual = fields
    return ShootingSteadyState(
        oscillator=osc,
        mean=mean,
        amplitude=amplitude,
        x0=x0,
        v0=v0,
        residual=residual,
        rtol=r,
    )
