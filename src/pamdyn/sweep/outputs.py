r"""The registry of quantities a sweep can compute, and the evaluation of one chunk.

An `Output` is a named group of result variables with their units and a
function ``compute(model, **options) -> {variable: array}`` that receives a
`SweepModel` -- the core records (`PAMSystem`, `HarmonicPressure`,
`NondimensionalOscillator`) built for all points of a chunk at once -- and
returns one value per point.  Adding an output is one `register_output` call:

>>> import numpy as np
>>> def _weight(model, **options):
...     return {"weight": np.asarray(model.system.mass) * np.asarray(model.system.gravity)}
>>> out = register_output(Output(name="weight", description="weight m g",
...                              variables=(Variable(name="weight", units="N",
...                                                  long_name="weight m g (Eq. 1)"),),
...                              compute=_weight))
>>> "weight" in OUTPUTS
True
>>> del OUTPUTS["weight"]  # (so that this example leaves the registry as it was)

Built-in outputs (see `OUTPUTS`): ``static_offset`` and ``scales`` (core
only), ``transient`` (integration of Eq. (7) and measures over a window,
`pamdyn.metrics`), ``stability`` (`pamdyn.floquet`), ``steady`` (harmonic
balance, `pamdyn.steady`) and ``mms`` (first-order multiple scales,
`pamdyn.mms`).  Outputs whose module is missing report it in
`available_outputs` and are refused by `check_available`.

`evaluate_chunk` computes the requested outputs for a chunk in one vectorised
call.  If that call raises, the chunk is bisected until the failing points are
isolated; each failing point gets ``status = STATUS_FAILED`` and the reason in
``message``, and the rest of the chunk is computed normally.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (1)-(7).
"""

from __future__ import annotations

import importlib
import importlib.util
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pamdyn._validate import ModelValidityWarning
from pamdyn.muscle import QuadraticPressureMuscle
from pamdyn.oscillator import SMALLNESS_LIMIT, NondimensionalOscillator
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import NondimensionalDamping, PAMSystem, ViscousDamping

__all__ = [
    "OUTPUTS",
    "STATUS_FAILED",
    "STATUS_MEANINGS",
    "STATUS_OK",
    "STATUS_WARNING",
    "Output",
    "SweepModel",
    "Variable",
    "available_outputs",
    "build_model",
    "check_available",
    "evaluate_chunk",
    "get_output",
    "register_output",
]

_FloatArray = NDArray[np.float64]

#: Every requested output was computed and the point is inside the model's validity.
STATUS_OK = 0
#: Computed, but the point lies where the model or the O(ε) theory is doubtful
#: (``message`` says why; `ModelValidityWarning` conditions).
STATUS_WARNING = 1
#: The point could not be computed (``message`` holds the exception); its values are
#: NaN (floats), -1 (integers) or False (flags).
STATUS_FAILED = 2
#: Meaning of each status code, stored in the results' attributes.
STATUS_MEANINGS = {
    STATUS_OK: "ok",
    STATUS_WARNING: "computed, outside the model's validity (see message)",
    STATUS_FAILED: "failed (see message); values are fill values",
}


@dataclass(frozen=True, slots=True, kw_only=True)
class Variable:
    """One result variable of an output.

    Attributes
    ----------
    name : str
        Variable name in the results.
    units : str
        Unit of the values (``"1"`` for pure numbers).
    long_name : str
        Description with the equation or method it comes from.
    dtype : {"float64", "int64", "bool"}
        Storage type; failed points get NaN, -1 or False.
    """

    name: str
    units: str
    long_name: str
    dtype: str = "float64"

    def __post_init__(self) -> None:
        if self.dtype not in ("float64", "int64", "bool"):
            raise ValueError(f"`dtype` must be 'float64', 'int64' or 'bool'; got {self.dtype!r}.")

    @property
    def fill(self) -> float | int | bool:
        """The value stored for a failed point."""
        return {"float64": np.nan, "int64": -1, "bool": False}[self.dtype]


@dataclass(frozen=True, slots=True, kw_only=True)
class SweepModel:
    """The core records of the points of a chunk, built once and shared by all outputs.

    Attributes
    ----------
    parameters : dict
        Parameter name -> SI value (array of the chunk's points or a float).
    system : PAMSystem
        Eq. (1)-(2) records with array fields.
    pressure : HarmonicPressure
        Eq. (4) with array fields.
    oscillator : NondimensionalOscillator
        Eq. (7) coefficients and scales, shape ``(n,)``.
    n : int
        Number of points.
    cache : dict
        Scratch space that outputs may share within one chunk.
    """

    parameters: Mapping[str, _FloatArray | float]
    system: PAMSystem
    pressure: HarmonicPressure
    oscillator: NondimensionalOscillator
    n: int
    cache: dict[str, Any] = field(default_factory=dict)


