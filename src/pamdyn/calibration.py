r"""Calibrate the muscle law of Eq. (2) of [1]_ from measurements, and carry the uncertainty on.

The paper says the constants :math:`c_1, c_2, c_3, d_1, d_2` of Eq. (2) "should be
determined from experiments".  This module does that, with the statistics a
designer needs to know how far to trust them:

* `fit_muscle` fits the five constants to measured (pressure, displacement,
  force) triples by linear least squares, with standard errors, covariance,
  t-based confidence intervals, R², residuals and the condition number, and
  refuses (``ValueError``) or warns (`CalibrationWarning`) when the data cannot
  identify the constants;
* `read_muscle_csv` / `fit_muscle_csv` read the data from a CSV file whose
  header carries the units (``pressure [kPa],displacement [mm],force [N]``);
* `propagate_uncertainty` samples the fitted constants from their sampling
  distribution and reports intervals on the static offset, the steady
  amplitude and the largest Floquet multiplier at an operating point.

Eq. (2) is linear in the constants,

.. math::

    F = c_1\frac{x}{l_{max}} + c_2\frac{P x}{l_{max}} + c_3\frac{P^2 x}{l_{max}}
        + d_1 + d_2 P ,

so the fit is ordinary least squares with the design-matrix columns
:math:`x/l_{max},\ P x/l_{max},\ P^2 x/l_{max},\ 1,\ P`.  :math:`l_{max}` is not
fitted: it only sets the scale of :math:`c_1, c_2, c_3` and must be given.

All quantities are SI (Pa, m, N) except where a function says otherwise; the
CSV reader is the boundary where units are converted (by `pamdyn.units`).

References
----------
.. [1] B. Kalita and S. K. Dwivedy, "Dynamic analysis of a parametrically excited
   golden Muga silk embedded pneumatic artificial muscle", Eq. (2) and Table 1.
"""

from __future__ import annotations

import csv
import dataclasses
import difflib
import importlib.util
import math
import re
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pamdyn import _validate
from pamdyn.muscle import QuadraticPressureMuscle
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import PAMSystem

__all__ = [
    "CONSTANT_NAMES",
    "CONSTANT_UNITS",
    "ILL_CONDITIONED",
    "CalibrationWarning",
    "LackOfFit",
    "MuscleData",
    "MuscleFit",
    "QuantityInterval",
    "ResponseUncertainty",
    "design_matrix",
    "displacement_from_length",
    "fit_muscle",
    "fit_muscle_csv",
    "propagate_uncertainty",
    "read_muscle_csv",
]

_FloatArray = NDArray[np.float64]

#: The fitted constants of Eq. (2), in the order of the design-matrix columns.
CONSTANT_NAMES: tuple[str, ...] = ("c1", "c2", "c3", "d1", "d2")
#: SI unit of each constant (the unit of `MuscleFit.constants`).
CONSTANT_UNITS: tuple[str, ...] = ("N", "N/Pa", "N/Pa^2", "N", "N/Pa")
#: Display unit of each constant (Table 1's) and the factor from SI to it.
_DISPLAY: tuple[tuple[str, float], ...] = (
    ("N", 1.0),
    ("N/kPa", 1e3),
    ("N/kPa^2", 1e6),
    ("N", 1.0),
    ("N/kPa", 1e3),
)

#: Above this condition number of the column-scaled design matrix a
#: `CalibrationWarning` is issued: some combination of the constants is then
#: determined ~1e6 times worse than the constants one by one, so the individual
#: values (not the fitted force) are unreliable; the well-designed example data
#: set has a condition number of about 20.
ILL_CONDITIONED = 1e6


class CalibrationWarning(UserWarning):
    """The data identify the constants of Eq. (2) only weakly, or cannot test the model."""


# ------------------------------------------------------------------------- the design
def design_matrix(pressure: ArrayLike, displacement: ArrayLike, *, lmax: float) -> _FloatArray:
    r"""Return the least-squares design matrix of Eq. (2) of [1]_.

    .. math::

        A = \left[\frac{x}{l_{max}},\ \frac{P x}{l_{max}},\ \frac{P^2 x}{l_{max}},\
        1,\ P\right],\qquad F = A\,(c_1, c_2, c_3, d_1, d_2)^T .

    Parameters
    ----------
    pressure : array_like, shape (n,)
        Gauge pressure P in Pa.
    displacement : array_like, shape (n,)
        Displacement x in m from the unstressed position.
    lmax : float
        Maximum muscle length in m (> 0).

    Returns
    -------
    ndarray, shape (n, 5)
        The columns in the order of `CONSTANT_NAMES`.

    Examples
    --------
    >>> design_matrix([1e3], [0.074], lmax=0.074).tolist()
    [[1.0, 1000.0, 1000000.0, 1.0, 1000.0]]
    """
    P = np.asarray(pressure, dtype=np.float64).reshape(-1)
    xi = np.asarray(displacement, dtype=np.float64).reshape(-1) / float(lmax)
    # Eq. (2): F = (c1 + c2 P + c3 P^2) x/lmax + d1 + d2 P
    return np.column_stack([xi, P * xi, P**2 * xi, np.ones_like(P), P])


def _distinct(values: _FloatArray) -> int:
    """Return the number of distinct values (closer than 1e-9 of the range counts as one)."""
    span = float(np.max(np.abs(values))) if values.size else 0.0
    if span == 0.0:
        return 1 if values.size else 0
    return int(np.unique(np.round(values / span, 9)).size)


def _t_quantile(level: float, dof: int) -> float:
    from scipy import stats

    return float(stats.t.ppf(0.5 * (1.0 + level), dof))


def _check_level(level: float) -> float:
    lv = float(_validate.finite("level", level))
    if not 0.0 < lv < 1.0:
        raise ValueError(f"`level` must be in (0, 1); got {level!r}.")
    return lv


@dataclass(frozen=True, slots=True, kw_only=True)
class LackOfFit:
    r"""F test of Eq. (2) against a richer model that contains it.

    The richer model fits, at each distinct pressure separately, a polynomial of
    degree `degree` in x (1: a line, 2: a parabola).  Eq. (2) is such a line at
    every pressure, with slope and offset tied to P by the quadratic and linear
    laws, so the two models are nested and

    .. math::

        F = rac{(\mathrm{SSE}_{(2)} - \mathrm{SSE}_{rich})/(k - 5)}
                 {\mathrm{SSE}_{rich}/(n - k)}

    follows the F distribution with :math:`(k - 5, n - k)` degrees of freedom if
    Eq. (2) is right (Gaussian errors).  A small `p_value` means the data
    depend on pressure (or, with degree 2, on x) in a way Eq. (2) cannot follow;
    its intervals are then not to be trusted.

    Attributes
    ----------
    statistic : float
        The F statistic.
    p_value : float
        :math:`P(F_{k-5,\,n-k} \ge 	ext{statistic})`.
    dof_model, dof_residual : int
        :math:`k - 5` and :math:`n - k`.
    degree : int
        Degree in x of the per-pressure polynomials.
    """

    statistic: float
    p_value: float
    dof_model: int
    dof_residual: int
    degree: int

    def __str__(self) -> str:
        shape = "line" if self.degree == 1 else "parabola"
        return (
            f"lack of fit against a separate {shape} in x at each pressure: F = "
            f"{self.statistic:.3g} on ({self.dof_model}, {self.dof_residual}) degrees of "
            f"freedom, p = {self.p_value:.3g} (small p: Eq. (2) does not describe these data)"
        )


