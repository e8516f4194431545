"""Case files: TOML descriptions of a study, resolved to the core's SI records.

A case file names the physical system (Eqs. 1-2 of [1]_), the pressure input
(Eq. 4) and the options of each analysis.  Every physical value may carry its
unit as a string (``stiffness = "8 N/mm"``); it is converted to SI once, here, by
`pamdyn.units`.  Keys that a file leaves out take the Table 1 values of [1]_, so
a partial file overrides only what it names, and no file at all is the paper's
case 1.  The schema is documented in ``docs/howto/case-files.md`` and in the
annotated ``examples/case.toml``.

Everything wrong with a file -- an unknown section or key, a wrong dimension
(``"12 kPa"`` for a stiffness), a value that is not a number, an out-of-range
value, two keys that exclude each other -- raises `CaseError`, whose message
names the file, the key and what was expected.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (1)-(7), Tables 1 and 2.
"""

from __future__ import annotations

import difflib
import math
import tomllib
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pamdyn import units
from pamdyn.muscle import QuadraticPressureMuscle
from pamdyn.oscillator import NondimensionalOscillator
from pamdyn.pressure import HarmonicPressure
from pamdyn.simulate import DEFAULT_RTOL, InitialState
from pamdyn.system import (
    STANDARD_GRAVITY,
    NondimensionalDamping,
    PAMSystem,
    ViscousDamping,
)

__all__ = [
    "CHART_AXES",
    "CHART_AXIS_DIMENSIONS",
    "MMS_AUTO_DISTANCE",
    "SCHEMA",
    "Case",
    "CaseError",
    "Key",
    "SimulationOptions",
    "apply_overrides",
    "case_template",
    "derived_parameters",
    "load_case",
    "parse_override",
    "range_unit",
    "resolve_case",
]

Range = Literal["finite", "positive", "nonnegative"]

#: Axes of a stability chart (the names of `pamdyn.charts.CHART_PARAMETERS`): the
#: dimension and range of their values in a case file, and the default range used
#: when a file names the axis but not its range.
CHART_AXIS_DIMENSIONS: dict[str, tuple[str, Range, list[object]]] = {
    "frequency": ("frequency", "positive", ["0.5 Hz", "14 Hz"]),
    "frequency_ratio": ("dimensionless", "positive", [0.1, 2.5]),
    "amplitude": ("pressure", "nonnegative", ["0 kPa", "30 kPa"]),
    "mean": ("pressure", "nonnegative", ["0 kPa", "100 kPa"]),
    "stiffness": ("stiffness", "nonnegative", ["4 N/mm", "20 N/mm"]),
    "mu": ("dimensionless", "nonnegative", [0.0, 0.2]),
    "mass": ("mass", "positive", ["1 kg", "12 kg"]),
}
#: Names of the axes a case file's ``[chart]`` section may sweep, in the order of
#: `CHART_AXIS_DIMENSIONS`: ``frequency`` (rad/s, written with a unit),
#: ``frequency_ratio``, ``amplitude`` and ``mean`` (Pa), ``stiffness`` (N/m), ``mu``
#: and ``mass`` (kg).
CHART_AXES = tuple(CHART_AXIS_DIMENSIONS)


class CaseError(ValueError):
    """A case file or a ``--set`` override is invalid.

    Attributes
    ----------
    source : str
        The file (or ``"--set"``) the bad value came from.
    key : str
        The dotted key, e.g. ``"system.stiffness"`` ("" for the whole file).
    problem : str
        What was expected and what was got.
    """

    def __init__(self, source: str, key: str, problem: str) -> None:
        self.source = source
        self.key = key
        self.problem = problem
        where = source if not key or source == f"--set {key}" else f"{source}: {key}"
        super().__init__(f"{where}: {problem}")


@dataclass(frozen=True, slots=True)
class Key:
    """One key of the case-file schema.

    Attributes
    ----------
    dimension : str
        A `pamdyn.units` dimension name ("stiffness", "pressure", ...), or
        ``"integer"``, ``"choice"``, ``"initial"`` for non-physical keys.
    default : object
        The Table 1 value, as a file would write it (``"12 N/mm"``), or None if
        the key has no default (it is one of an exclusive pair).
    range : {"finite", "positive", "nonnegative"}
        Allowed range of the SI value.
    help : str
        One line of documentation.
    display : str
        Unit in which `case show` prints the value ("" for pure numbers).
    choices : tuple of str
        Allowed values of a ``"choice"`` key.
    minimum : float or None
        Smallest allowed value (inclusive), beyond `range`.
    below : float or None
        The value must be smaller than this (exclusive).
    """

    dimension: str
    default: object
    range: Range = "finite"
    help: str = ""
    display: str = ""
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    below: float | None = None