ComputeFunction = Callable[..., Mapping[str, ArrayLike]]


@dataclass(frozen=True, slots=True, kw_only=True)
class Output:
    """A computable output: its variables and the function that computes them.

    Attributes
    ----------
    name : str
        Name used in `SweepSpec.outputs`.
    description : str
        One line for listings and the results' attributes.
    variables : tuple of Variable
        What `compute` returns.
    compute : callable
        ``compute(model: SweepModel, **options) -> {variable name: array (n,)}``.
        It must be a module-level function (it is sent to worker processes).
    requires : tuple of str
        Modules that must be importable (e.g. ``("pamdyn.floquet",)``).
    defaults : mapping
        Default options, documented in `description` and stored with results.
    """

    name: str
    description: str
    variables: tuple[Variable, ...]
    compute: ComputeFunction
    requires: tuple[str, ...] = ()
    defaults: Mapping[str, Any] = field(default_factory=dict)

    def options(self, given: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Return the defaults updated with `given`; unknown option names raise.

        Parameters
        ----------
        given : mapping of str to object, optional
            Options of this output from `SweepSpec.options` (the sweep file's
            ``[options.<name>]`` table); every key must be a key of `defaults`.
            None means no options.

        Returns
        -------
        dict
            `defaults` with the given values replacing them (values are not
            type-checked here).

        Raises
        ------
        ValueError
            If `given` has a key that is not in `defaults`.
        """
        given = dict(given or {})
        unknown = sorted(set(given) - set(self.defaults))
        if unknown:
            allowed = ", ".join(sorted(self.defaults)) or "none"
            raise ValueError(
                f"unknown option {unknown[0]!r} for output {self.name!r}; allowed: {allowed}."
            )
        return {**self.defaults, **given}


#: The registry: output name -> `Output`.
OUTPUTS: dict[str, Output] = {}


def register_output(output: Output, *, replace: bool = False) -> Output:
    """Add `output` to `OUTPUTS` and return it.

    Parameters
    ----------
    output : Output
        The output to register under ``output.name``.
    replace : bool, optional
        Replace an output already registered under that name (default False).

    Returns
    -------
    Output
        `output` itself (so that ``MINE = register_output(Output(...))`` works).

    Raises
    ------
    ValueError
        If an output of that name exists and `replace` is False, or a variable
        name is already used by another output or by a sweep parameter.
    """
    from pamdyn.sweep.spec import PARAMETERS

    if output.name in OUTPUTS and not replace:
        raise ValueError(f"output {output.name!r} is already registered; pass replace=True.")
    taken = {
        v.name: o.name for o in OUTPUTS.values() if o.name != output.name for v in o.variables
    }
    for v in output.variables:
        if v.name in taken or v.name in PARAMETERS or v.name in ("status", "message"):
            owner = taken.get(v.name, "the sweep's parameters or status")
            raise ValueError(f"variable name {v.name!r} of {output.name!r} is used by {owner}.")
    OUTPUTS[output.name] = output
    return output


def get_output(name: str) -> Output:
    """Return the registered output `name`; unknown names raise `ValueError`.

    Parameters
    ----------
    name : str
        A key of `OUTPUTS`.

    Returns
    -------
    Output
        The registered output.

    Raises
    ------
    ValueError
        If no output of that name is registered; the message lists those that are.
    """
    try:
        return OUTPUTS[name]
    except KeyError:
        raise ValueError(f"unknown output {name!r}; registered: {', '.join(OUTPUTS)}.") from None


def _importable(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def available_outputs() -> dict[str, bool]:
    """Return output name -> whether the modules it needs are importable.

    Returns
    -------
    dict of str to bool
        One entry per registered output, in registration order; True when every
        module of its `Output.requires` can be found (it is not imported).
    """
    return {name: all(_importable(m) for m in o.requires) for name, o in OUTPUTS.items()}


def check_available(names: Sequence[str]) -> None:
    """Raise `ValueError` if an output in `names` needs a module that is missing.

    Parameters
    ----------
    names : sequence of str
        Names of registered outputs (e.g. `SweepSpec.outputs`).

    Raises
    ------
    ValueError
        If a name is not registered, or an output needs a module that cannot be
        found; the first such name is reported.
    """
    for name in names:
        out = get_output(name)
        missing = [m for m in out.requires if not _importable(m)]
        if missing:
            raise ValueError(
                f"output {name!r} needs {missing[0]}, which is not available in this "
                "installation; remove it from `outputs`."
            )


# ------------------------------------------------------------------ model building
def build_model(parameters: Mapping[str, _FloatArray | float]) -> SweepModel:
    """Build the core records for a chunk of points, Eqs. (1)-(7) of [1]_.

    Parameters
    ----------
    parameters : mapping
        Every parameter of `pamdyn.sweep.spec.PARAMETERS` that applies (as
        returned by `SweepSpec.chunk_parameters`), SI units; arrays of equal
        length n, or floats.

    Returns
    -------
    SweepModel
        With arrays of shape ``(n,)``.

    Raises
    ------
    ValueError
        From the core records, e.g. a spring too soft for the muscle.
    """
    p = parameters
    n = max((int(np.size(v)) for v in p.values() if np.ndim(v) > 0), default=1)

    def arr(name: str) -> _FloatArray:
        return np.broadcast_to(np.asarray(p[name], dtype=np.float64), (n,)).copy()

    muscle = QuadraticPressureMuscle(**{k: arr(k) for k in ("c1", "c2", "c3", "d1", "d2", "lmax")})
    damping: ViscousDamping | NondimensionalDamping
    if "c" in p:
        damping = ViscousDamping(coefficient=arr("c"))
    else:
        damping = NondimensionalDamping(mu=arr("mu"), eps=arr("eps"))
    system = PAMSystem(
        mass=arr("mass"),
        stiffness=arr("stiffness"),
        muscle=muscle,
        damping=damping,
        gravity=arr("gravity"),
    )
    if "frequency_hz" in p:
        pressure = HarmonicPressure.from_hz(
            mean=arr("Pm"), amplitude=arr("P0"), frequency_hz=arr("frequency_hz")
        )
    else:
        pressure = system.tuned_pressure(
            mean=arr("Pm"), amplitude=arr("P0"), frequency_ratio=arr("frequency_ratio")
        )
    osc = NondimensionalOscillator.from_system(system, pressure, eps=arr("eps"))
    return SweepModel(parameters=p, system=system, pressure=pressure, oscillator=osc, n=n)


def _validity(model: SweepModel) -> tuple[NDArray[np.bool_], list[str]]:
    """Per point: outside the validity of Eq. (7)'s O(ε) terms, and why (empty if fine)."""
    osc = model.oscillator
    e = np.asarray(osc.eps)
    p1, p2 = np.abs(np.asarray(osc.p1)), np.abs(np.asarray(osc.p2))
    checks = (
        (e * p1 > SMALLNESS_LIMIT, f"eps*|p1| > {SMALLNESS_LIMIT}"),
        (e * p2 > SMALLNESS_LIMIT, f"eps*|p2| > {SMALLNESS_LIMIT}"),
        (e * np.asarray(osc.mu) > SMALLNESS_LIMIT, f"eps*mu > {SMALLNESS_LIMIT}"),
        (e * (p1 + p2) >= 1.0, "stiffness becomes negative during each cycle"),
        (
            np.asarray(model.pressure.amplitude) > np.asarray(model.pressure.mean),
            "P0 > Pm: pressure goes negative (Eq. 2 extrapolated)",
        ),
    )
    flags = [np.broadcast_to(c, (model.n,)) for c, _ in checks]
    messages = (
        [
            "; ".join(text for (_, text), f in zip(checks, flags, strict=True) if f[i])
            for i in range(model.n)
        ]
        if any(f.any() for f in flags)
        else [""] * model.n
    )
    return np.asarray(np.any(flags, axis=0)), messages


# ------------------------------------------------------------------ chunk evaluation
def _compute(
    parameters: Mapping[str, _FloatArray | float],
    outputs: Sequence[Output],
    options: Mapping[str, Mapping[str, Any]],
) -> tuple[dict[str, NDArray[Any]], NDArray[np.bool_], list[str]]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)  # recorded per point instead
        model = build_model(parameters)
        values: dict[str, NDArray[Any]] = {}
        for out in outputs:
            result = out.compute(model, **out.options(options.get(out.name)))
            for var in out.variables:
                if var.name not in result:
                    raise RuntimeError(
                        f"output {out.name!r} did not return its variable {var.name!r}."
                    )
                a = np.broadcast_to(np.asarray(result[var.name]), (model.n,))
                values[var.name] = a.astype(var.dtype)
        flag, messages = _validity(model)
    return values, flag, messages