def _lack_of_fit(P: _FloatArray, x: _FloatArray, F: _FloatArray, sse: float) -> LackOfFit | None:
    """F test of Eq. (2) against per-pressure polynomials in x, or None if not possible."""
    span = float(np.max(np.abs(P))) or 1.0
    keys = np.round(P / span, 9)
    groups = [np.flatnonzero(keys == k) for k in np.unique(keys)]
    distinct_x = min(_distinct(x[g]) for g in groups)
    degree = min(2, distinct_x - 1)
    if degree < 1:
        return None
    k = len(groups) * (degree + 1)
    n = F.size
    if k <= 5 or n - k < 1:
        return None
    sse_rich = 0.0
    xs = float(np.max(np.abs(x))) or 1.0
    for g in groups:
        V = np.vander(x[g] / xs, degree + 1)
        coef, *_ = np.linalg.lstsq(V, F[g], rcond=None)
        res = F[g] - V @ coef
        sse_rich += float(res @ res)
    if sse_rich <= n * (1e-10 * float(np.max(np.abs(F)))) ** 2:  # noise-free: undefined
        return None
    from scipy import stats

    d1, d2 = k - 5, n - k
    stat = max(sse - sse_rich, 0.0) / d1 / (sse_rich / d2)
    return LackOfFit(
        statistic=stat,
        p_value=float(stats.f.sf(stat, d1, d2)),
        dof_model=d1,
        dof_residual=d2,
        degree=degree,
    )


def _muscle_of(theta: _FloatArray, lmax: float) -> QuadraticPressureMuscle:
    """Return the muscle whose constants are the columns (c1, c2, c3, d1, d2) of `theta`."""
    return QuadraticPressureMuscle(
        c1=theta[:, 0], c2=theta[:, 1], c3=theta[:, 2], d1=theta[:, 3], d2=theta[:, 4], lmax=lmax
    )


