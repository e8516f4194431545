r"""Carry the uncertainty of a muscle fit to the response at one operating point.

`propagate_uncertainty` samples the constants of Eq. (2) of [1]_ from the
sampling distribution of a `pamdyn.calibration.fit.MuscleFit` and reports
intervals (`QuantityInterval`, collected in a `ResponseUncertainty`) on the
static offset, the steady amplitude and the largest Floquet multiplier.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, "Dynamic analysis of a parametrically excited
   golden Muga silk embedded pneumatic artificial muscle", Eqs. (1)-(7).
"""

from __future__ import annotations

import dataclasses
import importlib.util
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from pamdyn import _validate
from pamdyn.calibration._common import FloatArray as _FloatArray
from pamdyn.calibration._common import check_level as _check_level
from pamdyn.calibration._common import muscle_of as _muscle_of
from pamdyn.calibration.fit import MuscleFit
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import PAMSystem

__all__ = ["QuantityInterval", "ResponseUncertainty", "propagate_uncertainty"]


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
        """Return the intervals as plain data for JSON (SI values with their units).

        Returns
        -------
        dict
            The sampling options, the operating point, one entry per computed
            quantity, the probability of instability and the warnings.
        """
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
        """Return a plain-text summary, every number with its unit.

        Returns
        -------
        str
            One line per computed quantity, then what was not computed and the
            warnings.
        """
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