#: The case-file schema: section -> key -> `Key`.  Defaults are Table 1 of [1]_
#: (case 1 of Table 2) with the excitation tuned to simple resonance, Ω = 1.
SCHEMA: dict[str, dict[str, Key]] = {
    "system": {
        "mass": Key("mass", "6 kg", "positive", "moving mass m (Table 1 prints '6 N')", "kg"),
        "stiffness": Key("stiffness", "12 N/mm", "nonnegative", "spring stiffness k", "N/mm"),
        "mu": Key("dimensionless", 0.02, "nonnegative", "nondimensional damping μ (Eq. 6)"),
        "eps": Key("dimensionless", 0.1, "positive", "bookkeeping parameter ε of Eq. (7)"),
        "c": Key(
            "damping coefficient",
            None,
            "nonnegative",
            "viscous damping coefficient c, instead of mu",
            "N*s/m",
        ),
        "gravity": Key(
            "acceleration", f"{STANDARD_GRAVITY} m/s^2", "finite", "gravity g along +x", "m/s^2"
        ),
    },
    "muscle": {
        "c1": Key("force", "-234.25 N", "finite", "stiffness constant c1 (Eq. 2)", "N"),
        "c2": Key("force per pressure", "1.96 N/kPa", "finite", "c2 (Eq. 2)", "N/kPa"),
        "c3": Key(
            "force per pressure squared", "-0.003 N/kPa^2", "finite", "c3 (Eq. 2)", "N/kPa^2"
        ),
        "d1": Key("force", "-100 N", "finite", "offset force constant d1 (Eq. 2)", "N"),
        "d2": Key("force per pressure", "1 N/kPa", "finite", "d2 (Eq. 2)", "N/kPa"),
        "lmax": Key("length", "74 mm", "positive", "maximum muscle length lmax", "mm"),
    },
    "pressure": {
        "mean": Key("pressure", "30 kPa", "nonnegative", "mean gauge pressure Pm (Eq. 4)", "kPa"),
        "amplitude": Key("pressure", "7 kPa", "nonnegative", "pressure amplitude P0", "kPa"),
        "frequency_ratio": Key(
            "dimensionless", 1.0, "positive", "Ω = Ω̄/ω0 (1: simple, 2: principal parametric)"
        ),
        "frequency": Key(
            "frequency", None, "positive", "excitation frequency Ω̄, instead of frequency_ratio"
        ),
    },
    "simulation": {
        "periods": Key("dimensionless", 50, "positive", "length of the run in excitation periods"),
        "duration": Key("time", None, "positive", "length of the run in time, instead", "s"),
        "initial": Key("initial", "equilibrium", help="'equilibrium', 'rest' or {x=, v=}"),
        "samples_per_period": Key(
            "integer", 64, "positive", "output samples per period", minimum=4
        ),
        "equation": Key(
            "choice",
            "eq7",
            help="'eq7' (canonical Eq. 7) or 'eq3' (dimensional Eq. 3)",
            choices=("eq7", "eq3"),
        ),
        "mms": Key(
            "choice",
            "auto",
            help="multiple-scales overlay: 'auto' (nearest resonance), 'simple', 'principal', "
            "'none'",
            choices=("auto", "simple", "principal", "none"),
        ),
        "mms_variant": Key(
            "choice",
            "offset",
            help="MMS treatment of the static offset: 'offset' or 'paper'",
            choices=("offset", "paper"),
        ),
        "window_periods": Key(
            "dimensionless",
            20,
            "positive",
            "mean and amplitude are taken over the last N excitation periods",
        ),
        "rtol": Key(
            "dimensionless", DEFAULT_RTOL, "positive", "relative tolerance of the integrator"
        ),
    },
    "steady": {
        "tol": Key(
            "dimensionless",
            1e-10,
            "positive",
            "relative tolerance on the mean and the amplitude",
            below=1.0,
        ),
        "max_harmonics": Key(
            "integer", 512, "positive", "largest harmonic-balance order tried", minimum=4
        ),
        "linear_fraction": Key(
            "dimensionless",
            0.1,
            "positive",
            "flag swings above this fraction of lmax (linear force law of Eq. 2)",
        ),
        "periods": Key("dimensionless", 2, "positive", "periods of the orbit written and drawn"),
        "samples_per_period": Key(
            "integer", 128, "positive", "samples per period of the orbit", minimum=4
        ),
    },
    "response": {
        "ratio_range": Key(
            "range:dimensionless",
            [0.2, 4.0],
            "positive",
            "sweep of Ω = Ω̄/ω0 (lowest, highest)",
        ),
        "frequency_range": Key(
            "range:frequency",
            None,
            "positive",
            "sweep of the excitation frequency instead, e.g. ['1 Hz', '25 Hz']",
        ),
        "points": Key(
            "integer", 1201, "positive", "uniform points (clusters at resonances added)", minimum=2
        ),
        "quantity": Key(
            "choice",
            "amplitude",
            help="what the figure draws: 'amplitude', 'mean' or 'peak_to_peak'",
            choices=("amplitude", "mean", "peak_to_peak"),
        ),
        "mms": Key("bool", True, help="overlay the multiple-scales curves and tongues"),
        "band_tol": Key(
            "dimensionless", 1e-9, "positive", "tolerance in Ω of the unstable band edges"
        ),
    },
    "stability": {
        "x": Key(
            "choice",
            "frequency",
            help="horizontal axis: " + ", ".join(repr(a) for a in CHART_AXES),
            choices=CHART_AXES,
        ),
        "x_range": Key("range:axis:x", ["0.5 Hz", "14 Hz"], help="lowest and highest x"),
        "x_points": Key("integer", 400, "positive", "grid points along x", minimum=1),
        "y": Key(
            "choice",
            "amplitude",
            help="vertical axis (same choices as x)",
            choices=CHART_AXES,
        ),
        "y_range": Key("range:axis:y", ["0 kPa", "30 kPa"], help="lowest and highest y"),
        "y_points": Key("integer", 400, "positive", "grid points along y", minimum=1),
        "rtol": Key(
            "dimensionless",
            1e-6,
            "nonnegative",
            "stable where max|Floquet multiplier| <= 1 + rtol",
        ),
        "mms_orders": Key(
            "orders", [1], help="orders of the MMS transition curves drawn: [], [1], [1, 2]"
        ),
    },
}