# ----------------------------------------------------------------------- the record
@dataclass(frozen=True, slots=True, kw_only=True)
class MuscleFit:
    r"""Least-squares estimate of the constants of Eq. (2) of [1]_, with its statistics.

    Built by `fit_muscle`; all arrays are read-only.  Constants are SI, in the
    order of `CONSTANT_NAMES` (c1 [N], c2 [N/Pa], c3 [N/Pa²], d1 [N], d2 [N/Pa]).

    Attributes
    ----------
    constants : ndarray, shape (5,)
        The estimates :math:`\hat\theta`.
    standard_errors : ndarray, shape (5,)
        :math:`\sqrt{\mathrm{diag}\,\Sigma}`.
    covariance : ndarray, shape (5, 5)
        :math:`\Sigma = s^2 (A^TA)^{-1}`, the estimated covariance of the estimates.
    level : float
        Confidence level of `intervals` (default 0.95).
    intervals : ndarray, shape (5, 2)
        :math:`\hat\theta \pm t_{\nu,(1+level)/2}\,\mathrm{se}`, the exact
        confidence intervals for independent Gaussian force errors.
    t_critical : float
        The t quantile used.
    r_squared : float
        :math:`1 - \sum r^2/\sum (F - \bar F)^2` (NaN if all forces are equal).
    residual_std : float
        :math:`s = \sqrt{\sum r^2/\nu}` in N.
    dof : int
        Residual degrees of freedom :math:`\nu = n - 5`.
    residuals : ndarray, shape (n,)
        Measured minus fitted force, N.
    fitted : ndarray, shape (n,)
        Fitted force, N.
    condition_number : float
        2-norm condition number of the design matrix with unit-norm columns.
    pressure, displacement, force : ndarray, shape (n,)
        The data (Pa, m, N).
    lmax : float
        Maximum muscle length in m (given, not fitted).
    n_pressures, n_displacements : int
        Numbers of distinct pressures and displacements in the data.
    warnings : tuple of str
        Identifiability warnings (also issued as `CalibrationWarning`).
    source : str
        Where the data came from (a path, or ``"<arrays>"``).
    lack_of_fit : LackOfFit or None
        F test of Eq. (2) against a richer model (see `LackOfFit`); None where
        the design does not allow it.
    """

    constants: _FloatArray
    standard_errors: _FloatArray
    covariance: _FloatArray
    level: float
    intervals: _FloatArray
    t_critical: float
    r_squared: float
    residual_std: float
    dof: int
    residuals: _FloatArray
    fitted: _FloatArray
    condition_number: float
    pressure: _FloatArray
    displacement: _FloatArray
    force: _FloatArray
    lmax: float
    n_pressures: int
    n_displacements: int
    warnings: tuple[str, ...] = field(default=())
    source: str = "<arrays>"
    lack_of_fit: LackOfFit | None = None

    def __post_init__(self) -> None:
        if self.constants.shape != (5,) or self.covariance.shape != (5, 5):
            raise ValueError(
                "`constants` must have shape (5,) and `covariance` (5, 5); got "
                f"{self.constants.shape} and {self.covariance.shape}."
            )
        _validate.positive("lmax", self.lmax, "m")
        _check_level(self.level)

    # ------------------------------------------------------------------ access
    @property
    def n_points(self) -> int:
        """Number of measurements."""
        return int(self.force.size)

    @property
    def correlation(self) -> _FloatArray:
        """Correlation matrix of the estimates, shape (5, 5)."""
        se = self.standard_errors
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.asarray(self.covariance / np.outer(se, se))

    def estimate(self, name: str) -> tuple[float, float, float, float]:
        """Return ``(value, standard error, lower, upper)`` of one constant, SI.

        Parameters
        ----------
        name : {"c1", "c2", "c3", "d1", "d2"}
            The constant.
        """
        i = CONSTANT_NAMES.index(_validate.choice("name", name, CONSTANT_NAMES))
        lo, hi = self.intervals[i]
        return (
            float(self.constants[i]),
            float(self.standard_errors[i]),
            float(lo),
            float(hi),
        )

    @property
    def muscle(self) -> QuadraticPressureMuscle:
        """The fitted muscle, Eq. (2), with the estimated constants."""
        c1, c2, c3, d1, d2 = (float(v) for v in self.constants)
        return QuadraticPressureMuscle(c1=c1, c2=c2, c3=c3, d1=d1, d2=d2, lmax=self.lmax)

    # -------------------------------------------------------------- prediction
    def predict(self, displacement: ArrayLike, pressure: ArrayLike) -> _FloatArray:
        """Return the fitted force in N at `displacement` [m] and `pressure` [Pa] (broadcast)."""
        x, P = np.broadcast_arrays(
            np.asarray(displacement, dtype=np.float64), np.asarray(pressure, dtype=np.float64)
        )
        A = design_matrix(P, x, lmax=self.lmax)
        return np.asarray((A @ self.constants).reshape(x.shape))

    def confidence_band(
        self,
        displacement: ArrayLike,
        pressure: ArrayLike,
        *,
        level: float | None = None,
        kind: Literal["mean", "prediction"] = "mean",
    ) -> tuple[_FloatArray, _FloatArray]:
        r"""Return the lower and upper band of the force in N at the given points.

        Parameters
        ----------
        displacement, pressure : array_like
            Points (m, Pa); they broadcast.
        level : float, optional
            Confidence level; default the fit's `level`.
        kind : {"mean", "prediction"}
            ``"mean"``: interval of the model force :math:`a^T\theta`,
            half-width :math:`t\sqrt{a^T\Sigma a}`; ``"prediction"``: interval of
            one new measurement, half-width :math:`t\sqrt{a^T\Sigma a + s^2}`.

        Returns
        -------
        lower, upper : ndarray
            Bands in N, of the broadcast shape.
        """
        _validate.choice("kind", kind, ("mean", "prediction"))
        lv = self.level if level is None else _check_level(level)
        t = self.t_critical if level is None else _t_quantile(lv, self.dof)
        x, P = np.broadcast_arrays(
            np.asarray(displacement, dtype=np.float64), np.asarray(pressure, dtype=np.float64)
        )
        A = design_matrix(P, x, lmax=self.lmax)
        var = np.einsum("ij,jk,ik->i", A, self.covariance, A)
        if kind == "prediction":
            var = var + self.residual_std**2
        half = t * np.sqrt(np.maximum(var, 0.0))
        mid = A @ self.constants
        return (mid - half).reshape(x.shape), (mid + half).reshape(x.shape)

    # ---------------------------------------------------------------- sampling
    def sample_constants(
        self,
        n: int,
        *,
        seed: int | np.random.Generator | None = 0,
        distribution: Literal["t", "normal"] = "t",
    ) -> _FloatArray:
        r"""Draw `n` sets of constants from the sampling distribution of the fit.

        Parameters
        ----------
        n : int
            Number of samples (>= 1).
        seed : int or numpy Generator, optional
            Seed (default 0, so results are reproducible) or a generator.
        distribution : {"t", "normal"}
            ``"t"`` (default): the multivariate t with :math:`\nu` degrees of
            freedom, centre :math:`\hat\theta` and scale :math:`\Sigma` -- the
            exact distribution of :math:`\theta` given the data for Gaussian
            errors of unknown variance and a flat prior; ``"normal"``:
            :math:`N(\hat\theta, \Sigma)`, which ignores the uncertainty of
            :math:`s` (the two agree for many points).

        Returns
        -------
        ndarray, shape (n, 5)
            SI constants in the order of `CONSTANT_NAMES`.
        """
        _validate.choice("distribution", distribution, ("t", "normal"))
        if int(n) < 1:
            raise ValueError(f"`n` must be >= 1; got {n!r}.")
        rng = np.random.default_rng(seed)
        # square root of Sigma through the (well-scaled) correlation matrix
        se = self.standard_errors
        safe = np.where(se > 0, se, 1.0)
        corr = self.covariance / np.outer(safe, safe)
        lam, Q = np.linalg.eigh(corr)
        root = (se[:, None] * Q) * np.sqrt(np.clip(lam, 0.0, None))[None, :]
        z = rng.standard_normal((int(n), 5))
        if distribution == "t":
            z = z * np.sqrt(self.dof / rng.chisquare(self.dof, size=(int(n), 1)))
        return np.asarray(self.constants[None, :] + z @ root.T)

    def sample_muscle(
        self,
        n: int,
        *,
        seed: int | np.random.Generator | None = 0,
        distribution: Literal["t", "normal"] = "t",
    ) -> QuadraticPressureMuscle:
        """Return one `QuadraticPressureMuscle` whose constants are arrays of `n` samples.

        See `sample_constants`; the muscle broadcasts like any array-valued one.
        """
        return _muscle_of(
            self.sample_constants(n, seed=seed, distribution=distribution), self.lmax
        )

    # ------------------------------------------------------------------ output
    def to_case_fragment(self, *, digits: int = 10) -> str:
        """Return the ``[muscle]`` section of a case file (TOML, with units).

        The text is accepted by `pamdyn.config.load_case` (alone, or pasted into
        a case file); the comment lines above the section record the source,
        the fit statistics and the confidence intervals.

        Parameters
        ----------
        digits : int, optional
            Significant digits of each constant (default 10, far below the
            statistical uncertainty, so that the round trip is exact enough).

        Returns
        -------
        str
            TOML text ending in a newline.
        """
        pct = f"{100 * self.level:g} %"
        lines = [
            "# Muscle constants of Eq. (2), least-squares fit by pamdyn (pamdyn.calibration)",
            f"# data: {self.source}; {self.n_points} points, {self.n_pressures} pressures, "
            f"{self.n_displacements} displacements",
            f"# R^2 = {self.r_squared:.6g}; residual std {self.residual_std:.4g} N "
            f"({self.dof} degrees of freedom); condition number {self.condition_number:.3g}",
            f"# {pct} confidence intervals (t distribution):",
        ]
        for i, name in enumerate(CONSTANT_NAMES):
            unit, f = _DISPLAY[i]
            lo, hi = self.intervals[i] * f
            lines.append(
                f"#   {name} in [{lo:.6g}, {hi:.6g}] {unit}"
                f" (standard error {self.standard_errors[i] * f:.3g} {unit})"
            )
        if self.lack_of_fit is not None:
            lines.append(f"# {self.lack_of_fit}")
        lines.extend(f"# warning: {w}" for w in self.warnings)
        lines.append("[muscle]")
        for i, name in enumerate(CONSTANT_NAMES):
            unit, f = _DISPLAY[i]
            lines.append(f'{name} = "{self.constants[i] * f:.{digits}g} {unit}"')
        lines.append(f'lmax = "{self.lmax * 1e3:.{digits}g} mm"')
        return "\n".join(lines) + "\n"

    def case_overrides(self, *, digits: int = 10) -> list[str]:
        """Return ``section.key=value`` overrides that put the fitted muscle into a case.

        For `pamdyn.config.load_case` (``overrides=``) or the CLI's ``--set``:
        ``['muscle.c1="-234.25 N"', ..., 'muscle.lmax="74 mm"']``.  Loading a
        case with them makes every derived quantity (ω0, a tuned frequency, the
        static offset) use the fitted constants.
        """
        out = []
        for i, name in enumerate(CONSTANT_NAMES):
            unit, f = _DISPLAY[i]
            out.append(f'muscle.{name}="{self.constants[i] * f:.{digits}g} {unit}"')
        out.append(f'muscle.lmax="{self.lmax * 1e3:.{digits}g} mm"')
        return out

    def to_dict(self) -> dict[str, object]:
        """Return the fit as plain data for JSON: every value as ``{"value", "unit"}``, SI."""

        def q(value: float, unit: str) -> dict[str, object]:
            return {"value": float(value), "unit": unit}

        constants: dict[str, object] = {}
        for i, name in enumerate(CONSTANT_NAMES):
            unit = CONSTANT_UNITS[i]
            constants[name] = {
                "value": float(self.constants[i]),
                "unit": unit,
                "standard_error": float(self.standard_errors[i]),
                "interval": [float(v) for v in self.intervals[i]],
            }
        return {
            "source": self.source,
            "equation": "F = (c1 + c2 P + c3 P^2) x/lmax + d1 + d2 P  (Eq. 2)",
            "constants": constants,
            "lmax": q(self.lmax, "m"),
            "level": self.level,
            "covariance": {"order": list(CONSTANT_NAMES), "matrix": self.covariance.tolist()},
            "correlation": self.correlation.tolist(),
            "r_squared": self.r_squared,
            "residual_std": q(self.residual_std, "N"),
            "dof": self.dof,
            "t_critical": self.t_critical,
            "condition_number": self.condition_number,
            "n_points": self.n_points,
            "n_pressures": self.n_pressures,
            "n_displacements": self.n_displacements,
            "pressure_range": {
                "value": [float(self.pressure.min()), float(self.pressure.max())],
                "unit": "Pa",
            },
            "displacement_range": {
                "value": [float(self.displacement.min()), float(self.displacement.max())],
                "unit": "m",
            },
            "lack_of_fit": None
            if self.lack_of_fit is None
            else {
                "statistic": self.lack_of_fit.statistic,
                "p_value": self.lack_of_fit.p_value,
                "dof": [self.lack_of_fit.dof_model, self.lack_of_fit.dof_residual],
                "degree_in_x": self.lack_of_fit.degree,
            },
            "warnings": list(self.warnings),
        }

    def summary(self) -> str:
        """Return a plain-text table of the fit, every number with its unit."""
        pct = f"{100 * self.level:g} %"
        P, x = self.pressure, self.displacement
        lines = [
            f"Muscle constants of Eq. (2), least-squares fit to {self.source}",
            f"  {self.n_points} points: {self.n_pressures} pressures "
            f"({P.min() / 1e3:.4g} to {P.max() / 1e3:.4g} kPa), {self.n_displacements} "
            f"displacements ({x.min() * 1e3:.4g} to {x.max() * 1e3:.4g} mm); "
            f"lmax = {self.lmax * 1e3:.4g} mm (given)",
            f"  {'constant':<9}{'estimate':>22}{'std. error':>20}   {pct} interval",
        ]
        for i, name in enumerate(CONSTANT_NAMES):
            unit, f = _DISPLAY[i]
            v, se = self.constants[i] * f, self.standard_errors[i] * f
            lo, hi = self.intervals[i] * f
            lines.append(
                f"  {name:<9}{f'{v:.6g} {unit}':>22}{f'{se:.3g} {unit}':>20}   "
                f"[{lo:.6g}, {hi:.6g}] {unit}"
            )
        lines.append(
            f"  R² = {self.r_squared:.6g}, residual std {self.residual_std:.4g} N "
            f"({self.dof} degrees of freedom), condition number {self.condition_number:.3g} "
            "(unit-norm columns)"
        )
        if self.lack_of_fit is not None:
            lines.append(f"  {self.lack_of_fit}")
        lines.extend(f"  warning: {w}" for w in self.warnings)
        return "\n".join(lines)