_NO_EQUILIBRIUM = (
    "no equilibrium: the mean effective stiffness k + (c1 + c2 Pm + c3 (Pm^2 + P0^2/2))/lmax "
    "is <= 0 N/m, the muscle overcomes the spring (Eq. 5)"
)


def _no_equilibrium(parameters: Mapping[str, _FloatArray | float], n: int) -> NDArray[np.bool_]:
    """Per point: True where the mean effective stiffness is not positive (Eq. 5)."""
    p = parameters
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        muscle = QuadraticPressureMuscle(
            **{k: p[k] for k in ("c1", "c2", "c3", "d1", "d2", "lmax")}
        )
        system = PAMSystem(
            mass=p["mass"],
            stiffness=p["stiffness"],
            muscle=muscle,
            damping=ViscousDamping(coefficient=0.0),
            gravity=p["gravity"],
        )
        pressure = HarmonicPressure(mean=p["Pm"], amplitude=p["P0"], angular_frequency=1.0)
        K = np.asarray(system.mean_effective_stiffness(pressure))
    return np.asarray(np.broadcast_to(~(K > 0), (n,)))


def _subset(
    parameters: Mapping[str, _FloatArray | float], idx: NDArray[np.intp]
) -> dict[str, _FloatArray | float]:
    return {
        k: (v[idx] if isinstance(v, np.ndarray) and v.ndim else v) for k, v in parameters.items()
    }