#: Pairs of keys of which a file may give at most one.
EXCLUSIVE: tuple[tuple[str, str, str], ...] = (
    ("system", "mu", "c"),
    ("pressure", "frequency_ratio", "frequency"),
    ("simulation", "periods", "duration"),
    ("response", "ratio_range", "frequency_range"),
)

_TOP_LEVEL = {"title"}

#: ``simulation.mms = "auto"`` draws the multiple-scales response of the resonance
#: nearest to Ω (1: simple, 2: principal parametric) when Ω is within this
#: distance of it, and none otherwise.
MMS_AUTO_DISTANCE = 0.5


def _mms_resonance(choice: str, Omega: float) -> Literal["simple", "principal"] | None:
    if choice == "none":
        return None
    if choice == "simple":
        return "simple"
    if choice == "principal":
        return "principal"
    if abs(Omega - 1.0) <= min(abs(Omega - 2.0), MMS_AUTO_DISTANCE):
        return "simple"
    if abs(Omega - 2.0) <= MMS_AUTO_DISTANCE:
        return "principal"
    return None


@dataclass(frozen=True, slots=True, kw_only=True)
class SimulationOptions:
    """Options of a time response (the ``[simulation]`` section).

    Attributes
    ----------
    periods : float or None
        Length of the run in excitation periods (exclusive with `duration`).
    duration : float or None
        Length of the run in s.
    initial : InitialState
        ``"equilibrium"``, ``"rest"`` or ``(x0 [m], v0 [m/s])``.
    samples_per_period : int
        Output samples per excitation period.
    equation : {"eq7", "eq3"}
        Integrate the canonical Eq. (7) or the dimensional Eq. (3).
    mms : {"simple", "principal", None}
        The resonance of the multiple-scales response drawn next to the
        numerical one (None: none); ``"auto"`` in the file is resolved here to
        the resonance nearest to Ω, or None if Ω is more than
        `MMS_AUTO_DISTANCE` from both 1 and 2.
    mms_variant : {"offset", "paper"}
        Treatment of the static offset in the MMS response.
    window_periods : float
        The mean and amplitude are measured over the last `window_periods`
        excitation periods (see `pamdyn.metrics.Window`).
    rtol : float
        Relative tolerance of the integrator.
    """

    periods: float | None
    duration: float | None
    initial: InitialState
    samples_per_period: int
    equation: Literal["eq7", "eq3"]
    mms: Literal["simple", "principal"] | None
    mms_variant: Literal["offset", "paper"]
    window_periods: float
    rtol: float