# ----------------------------------------------------------------------- the fit
def _as_column(name: str, value: ArrayLike, unit: str) -> _FloatArray:
    arr = np.asarray(_validate.finite(name, value, unit), dtype=np.float64)
    if arr.ndim != 1:
        raise ValueError(f"`{name}` must be a 1-d array of measurements; got shape {arr.shape}.")
    return arr


def fit_muscle(
    pressure: ArrayLike,
    displacement: ArrayLike,
    force: ArrayLike,
    *,
    lmax: float,
    level: float = 0.95,
    source: str = "<arrays>",
) -> MuscleFit:
    r"""Fit the constants of Eq. (2) of [1]_ to measurements by linear least squares.

    .. math::

        \hat\theta = \arg\min_\theta \lVert F - A\theta\rVert_2,\qquad
        \theta = (c_1, c_2, c_3, d_1, d_2),\qquad
        A = \left[\tfrac{x}{l_{max}}, \tfrac{Px}{l_{max}}, \tfrac{P^2x}{l_{max}}, 1, P\right].

    Parameters
    ----------
    pressure : array_like, shape (n,)
        Gauge pressure P in Pa.
    displacement : array_like, shape (n,)
        Displacement x in m from the unstressed position (the x of Eq. 1).  If
        you measured muscle length, convert it with `displacement_from_length`.
    force : array_like, shape (n,)
        Measured muscle force in N, with the sign of Eq. (2).
    lmax : float
        Maximum muscle length in m (> 0); not fitted.
    level : float, optional
        Confidence level of the intervals, in (0, 1); default 0.95.
    source : str, optional
        Name of the data, kept in the result.

    Returns
    -------
    MuscleFit
        Estimates, standard errors, covariance, intervals, R², residuals,
        condition number and warnings.

    Raises
    ------
    ValueError
        If an input is not finite or not 1-d, the lengths differ, there are
        fewer than 6 points, fewer than 3 distinct pressures, fewer than 2
        distinct displacements, or the design matrix is rank deficient.

    Warns
    -----
    CalibrationWarning
        If the scaled design matrix has a condition number above
        `ILL_CONDITIONED`, or there are exactly 3 distinct pressures (the
        quadratic in P is then interpolated, not tested), exactly 2 distinct
        displacements (linearity in x is not tested), or a displacement larger
        than `lmax` (usually a unit slip).

    Notes
    -----
    The columns of A are scaled to unit norm before the SVD solve (a :math:`P^2`
    column is ~1e10 Pa² and would otherwise swamp the others); the condition
    number is that of the scaled matrix.  The covariance is
    :math:`\Sigma = s^2 (A^TA)^{-1}` with :math:`s^2 = \lVert r\rVert^2/(n-5)`,
    and the intervals use the t distribution with :math:`n - 5` degrees of
    freedom (``scipy.stats.t``).  They are exact if the force errors are
    independent, Gaussian and of equal variance and the pressure and
    displacement are known exactly (no errors-in-variables); look at the
    residuals (`pamdyn.plotting.calibration.plot_fit_residuals`) to check.

    Examples
    --------
    >>> true = QuadraticPressureMuscle.from_paper()
    >>> P, x = np.meshgrid(np.linspace(0, 100e3, 6), np.linspace(0, 0.03, 4))
    >>> F = true.force(x.ravel(), P.ravel())
    >>> fit = fit_muscle(P.ravel(), x.ravel(), F, lmax=0.074)
    >>> round(float(fit.constants[0]), 6), round(float(fit.constants[1]) * 1e3, 9)  # N, N/kPa
    (-234.25, 1.96)
    """
    lm = float(_validate.positive("lmax", lmax, "m"))
    lv = _check_level(level)
    P = _as_column("pressure", pressure, "Pa")
    x = _as_column("displacement", displacement, "m")
    F = _as_column("force", force, "N")
    if not P.size == x.size == F.size:
        raise ValueError(
            "`pressure`, `displacement` and `force` must have equal lengths; got "
            f"{P.size}, {x.size} and {F.size}."
        )
    n = F.size
    if n < 6:
        raise ValueError(
            f"need at least 6 measurements to fit 5 constants and estimate the noise; got {n}."
        )
    nP, nx = _distinct(P), _distinct(x)
    if nP < 3:
        raise ValueError(
            f"`pressure` must take at least 3 distinct values to identify c1, c2, c3 "
            f"(a quadratic in P); got {nP} ({', '.join(f'{v:g} Pa' for v in np.unique(P)[:5])}). "
            "Measure at more pressures."
        )
    if nx < 2:
        raise ValueError(
            f"`displacement` must take at least 2 distinct values to separate the stiffness "
            f"(c terms) from the offset (d terms); got {nx} ({float(x[0])!r} m). "
            "Measure at more lengths."
        )
    notes: list[str] = []
    if nP == 3:
        notes.append(
            "only 3 distinct pressures: the quadratic in P passes through them exactly, so "
            "the data cannot test the quadratic law of Eq. (2); measure at 4 or more"
        )
    if float(np.max(np.abs(x))) > lm:
        notes.append(
            f"displacements up to {float(np.max(np.abs(x))) * 1e3:.4g} mm exceed lmax = "
            f"{lm * 1e3:.4g} mm, the maximum muscle length of Eq. (2): check the units of the "
            "displacement column and the value of lmax"
        )
    if nx == 2:
        notes.append(
            "only 2 distinct displacements: the data cannot test linearity in x of Eq. (2); "
            "measure at 3 or more"
        )

    A = design_matrix(P, x, lmax=lm)
    scale = np.linalg.norm(A, axis=0)
    As = A / scale  # unit-norm columns: Pa^2 would otherwise swamp the others
    U, S, Vt = np.linalg.svd(As, full_matrices=False)
    if S[-1] <= S[0] * n * np.finfo(np.float64).eps:
        raise ValueError(
            "the design matrix [x/lmax, P x/lmax, P^2 x/lmax, 1, P] is rank deficient: the "
            "constants of Eq. (2) cannot be identified from these data (for example, every "
            "pressure measured at a single displacement). Measure a grid of pressures and "
            "displacements."
        )
    cond = float(S[0] / S[-1])
    if cond > ILL_CONDITIONED:
        notes.append(
            f"the design matrix is ill-conditioned (condition number {cond:.3g} > "
            f"{ILL_CONDITIONED:.0e}): some combinations of the constants are barely "
            "determined, so the individual constants are unreliable; widen the ranges of "
            "pressure and displacement"
        )
    theta_s = Vt.T @ ((U.T @ F) / S)
    theta = theta_s / scale
    fitted = A @ theta
    r = F - fitted
    dof = n - 5
    sse = float(r @ r)
    s2 = sse / dof
    Vs = Vt.T / S  # (A_s^T A_s)^-1 = V S^-2 V^T
    cov = s2 * (Vs @ Vs.T) / np.outer(scale, scale)
    cov = 0.5 * (cov + cov.T)
    se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    t = _t_quantile(lv, dof)
    intervals = np.column_stack([theta - t * se, theta + t * se])
    sst = float(np.sum((F - F.mean()) ** 2))
    r2 = 1.0 - sse / sst if sst > 0 else math.nan
    for note in notes:
        warnings.warn(note, CalibrationWarning, stacklevel=2)
    arrays = [theta, se, cov, intervals, r, fitted, P.copy(), x.copy(), F.copy()]
    for a in arrays:
        a.setflags(write=False)
    return MuscleFit(
        constants=arrays[0],
        standard_errors=arrays[1],
        covariance=arrays[2],
        level=lv,
        intervals=arrays[3],
        t_critical=t,
        r_squared=r2,
        residual_std=math.sqrt(s2),
        dof=dof,
        residuals=arrays[4],
        fitted=arrays[5],
        condition_number=cond,
        pressure=arrays[6],
        displacement=arrays[7],
        force=arrays[8],
        lmax=lm,
        n_pressures=nP,
        n_displacements=nx,
        warnings=tuple(notes),
        source=source,
        lack_of_fit=_lack_of_fit(P, x, F, sse),
    )


