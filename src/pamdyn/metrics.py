r"""Response measures: mean, amplitude and peak-to-peak, over stated windows.

The paper's Table 2 reports a "mean" and an "amplitude" of each time response
without saying over which part of the response they were taken.  This module
makes the choice explicit: every measure is taken over a `Window` that is
stored with the result and can be printed (`Window.describe`).

Two sources are supported:

* a sampled time series (`measures`, or `response_measures` for a
  `pamdyn.simulate.TimeResponse`), where the extremes are refined between
  samples by a parabola through the three samples around the sampled extreme;
* a truncated Fourier series of one period (`fourier_measures`), as returned
  by harmonic balance, where the extremes are located on a fine grid and then
  refined by Newton's method on the derivative of the series, so that they are
  exact to rounding.

Definitions (for a signal :math:`x` over a window :math:`[t_0, t_1]`):

.. math::

    \text{mean} = \frac{1}{t_1 - t_0}\int_{t_0}^{t_1} x\,dt,\qquad
    \text{amplitude} = \frac{\max x - \min x}{2},\qquad
    \text{peak-to-peak} = \max x - \min x,\qquad
    \text{midrange} = \frac{\max x + \min x}{2}.

The time average equals the midrange only for a signal that is symmetric about
its mean; for the parametrically excited Eq. (7) of [1]_ it is not, and both
are reported.  A time average over a window that is not a whole number of
excitation periods is biased by the unfinished period; `Window.last_periods` with a
whole number of periods avoids that.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eq. (7) and Table 2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pamdyn import _validate

if TYPE_CHECKING:  # pragma: no cover
    from pamdyn.simulate import TimeResponse

__all__ = [
    "FourierExtrema",
    "ResponseMeasures",
    "Window",
    "fourier_extrema",
    "fourier_measures",
    "fourier_series",
    "measures",
    "response_measures",
]

_FloatArray = NDArray[np.float64]
_ComplexArray = NDArray[np.complex128]

WindowUnit = Literal["s", "tau", "periods"]
_UNITS: tuple[WindowUnit, ...] = ("s", "tau", "periods")
_UNIT_WORDS = {"s": "s", "tau": "in tau", "periods": "excitation periods"}


@dataclass(frozen=True, slots=True, kw_only=True)
class Window:
    r"""The part of a time response over which a measure is taken.

    Either ``last`` (a length counted back from the end of the response) or
    ``start``/``stop`` (bounds from the start of the response; ``None`` means
    the start or the end of the response).  Lengths and bounds are in `unit`.

    Parameters
    ----------
    start, stop : float or None, optional
        Bounds of the window, measured from the start of the response.
    last : float or None, optional
        Length of a window that ends at the end of the response (> 0).
    unit : {"periods", "s", "tau"}, optional
        Unit of `start`, `stop` and `last`: excitation periods
        :math:`2\pi/\bar\Omega` (default), seconds, or nondimensional time τ.

    Raises
    ------
    ValueError
        If both `last` and `start`/`stop` are given, a bound is negative or not
        finite, or ``stop <= start``.

    Examples
    --------
    >>> Window.last_periods(20).describe()
    'the last 20 excitation periods'
    >>> Window(start=0.5, stop=2.0, unit="s").describe()
    'from 0.5 s to 2 s'
    """

    start: float | None = None
    stop: float | None = None
    last: float | None = None
    unit: WindowUnit = "periods"

    def __post_init__(self) -> None:
        _validate.choice("unit", self.unit, _UNITS)
        if self.last is not None:
            if self.start is not None or self.stop is not None:
                raise ValueError(
                    "give either `last` or `start`/`stop` for a Window; got "
                    f"last={self.last!r}, start={self.start!r}, stop={self.stop!r}."
                )
            object.__setattr__(self, "last", float(_validate.positive("last", self.last)))
        for name in ("start", "stop"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, float(_validate.nonnegative(name, value)))
        if self.start is not None and self.stop is not None and self.stop <= self.start:
            raise ValueError(f"`stop` must be > `start` ({self.start!r}); got {self.stop!r}.")

    @classmethod
    def last_periods(cls, n: float) -> Window:
        r"""Return the window of the last `n` excitation periods.

        Parameters
        ----------
        n : float
            Length of the window in excitation periods :math:`2\pi/\bar\Omega`
            (> 0; need not be an integer).

        Returns
        -------
        Window
            ``Window(last=n, unit="periods")``.

        Raises
        ------
        ValueError
            If `n` is not finite and > 0.
        """
        return cls(last=n, unit="periods")

    @classmethod
    def whole(cls) -> Window:
        """Return the window that covers the whole response.

        Returns
        -------
        Window
            ``Window()``: no bounds, so from the start to the end of the response.
        """
        return cls()

    def describe(self) -> str:
        """Return the window in words, with its unit (for reports and plot labels).

        Returns
        -------
        str
            E.g. ``"the last 20 excitation periods"``, ``"from 0.5 s to 2 s"`` or
            ``"the whole response"``.
        """
        if self.last is not None:
            return f"the last {self._amount(self.last)}"
        if self.start is None and self.stop is None:
            return "the whole response"
        lo = "the start" if self.start is None else self._amount(self.start)
        hi = "the end" if self.stop is None else self._amount(self.stop)
        return f"from {lo} to {hi}"

    def _amount(self, value: float) -> str:
        """Return ``"1 excitation period"``, ``"20 excitation periods"``, ``"0.5 s"``."""
        word = _UNIT_WORDS[self.unit]
        if self.unit == "periods" and value == 1:
            word = "excitation period"
        return f"{value:g} {word}"

    def bounds(
        self, t_end: ArrayLike, period: ArrayLike = np.nan
    ) -> tuple[_FloatArray, _FloatArray]:
        """Return ``(t0, t1)`` in the time unit of the series.

        Parameters
        ----------
        t_end : array_like
            Duration of the response (its last time minus its first), in the
            time unit of the series.
        period : array_like, optional
            Excitation period in the same unit; needed when ``unit="periods"``.

        Returns
        -------
        tuple of ndarray
            Window bounds measured from the start of the series.
        """
        end = np.asarray(t_end, dtype=np.float64)
        if self.last is None and self.start is None and self.stop is None:
            return np.zeros_like(end), end.copy()
        scale = np.asarray(period, dtype=np.float64) if self.unit == "periods" else 1.0
        if self.unit == "periods" and not np.all(np.isfinite(scale)):
            raise ValueError(
                "a Window in 'periods' needs the excitation period; pass `period` or use "
                "unit='s' or 'tau'."
            )
        if self.last is not None:
            return np.asarray(end - self.last * scale), np.asarray(end + 0.0 * scale)
        t0 = 0.0 if self.start is None else self.start
        t0a = np.asarray(t0 * scale + 0.0 * end)
        t1a = np.asarray(end + 0.0 * scale) if self.stop is None else np.asarray(self.stop * scale)
        return t0a, t1a


@dataclass(frozen=True, slots=True, kw_only=True)
class ResponseMeasures:
    r"""Mean, amplitude and peak-to-peak of a response over a stated window.

    All values are in the unit of the measured signal (m for a `TimeResponse`,
    units of the length scale for a nondimensional series); the ``*_mm``
    properties convert a signal in metres to millimetres.

    Attributes
    ----------
    mean : ndarray or float
        Time average over the window.
    midrange : ndarray or float
        :math:`(\max + \min)/2`.
    amplitude : ndarray or float
        :math:`(\max - \min)/2`.
    peak_to_peak : ndarray or float
        :math:`\max - \min`.
    maximum, minimum : ndarray or float
        Extremes over the window (refined between samples if `refined`).
    window : Window
        The window the measures were taken over.
    t_start, t_stop : ndarray or float
        The window's bounds, in the time unit of the series.
    n_samples : int
        Number of samples inside the window (0 for a Fourier series).
    refined : bool
        True if the extremes were refined between samples or grid points.
    source : str
        What was measured ("time series" or "Fourier series").
    """

    mean: _FloatArray | float
    midrange: _FloatArray | float
    amplitude: _FloatArray | float
    peak_to_peak: _FloatArray | float
    maximum: _FloatArray | float
    minimum: _FloatArray | float
    window: Window
    t_start: _FloatArray | float
    t_stop: _FloatArray | float
    n_samples: int
    refined: bool
    source: str

    @property
    def mean_mm(self) -> _FloatArray | float:
        """Time average in mm, for a signal in m."""
        return _scaled(self.mean, 1e3)

    @property
    def amplitude_mm(self) -> _FloatArray | float:
        r"""Amplitude :math:`(\max - \min)/2` in mm, for a signal in m."""
        return _scaled(self.amplitude, 1e3)

    @property
    def peak_to_peak_mm(self) -> _FloatArray | float:
        """Peak-to-peak in mm, for a signal in m."""
        return _scaled(self.peak_to_peak, 1e3)

    @property
    def midrange_mm(self) -> _FloatArray | float:
        r"""Midrange :math:`(\max + \min)/2` in mm, for a signal in m."""
        return _scaled(self.midrange, 1e3)


def _scaled(value: _FloatArray | float, factor: float) -> _FloatArray | float:
    out = np.asarray(value) * factor
    return float(out) if out.ndim == 0 else out


def _real(value: ArrayLike) -> _FloatArray | float:
    out = np.asarray(value, dtype=np.float64)
    return float(out) if out.ndim == 0 else out


# --------------------------------------------------------------------- sampled series
def _parabolic_peak(
    t: _FloatArray, x: _FloatArray, j: NDArray[np.intp], ok: NDArray[np.bool_]
) -> _FloatArray:
    """Vertex value of the parabola through samples j-1, j, j+1 (where `ok`)."""
    n = x.shape[-1]
    jm = np.clip(j - 1, 0, n - 1)
    jp = np.clip(j + 1, 0, n - 1)

    def take(a: _FloatArray, idx: NDArray[np.intp]) -> _FloatArray:
        return np.take_along_axis(a, idx[..., None], axis=-1)[..., 0]

    tb = np.broadcast_to(t, x.shape)
    t0, t1, t2 = take(tb, jm), take(tb, j), take(tb, jp)
    x0, x1, x2 = take(x, jm), take(x, j), take(x, jp)
    h0 = t1 - t0
    h1 = t2 - t1
    with np.errstate(divide="ignore", invalid="ignore"):
        d0 = (x1 - x0) / h0
        d1 = (x2 - x1) / h1
        curv = (d1 - d0) / (h0 + h1)  # half the second derivative
        # x(t) = x1 + s (t - t1) + curv (t - t1)^2 with s the centred slope
        s = d0 + curv * h0
        dt = -s / (2.0 * curv)
        peak = x1 + s * dt + curv * dt**2
    good = ok & np.isfinite(peak) & (np.abs(dt) <= np.maximum(h0, h1))
    return np.where(good, peak, x1)


def measures(
    x: ArrayLike,
    t: ArrayLike,
    *,
    window: Window | None = None,
    period: ArrayLike = np.nan,
    refine: bool = True,
) -> ResponseMeasures:
    """Return mean, amplitude and peak-to-peak of sampled signals over a window.

    Parameters
    ----------
    x : array_like, shape (..., n)
        Samples; the last axis is time.
    t : array_like, shape (n,) or (..., n)
        Sample times, increasing, in any time unit (s or τ).
    window : Window, optional
        Where to measure; default the whole series.
    period : array_like, optional
        Excitation period in the unit of `t`; needed for windows in periods.
    refine : bool, optional
        Refine the extremes between samples by a parabola through the three
        samples around each sampled extreme (default True).  The refined extreme
        is never less extreme than the sampled one.

    Returns
    -------
    ResponseMeasures
        The measures, in the unit of `x`.

    Raises
    ------
    ValueError
        If the window holds fewer than 2 samples of some series.

    Examples
    --------
    >>> t = np.linspace(0.0, 10.0, 2001)
    >>> x = 1.0 + 0.5 * np.sin(2 * np.pi * t)
    >>> m = measures(x, t, window=Window.last_periods(5), period=1.0)
    >>> round(m.mean, 6), round(m.amplitude, 6)
    (1.0, 0.5)
    """
    w = Window() if window is None else window
    xa = np.asarray(x, dtype=np.float64)
    ta = np.asarray(t, dtype=np.float64)
    if xa.ndim == 0 or ta.shape[-1] != xa.shape[-1]:
        raise ValueError(
            f"`x` and `t` must share their last (time) axis; got shapes {xa.shape} and {ta.shape}."
        )
    rel = ta - ta[..., :1]
    t0, t1 = w.bounds(rel[..., -1], period)
    tol = 1e-12 * np.maximum(np.abs(rel[..., -1]), 1.0)
    mask = (rel >= (t0 - tol)[..., None]) & (rel <= (t1 + tol)[..., None])
    mask = np.broadcast_to(mask, xa.shape)
    count = mask.sum(axis=-1)
    if np.any(count < 2):
        raise ValueError(
            f"the window ({w.describe()}) holds fewer than 2 samples; got "
            f"{int(np.min(count))}. Use a longer response or a wider window."
        )
    tb = np.broadcast_to(ta, xa.shape)
    seg = mask[..., 1:] & mask[..., :-1]
    dt = np.diff(tb, axis=-1)
    area = np.sum(np.where(seg, 0.5 * (xa[..., 1:] + xa[..., :-1]) * dt, 0.0), axis=-1)
    span = np.sum(np.where(seg, dt, 0.0), axis=-1)
    mean = area / span  # trapezoidal time average
    xmax_s = np.where(mask, xa, -np.inf)
    xmin_s = np.where(mask, xa, np.inf)
    jmax = np.argmax(xmax_s, axis=-1)
    jmin = np.argmin(xmin_s, axis=-1)
    xmax = np.take_along_axis(xa, jmax[..., None], axis=-1)[..., 0]
    xmin = np.take_along_axis(xa, jmin[..., None], axis=-1)[..., 0]
    if refine:
        # refine at the most extreme interior sample (both neighbours in the window), so
        # that a sampled extreme at the window's edge does not hide a peak inside it
        inner = mask.copy()
        inner[..., 0] = False
        inner[..., -1] = False
        inner[..., 1:-1] &= mask[..., :-2] & mask[..., 2:]
        has = np.any(inner, axis=-1)
        jmax_i = np.argmax(np.where(inner, xa, -np.inf), axis=-1)
        jmin_i = np.argmin(np.where(inner, xa, np.inf), axis=-1)
        xmax = np.maximum(xmax, _parabolic_peak(ta, xa, jmax_i, has))
        xmin = np.minimum(xmin, _parabolic_peak(ta, xa, jmin_i, has))
    return ResponseMeasures(
        mean=_real(mean),
        midrange=_real(0.5 * (xmax + xmin)),
        amplitude=_real(0.5 * (xmax - xmin)),
        peak_to_peak=_real(xmax - xmin),
        maximum=_real(xmax),
        minimum=_real(xmin),
        window=w,
        t_start=_real(t0 + ta[..., 0]),
        t_stop=_real(t1 + ta[..., 0]),
        n_samples=int(np.min(count)),
        refined=refine,
        source="time series",
    )


def response_measures(
    response: TimeResponse, *, window: Window | None = None, refine: bool = True
) -> ResponseMeasures:
    """Return the measures of a `TimeResponse`'s displacement, in m.

    Parameters
    ----------
    response : TimeResponse
        A response from `pamdyn.simulate.simulate` or `simulate_physical`.
    window : Window, optional
        Default: the last 20 excitation periods.  Windows in ``"tau"`` use the
        response's τ axis, the others its time axis in s.
    refine : bool, optional
        Refine the extremes between samples (see `measures`).

    Returns
    -------
    ResponseMeasures
        In m (``*_mm`` properties in mm); `t_start`/`t_stop` in s (or τ).

    Examples
    --------
    >>> from pamdyn import PAMSystem, NondimensionalOscillator, simulate
    >>> system = PAMSystem.from_paper()
    >>> p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=2.0)
    >>> r = simulate(NondimensionalOscillator.from_system(system, p), periods=40)
    >>> round(response_measures(r, window=Window.last_periods(10)).mean_mm, 1)
    13.4
    """
    w = Window.last_periods(20) if window is None else window
    osc = response.oscillator
    if w.unit == "tau":
        return measures(response.x, response.tau, window=w, refine=refine)
    period_s = np.asarray(osc.period) / np.asarray(osc.omega0)
    return measures(response.x, response.t, window=w, period=period_s, refine=refine)


# ----------------------------------------------------------------------- Fourier series
@dataclass(frozen=True, slots=True, kw_only=True)
class FourierExtrema:
    r"""Extremes of a real Fourier series over one period and where they occur.

    Attributes
    ----------
    maximum, minimum : ndarray
        Extreme values.
    phase_max, phase_min : ndarray
        Phases :math:`\theta \in [0, 2\pi)` of the extremes (θ = Ωτ for Eq. 7).
    """

    maximum: _FloatArray
    minimum: _FloatArray
    phase_max: _FloatArray
    phase_min: _FloatArray


def fourier_series(coefficients: ArrayLike, theta: ArrayLike) -> _FloatArray:
    r"""Evaluate :math:`x(\theta) = c_0 + 2\,\mathrm{Re}\sum_{k\ge1} c_k e^{ik\theta}`.

    Parameters
    ----------
    coefficients : array_like, shape (..., K+1)
        Complex coefficients :math:`c_0, \dots, c_K` of a real series
        (:math:`c_{-k} = \bar c_k`).
    theta : array_like, shape (..., m)
        Phases; broadcast against the leading axes of `coefficients`.

    Returns
    -------
    ndarray, shape (..., m)
        The series at `theta`.
    """
    c = np.asarray(coefficients, dtype=np.complex128)
    th = np.asarray(theta, dtype=np.float64)
    k = np.arange(1, c.shape[-1])
    E = np.exp(1j * th[..., None] * k)
    return np.asarray(
        c[..., None, 0].real + 2.0 * np.einsum("...mk,...k->...m", E, c[..., 1:]).real
    )


def _series_derivatives(
    c: _ComplexArray, theta: _FloatArray
) -> tuple[_FloatArray, _FloatArray, _FloatArray]:
    r"""Value, first and second derivative of the series at `theta` (shape (..., m)).

    Horner's scheme in :math:`z = e^{i\theta}` for :math:`\sum c_k z^k`,
    :math:`\sum k c_k z^k` and :math:`\sum k^2 c_k z^k`.
    """
    z = np.exp(1j * theta)
    K = c.shape[-1] - 1
    p0 = np.zeros(z.shape, dtype=np.complex128)
    p1 = np.zeros_like(p0)
    p2 = np.zeros_like(p0)
    for k in range(K, 0, -1):
        ck = c[..., k, None]
        p0 = (p0 + ck) * z
        p1 = (p1 + k * ck) * z
        p2 = (p2 + (k * k) * ck) * z
    x = c[..., 0, None].real + 2.0 * p0.real
    return x, -2.0 * p1.imag, -2.0 * p2.real


def _refine_extreme(
    c: _ComplexArray, grid: _FloatArray, sign: float, candidates: int, iterations: int
) -> tuple[_FloatArray, _FloatArray]:
    """Refine the `candidates` best grid local extremes of ``sign * x`` by Newton's method."""
    M = grid.shape[-1]
    h = 2.0 * np.pi / M
    y = sign * grid
    is_peak = (y >= np.roll(y, 1, axis=-1)) & (y >= np.roll(y, -1, axis=-1))
    score = np.where(is_peak, y, -np.inf)
    kc = min(candidates, M)
    idx = np.argsort(score, axis=-1)[..., ::-1][..., :kc]
    best_grid = np.take_along_axis(y, idx[..., :1], axis=-1)[..., 0]
    theta0 = idx * h
    theta = theta0.copy()
    for _ in range(iterations):
        _, d1, d2 = _series_derivatives(c, theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = -d1 / d2
        good = np.isfinite(step) & (sign * d2 < 0)
        theta = np.where(good, theta + step, theta)
        theta = np.clip(theta, theta0 - 1.5 * h, theta0 + 1.5 * h)
    val, _, _ = _series_derivatives(c, theta)
    yv = sign * val
    yv = np.where(np.isfinite(yv), yv, -np.inf)
    j = np.argmax(yv, axis=-1)
    ybest = np.take_along_axis(yv, j[..., None], axis=-1)[..., 0]
    th_best = np.take_along_axis(theta, j[..., None], axis=-1)[..., 0]
    use_grid = ybest < best_grid
    th_best = np.where(use_grid, idx[..., 0] * h, th_best)
    ybest = np.maximum(ybest, best_grid)
    return sign * ybest, np.mod(th_best, 2.0 * np.pi)


def fourier_extrema(
    coefficients: ArrayLike, *, grid_factor: int = 8, candidates: int = 2, iterations: int = 4
) -> FourierExtrema:
    r"""Return the maximum and minimum over one period of a real Fourier series.

    The series :math:`x(\theta) = c_0 + 2\,\mathrm{Re}\sum_{k=1}^{K} c_k e^{ik\theta}`
    is sampled on a grid of :math:`M = \max(64, \text{grid\_factor}\cdot K)`
    points (by an inverse real FFT); the `candidates` largest grid local maxima
    (and minima) are then refined by Newton's method on :math:`x'(\theta) = 0`,
    with the step limited to 1.5 grid spacings.  The result is never less
    extreme than the best grid value, and is exact to rounding when the grid
    resolves the highest harmonic (grid spacing well below :math:`\pi/K`).

    Parameters
    ----------
    coefficients : array_like, shape (..., K+1)
        Complex coefficients :math:`c_0 \dots c_K`.
    grid_factor : int, optional
        Grid points per harmonic (>= 4); default 8.
    candidates : int, optional
        Number of grid local extremes refined (default 2), so that two nearly
        equal peaks cannot be confused.
    iterations : int, optional
        Newton iterations (default 4; convergence is quadratic).

    Returns
    -------
    FourierExtrema
        Extreme values and their phases.

    Examples
    --------
    >>> e = fourier_extrema([0.0, 0.5j])   # x = -sin(theta)
    >>> round(float(e.maximum), 12), round(float(e.phase_max), 6)
    (1.0, 4.712389)
    """
    c = np.asarray(coefficients, dtype=np.complex128)
    if c.ndim == 0 or c.shape[-1] < 1:
        raise ValueError(f"`coefficients` must have a last axis of length >= 1; got {c.shape}.")
    if int(grid_factor) < 4:
        raise ValueError(f"`grid_factor` must be >= 4; got {grid_factor!r}.")
    # Drop trailing harmonics that cannot change the extremes at rounding level.
    mag = np.abs(np.nan_to_num(c[..., 1:]))
    tail = 2.0 * np.cumsum(mag[..., ::-1], axis=-1)[..., ::-1]
    scale = np.abs(np.nan_to_num(c[..., :1].real)) + (tail[..., :1] if tail.size else 0.0)
    negligible = np.all(tail <= 1e-17 * scale, axis=tuple(range(c.ndim - 1)))
    K = c.shape[-1] - 1
    while K > 0 and negligible[K - 1]:
        K -= 1
    c = c[..., : K + 1]
    if K == 0:
        x0 = np.asarray(c[..., 0].real)
        zero = np.zeros_like(x0)
        return FourierExtrema(maximum=x0, minimum=x0, phase_max=zero, phase_min=zero)
    M = max(64, int(grid_factor) * K)
    M += M % 2
    spectrum = np.zeros((*c.shape[:-1], M // 2 + 1), dtype=np.complex128)
    spectrum[..., : K + 1] = c * M
    grid = np.fft.irfft(spectrum, n=M, axis=-1)
    xmax, thmax = _refine_extreme(c, grid, 1.0, candidates, iterations)
    xmin, thmin = _refine_extreme(c, grid, -1.0, candidates, iterations)
    return FourierExtrema(maximum=xmax, minimum=xmin, phase_max=thmax, phase_min=thmin)


def fourier_measures(coefficients: ArrayLike, **options: int) -> ResponseMeasures:
    r"""Return the measures of a periodic signal given by its Fourier coefficients.

    The mean is :math:`c_0` exactly (the average over a whole period); the
    extremes come from `fourier_extrema`.  The window is one whole period.

    Parameters
    ----------
    coefficients : array_like, shape (..., K+1)
        Complex coefficients :math:`c_0 \dots c_K` of a real series.
    **options
        Passed to `fourier_extrema` (`grid_factor`, `candidates`, `iterations`).

    Returns
    -------
    ResponseMeasures
        In the unit of the coefficients.

    Examples
    --------
    >>> m = fourier_measures([2.0, 0.25 - 0.25j])
    >>> round(m.mean, 12), round(m.amplitude, 12)
    (2.0, 0.707106781187)
    """
    c = np.asarray(coefficients, dtype=np.complex128)
    ext = fourier_extrema(c, **options)
    zero = np.zeros_like(ext.maximum)
    return ResponseMeasures(
        mean=_real(c[..., 0].real),
        midrange=_real(0.5 * (ext.maximum + ext.minimum)),
        amplitude=_real(0.5 * (ext.maximum - ext.minimum)),
        peak_to_peak=_real(ext.maximum - ext.minimum),
        maximum=_real(ext.maximum),
        minimum=_real(ext.minimum),
        window=Window(last=1.0, unit="periods"),
        t_start=_real(zero),
        t_stop=_real(zero + 2.0 * np.pi),
        n_samples=0,
        refined=True,
        source="Fourier series",
    )
