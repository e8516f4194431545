r"""Least-squares fit of the constants of Eq. (2) of [1]_, with its statistics.

Eq. (2) is linear in the constants,

.. math::

    F = c_1\frac{x}{l_{max}} + c_2\frac{P x}{l_{max}} + c_3\frac{P^2 x}{l_{max}}
        + d_1 + d_2 P ,

so the fit (`fit_muscle`, giving a `MuscleFit`) is ordinary least squares with
the design-matrix columns (`design_matrix`)
:math:`x/l_{max},\ P x/l_{max},\ P^2 x/l_{max},\ 1,\ P`.  :math:`l_{max}` is not
fitted: it only sets the scale of :math:`c_1, c_2, c_3` and must be given.
Measured lengths are converted to the displacement x by `displacement_from_length`.

All quantities are SI (Pa, m, N).

References
----------
.. [1] B. Kalita and S. K. Dwivedy, "Dynamic analysis of a parametrically excited
   golden Muga silk embedded pneumatic artificial muscle", Eq. (2) and Table 1.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from pamdyn import _validate
from pamdyn.calibration._common import FloatArray as _FloatArray
from pamdyn.calibration._common import check_level as _check_level
from pamdyn.calibration._common import muscle_of as _muscle_of
from pamdyn.muscle import QuadraticPressureMuscle

__all__ = [
    "CONSTANT_NAMES",
    "CONSTANT_UNITS",
    "ILL_CONDITIONED",
    "CalibrationWarning",
    "LackOfFit",
    "MuscleFit",
    "design_matrix",
    "displacement_from_length",
    "fit_muscle",
]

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


@dataclass(frozen=True, slots=True, kw_only=True)
class LackOfFit:
    r"""F test of Eq. (2) against a richer model that contains it.

    The richer model fits, at each distinct pressure separately, a polynomial of
    degree `degree` in x (1: a line, 2: a parabola).  Eq. (2) is such a line at
    every pressure, with slope and offset tied to P by the quadratic and linear
    laws, so the two models are nested and

    .. math::

        F = \frac{(\mathrm{SSE}_{(2)} - \mathrm{SSE}_{rich})/(k - 5)}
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
        :math:`P(F_{k-5,\,n-k} \ge \text{statistic})`.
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

        Returns
        -------
        value, standard_error, lower, upper : float
            The estimate, its standard error and its confidence interval at
            `level`, in the SI unit of the constant (`CONSTANT_UNITS`).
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
        """Return the fitted force in N at `displacement` [m] and `pressure` [Pa] (broadcast).

        Parameters
        ----------
        displacement, pressure : array_like
            Points (m, Pa); they broadcast.

        Returns
        -------
        ndarray
            Force of Eq. (2) with the estimated constants, in N, of the broadcast shape.
        """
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

        Parameters
        ----------
        n : int
            Number of samples (>= 1).
        seed : int or numpy Generator, optional
            Seed (default 0, so results are reproducible) or a generator.
        distribution : {"t", "normal"}
            Sampling distribution of the constants (see `sample_constants`).

        Returns
        -------
        QuadraticPressureMuscle
            Constants of shape (n,), SI; `lmax` is the fit's.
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

        Parameters
        ----------
        digits : int, optional
            Significant digits of each constant (default 10).

        Returns
        -------
        list of str
            One override per constant of Eq. (2), then ``muscle.lmax``, each
            value with its unit.
        """
        out = []
        for i, name in enumerate(CONSTANT_NAMES):
            unit, f = _DISPLAY[i]
            out.append(f'muscle.{name}="{self.constants[i] * f:.{digits}g} {unit}"')
        out.append(f'muscle.lmax="{self.lmax * 1e3:.{digits}g} mm"')
        return out

    def to_dict(self) -> dict[str, object]:
        """Return the fit as plain data for JSON: every value as ``{"value", "unit"}``, SI.

        Returns
        -------
        dict
            The constants with standard errors and intervals, the covariance and
            correlation, the fit statistics, the data ranges, the lack-of-fit test
            and the warnings.
        """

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
        """Return a plain-text table of the fit, every number with its unit.

        Returns
        -------
        str
            The data ranges, one line per constant (estimate, standard error,
            interval, in Table 1's units), the fit statistics and the warnings.
        """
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