# ----------------------------------------------------------------- length convention
def displacement_from_length(
    length: ArrayLike,
    *,
    reference_length: float,
    convention: Literal["extension", "contraction"],
) -> _FloatArray:
    r"""Convert measured muscle lengths to the displacement x of Eqs. (1)-(2) of [1]_.

    x is measured from the unstressed position of the spring and muscle, positive
    in the direction of gravity (Eq. 1).  How a length turns into x depends on
    the rig, so both the reference and the sign must be given; pamdyn never
    guesses them.

    Parameters
    ----------
    length : array_like
        Measured muscle length l in m.
    reference_length : float
        :math:`l_0` in m (> 0): the muscle length at x = 0, the unstressed
        position.
    convention : {"extension", "contraction"}
        ``"extension"``: :math:`x = l - l_0` (x grows as the muscle lengthens,
        e.g. a muscle above the hanging mass); ``"contraction"``:
        :math:`x = l_0 - l` (x grows as the muscle shortens).

    Returns
    -------
    ndarray
        x in m.

    Examples
    --------
    >>> x = displacement_from_length([0.074, 0.064], reference_length=0.074,
    ...                              convention="contraction")
    >>> (x * 1e3).round(9).tolist()  # mm
    [0.0, 10.0]
    """
    _validate.choice("convention", convention, ("extension", "contraction"))
    l0 = float(_validate.positive("reference_length", reference_length, "m"))
    lengths = np.asarray(_validate.finite("length", length, "m"), dtype=np.float64)
    return np.asarray(lengths - l0 if convention == "extension" else l0 - lengths)


# ------------------------------------------------------------------------ CSV reading
@dataclass(frozen=True, slots=True, kw_only=True)
class MuscleData:
    """Measurements read from a CSV file, converted to SI.

    Attributes
    ----------
    pressure : ndarray
        Gauge pressure in Pa.
    displacement : ndarray
        Displacement x in m from the unstressed position (converted from length
        if the file gave length; see `length`).
    force : ndarray
        Force in N.
    length : ndarray or None
        The measured muscle length in m, if the file gave length.
    columns : tuple of str
        The headers of the columns used, as written in the file.
    ignored : tuple of str
        Headers of the other columns (not used).
    comments : tuple of str
        The file's comment lines (without ``#``).
    source : str
        The path.
    """

    pressure: _FloatArray
    displacement: _FloatArray
    force: _FloatArray
    length: _FloatArray | None
    columns: tuple[str, ...]
    ignored: tuple[str, ...]
    comments: tuple[str, ...]
    source: str


_HEADER = re.compile(r"^\s*(?P<name>[^\[\]]*?)\s*\[(?P<unit>[^\[\]]*)\]\s*$")
_COLUMNS = {
    "pressure": "pressure",
    "displacement": "length",
    "length": "length",
    "force": "force",
}


def _unit_factor(column: str, unit: str, dim: str, source: str) -> float:
    """Return the SI value of one `unit` of `dim` (`pamdyn.units`); errors name the column."""
    from pamdyn import units

    if not unit.strip():
        raise ValueError(
            f"{source}: column {column!r} has an empty unit; write it as "
            f"'{column.split('[')[0].strip()} [{units.dimension(dim).si}]'."
        )
    try:
        return units.parse_quantity(f"1 {unit.strip()}", dim)
    except units.UnitError as exc:
        example = units.dimension(dim).example.split(" ", 1)[-1]
        base = column.split("[")[0].strip()
        raise ValueError(
            f"{source}: column {column!r}: the unit {unit.strip()!r} is not a unit of {dim}; "
            f"write the column as '{base} [{example}]' (pamdyn.units: {exc})."
        ) from None


def _to_si(value: object, dim: str, name: str) -> float:
    if isinstance(value, str):
        from pamdyn import units

        try:
            return units.parse_quantity(value, dim)
        except units.UnitError as exc:
            raise ValueError(f"`{name}`: {exc}.") from None
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"`{name}` must be a number in {_units_si(dim)} or a string with a unit.")
    return float(_validate.finite(name, value, _units_si(dim)))


def _units_si(dim: str) -> str:
    """Return the SI unit of a `pamdyn.units` dimension name (e.g. ``"length"`` -> ``"m"``)."""
    from pamdyn import units

    return units.dimension(dim).si


