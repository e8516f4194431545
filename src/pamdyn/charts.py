r"""Stability charts over physical parameters, the safe operating map, Table 2 stability.

The paper promises "parametric instability regions ... to specify the safe
operating range" [1]_.  First-order multiple scales sees only the first tongues
(near :math:`\Omega = 2` and :math:`\Omega = 1`); the charts here are exact: each
grid point is a Floquet analysis of the homogeneous Eq. (7)
(`pamdyn.floquet.floquet_analysis`), so every tongue that the grid resolves --
near :math:`\Omega = 2/n` for n = 1, 2, 3, ... -- appears.

A chart is drawn over any two of

==================  ===============================  ========  ============
name                parameter                        SI unit   shown in
==================  ===============================  ========  ============
``frequency``       excitation frequency             Hz        Hz
``frequency_ratio`` :math:`\Omega = \bar\Omega/\omega_0`   1   1
``amplitude``       pressure amplitude :math:`P_0`   Pa        kPa
``mean``            mean pressure :math:`P_m`        Pa        kPa
``stiffness``       spring stiffness k               N/m       N/mm
``mu``              damping :math:`\mu` (Eq. 6)      1         1
``mass``            mass m                           kg        kg
==================  ===============================  ========  ============

Inputs are SI (the ``frequency`` axis in Hz); the records convert to the display
units only in `StabilityChart.to_xarray` and in the plots.  In physical
coordinates :math:`\omega_0` depends on :math:`P_m`, :math:`P_0`, k and m (Eq. 5),
so the oscillators are built over the broadcast grid with
`NondimensionalOscillator.from_system`; nothing is re-derived here.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (4)-(7), Table 1 and Table 2.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pamdyn import _validate
from pamdyn.floquet import DEFAULT_STABILITY_RTOL, FloquetResult, Method, floquet_analysis
from pamdyn.oscillator import NondimensionalOscillator
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import NondimensionalDamping, PAMSystem

__all__ = [
    "CHART_PARAMETERS",
    "CaseStability",
    "MMSTransitionCurve",
    "SafeOperatingMap",
    "StabilityChart",
    "paper_case_stability",
    "safe_operating_map",
    "stability_chart",
]

_FloatArray: TypeAlias = NDArray[np.float64]
Stroke: TypeAlias = float | tuple[float, float] | None


@dataclass(frozen=True, slots=True)
class _Parameter:
    label: str
    si_unit: str
    display_unit: str
    display_scale: float  # display value = SI value * display_scale


#: The parameters a chart can sweep: name -> (label, SI unit, display unit, scale).
CHART_PARAMETERS: dict[str, _Parameter] = {
    "frequency": _Parameter("excitation frequency", "Hz", "Hz", 1.0),
    "frequency_ratio": _Parameter("frequency ratio Omega", "1", "1", 1.0),
    "amplitude": _Parameter("pressure amplitude P0", "Pa", "kPa", 1e-3),
    "mean": _Parameter("mean pressure Pm", "Pa", "kPa", 1e-3),
    "stiffness": _Parameter("spring stiffness k", "N/m", "N/mm", 1e-3),
    "mu": _Parameter("damping mu", "1", "1", 1.0),
    "mass": _Parameter("mass m", "kg", "kg", 1.0),
}
_FREQUENCY_AXES = ("frequency", "frequency_ratio")


# ------------------------------------------------------------------------ records
@dataclass(frozen=True, slots=True, kw_only=True)
class MMSTransitionCurve:
    r"""A multiple-scales transition curve in the chart's coordinates.

    Attributes
    ----------
    resonance : {"principal", "simple"}
        Tongue near :math:`\Omega = 2` or :math:`\Omega = 1`.
    order : int
        Order of the approximation (1: first-order multiple scales, Eqs. 9-13).
    parameter : ndarray
        Values of the chart's non-frequency axis (SI).
    lower, upper : ndarray
        Bounds on the frequency axis (SI: Hz, or Ω for ``frequency_ratio``);
        NaN where damping closes the tongue.
    """

    resonance: str
    order: int
    parameter: _FloatArray
    lower: _FloatArray
    upper: _FloatArray


@dataclass(frozen=True, slots=True, kw_only=True)
class StabilityChart:
    r"""Floquet stability of the trivial state of Eq. (7) of [1]_ over a 2-D grid.

    Attributes
    ----------
    x_name, y_name : str
        Swept parameters (keys of `CHART_PARAMETERS`).
    x, y : ndarray
        Grid coordinates in SI units (frequency in Hz); the arrays of `floquet`
        have shape ``(y.size, x.size)``.
    floquet : FloquetResult
        The analysis at every grid point (multipliers, growth rates, ...).
    system : PAMSystem
        The base system (the swept fields replaced at each point).
    fixed : tuple of (str, float)
        The parameters held fixed, in SI units.
    mms_curves : tuple of MMSTransitionCurve
        Multiple-scales transition curves for the overlay (empty when neither
        axis is a frequency or `pamdyn.mms` is not available).
    notes : tuple of str
        Model-validity warnings raised while building the grid, recorded once each.
    """

    x_name: str
    y_name: str
    x: _FloatArray
    y: _FloatArray
    floquet: FloquetResult
    system: PAMSystem
    fixed: tuple[tuple[str, float], ...]
    mms_curves: tuple[MMSTransitionCurve, ...] = field(default=())
    notes: tuple[str, ...] = field(default=())

    # ---------------------------------------------------------------- views
    @property
    def stable(self) -> NDArray[np.bool_]:
        """Stability of the trivial state, shape (ny, nx)."""
        return self.floquet.stable

    @property
    def max_abs_multiplier(self) -> _FloatArray:
        r""":math:`\max|\rho|`, shape (ny, nx)."""
        return self.floquet.max_abs_multiplier

    @property
    def growth_rate_per_s(self) -> _FloatArray:
        """Growth (> 0) or decay (< 0) rate of the free motion in 1/s, shape (ny, nx)."""
        return self.floquet.growth_rate_per_s

    @property
    def Omega(self) -> _FloatArray:
        r"""Frequency ratio :math:`\Omega` at each grid point."""
        osc = self.floquet.oscillator
        return np.asarray(np.broadcast_to(np.asarray(osc.Omega), self.floquet.shape))

    @property
    def omega0(self) -> _FloatArray:
        r""":math:`\omega_0` in rad/s at each grid point (Eq. 5)."""
        osc = self.floquet.oscillator
        return np.asarray(np.broadcast_to(np.asarray(osc.omega0), self.floquet.shape))

    @property
    def unstable_fraction(self) -> float:
        """Fraction of grid points whose trivial state is unstable."""
        return float(np.count_nonzero(~self.stable) / self.stable.size)

    def display(self, axis: Literal["x", "y"]) -> tuple[_FloatArray, str]:
        """Return an axis in display units and its label with the unit.

        Parameters
        ----------
        axis : {"x", "y"}
            Which axis.  Any value other than ``"x"`` is read as ``"y"`` (not
            checked).

        Returns
        -------
        values : ndarray
            The axis values in its display unit (Hz, kPa, N/mm, kg or pure
            numbers; see `CHART_PARAMETERS`).
        label : str
            The axis label with the unit in parentheses, e.g.
            ``"pressure amplitude P0 (kPa)"``; no unit for a pure number.
        """
        name = self.x_name if axis == "x" else self.y_name
        values = self.x if axis == "x" else self.y
        p = CHART_PARAMETERS[name]
        unit = "" if p.display_unit == "1" else f" ({p.display_unit})"
        return np.asarray(values * p.display_scale), f"{p.label}{unit}"

    def to_xarray(self) -> Any:
        """Return the chart as an `xarray.Dataset` in display units (imports xarray).

        Coordinates carry ``units`` and ``long_name`` attributes; data variables
        are ``stable``, ``max_abs_multiplier``, ``growth_rate_per_s`` (1/s),
        ``growth_rate`` (1/τ), ``multiplier_sign``, ``Omega`` and ``omega0`` (rad/s).

        Returns
        -------
        xarray.Dataset
            Dimensions ``(y_name, x_name)``, coordinates in display units (see
            `display`); the attributes hold the title, the stability tolerance,
            the Floquet method and message, the fixed parameters (in display
            units, the unit in the key) and the notes.
        """
        import xarray as xr

        coords = {}
        for axis, name in (("y", self.y_name), ("x", self.x_name)):
            values, _ = self.display(axis)  # type: ignore[arg-type]
            p = CHART_PARAMETERS[name]
            coords[name] = (name, values, {"units": p.display_unit, "long_name": p.label})
        dims = (self.y_name, self.x_name)
        f = self.floquet
        data = {
            "stable": (
                dims, np.asarray(f.stable), {"units": "1", "long_name": "trivial state stable"},
            ),
            "max_abs_multiplier": (
                dims, np.asarray(f.max_abs_multiplier),
                {"units": "1", "long_name": "largest Floquet multiplier modulus"},
            ),
            "growth_rate_per_s": (
                dims, np.asarray(f.growth_rate_per_s),
                {"units": "1/s", "long_name": "growth rate of the free motion"},
            ),
            "growth_rate": (
                dims, np.asarray(f.growth_rate),
                {"units": "1", "long_name": "growth rate per unit tau"},
            ),
            "multiplier_sign": (
                dims, np.asarray(f.multiplier_sign),
                {"units": "1", "long_name": "sign of real multipliers (0: complex pair)"},
            ),
            "Omega": (dims, self.Omega, {"units": "1", "long_name": "frequency ratio"}),
            "omega0": (dims, self.omega0, {"units": "rad/s", "long_name": "natural frequency"}),
        }  # fmt: skip
        attrs: dict[str, Any] = {
            "title": "Floquet stability of the trivial state of Eq. (7), Kalita & Dwivedy",
            "stability_rtol": f.tolerance,
            "method": f.method,
            "message": f.message,
        }
        for name, value in self.fixed:
            par = CHART_PARAMETERS[name]
            attrs[f"{name} ({par.display_unit})"] = value * par.display_scale
        attrs["notes"] = " | ".join(self.notes)
        return xr.Dataset(data, coords=coords, attrs=attrs)


# ------------------------------------------------------------------- grid building
def _axis(spec: tuple[str, ArrayLike], which: str) -> tuple[str, _FloatArray]:
    try:
        name, values = spec
    except (TypeError, ValueError):
        raise ValueError(
            f"`{which}` must be a pair (name, values), e.g. "
            f"('frequency', np.linspace(1, 14, 200)); got {spec!r}."
        ) from None
    _validate.choice(which, name, tuple(CHART_PARAMETERS))
    arr = np.asarray(_validate.finite(f"{which} values", values), dtype=np.float64).reshape(-1)
    if arr.size < 1:
        raise ValueError(f"`{which}` needs at least one value; got an empty array.")
    return name, arr


def _grid_oscillator(
    system: PAMSystem,
    grid: dict[str, _FloatArray],
    *,
    eps: float | None,
) -> NondimensionalOscillator:
    """Build Eq. (7) over the broadcast grid of physical parameters (Eqs. 3-6)."""
    sys_ = system
    if "stiffness" in grid:
        sys_ = dataclasses.replace(sys_, stiffness=grid["stiffness"])
    if "mass" in grid:
        sys_ = dataclasses.replace(sys_, mass=grid["mass"])
    if "mu" in grid:
        e = sys_.damping.eps if isinstance(sys_.damping, NondimensionalDamping) else (eps or 0.1)
        sys_ = dataclasses.replace(sys_, damping=NondimensionalDamping(mu=grid["mu"], eps=e))
    mean, amplitude = grid["mean"], grid["amplitude"]
    if "frequency_ratio" in grid:
        pressure = sys_.tuned_pressure(
            mean=mean, amplitude=amplitude, frequency_ratio=grid["frequency_ratio"]
        )
    else:
        pressure = HarmonicPressure.from_hz(
            mean=mean, amplitude=amplitude, frequency_hz=grid["frequency"]
        )
    return NondimensionalOscillator.from_system(sys_, pressure, eps=eps)


def _collect(notes: list[str], caught: list[warnings.WarningMessage]) -> None:
    for w in caught:
        text = str(w.message)
        if text not in notes:
            notes.append(text)


def _mms_curves(
    system: PAMSystem,
    freq_name: str,
    other_name: str,
    other: _FloatArray,
    base: dict[str, _FloatArray],
    eps: float | None,
    notes: list[str],
    orders: Sequence[int],
) -> tuple[MMSTransitionCurve, ...]:
    """Transition curves of `pamdyn.mms` along the non-frequency axis, in chart units."""
    try:
        from pamdyn.mms import transition_frequencies
    except ImportError:  # pragma: no cover - pamdyn.mms is part of the package
        notes.append("pamdyn.mms is not available: no multiple-scales overlay.")
        return ()
    grid = dict(base)
    grid[other_name] = other
    grid[freq_name] = np.asarray(1.0)  # any value: the transition curves ignore it
    curves = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        osc = _grid_oscillator(system, grid, eps=eps)
        scale = (
            np.ones(osc.shape)
            if freq_name == "frequency_ratio"
            else np.asarray(osc.omega0) / (2.0 * math.pi)
        )
        for order in orders:
            for resonance in ("principal", "simple"):
                lo, hi = transition_frequencies(osc, resonance=resonance, order=order)
                curves.append(
                    MMSTransitionCurve(
                        resonance=resonance,
                        order=int(order),
                        parameter=np.broadcast_to(other, np.shape(lo)).copy(),
                        lower=np.asarray(lo * scale),
                        upper=np.asarray(hi * scale),
                    )
                )
    _collect(notes, caught)
    return tuple(curves)


def _default_axes(
    x: tuple[str, ArrayLike] | None, y: tuple[str, ArrayLike] | None
) -> tuple[tuple[str, ArrayLike], tuple[str, ArrayLike]]:
    if x is None:
        x = ("frequency", np.linspace(0.5, 14.0, 400))  # Hz: Omega ~ 0.08 .. 2.2 for Table 1
    if y is None:
        y = ("amplitude", np.linspace(0.0, 70e3, 400))  # Pa: Table 2 goes up to 70 kPa
    return x, y


def stability_chart(
    system: PAMSystem | None = None,
    *,
    x: tuple[str, ArrayLike] | None = None,
    y: tuple[str, ArrayLike] | None = None,
    mean: float = 30e3,
    amplitude: float = 7e3,
    frequency: float | None = None,
    frequency_ratio: float = 2.0,
    eps: float | None = None,
    rtol: float = DEFAULT_STABILITY_RTOL,
    method: Method = "auto",
    mms_orders: Sequence[int] = (1,),
) -> StabilityChart:
    r"""Exact Floquet stability chart of Eq. (7) of [1]_ over two physical parameters.

    Parameters
    ----------
    system : PAMSystem, optional
        The system; default `PAMSystem.from_paper()` (Table 1).
    x, y : (str, array_like), optional
        Swept parameters and their values in SI units (see `CHART_PARAMETERS`).
        Defaults: ``("frequency", linspace(0.5, 14, 400))`` Hz by
        ``("amplitude", linspace(0, 70e3, 400))`` Pa (the range of Table 2), a
        400 x 400 chart over :math:`\Omega \approx 0.08 \dots 2.2`, i.e. the tongues
        near :math:`\Omega = 2/n` for n = 1 ... 25.  Above :math:`P_0 = P_m` the
        gauge pressure goes negative during part of the cycle; the chart records
        that warning in `StabilityChart.notes`.
    mean, amplitude : float, optional
        :math:`P_m` and :math:`P_0` in Pa where they are not swept (Table 1: 30 and 7 kPa).
    frequency : float, optional
        Excitation frequency in Hz where no frequency axis is swept; if None,
        the frequency is `frequency_ratio` times :math:`\omega_0` at each point.
    frequency_ratio : float, optional
        :math:`\Omega` where no frequency axis is swept and `frequency` is None (default 2).
    eps : float, optional
        Bookkeeping parameter; default that of the system's damping (0.1).
    rtol : float, optional
        Stability tolerance (see `pamdyn.floquet.floquet_analysis`).
    method : {"auto", "numba", "numpy", "solve_ivp"}, optional
        Floquet backend.
    mms_orders : sequence of int, optional
        Orders of the multiple-scales transition curves to compute for the
        overlay (default first order only; ``(1, 2)`` adds the second-order
        curves of `pamdyn.mms`; ``()`` none).

    Returns
    -------
    StabilityChart
        Frozen record; arrays have shape ``(len(y values), len(x values))``.

    Raises
    ------
    ValueError
        If an axis is unknown or repeated, a value is out of range, or the
        muscle overcomes the spring somewhere on the grid (no equilibrium).

    Notes
    -----
    The grid is built with broadcasting (``y`` along axis 0, ``x`` along axis 1),
    so the whole chart is one call of `pamdyn.floquet.floquet_analysis`.  A
    tongue narrower than the grid spacing can fall between grid points; the
    Table 1 tongues of order n > 3 are closed by damping at these amplitudes.

    Examples
    --------
    >>> import numpy as np
    >>> chart = stability_chart(x=("frequency", np.linspace(11, 14, 7)),
    ...                         y=("amplitude", np.array([7e3, 30e3])))
    >>> chart.stable.shape, bool(chart.stable.all())
    ((2, 7), False)
    """
    sys_ = PAMSystem.from_paper() if system is None else system
    x, y = _default_axes(x, y)
    x_name, xv = _axis(x, "x")
    y_name, yv = _axis(y, "y")
    if x_name == y_name:
        raise ValueError(f"`x` and `y` must be different parameters; got {x_name!r} twice.")
    if x_name in _FREQUENCY_AXES and y_name in _FREQUENCY_AXES:
        raise ValueError("only one of `x` and `y` can be a frequency axis.")
    grid: dict[str, _FloatArray] = {
        "mean": np.asarray(mean, dtype=np.float64),
        "amplitude": np.asarray(amplitude, dtype=np.float64),
    }
    fixed: list[tuple[str, float]] = [
        (k, float(v)) for k, v in grid.items() if k not in (x_name, y_name)
    ]
    if x_name not in _FREQUENCY_AXES and y_name not in _FREQUENCY_AXES:
        if frequency is None:
            grid["frequency_ratio"] = np.asarray(
                _validate.positive("frequency_ratio", frequency_ratio), dtype=np.float64
            )
            fixed.append(("frequency_ratio", float(frequency_ratio)))
        else:
            grid["frequency"] = np.asarray(
                _validate.positive("frequency", frequency, "Hz"), dtype=np.float64
            )
            fixed.append(("frequency", float(frequency)))
    base = dict(grid)
    grid[x_name] = xv[None, :]
    grid[y_name] = yv[:, None]
    notes: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        osc = _grid_oscillator(sys_, grid, eps=eps)
    _collect(notes, caught)
    result = floquet_analysis(osc, rtol=rtol, method=method)
    curves: tuple[MMSTransitionCurve, ...] = ()
    if mms_orders:
        if x_name in _FREQUENCY_AXES:
            curves = _mms_curves(sys_, x_name, y_name, yv, base, eps, notes, mms_orders)
        elif y_name in _FREQUENCY_AXES:
            curves = _mms_curves(sys_, y_name, x_name, xv, base, eps, notes, mms_orders)
    for arr in (xv, yv):
        arr.setflags(write=False)
    return StabilityChart(
        x_name=x_name,
        y_name=y_name,
        x=xv,
        y=yv,
        floquet=result,
        system=sys_,
        fixed=tuple(fixed),
        mms_curves=curves,
        notes=tuple(notes),
    )


# ------------------------------------------------------------- safe operating map
@dataclass(frozen=True, slots=True, kw_only=True)
class SafeOperatingMap:
    r"""Where the motion of Eq. (7) stays bounded, and (optionally) within the stroke.

    Attributes
    ----------
    chart : StabilityChart
        The Floquet chart (``chart.stable`` is the boundedness criterion).
    bounded : ndarray of bool
        The trivial state is stable, so the forced response is bounded (a linear
        equation: its forced response is bounded exactly when the homogeneous
        one decays or is neutrally stable).
    within_stroke : ndarray of bool or None
        The periodic steady state (harmonic balance, `pamdyn.steady`) stays
        within `stroke`; None if no stroke was asked for.
    safe : ndarray of bool
        ``bounded & within_stroke`` (or ``bounded`` alone).
    stroke : None, float or (float, float)
        The stroke criterion in m: a largest peak-to-peak swing, or the allowed
        interval (lower, upper) of the displacement from the unstressed position.
    steady : object or None
        The `pamdyn.steady.SteadyState` of the grid, when a stroke was checked.
    notes : tuple of str
        How the stroke was checked, and anything that could not be.
    """

    chart: StabilityChart
    bounded: NDArray[np.bool_]
    within_stroke: NDArray[np.bool_] | None
    safe: NDArray[np.bool_]
    stroke: Stroke
    steady: Any = None
    notes: tuple[str, ...] = ()

    @property
    def safe_fraction(self) -> float:
        """Fraction of grid points that are safe."""
        return float(np.count_nonzero(self.safe) / self.safe.size)


def _stroke_check(
    osc: NondimensionalOscillator, bounded: NDArray[np.bool_], stroke: Stroke, system: PAMSystem
) -> tuple[NDArray[np.bool_] | None, Any, list[str]]:
    """Steady-state stroke check via `pamdyn.steady` (the steady-state engineer's hook)."""
    notes: list[str] = []
    try:
        from pamdyn.steady import periodic_steady_state
    except ImportError:  # pragma: no cover - pamdyn.steady is part of the package
        return None, None, ["pamdyn.steady is not available: the stroke was not checked."]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        steady = periodic_steady_state(osc, check_stability=False, system=system)
    _collect(notes, caught)
    length = np.asarray(osc.length)
    top = np.asarray(steady.maximum) * length  # m
    bottom = np.asarray(steady.minimum) * length  # m
    if isinstance(stroke, tuple):
        lo, hi = (float(_validate.finite("stroke", s, "m")) for s in stroke)
        if not lo < hi:
            raise ValueError(
                f"`stroke` must be (lower, upper) with lower < upper m; got {stroke!r}."
            )
        inside = (bottom >= lo) & (top <= hi)
        notes.append(f"stroke: displacement within [{lo * 1e3:g}, {hi * 1e3:g}] mm.")
    else:
        s = float(_validate.positive("stroke", float(stroke) if stroke is not None else 0.0, "m"))
        inside = (top - bottom) <= s
        notes.append(f"stroke: peak-to-peak swing <= {s * 1e3:g} mm.")
    inside = np.where(np.isfinite(top) & np.isfinite(bottom), inside, False) & bounded
    return np.asarray(inside), steady, notes


def safe_operating_map(
    system: PAMSystem | None = None,
    *,
    x: tuple[str, ArrayLike] | None = None,
    y: tuple[str, ArrayLike] | None = None,
    stroke: Stroke = None,
    **chart_options: Any,
) -> SafeOperatingMap:
    r"""Return the safe operating map of a system: bounded motion, optionally within the stroke.

    Parameters
    ----------
    system : PAMSystem, optional
        Default `PAMSystem.from_paper()` (Table 1).
    x, y : (str, array_like), optional
        Axes as in `stability_chart` (same defaults).
    stroke : None, float or (float, float), optional
        None (default): safe means bounded (Floquet-stable trivial state).  A
        float: also require the steady peak-to-peak swing to be at most this many
        metres.  A pair ``(lower, upper)`` in m: also require the steady
        displacement (from the unstressed position, Eq. 1) to stay in that
        interval.  The steady state is the exact periodic solution of Eq. (7)
        from `pamdyn.steady.periodic_steady_state` (harmonic balance).
    **chart_options
        Passed to `stability_chart` (``mean``, ``amplitude``, ``rtol``, ...).

    Returns
    -------
    SafeOperatingMap
        Frozen record with `bounded`, `within_stroke` and `safe` on the chart grid.

    Examples
    --------
    >>> import numpy as np
    >>> m = safe_operating_map(x=("frequency", np.array([5.0, 12.7])),
    ...                        y=("amplitude", np.array([7e3])), stroke=(0.0, 0.074))
    >>> m.bounded.tolist(), m.safe.tolist()
    ([[True, False]], [[True, False]])
    """
    chart = stability_chart(system, x=x, y=y, **chart_options)
    bounded = np.asarray(chart.stable)
    if stroke is None:
        return SafeOperatingMap(
            chart=chart, bounded=bounded, within_stroke=None, safe=bounded, stroke=None,
            notes=("safe = bounded (Floquet); no stroke criterion given.",),
        )  # fmt: skip
    inside, steady, notes = _stroke_check(chart.floquet.oscillator, bounded, stroke, chart.system)
    safe = bounded if inside is None else bounded & inside
    return SafeOperatingMap(
        chart=chart,
        bounded=bounded,
        within_stroke=inside,
        safe=np.asarray(safe),
        stroke=stroke,
        steady=steady,
        notes=tuple(notes),
    )


# --------------------------------------------------------------- Table 2 stability
@dataclass(frozen=True, slots=True, kw_only=True)
class CaseStability:
    r"""Floquet stability of the trivial state for each case and frequency ratio.

    Arrays have shape ``(n_cases, n_ratios)``.

    Attributes
    ----------
    labels : tuple of str
        Case labels ("case 1", ...).
    stiffness, amplitude, mean, mu : ndarray, shape (n_cases,)
        k in N/m, :math:`P_0` and :math:`P_m` in Pa, μ.
    frequency_ratios : ndarray, shape (n_ratios,)
        :math:`\Omega` values (1: simple, 2: principal parametric resonance).
    floquet : FloquetResult
        Full results, shape (n_cases, n_ratios).
    notes : tuple of str
        Model-validity warnings raised while building the cases (case 3 of Table 2
        has P0 > Pm, a negative gauge pressure), recorded once each.
    """

    labels: tuple[str, ...]
    stiffness: _FloatArray
    amplitude: _FloatArray
    mean: _FloatArray
    mu: _FloatArray
    frequency_ratios: _FloatArray
    floquet: FloquetResult
    notes: tuple[str, ...] = ()

    @property
    def stable(self) -> NDArray[np.bool_]:
        """Stability of the trivial state."""
        return self.floquet.stable

    @property
    def max_abs_multiplier(self) -> _FloatArray:
        r""":math:`\max|\rho|`."""
        return self.floquet.max_abs_multiplier

    @property
    def growth_rate_per_s(self) -> _FloatArray:
        """Growth (> 0) or decay (< 0) rate in 1/s."""
        return self.floquet.growth_rate_per_s

    def rows(self) -> list[dict[str, Any]]:
        r"""Return one dict per (case, Ω) with units in the keys (for tables and CSV).

        Returns
        -------
        list of dict
            Case by case, Ω by Ω (``n_cases * n_ratios`` rows), with the keys
            ``"case"``, ``"k (N/mm)"``, ``"P0 (kPa)"``, ``"Pm (kPa)"``, ``"mu"``,
            ``"Omega"``, ``"frequency (Hz)"`` (:math:`\Omega\omega_0/2\pi`),
            ``"stable"`` (bool), ``"max |rho|"`` and ``"growth rate (1/s)"``;
            values are Python floats, str and bool.
        """
        out = []
        f = self.floquet
        for i, label in enumerate(self.labels):
            for j, W in enumerate(self.frequency_ratios):
                out.append(
                    {
                        "case": label,
                        "k (N/mm)": float(self.stiffness[i]) / 1e3,
                        "P0 (kPa)": float(self.amplitude[i]) / 1e3,
                        "Pm (kPa)": float(self.mean[i]) / 1e3,
                        "mu": float(self.mu[i]),
                        "Omega": float(W),
                        "frequency (Hz)": float(
                            W * np.asarray(f.oscillator.omega0)[i, 0] / (2 * math.pi)
                        ),
                        "stable": bool(f.stable[i, j]),
                        "max |rho|": float(f.max_abs_multiplier[i, j]),
                        "growth rate (1/s)": float(f.growth_rate_per_s[i, j]),
                    }
                )
        return out

    def to_xarray(self) -> Any:
        """Return the table as an `xarray.Dataset` over (case, Omega) (imports xarray).

        Returns
        -------
        xarray.Dataset
            Variables ``stable``, ``max_abs_multiplier`` and ``growth_rate_per_s``
            (1/s) over ``(case, Omega)``, and ``stiffness`` (N/mm), ``amplitude``
            and ``mean`` (kPa) and ``mu`` over ``case``; every variable carries
            its ``units``.  The attributes hold the stability tolerance and the
            Floquet message.
        """
        import xarray as xr

        f = self.floquet
        dims = ("case", "Omega")
        return xr.Dataset(
            {
                "stable": (dims, np.asarray(f.stable), {"units": "1"}),
                "max_abs_multiplier": (dims, np.asarray(f.max_abs_multiplier), {"units": "1"}),
                "growth_rate_per_s": (dims, np.asarray(f.growth_rate_per_s), {"units": "1/s"}),
                "stiffness": ("case", self.stiffness * 1e-3, {"units": "N/mm"}),
                "amplitude": ("case", self.amplitude * 1e-3, {"units": "kPa"}),
                "mean": ("case", self.mean * 1e-3, {"units": "kPa"}),
                "mu": ("case", self.mu, {"units": "1"}),
            },
            coords={
                "case": ("case", list(self.labels)),
                "Omega": ("Omega", self.frequency_ratios, {"units": "1"}),
            },
            attrs={"stability_rtol": f.tolerance, "message": f.message},
        )


def _case_tuple(case: Any, index: int) -> tuple[str, float, float, float, float]:
    if all(hasattr(case, a) for a in ("stiffness", "P0", "Pm", "mu")):  # pamdyn.paper.PaperCase
        number = getattr(case, "number", index + 1)
        return f"case {number}", case.stiffness, case.P0, case.Pm, case.mu
    try:
        if len(case) == 5:
            number, k, P0, Pm, mu = case
            return f"case {number}", float(k), float(P0), float(Pm), float(mu)
        k, P0, Pm, mu = case
    except (TypeError, ValueError):
        raise ValueError(
            "each case must be a pamdyn.paper.PaperCase, (k N/m, P0 Pa, Pm Pa, mu) or "
            f"(number, k, P0, Pm, mu); got {case!r}."
        ) from None
    return f"case {index + 1}", float(k), float(P0), float(Pm), float(mu)


def paper_case_stability(
    cases: Sequence[Any] | None = None,
    *,
    frequency_ratios: ArrayLike = (1.0, 2.0),
    eps: float = 0.1,
    system: PAMSystem | None = None,
    rtol: float = DEFAULT_STABILITY_RTOL,
    method: Method = "auto",
) -> CaseStability:
    r"""Return the Floquet stability of the Table 2 cases of [1]_ at Ω = 1 and Ω = 2.

    Parameters
    ----------
    cases : sequence, optional
        `pamdyn.paper.PaperCase` records, or tuples ``(k N/m, P0 Pa, Pm Pa, mu)``
        or ``(number, k, P0, Pm, mu)``.  Default: the five cases of Table 2
        (a private copy, `_TABLE2_CASES`).
    frequency_ratios : array_like, optional
        :math:`\Omega = \bar\Omega/\omega_0` values (default 1 and 2, the paper's
        simple and principal parametric resonance).
    eps : float, optional
        Bookkeeping parameter (Table 1: 0.1); μ of each case multiplies it.
    system : PAMSystem, optional
        Base system for the muscle and mass (default Table 1); k and μ are
        replaced by each case's.
    rtol, method
        As in `pamdyn.floquet.floquet_analysis`.

    Returns
    -------
    CaseStability
        Stable or not, :math:`\max|\rho|` and the growth/decay rate in 1/s.

    Examples
    --------
    >>> t = paper_case_stability()
    >>> t.stable.tolist()[0]  # case 1: Omega = 1 stable, Omega = 2 in the principal tongue
    [True, False]
    """
    if cases is None:
        from pamdyn.paper import load_paper

        cases = load_paper().cases
    rows = [_case_tuple(c, i) for i, c in enumerate(cases)]
    if not rows:
        raise ValueError("`cases` must contain at least one case; got an empty sequence.")
    labels = tuple(r[0] for r in rows)
    k, P0, Pm, mu = (np.array([r[i] for r in rows], dtype=np.float64) for i in range(1, 5))
    ratios = np.asarray(
        _validate.positive("frequency_ratios", frequency_ratios), dtype=np.float64
    ).reshape(-1)
    base = PAMSystem.from_paper() if system is None else system
    sys_ = dataclasses.replace(
        base, stiffness=k[:, None], damping=NondimensionalDamping(mu=mu[:, None], eps=eps)
    )
    notes: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        # case 3 has P0 > Pm (negative gauge pressure): the paper's own choice, recorded
        warnings.simplefilter("always")
        pressure = sys_.tuned_pressure(
            mean=Pm[:, None], amplitude=P0[:, None], frequency_ratio=ratios[None, :]
        )
        osc = NondimensionalOscillator.from_system(sys_, pressure, eps=eps)
    _collect(notes, caught)
    result = floquet_analysis(osc, rtol=rtol, method=method)
    return CaseStability(
        labels=labels,
        stiffness=k,
        amplitude=P0,
        mean=Pm,
        mu=mu,
        frequency_ratios=ratios,
        floquet=result,
        notes=tuple(notes),
    )