def evaluate_chunk(
    parameters: Mapping[str, _FloatArray | float],
    outputs: Sequence[Output | str],
    options: Mapping[str, Mapping[str, Any]] | None = None,
) -> dict[str, Any]:
    """Compute `outputs` at every point of a chunk, isolating the points that fail.

    Parameters
    ----------
    parameters : mapping
        As for `build_model`: arrays of length n (the chunk) and floats.
    outputs : sequence of Output or str
        The outputs (or their registered names).
    options : mapping, optional
        Output name -> options for that output.

    Returns
    -------
    dict
        ``{"values": {variable: array (n,)}, "status": int8 array (n,),
        "message": list of n str, "warnings": list of str}``: every point has
        a status (`STATUS_OK`, `STATUS_WARNING`, `STATUS_FAILED`) and, unless
        OK, a message.  ``warnings`` collects other warnings raised while
        computing (e.g. numerical ones), once each.

    Notes
    -----
    The chunk is computed in one vectorised call.  If it raises, it is split in
    halves recursively until each failing point is alone, so a chunk of n
    points with f failures costs about ``1 + 2 f log2(n)`` calls.  Values that
    depend on the composition of the call only through an adaptive time step
    (``transient``) may then differ from an unsplit run by the integration
    tolerance.
    """
    outs = [get_output(o) if isinstance(o, str) else o for o in outputs]
    opts = dict(options or {})
    n = max((int(np.size(v)) for v in parameters.values() if np.ndim(v) > 0), default=1)
    values = {v.name: np.full(n, v.fill, dtype=v.dtype) for o in outs for v in o.variables}
    status = np.zeros(n, dtype=np.int8)
    message = [""] * n
    seen: list[str] = []

    def attempt(idx: NDArray[np.intp]) -> None:
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                got, flag, texts = _compute(_subset(parameters, idx), outs, opts)
        except Exception as exc:
            if idx.size == 1:
                i = int(idx[0])
                status[i] = STATUS_FAILED
                message[i] = f"{type(exc).__name__}: {exc}"
                return
            half = idx.size // 2
            attempt(idx[:half])
            attempt(idx[half:])
            return
        for w in caught:
            text = f"{w.category.__name__}: {w.message}"
            if text not in seen:
                seen.append(text)
        for name, a in got.items():
            values[name][idx] = a
        status[idx] = np.where(flag, STATUS_WARNING, STATUS_OK)
        for j, i in enumerate(idx):
            message[int(i)] = texts[j]

    try:  # screen the usual failure at once, so that bisection is for the unexpected
        bad = _no_equilibrium(parameters, n)
    except Exception:
        bad = np.zeros(n, dtype=bool)
    status[bad] = STATUS_FAILED
    for i in np.flatnonzero(bad):
        message[int(i)] = _NO_EQUILIBRIUM
    todo = np.flatnonzero(~bad)
    if todo.size:
        attempt(todo)
    return {"values": values, "status": status, "message": message, "warnings": seen}