@dataclass(frozen=True, slots=True, kw_only=True)
class Case:
    """A resolved case: the core records plus the SI values they were built from.

    Attributes
    ----------
    system : PAMSystem
        Mass, spring, damper and muscle (SI).
    pressure : HarmonicPressure
        The pressure input (Pa, rad/s).
    simulation : SimulationOptions
        Options of the time response.
    values : dict
        section -> key -> resolved value (SI floats; strings for choices), every
        key of the schema that applies, defaults included.
    given : dict of str to str
        Dotted key -> where it was set (the file, or ``"--set section.key"``), for
        the keys that were set explicitly; the others took their defaults.
    source : str
        Where the case came from (a path, or ``"<Table 1 defaults>"``).
    title : str
        The file's ``title``, if any.
    warnings : tuple of str
        Model-validity warnings raised while building the records.
    """

    system: PAMSystem
    pressure: HarmonicPressure
    simulation: SimulationOptions
    values: dict[str, dict[str, Any]]
    given: dict[str, str]
    source: str
    title: str = ""
    warnings: tuple[str, ...] = field(default=())

    def oscillator(self) -> NondimensionalOscillator:
        """Return the canonical Eq. (7) of this case (warnings silenced; see `warnings`).

        Returns
        -------
        NondimensionalOscillator
            ``NondimensionalOscillator.from_system(system, pressure)`` (Eqs. 5-7),
            with ω0 in rad/s and the length scale 1 m.  Model-validity warnings
            are not repeated: they were collected in `warnings` when the case
            was built.
        """
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return NondimensionalOscillator.from_system(self.system, self.pressure)


# ----------------------------------------------------------------- overrides
def parse_override(text: str) -> tuple[str, str, object]:
    """Split a ``--set section.key=value`` override into ``(section, key, value)``.

    The value is read as a TOML value if it is one (``2``, ``true``, ``"8 N/mm"``,
    ``{x = "2 mm", v = "0 m/s"}``), otherwise it is kept as a string, so that
    ``--set system.stiffness="8 N/mm"`` works after the shell removes the quotes.

    Parameters
    ----------
    text : str
        One override, ``section.key=value`` (exactly one dot before the ``=``;
        whitespace around the name and the value is ignored).

    Returns
    -------
    section : str
        The case-file section, e.g. ``"system"``.
    key : str
        The key within the section, e.g. ``"stiffness"``.
    value : object
        The TOML value (int, float, bool, str, dict, list), or the raw text if
        it is not valid TOML.  It is not checked against the schema here.

    Raises
    ------
    CaseError
        If `text` is not of the form ``section.key=value``.
    """
    name, sep, raw = text.partition("=")
    name = name.strip()
    section, dot, key = name.partition(".")
    if not sep or not dot or not section or not key or "." in key:
        raise CaseError(
            "--set",
            name or text,
            f"expected section.key=value, such as system.stiffness='8 N/mm'; got {text!r}",
        )
    raw = raw.strip()
    if raw == "":
        raise CaseError("--set", name, "has no value after '='")
    try:
        value: object = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return section, key, value