def read_muscle_csv(
    path: str | Path,
    *,
    reference_length: float | str | None = None,
    convention: Literal["extension", "contraction"] | None = None,
) -> MuscleData:
    """Read (pressure, displacement or length, force) measurements from a CSV file.

    The file is plain CSV; lines starting with ``#`` are comments.  The first
    other line is the header, in which every used column carries its unit in
    brackets::

        # my rig, 2026-05-01
        pressure [kPa],displacement [mm],force [N]
        0,0,-100.3
        ...

    Column names (case-insensitive): ``pressure`` (gauge), ``force``, and either
    ``displacement`` (x of Eq. 1, from the unstressed position) or ``length``
    (muscle length; then `reference_length` and `convention` are required, see
    `displacement_from_length`).  Any unit of the right dimension works
    (``kPa``, ``bar``, ``psi``; ``mm``, ``in``; ``N``, ``kN``, ``lbf``).  Other
    columns are ignored and listed in `MuscleData.ignored`.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    reference_length : float (m) or str with unit, optional
        Muscle length at x = 0; required for length data, refused otherwise.
    convention : {"extension", "contraction"}, optional
        How length gives x; required for length data, refused otherwise.

    Returns
    -------
    MuscleData
        The measurements in SI.

    Raises
    ------
    ValueError
        If the file cannot be read, a column is missing or duplicated, a used
        column has no unit or a unit of the wrong dimension, a row has the wrong
        number of cells, or a value is empty, not a number or not finite; the
        message names the file, the column and the line.
    """
    p = Path(path)
    source = str(p)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise ValueError(f"{source}: no such data file.") from None
    except IsADirectoryError:
        raise ValueError(f"{source}: is a directory, not a CSV file.") from None
    except UnicodeDecodeError:
        raise ValueError(f"{source}: is not UTF-8 text (a CSV file is).") from None
    comments: list[str] = []
    rows: list[tuple[int, list[str]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comments.append(stripped[1:].strip())
            continue
        rows.append((lineno, next(csv.reader([line]))))
    if not rows:
        raise ValueError(f"{source}: no header line; expected e.g. {_EXAMPLE_HEADER!r}.")
    header_line, header = rows[0]
    if len(header) == 1 and any(sep in header[0] for sep in (";", "\t")):
        raise ValueError(
            f"{source}: line {header_line}: the columns must be separated by commas; got "
            f"{header[0]!r}."
        )
    found: dict[str, tuple[int, str, str]] = {}  # role -> (index, header, unit)
    ignored: list[str] = []
    for j, cell in enumerate(header):
        m = _HEADER.match(cell)
        name = (m.group("name") if m else cell).strip().lower()
        if name not in _COLUMNS:
            ignored.append(cell.strip())
            continue
        if m is None:
            raise ValueError(
                f"{source}: line {header_line}: column {cell.strip()!r} has no unit; write "
                f"it as '{name} [{_units_si(_COLUMNS[name])}]' (the unit in brackets)."
            )
        if name in found:
            raise ValueError(
                f"{source}: line {header_line}: column {name!r} appears twice "
                f"({found[name][1]!r} and {cell.strip()!r})."
            )
        found[name] = (j, cell.strip(), m.group("unit"))
    if "displacement" in found and "length" in found:
        raise ValueError(f"{source}: give either a 'displacement' or a 'length' column, not both.")
    x_role = "length" if "length" in found else "displacement"
    for role in ("pressure", x_role, "force"):
        if role not in found:
            wanted = "'displacement' or 'length'" if role == x_role else repr(role)
            names = {c.split("[")[0].strip().lower(): c for c in ignored}
            close = difflib.get_close_matches(role, list(names), n=1)
            hint = f"; is {names[close[0]]!r} a misspelling of it?" if close else ""
            shown = ",".join(h.strip() for h in header)
            raise ValueError(
                f"{source}: missing column {wanted} (the header is {shown!r}){hint}; "
                f"expected e.g. {_EXAMPLE_HEADER!r}."
            )
    if x_role == "length":
        if reference_length is None or convention is None:
            raise ValueError(
                f"{source}: the data give muscle length ({found['length'][1]!r}); say how it "
                "gives the displacement x of Eq. (1): reference_length (the length at x = 0, the "
                "unstressed position) and convention='contraction' (x = l0 - l) or "
                "'extension' (x = l - l0). pamdyn does not guess them."
            )
    elif reference_length is not None or convention is not None:
        raise ValueError(
            f"{source}: reference_length and convention apply to a 'length' column only; this "
            f"file gives displacement ({found['displacement'][1]!r})."
        )
    factors = {
        role: _unit_factor(found[role][1], found[role][2], _COLUMNS[role], source)
        for role in ("pressure", x_role, "force")
    }
    values: dict[str, list[float]] = {role: [] for role in factors}
    width = len(header)
    for lineno, cells in rows[1:]:
        if len(cells) != width:
            raise ValueError(
                f"{source}: line {lineno}: expected {width} cells like the header; got "
                f"{len(cells)}."
            )
        for role in factors:
            j, head, _ = found[role]
            cell = cells[j].strip()
            try:
                v = float(cell)
            except ValueError:
                v = math.nan
                if cell:
                    raise ValueError(
                        f"{source}: line {lineno}: column {head!r}: {cell!r} is not a number."
                    ) from None
            if not math.isfinite(v):
                raise ValueError(
                    f"{source}: line {lineno}: column {head!r}: "
                    f"{'empty cell' if not cell else repr(cell)}; every value must be a finite "
                    "number (remove the row or fill in the measurement)."
                )
            values[role].append(v * factors[role])
    if not values["force"]:
        raise ValueError(f"{source}: no data rows after the header.")
    P = np.asarray(values["pressure"])
    F = np.asarray(values["force"])
    length: _FloatArray | None = None
    if x_role == "length":
        assert reference_length is not None
        assert convention is not None
        length = np.asarray(values["length"])
        l0 = _to_si(reference_length, "length", "reference_length")
        x = displacement_from_length(length, reference_length=l0, convention=convention)
    else:
        x = np.asarray(values["displacement"])
    return MuscleData(
        pressure=P,
        displacement=x,
        force=F,
        length=length,
        columns=tuple(found[r][1] for r in ("pressure", x_role, "force")),
        ignored=tuple(ignored),
        comments=tuple(comments),
        source=source,
    )


_EXAMPLE_HEADER = "pressure [kPa],displacement [mm],force [N]"


def fit_muscle_csv(
    path: str | Path,
    *,
    lmax: float | str,
    reference_length: float | str | None = None,
    convention: Literal["extension", "contraction"] | None = None,
    level: float = 0.95,
) -> MuscleFit:
    """Read a CSV file with `read_muscle_csv` and fit Eq. (2) with `fit_muscle`.

    Parameters
    ----------
    path : str or Path
        The CSV file (units in the header; see `read_muscle_csv`).
    lmax : float (m) or str with unit
        Maximum muscle length, e.g. ``0.074`` or ``"74 mm"``.
    reference_length : float (m) or str with unit, optional
        For length data: the length at x = 0 (see `displacement_from_length`).
    convention : {"extension", "contraction"}, optional
        For length data: how length gives x.
    level : float, optional
        Confidence level of the intervals; default 0.95.

    Returns
    -------
    MuscleFit
        The fit; its `source` is the path.

    Raises
    ------
    ValueError
        For unreadable or bad data (see `read_muscle_csv`) or data that cannot
        identify the constants (see `fit_muscle`).
    """
    data = read_muscle_csv(path, reference_length=reference_length, convention=convention)
    lm = _to_si(lmax, "length", "lmax")
    try:
        return fit_muscle(
            data.pressure, data.displacement, data.force, lmax=lm, level=level, source=data.source
        )
    except ValueError as exc:
        raise ValueError(f"{data.source}: {exc}") from None


# ------------------------------------------------------------ uncertainty propagation
@dataclass(frozen=True, slots=True, kw_only=True)
class QuantityInterval:
    """Monte Carlo summary of one response quantity over the sampled constants.

    Attributes
    ----------
    name : str
        ``"static_offset"``, ``"amplitude"`` or ``"max_abs_multiplier"``.
    unit : str
        SI unit of the values ("m", or "" for a multiplier).
    description : str
        What the quantity is.
    nominal : float
        The value at the fitted constants (NaN if it does not exist there).
    median, mean, std : float
        Of the valid samples.
    lower, upper : float
        Equal-tailed percentile interval of the valid samples at `level`.
    level : float
        Probability content of the interval.
    samples : ndarray, shape (n_samples,)
        One value per sample; NaN where the quantity does not exist.
    n_valid : int
        Number of finite samples the summary is taken over.
    note : str
        How the quantity was computed, and what the NaN samples mean.
    """

    name: str
    unit: str
    description: str
    nominal: float
    median: float
    mean: float
    std: float
    lower: float
    upper: float
    level: float
    samples: _FloatArray
    n_valid: int
    note: str = ""

    def __str__(self) -> str:
        f, u = (1e3, "mm") if self.unit == "m" else (1.0, self.unit)
        unit = f" {u}" if u else ""
        at = (
            f"{self.nominal * f:.5g}{unit} at the fitted constants"
            if math.isfinite(self.nominal)
            else "none at the fitted constants"
        )
        return (
            f"{self.description}: {at}; "
            f"{100 * self.level:g} % interval [{self.lower * f:.5g}, {self.upper * f:.5g}]{unit} "
            f"(median {self.median * f:.5g}{unit}, {self.n_valid} of {self.samples.size} samples)"
        )


def _summarise(
    name: str,
    unit: str,
    description: str,
    nominal: float,
    samples: _FloatArray,
    level: float,
    note: str,
) -> QuantityInterval:
    good = samples[np.isfinite(samples)]
    alpha = 0.5 * (1.0 - level)
    if good.size:
        lo, med, hi = (float(v) for v in np.quantile(good, [alpha, 0.5, 1.0 - alpha]))
        mean, std = float(good.mean()), float(good.std(ddof=1)) if good.size > 1 else math.nan
    else:
        lo = med = hi = mean = std = math.nan
    samples = np.array(samples, dtype=np.float64)
    samples.setflags(write=False)
    return QuantityInterval(
        name=name,
        unit=unit,
        description=description,
        nominal=float(nominal),
        median=med,
        mean=mean,
        std=std,
        lower=lo,
        upper=hi,
        level=level,
        samples=samples,
        n_valid=int(good.size),
        note=note,
    )


@dataclass(frozen=True, slots=True, kw_only=True)
class ResponseUncertainty:
    r"""How much the response at one operating point depends on the muscle fit.

    Built by `propagate_uncertainty`.

    Attributes
    ----------
    fit : MuscleFit
        The calibration whose uncertainty is propagated.
    system : PAMSystem
        The system with the *fitted* muscle (the nominal system).
    pressure : HarmonicPressure
        The nominal pressure input.
    hold : {"frequency", "frequency_ratio"}
        What was held fixed across samples (see `propagate_uncertainty`).
    constants : ndarray, shape (n_samples, 5)
        The sampled constants, SI.
    static_offset : QuantityInterval
        Mean position :math:`(mg - d_1 - d_2P_m)/(m\omega_0^2)` in m.
    amplitude : QuantityInterval or None
        Steady amplitude (max - min)/2 in m from `pamdyn.steady`; None if not
        computed (see `unavailable`).
    max_abs_multiplier : QuantityInterval or None
        Largest Floquet multiplier modulus from `pamdyn.floquet`; the trivial
        state is stable where it is < 1.  None if not computed.
    probability_unstable : float or None
        Fraction of the valid samples whose trivial state is unstable (Floquet).
    n_no_equilibrium : int
        Samples whose mean effective stiffness is <= 0 (no equilibrium); they
        are NaN in every quantity.
    unavailable : tuple of str
        Quantities asked for but not computed, each with the reason.
    warnings : tuple of str
        Model-validity and extrapolation warnings met while evaluating.
    n_samples, seed, distribution, level
        The sampling options.
    """

    fit: MuscleFit
    system: PAMSystem
    pressure: HarmonicPressure
    hold: str
    constants: _FloatArray
    static_offset: QuantityInterval
    amplitude: QuantityInterval | None
    max_abs_multiplier: QuantityInterval | None
    probability_unstable: float | None
    n_no_equilibrium: int
    unavailable: tuple[str, ...]
    warnings: tuple[str, ...]
    n_samples: int
    seed: int | None
    distribution: str
    level: float

    def to_dict(self) -> dict[str, object]:
        """Return the intervals as plain data for JSON (SI values with their units)."""
        out: dict[str, object] = {
            "n_samples": self.n_samples,
            "seed": self.seed,
            "distribution": self.distribution,
            "level": self.level,
            "hold": self.hold,
            "operating_point": {
                "mean": {"value": float(np.asarray(self.pressure.mean)), "unit": "Pa"},
                "amplitude": {"value": float(np.asarray(self.pressure.amplitude)), "unit": "Pa"},
                "angular_frequency": {
                    "value": float(np.asarray(self.pressure.angular_frequency)),
                    "unit": "rad/s",
                },
            },
        }
        for q in (self.static_offset, self.amplitude, self.max_abs_multiplier):
            if q is None:
                continue
            out[q.name] = {
                "description": q.description,
                "unit": q.unit,
                "nominal": q.nominal,
                "median": q.median,
                "mean": q.mean,
                "std": q.std,
                "interval": [q.lower, q.upper],
                "n_valid": q.n_valid,
                "note": q.note,
            }
        out["probability_unstable"] = self.probability_unstable
        out["n_no_equilibrium"] = self.n_no_equilibrium
        out["unavailable"] = list(self.unavailable)
        out["warnings"] = list(self.warnings)
        return out

    def summary(self) -> str:
        """Return a plain-text summary, every number with its unit."""
        p = self.pressure
        lines = [
            f"Uncertainty of the response from the muscle fit ({self.n_samples} samples of the "
            f"constants, {self.distribution} distribution, seed {self.seed}), at Pm = "
            f"{float(np.asarray(p.mean)) / 1e3:.4g} kPa, P0 = "
            f"{float(np.asarray(p.amplitude)) / 1e3:.4g} kPa, "
            f"{float(np.asarray(p.angular_frequency)) / (2 * math.pi):.5g} Hz "
            f"(held fixed: {self.hold.replace('_', ' ')})",
            f"  {self.static_offset}",
        ]
        for q in (self.amplitude, self.max_abs_multiplier):
            if q is not None:
                lines.append(f"  {q}")
        if self.probability_unstable is not None:
            lines.append(
                f"  probability that the trivial state is unstable: "
                f"{100 * self.probability_unstable:.3g} %"
            )
        if self.n_no_equilibrium:
            lines.append(
                f"  {self.n_no_equilibrium} samples have no equilibrium (the muscle overcomes "
                "the spring)"
            )
        lines.extend(f"  not computed: {u}" for u in self.unavailable)
        lines.extend(f"  warning: {w}" for w in self.warnings)
        return "\n".join(lines)


_QUANTITIES = ("static_offset", "amplitude", "max_abs_multiplier")
_STEADY_FLAGS = (
    ("swing_exceeds_lmax", "the steady swing (max - min) exceeds the muscle length lmax"),
    ("beyond_linear_range", "the steady swing is beyond the linear range of Eq. (2)"),
    ("negative_pressure", "the pressure P(t) goes negative (P0 > Pm)"),
)


def _recorded(
    caught: list[warnings.WarningMessage], fn: Any, *calls: tuple[Any, ...]
) -> list[Any]:
    """Return ``[fn(*args) for args in calls]``, appending the warnings raised to `caught`."""
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        out = [fn(*args) for args in calls]
    caught += rec
    return out


def _have(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def propagate_uncertainty(
    fit: MuscleFit,
    system: PAMSystem,
    pressure: HarmonicPressure,
    *,
    n_samples: int = 2000,
    seed: int | None = 0,
    level: float = 0.95,
    hold: Literal["frequency", "frequency_ratio"] = "frequency",
    distribution: Literal["t", "normal"] = "t",
    quantities: Sequence[str] = _QUANTITIES,
) -> ResponseUncertainty:
    r"""Carry the uncertainty of a muscle fit to the response at one operating point.

    Draws `n_samples` sets of the constants of Eq. (2) of [1]_ from the sampling
    distribution of `fit` (`MuscleFit.sample_constants`), builds the system of
    Eqs. (1)-(3) with each (all samples in one array-valued muscle, so every
    analysis is one vectorised call) and reports equal-tailed intervals of

    * the static offset :math:`(mg - d_1 - d_2P_m)/(m\omega_0^2)`, the mean
      position (Eq. 6, :math:`\varepsilon f_1`), from the core;
    * the steady amplitude :math:`(\max x - \min x)/2`, from
      `pamdyn.steady.steady_state_physical` (exact harmonic balance);
    * the largest Floquet multiplier modulus :math:`\max|\rho|`, from
      `pamdyn.floquet.floquet_analysis` (< 1: stable), and the probability that
      the operating point is unstable.

    Parameters
    ----------
    fit : MuscleFit
        The calibration.
    system : PAMSystem
        Mass, spring, damper and gravity; its muscle is replaced by the fitted
        (and sampled) ones.  Its damping is kept as given: a
        `NondimensionalDamping` keeps μ (so c changes with ω0 from sample to
        sample), a `ViscousDamping` keeps c.
    pressure : HarmonicPressure
        The operating point (scalar fields).
    n_samples : int, optional
        Number of Monte Carlo samples (default 2000: the 2.5 % and 97.5 %
        quantiles then carry a sampling error of about 0.1 standard deviations).
    seed : int or None, optional
        Seed of the sampler (default 0: reproducible).
    level : float, optional
        Probability content of the intervals (default 0.95).
    hold : {"frequency", "frequency_ratio"}, optional
        ``"frequency"`` (default): the excitation frequency in Hz is what the
        operator sets, so it is the same for every sample and the ratio
        :math:`\Omega = \bar\Omega/\omega_0` varies with the sample's
        :math:`\omega_0`; ``"frequency_ratio"``: each sample is re-tuned to the
        nominal :math:`\Omega` (e.g. to study "at resonance, whatever ω0 is").
    distribution : {"t", "normal"}, optional
        Sampling distribution of the constants (see `MuscleFit.sample_constants`).
    quantities : sequence of str, optional
        Any of ``"static_offset"`` (always computed), ``"amplitude"``,
        ``"max_abs_multiplier"``.

    Returns
    -------
    ResponseUncertainty
        Intervals, the samples, and what could not be computed and why.

    Raises
    ------
    ValueError
        If an option is out of range, the pressure is array-valued, or the
        nominal system has no equilibrium.

    Notes
    -----
    The constants are sampled from the exact (t) distribution of the linear
    fit; the response is a nonlinear function of them, so its interval comes
    from the sample quantiles, not from a linearisation.  The intervals say how
    much the answer depends on the *calibration*; they assume that Eq. (2) is
    the right law and that the operating point lies inside the calibrated
    ranges of pressure and displacement (a warning says when it does not).
    Amplitude and multiplier intervals are taken over the samples that have a
    value: amplitudes only over stable samples.
    """
    if not isinstance(fit, MuscleFit):
        raise TypeError(f"`fit` must be a MuscleFit; got {type(fit).__name__}.")
    lv = _check_level(level)
    _validate.choice("hold", hold, ("frequency", "frequency_ratio"))
    _validate.choice("distribution", distribution, ("t", "normal"))
    for q in quantities:
        _validate.choice("quantities", q, _QUANTITIES)
    n = int(n_samples)
    if n < 2:
        raise ValueError(f"`n_samples` must be >= 2; got {n_samples!r}.")
    for name in ("mean", "amplitude", "angular_frequency"):
        if np.ndim(getattr(pressure, name)) != 0:
            raise ValueError(
                f"`pressure.{name}` must be a single value (one operating point); got shape "
                f"{np.shape(getattr(pressure, name))}."
            )
    Pm, P0 = float(np.asarray(pressure.mean)), float(np.asarray(pressure.amplitude))
    notes: list[str] = []
    Pd = fit.pressure
    if Pm - P0 < Pd.min() or Pm + P0 > Pd.max():
        notes.append(
            f"the pressure cycle {(Pm - P0) / 1e3:.4g} to {(Pm + P0) / 1e3:.4g} kPa leaves the "
            f"calibrated range {Pd.min() / 1e3:.4g} to {Pd.max() / 1e3:.4g} kPa: Eq. (2) is "
            "extrapolated"
        )

    nominal = dataclasses.replace(system, muscle=fit.muscle)
    x_nom = float(nominal.static_equilibrium(pressure))  # raises if no equilibrium
    xd = fit.displacement
    if not xd.min() <= x_nom <= xd.max():
        notes.append(
            f"the static offset {x_nom * 1e3:.4g} mm lies outside the calibrated displacements "
            f"{xd.min() * 1e3:.4g} to {xd.max() * 1e3:.4g} mm: Eq. (2) is extrapolated"
        )
    theta = fit.sample_constants(n, seed=seed, distribution=distribution)
    muscles = _muscle_of(theta, fit.lmax)
    family = dataclasses.replace(system, muscle=muscles)
    K = np.asarray(family.mean_effective_stiffness(pressure))
    ok = K > 0
    n_bad = int(n - np.count_nonzero(ok))
    idx = np.flatnonzero(ok)
    good_muscle = _muscle_of(theta[idx], fit.lmax)
    good = dataclasses.replace(system, muscle=good_muscle)
    if hold == "frequency":
        p_nom = pressure
        p_good = pressure
    else:
        ratio = float(np.asarray(pressure.angular_frequency)) / float(
            np.asarray(nominal.natural_frequency(pressure))
        )
        p_nom = pressure
        p_good = good.tuned_pressure(mean=Pm, amplitude=P0, frequency_ratio=ratio)

    def full(values: ArrayLike) -> _FloatArray:
        out = np.full(n, np.nan)
        out[idx] = np.asarray(values, dtype=np.float64)
        return out

    static = full(good.static_equilibrium(p_good))  # vectorised over the samples
    static_q = _summarise(
        "static_offset",
        "m",
        "static offset (mean position)",
        x_nom,
        static,
        lv,
        "(mg - d1 - d2 Pm)/(m omega0^2), Eqs. (5)-(6); NaN where there is no equilibrium",
    )
    unavailable: list[str] = []
    amp_q: QuantityInterval | None = None
    mult_q: QuantityInterval | None = None
    p_unstable: float | None = None
    caught: list[warnings.WarningMessage] = []
    if "amplitude" in quantities:
        if _have("pamdyn.steady"):
            from pamdyn import steady

            s_nom, s_good = _recorded(
                caught, steady.steady_state_physical, (nominal, p_nom), (good, p_good)
            )
            amp_q = _summarise(
                "amplitude",
                "m",
                "steady amplitude (max - min)/2",
                float(np.asarray(s_nom.amplitude_mm)) / 1e3,
                full(np.asarray(s_good.amplitude_mm) / 1e3),
                lv,
                f"pamdyn.steady harmonic balance; {s_good.message}",
            )
            for attr, text in _STEADY_FLAGS:
                flag = getattr(s_good, attr, None)
                if flag is not None and np.any(flag):
                    count = int(np.count_nonzero(flag))
                    notes.append(f"{count} of {n} samples: {text} (pamdyn.steady)")
        else:
            unavailable.append("amplitude: pamdyn.steady is not available")
    if "max_abs_multiplier" in quantities:
        if _have("pamdyn.floquet"):
            from pamdyn import floquet
            from pamdyn.oscillator import NondimensionalOscillator

            o_nom, o_good = _recorded(
                caught, NondimensionalOscillator.from_system, (nominal, p_nom), (good, p_good)
            )
            f_nom, f_good = _recorded(caught, floquet.floquet_analysis, (o_nom,), (o_good,))
            rho = np.asarray(f_good.max_abs_multiplier, dtype=np.float64).reshape(-1)
            mult_q = _summarise(
                "max_abs_multiplier",
                "",
                "largest Floquet multiplier |rho| (stable < 1)",
                float(np.asarray(f_nom.max_abs_multiplier)),
                full(rho),
                lv,
                "pamdyn.floquet.floquet_analysis of Eq. (7)",
            )
            stable = np.asarray(f_good.stable, dtype=bool).reshape(-1)
            p_unstable = float(np.count_nonzero(~stable)) / max(stable.size, 1)
        else:
            unavailable.append("max_abs_multiplier: pamdyn.floquet is not available")
    for w in caught:
        text = " ".join(str(w.message).split())
        if text not in notes:
            notes.append(text)
    if n_bad:
        notes.append(
            f"{n_bad} of {n} samples have no equilibrium (mean effective stiffness <= 0 N/m); "
            "they are NaN and left out of the intervals"
        )
    theta.setflags(write=False)
    return ResponseUncertainty(
        fit=fit,
        system=nominal,
        pressure=pressure,
        hold=hold,
        constants=theta,
        static_offset=static_q,
        amplitude=amp_q,
        max_abs_multiplier=mult_q,
        probability_unstable=p_unstable,
        n_no_equilibrium=n_bad,
        unavailable=tuple(unavailable),
        warnings=tuple(notes),
        n_samples=n,
        seed=seed,
        distribution=distribution,
        level=lv,
    )