# ------------------------------------------------------------------ built-in outputs
def _static_offset(model: SweepModel) -> dict[str, ArrayLike]:
    osc = model.oscillator
    return {"static_offset": np.asarray(osc.static_offset) * np.asarray(osc.length)}  # Eq. (6)


def _scales(model: SweepModel) -> dict[str, ArrayLike]:
    osc = model.oscillator
    return {
        "omega0": osc.omega0,  # Eq. (5)
        "Omega": osc.Omega,  # Eq. (6)
        "excitation_frequency": model.pressure.frequency_hz,
        "damping_coefficient": model.system.damping_coefficient(model.pressure),
    }


def _transient(
    model: SweepModel,
    *,
    periods: float,
    window_periods: float,
    initial: str,
    samples_per_period: int,
    rtol: float,
    batch: int,
) -> dict[str, ArrayLike]:
    import dataclasses

    from pamdyn.metrics import Window, measures
    from pamdyn.simulate import simulate

    if not 0 < window_periods <= periods:
        raise ValueError(
            f"`window_periods` must be in (0, periods={periods!r}]; got {window_periods!r}."
        )
    if int(batch) != batch or batch < 1:
        raise ValueError(f"`batch` must be a whole number >= 1; got {batch!r}.")
    osc = model.oscillator
    names = ("eps", "mu", "p1", "p2", "f1", "f2", "Omega", "omega0", "length")
    fields = {k: np.broadcast_to(np.asarray(getattr(osc, k)), (model.n,)) for k in names}
    window = Window(start=periods - window_periods, stop=periods, unit="periods")
    out = {k: np.empty(model.n) for k in ("mean", "amplitude", "peak_to_peak")}
    # Points with the same Omega share one time grid on which their window is a whole
    # number of periods, so they are integrated together, `batch` at a time (bounded
    # memory, samples x batch); points with different Omega are integrated separately,
    # so no point's result depends on the other points of its chunk.
    _, group = np.unique(fields["Omega"], return_inverse=True)
    for g in range(int(group.max()) + 1 if model.n else 0):
        members = np.flatnonzero(group == g)
        for lo in range(0, members.size, int(batch)):
            idx = members[lo : lo + int(batch)]
            sub = dataclasses.replace(osc, **{k: v[idx].copy() for k, v in fields.items()})
            r = simulate(
                sub,
                periods=periods,
                samples_per_period=samples_per_period,
                initial=initial,  # type: ignore[arg-type]
                rtol=rtol,
            )
            m = measures(r.x, r.tau, window=window, period=np.asarray(sub.period))
            out["mean"][idx] = m.mean
            out["amplitude"][idx] = m.amplitude
            out["peak_to_peak"][idx] = m.peak_to_peak
    return {
        "transient_mean": out["mean"],
        "transient_amplitude": out["amplitude"],
        "transient_peak_to_peak": out["peak_to_peak"],
    }


def _stability(model: SweepModel, *, rtol: float, method: str) -> dict[str, ArrayLike]:
    floquet = importlib.import_module("pamdyn.floquet")
    res = floquet.floquet_analysis(model.oscillator, rtol=rtol, method=method)
    return {
        "stable": res.stable,
        "max_abs_multiplier": res.max_abs_multiplier,
        "growth_rate_per_s": res.growth_rate_per_s,
    }


def _steady(model: SweepModel, *, tol: float, max_harmonics: int) -> dict[str, ArrayLike]:
    steady = importlib.import_module("pamdyn.steady")
    s = steady.periodic_steady_state(
        model.oscillator,
        tol=tol,
        max_harmonics=max_harmonics,
        system=model.system,
        pressure=model.pressure,
    )
    L = np.asarray(model.oscillator.length)
    return {
        "steady_mean": np.asarray(s.mean) * L,
        "steady_amplitude": np.asarray(s.amplitude) * L,
        "steady_peak_to_peak": np.asarray(s.peak_to_peak) * L,
        "steady_status": s.status,
    }


def _mms(model: SweepModel, *, resonance: str, variant: str) -> dict[str, ArrayLike]:
    mms = importlib.import_module("pamdyn.mms")
    fp = mms.fixed_points(model.oscillator, resonance, variant=variant)
    L = np.asarray(model.oscillator.length)
    return {
        "mms_mean": np.asarray(fp.mean) * L,  # Eq. (11) or (14)
        "mms_amplitude": np.asarray(fp.a) * L,
        "mms_stable": fp.stable,
    }