def apply_overrides(
    data: Mapping[str, Any], overrides: Sequence[str], *, source: str = "--set"
) -> dict[str, Any]:
    """Return a copy of a parsed TOML document with ``a.b.c=value`` overrides applied.

    For files other than case files (e.g. sweep files), whose keys may be nested
    to any depth or sit at the top level.  Values are read as in `parse_override`.

    Parameters
    ----------
    data : mapping
        The parsed TOML document; it is deep-copied, not modified.
    overrides : sequence of str
        Overrides ``a.b.c=value``, applied in order (a later one wins); missing
        tables on the path are created.
    source : str, optional
        What error messages name as the origin of the overrides; default
        ``"--set"``.

    Returns
    -------
    dict
        The document with the overrides applied.  Keys are not checked against
        any schema.

    Raises
    ------
    CaseError
        If an override is not ``path=value``, or its path runs through a value
        that is not a table.
    """
    import copy

    out: dict[str, Any] = copy.deepcopy(dict(data))
    for text in overrides:
        name, sep, raw = text.partition("=")
        path = [part.strip() for part in name.split(".")]
        if not sep or not all(path):
            raise CaseError(source, name or text, f"expected key=value or a.b=value; got {text!r}")
        if raw.strip() == "":
            raise CaseError(source, name.strip(), "has no value after '='")
        try:
            value: object = tomllib.loads(f"v = {raw.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw.strip()
        node = out
        for i, part in enumerate(path[:-1]):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise CaseError(
                    source, ".".join(path[: i + 1]), f"is a value, not a table; got {child!r}"
                )
            node = child
        node[path[-1]] = value
    return out


# ----------------------------------------------------------------- resolving
def _suggest(word: str, options: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, list(options), n=1)
    allowed = ", ".join(sorted(options))
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"allowed: {allowed}{hint}"


def _si_unit(dimension: str) -> str:
    try:
        return units.dimension(dimension).si
    except units.UnitError:
        return ""


def _check_range(source: str, dotted: str, value: float, spec: Key) -> float:
    unit = _si_unit(spec.dimension)
    shown = f" {unit}" if unit else ""
    if not math.isfinite(value):
        raise CaseError(source, dotted, f"must be a finite number{shown}; got {value!r}")
    if spec.range == "positive" and not value > 0:
        raise CaseError(source, dotted, f"must be > 0{shown}; got {value!r}{shown}")
    if spec.range == "nonnegative" and not value >= 0:
        raise CaseError(source, dotted, f"must be >= 0{shown}; got {value!r}{shown}")
    if spec.minimum is not None and value < spec.minimum:
        raise CaseError(source, dotted, f"must be >= {spec.minimum:g}{shown}; got {value!r}")
    if spec.below is not None and not value < spec.below:
        raise CaseError(source, dotted, f"must be < {spec.below:g}{shown}; got {value!r}")
    return value


def _resolve_initial(source: str, dotted: str, raw: object) -> InitialState:
    if isinstance(raw, str):
        if raw not in ("equilibrium", "rest"):
            raise CaseError(
                source,
                dotted,
                f"expected 'equilibrium', 'rest' or a table {{x = '2 mm', v = '0 m/s'}}; "
                f"got {raw!r}",
            )
        return "equilibrium" if raw == "equilibrium" else "rest"
    if isinstance(raw, Mapping):
        extra = set(raw) - {"x", "v"}
        if extra:
            raise CaseError(source, f"{dotted}.{sorted(extra)[0]}", "unknown key; allowed: v, x")
        out: list[float] = []
        for sub, dim in (("x", "length"), ("v", "velocity")):
            try:
                value = units.parse_quantity(raw.get(sub, 0.0), dim)
            except units.UnitError as exc:
                raise CaseError(source, f"{dotted}.{sub}", str(exc)) from None
            out.append(_check_range(source, f"{dotted}.{sub}", value, Key(dim, None, "finite")))
        return (out[0], out[1])
    raise CaseError(
        source,
        dotted,
        f"expected 'equilibrium', 'rest' or a table {{x = '2 mm', v = '0 m/s'}}; got {raw!r}",
    )


def _range_dimension(spec: Key, section_values: Mapping[str, Any]) -> Key:
    """Return the `Key` that each end of a ``range:`` key is checked against."""
    dim = spec.dimension.removeprefix("range:")
    if dim.startswith("axis:"):
        axis = section_values[dim.removeprefix("axis:")]
        name, rng, _ = CHART_AXIS_DIMENSIONS[axis]
        return Key(name, None, rng)
    return Key(dim, None, spec.range)


def range_unit(spec: Key, section_values: Mapping[str, Any]) -> str:
    """Return the SI unit of the ends of a ``range:`` key ("" if dimensionless).

    Parameters
    ----------
    spec : Key
        A schema key whose `Key.dimension` is ``"range:<dimension>"`` or
        ``"range:axis:<key>"`` (the dimension of the chart axis named by `<key>`).
    section_values : mapping of str to object
        The resolved values of the key's section; read only for
        ``"range:axis:<key>"``, to find which axis is named.

    Returns
    -------
    str
        The SI unit, e.g. ``"Pa"`` or ``"rad/s"``; ``""`` for a dimensionless axis.

    Raises
    ------
    KeyError
        If the axis key is missing from `section_values` or names an axis not in
        `CHART_AXIS_DIMENSIONS`.
    """
    return _si_unit(_range_dimension(spec, section_values).dimension)


def _resolve_range(
    source: str, dotted: str, raw: object, spec: Key, section_values: Mapping[str, Any]
) -> tuple[float, float]:
    end = _range_dimension(spec, section_values)
    example = units.dimension(end.dimension).example if end.dimension != "dimensionless" else "1"
    if not isinstance(raw, list | tuple) or len(raw) != 2:
        raise CaseError(
            source,
            dotted,
            f"expected a pair [lowest, highest] of {end.dimension} values, such as "
            f"[{example!r}, ...]; got {raw!r}",
        )
    out = []
    for i, item in enumerate(raw):
        try:
            v = units.parse_quantity(item, end.dimension)
        except units.UnitError as exc:
            raise CaseError(source, f"{dotted}[{i}]", str(exc)) from None
        out.append(_check_range(source, f"{dotted}[{i}]", v, end))
    if not out[1] > out[0]:
        raise CaseError(source, dotted, f"must be increasing [lowest, highest]; got {raw!r}")
    return (out[0], out[1])


def _resolve_value(
    source: str, dotted: str, raw: object, spec: Key, section_values: Mapping[str, Any]
) -> object:
    if spec.dimension.startswith("range:"):
        return _resolve_range(source, dotted, raw, spec, section_values)
    if spec.dimension == "bool":
        if not isinstance(raw, bool):
            raise CaseError(source, dotted, f"expected true or false; got {raw!r}")
        return raw
    if spec.dimension == "orders":
        if (
            not isinstance(raw, list)
            or any(isinstance(o, bool) or o not in (1, 2) for o in raw)
            or len(set(raw)) != len(raw)
        ):
            raise CaseError(source, dotted, f"expected a list of orders from 1, 2; got {raw!r}")
        return tuple(int(o) for o in raw)
    if spec.dimension == "initial":
        return _resolve_initial(source, dotted, raw)
    if spec.dimension == "choice":
        if not isinstance(raw, str) or raw not in spec.choices:
            allowed = ", ".join(repr(c) for c in spec.choices)
            raise CaseError(source, dotted, f"expected one of {allowed}; got {raw!r}")
        return raw
    if spec.dimension == "integer":
        if isinstance(raw, bool) or not isinstance(raw, int):
            raise CaseError(source, dotted, f"expected a whole number; got {raw!r}")
        _check_range(source, dotted, float(raw), spec)
        return int(raw)
    try:
        value = units.parse_quantity(raw, spec.dimension)
    except units.UnitError as exc:
        raise CaseError(source, dotted, str(exc)) from None
    return _check_range(source, dotted, value, spec)


def _merge(
    layers: Sequence[tuple[str, Mapping[str, Any]]],
) -> tuple[dict[str, dict[str, tuple[str, object]]], str, dict[str, str]]:
    """Check names and merge the layers; return section -> key -> (source, raw value)."""
    merged: dict[str, dict[str, tuple[str, object]]] = {s: {} for s in SCHEMA}
    title = ""
    given: dict[str, str] = {}
    for source, data in layers:
        for section, content in data.items():
            if section in _TOP_LEVEL:
                if not isinstance(content, str):
                    raise CaseError(source, section, f"expected a string; got {content!r}")
                title = content
                continue
            if section not in SCHEMA:
                if not isinstance(content, Mapping):
                    raise CaseError(
                        source,
                        section,
                        "unknown top-level key; put parameters in a section such as "
                        f"[system] ({_suggest(section, [*SCHEMA, *_TOP_LEVEL])})",
                    )
                raise CaseError(
                    source, f"[{section}]", f"unknown section ({_suggest(section, list(SCHEMA))})"
                )
            if not isinstance(content, Mapping):
                raise CaseError(
                    source, section, f"expected a section [{section}]; got {content!r}"
                )
            for key, raw in content.items():
                if key not in SCHEMA[section]:
                    raise CaseError(
                        source,
                        f"{section}.{key}",
                        f"unknown key ({_suggest(key, list(SCHEMA[section]))})",
                    )
                # a later layer that sets one of an exclusive pair replaces the other
                for sec, a, b in EXCLUSIVE:
                    if sec == section and key in (a, b):
                        other = b if key == a else a
                        if other in merged[section] and merged[section][other][0] != source:
                            del merged[section][other]
                            given.pop(f"{section}.{other}", None)
                merged[section][key] = (source, raw)
                given[f"{section}.{key}"] = source
    for sec, a, b in EXCLUSIVE:
        if a in merged[sec] and b in merged[sec]:
            raise CaseError(
                merged[sec][b][0],
                f"{sec}.{b}",
                f"give either {sec}.{a} or {sec}.{b}, not both",
            )
    return merged, title, given


def resolve_case(
    data: Mapping[str, Any] | None = None,
    *,
    source: str = "<case>",
    overrides: Sequence[str] = (),
) -> Case:
    """Resolve a parsed case file (a TOML table) and overrides into a `Case`.

    Parameters
    ----------
    data : mapping, optional
        The parsed TOML document; None or ``{}`` for the Table 1 defaults.
    source : str, optional
        Name of the file, quoted in errors.
    overrides : sequence of str, optional
        ``section.key=value`` strings (see `parse_override`), applied after `data`.

    Returns
    -------
    Case
        The resolved case.

    Raises
    ------
    CaseError
        For any invalid key or value; the message names the source and the key.
    """
    layers: list[tuple[str, Mapping[str, Any]]] = [(source, data or {})]
    for text in overrides:
        section, key, value = parse_override(text)
        layers.append((f"--set {section}.{key}", {section: {key: value}}))
    merged, title, given = _merge(layers)

    values: dict[str, dict[str, Any]] = {}
    for section, keys in SCHEMA.items():
        values[section] = {}
        for key, spec in keys.items():
            if key in merged[section]:
                src, raw = merged[section][key]
            elif spec.dimension.startswith("range:axis:"):
                axis = values[section][spec.dimension.removeprefix("range:axis:")]
                src, raw = "<defaults>", CHART_AXIS_DIMENSIONS[axis][2]
            else:
                src, raw = "<Table 1 defaults>", spec.default
            if raw is None:
                continue
            values[section][key] = _resolve_value(
                src, f"{section}.{key}", raw, spec, values[section]
            )
    # keys left to their defaults that an exclusive partner replaced
    for sec, a, b in EXCLUSIVE:
        if b in values[sec] and f"{sec}.{a}" not in given:
            values[sec].pop(a, None)
    return _build(values, given, source, title)


def _build(
    values: dict[str, dict[str, Any]], given: dict[str, str], source: str, title: str
) -> Case:
    sysv, musv, prv, simv = (values[s] for s in ("system", "muscle", "pressure", "simulation"))
    caught: list[str] = []
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        muscle = QuadraticPressureMuscle(**musv)
        damping: ViscousDamping | NondimensionalDamping
        if "c" in sysv:
            damping = ViscousDamping(coefficient=sysv["c"])
        else:
            damping = NondimensionalDamping(mu=sysv["mu"], eps=sysv["eps"])
        system = PAMSystem(
            mass=sysv["mass"],
            stiffness=sysv["stiffness"],
            muscle=muscle,
            damping=damping,
            gravity=sysv["gravity"],
        )
        try:
            if "frequency" in prv:
                pressure = HarmonicPressure(
                    mean=prv["mean"],
                    amplitude=prv["amplitude"],
                    angular_frequency=prv["frequency"],
                )
                system.natural_frequency(pressure)  # raises if there is no equilibrium
            else:
                pressure = system.tuned_pressure(
                    mean=prv["mean"],
                    amplitude=prv["amplitude"],
                    frequency_ratio=prv["frequency_ratio"],
                )
        except ValueError as exc:
            if "effective_stiffness" not in str(exc):
                raise
            # Eq. (5): k_eff = k + (c1 + c2 Pm + c3 (Pm^2 + P0^2/2))/lmax must be > 0
            k_eff = float(
                system.mean_effective_stiffness(
                    HarmonicPressure(
                        mean=prv["mean"], amplitude=prv["amplitude"], angular_frequency=1.0
                    )
                )
            )
            k_min = float(sysv["stiffness"]) - k_eff
            raise CaseError(
                source,
                "system.stiffness",
                "the spring is too soft for this muscle and pressure: the stiffness k "
                f"must exceed {k_min / 1e3:.4g} N/mm "
                "(k + (c1 + c2 Pm + c3 (Pm^2 + P0^2/2))/lmax > 0). "
                "Use a stiffer spring or other pressures.",
            ) from None
        osc = NondimensionalOscillator.from_system(system, pressure, eps=sysv["eps"])
    for w in record:
        text = str(w.message)
        if text not in caught:
            caught.append(text)
    for text in osc.validity_warnings():
        if text not in caught:
            caught.append(text)
    run = simv.get("periods")
    if run is None:
        run = simv["duration"] / float(pressure.period)
    if simv["window_periods"] > run * (1 + 1e-12):
        if "simulation.window_periods" not in given:  # the default window: the whole run
            simv["window_periods"] = run
        else:
            raise CaseError(
                given.get("simulation.window_periods", source),
                "simulation.window_periods",
                f"must not exceed the length of the run ({run:g} excitation periods); "
                f"got {simv['window_periods']!r}",
            )
    stab = values["stability"]
    if stab["x"] == stab["y"]:
        raise CaseError(
            given.get("stability.y", source),
            "stability.y",
            f"must differ from stability.x; both are {stab['x']!r}",
        )
    if {stab["x"], stab["y"]} == {"frequency", "frequency_ratio"}:
        raise CaseError(
            given.get("stability.y", source),
            "stability.y",
            "only one of stability.x and stability.y can be a frequency axis",
        )
    sim = SimulationOptions(
        periods=simv.get("periods"),
        duration=simv.get("duration"),
        initial=simv["initial"],
        samples_per_period=simv["samples_per_period"],
        equation=simv["equation"],
        mms=_mms_resonance(simv["mms"], float(osc.Omega)),
        mms_variant=simv["mms_variant"],
        window_periods=simv["window_periods"],
        rtol=simv["rtol"],
    )
    return Case(
        system=system,
        pressure=pressure,
        simulation=sim,
        values=values,
        given=given,
        source=source,
        title=title,
        warnings=tuple(caught),
    )


def load_case(path: str | Path | None = None, *, overrides: Sequence[str] = ()) -> Case:
    """Read a TOML case file and resolve it (and `overrides`) into a `Case`.

    Parameters
    ----------
    path : str or Path, optional
        The case file; None for the Table 1 defaults.
    overrides : sequence of str, optional
        ``section.key=value`` strings applied after the file.

    Returns
    -------
    Case
        The resolved case.

    Raises
    ------
    CaseError
        If the file cannot be read, is not valid TOML, or has an invalid key or
        value.

    Examples
    --------
    >>> case = load_case(overrides=["system.stiffness=8 N/mm"])
    >>> case.system.stiffness
    8000.0
    """
    if path is None:
        return resolve_case({}, source="<Table 1 defaults>", overrides=overrides)
    p = Path(path)
    try:
        text = p.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise CaseError(str(p), "", "no such case file") from None
    except IsADirectoryError:
        raise CaseError(str(p), "", "is a directory, not a case file") from None
    except UnicodeDecodeError:
        raise CaseError(str(p), "", "is not UTF-8 text (a TOML case file is)") from None
    except OSError as exc:
        raise CaseError(str(p), "", f"cannot be read: {exc.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(str(p), "", f"is not valid TOML: {exc}") from None
    return resolve_case(data, source=str(p), overrides=overrides)


# ----------------------------------------------------------------- template
def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)


def case_template() -> str:
    """Return a complete case file with every key at its default, one comment per key.

    Keys without a default (the second of an exclusive pair) are written as
    comments.  `load_case` reads the text to the Table 1 defaults.

    Returns
    -------
    str
        TOML text.
    """
    lines = [
        "# pamdyn case file: every key at its default (Table 1 of Kalita & Dwivedy for the",
        "# physics).  Values may carry units ('12 N/mm'); bare numbers are SI.  Delete what",
        "# you do not change.  Schema: docs/howto/case-files.md.",
        "",
        'title = ""',
    ]
    examples = {
        "system.c": '"0.96 N*s/m"',
        "pressure.frequency": '"6.4 Hz"',
        "simulation.duration": '"8 s"',
        "response.frequency_range": '["1 Hz", "25 Hz"]',
    }
    for section, keys in SCHEMA.items():
        lines += ["", f"[{section}]"]
        for key, spec in keys.items():
            if spec.default is None:
                example = examples.get(f"{section}.{key}", "...")
                lines.append(f"# {key} = {example}  # {spec.help}")
                continue
            lines.append(f"{key} = {_toml_value(spec.default)}  # {spec.help}")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------- derived
def derived_parameters(case: Case) -> dict[str, tuple[float, str, str]]:
    """Return the derived parameters of a case: name -> (SI value, SI unit, description).

    Contains ω0 (Eq. 5) in rad/s and Hz, the excitation frequency Ω̄ and ratio Ω,
    the damping coefficient c, the mean effective stiffness, the static offset
    εf1 (the mean position, Eq. 6) and the ε-scaled coefficients of Eq. (7).

    Parameters
    ----------
    case : Case
        A resolved case (see `load_case`, `resolve_case`).

    Returns
    -------
    dict of str to (float, str, str)
        Name -> (value in SI, its SI unit or ``""`` for a pure number, a
        one-line description).  The names are ``omega0``, ``omega0_hz``,
        ``excitation_frequency``, ``excitation_frequency_hz``,
        ``excitation_period``, ``Omega``, ``damping_coefficient``,
        ``effective_stiffness``, ``static_offset``, ``eps_mu``, ``eps_p1``,
        ``eps_p2``, ``eps_f1``, ``eps_f2``, ``mu``, ``p1``, ``p2``, ``f1`` and
        ``f2``; ``f1``, ``f2`` and their ε-multiples are lengths in m (the
        dimensionless coefficients times the oscillator's length scale).
    """
    osc = case.oscillator()
    system, pressure = case.system, case.pressure
    w0 = float(osc.omega0)
    W = float(pressure.angular_frequency)
    e = float(osc.eps)
    L = float(osc.length)
    return {
        "omega0": (w0, "rad/s", "natural frequency ω0 (Eq. 5)"),
        "omega0_hz": (w0 / (2 * math.pi), "Hz", "natural frequency ω0/2π"),
        "excitation_frequency": (W, "rad/s", "excitation frequency Ω̄"),
        "excitation_frequency_hz": (W / (2 * math.pi), "Hz", "excitation frequency Ω̄/2π"),
        "excitation_period": (2 * math.pi / W, "s", "excitation period 2π/Ω̄"),
        "Omega": (float(osc.Omega), "", "frequency ratio Ω = Ω̄/ω0 (Eq. 6)"),
        "damping_coefficient": (
            float(system.damping_coefficient(pressure)),
            "N*s/m",
            "damping coefficient c = 2εμmω0",
        ),
        "effective_stiffness": (
            float(system.mean_effective_stiffness(pressure)),
            "N/m",
            "mean effective stiffness mω0²",
        ),
        "static_offset": (float(osc.static_offset) * L, "m", "static offset εf1 (mean position)"),
        "eps_mu": (e * float(osc.mu), "", "εμ"),
        "eps_p1": (e * float(osc.p1), "", "εp1"),
        "eps_p2": (e * float(osc.p2), "", "εp2"),
        "eps_f1": (e * float(osc.f1) * L, "m", "εf1"),
        "eps_f2": (e * float(osc.f2) * L, "m", "εf2"),
        "mu": (float(osc.mu), "", "μ"),
        "p1": (float(osc.p1), "", "p1 (Eq. 7)"),
        "p2": (float(osc.p2), "", "p2 (Eq. 7)"),
        "f1": (float(osc.f1) * L, "m", "f1 (Eq. 7)"),
        "f2": (float(osc.f2) * L, "m", "f2 (Eq. 7)"),
    }