def _variables(*rows: tuple[str, ...]) -> tuple[Variable, ...]:
    """Return the `Variable` of each row ``(name, units, long_name[, dtype])``."""
    return tuple(
        Variable(
            name=row[0], units=row[1], long_name=row[2], **({"dtype": row[3]} if row[3:] else {})
        )
        for row in rows
    )


register_output(
    Output(
        name="static_offset",
        description="mean position eps*f1*L of Eq. (7) without its harmonic terms (Eq. 6)",
        variables=_variables(
            (
                "static_offset",
                "m",
                (
                    "static offset eps*f1*L: mean position, from the unstressed "
                    "position (Eq. 6, sign corrected)"
                ),
            ),
        ),
        compute=_static_offset,
    )
)
register_output(
    Output(
        name="scales",
        description="natural frequency, frequency ratio, excitation frequency and damping",
        variables=_variables(
            ("omega0", "rad/s", "natural frequency omega0 (Eq. 5)"),
            ("Omega", "1", "frequency ratio Omega (Eq. 6)"),
            ("excitation_frequency", "Hz", "excitation frequency (Eq. 4)"),
            ("damping_coefficient", "N*s/m", "damping coefficient c = 2 eps mu m omega0 (Eq. 6)"),
        ),
        compute=_scales,
    )
)
register_output(
    Output(
        name="transient",
        description="time response of Eq. (7) (pamdyn.simulate): mean, amplitude and "
        "peak-to-peak over excitation periods [periods - window_periods, periods]",
        variables=_variables(
            ("transient_mean", "m", "time average of x over the window (Eq. 7 integrated)"),
            ("transient_amplitude", "m", "(max - min)/2 of x over the window (Eq. 7 integrated)"),
            ("transient_peak_to_peak", "m", "max - min of x over the window (Eq. 7 integrated)"),
        ),
        compute=_transient,
        requires=("pamdyn.metrics",),
        defaults={
            "periods": 100.0,
            "window_periods": 20.0,
            "initial": "equilibrium",
            "samples_per_period": 64,
            "rtol": 1e-9,
            "batch": 128,
        },
    )
)
register_output(
    Output(
        name="stability",
        description="Floquet stability of the trivial state of Eq. (7) (pamdyn.floquet)",
        variables=_variables(
            ("stable", "1", "all Floquet multipliers inside the unit circle", "bool"),
            ("max_abs_multiplier", "1", "largest |Floquet multiplier|"),
            (
                "growth_rate_per_s",
                "1/s",
                "growth rate ln(max|multiplier|)/T of the homogeneous motion",
            ),
        ),
        compute=_stability,
        requires=("pamdyn.floquet",),
        defaults={"rtol": 1e-6, "method": "auto"},
    )
)
register_output(
    Output(
        name="steady",
        description="exact periodic steady state by harmonic balance (pamdyn.steady): "
        "mean, amplitude, peak-to-peak swing",
        variables=_variables(
            ("steady_mean", "m", "time average of x over a period"),
            ("steady_amplitude", "m", "(max - min)/2 of x over a period"),
            ("steady_peak_to_peak", "m", "swing max - min of x over a period"),
            (
                "steady_status",
                "1",
                (
                    "pamdyn.steady status: 0 ok, 1 unstable (no steady state), "
                    "2 not converged, 3 singular, 4 stability unchecked"
                ),
                "int64",
            ),
        ),
        compute=_steady,
        requires=("pamdyn.steady", "pamdyn.floquet"),
        defaults={"tol": 1e-10, "max_harmonics": 512},
    )
)
register_output(
    Output(
        name="mms",
        description="first-order multiple-scales estimate (pamdyn.mms.fixed_points) near "
        "Omega = 1 (resonance='simple') or Omega = 2 ('principal'); valid for small eps and "
        "small detuning only",
        variables=_variables(
            ("mms_mean", "m", "MMS mean position of the steady state (Eq. 11 or 14)"),
            (
                "mms_amplitude",
                "m",
                "MMS amplitude a of the slow-flow fixed point (Eqs. 9-10 or 12-13)",
            ),
            ("mms_stable", "1", "slow-flow fixed point stable (Jacobian eigenvalues)", "bool"),
        ),
        compute=_mms,
        requires=("pamdyn.mms",),
        defaults={"resonance": "simple", "variant": "offset"},
    )
)
