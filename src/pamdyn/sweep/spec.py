r"""Sweep specifications: which physical parameters vary, over which values.

A `SweepSpec` names a *design* -- a `Grid` (outer product of 1-D axes), a
`PointList` (explicit parameter sets) or a `Sample` (a Latin hypercube or Sobol
space-filling sample of a box) -- the parameters held fixed, the outputs to
compute (see `pamdyn.sweep.outputs`) and the chunk size.  Everything is in SI
units (kg, N/m, Pa, Hz, ...); units are converted at the boundary, by
`load_sweep_spec` for TOML files.  The parameters are those of the physical
model of [1]_: the system of Eq. (1) (``mass``, ``stiffness``, ``mu`` or ``c``,
``eps``, ``gravity``), the muscle of Eq. (2) (``c1``, ``c2``, ``c3``, ``d1``,
``d2``, ``lmax``) and the pressure of Eq. (4) (``Pm``, ``P0`` and
``frequency_hz`` or ``frequency_ratio``); see `PARAMETERS`.  A parameter that is
neither swept nor fixed takes its Table 1 value.

The points of a sweep are numbered ``0 .. n_points - 1`` (C order over the grid
axes) and cut into chunks of `SweepSpec.chunk_size` consecutive points; a chunk
is one vectorised call of the core and the unit of storage and of resumption.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (1), (2), (4) and Table 1.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pamdyn.muscle import QuadraticPressureMuscle
from pamdyn.system import STANDARD_GRAVITY

__all__ = [
    "PARAMETERS",
    "Grid",
    "Parameter",
    "PointList",
    "Sample",
    "SweepSpec",
    "canonical_name",
]

_FloatArray = NDArray[np.float64]
Range: TypeAlias = Literal["finite", "positive", "nonnegative"]


@dataclass(frozen=True, slots=True, kw_only=True)
class Parameter:
    """A physical parameter that a sweep can vary.

    Attributes
    ----------
    name : str
        Canonical name, used as the coordinate name in the results.
    units : str
        SI unit of the values (``"1"`` for pure numbers), stored as the ``units``
        attribute of the coordinate.
    dimension : str
        `pamdyn.units` dimension used to read a value with a unit from a file.
    default : float or None
        The Table 1 value of [1]_, or None if the parameter is the alternative
        of another one (``c`` for ``mu``, ``frequency_hz`` for ``frequency_ratio``).
    range : {"finite", "positive", "nonnegative"}
        Allowed range.
    long_name : str
        Description with the equation it enters.
    aliases : tuple of str
        Other accepted spellings (the case-file keys such as ``"system.stiffness"``).
    """

    name: str
    units: str
    dimension: str
    default: float | None
    range: Range
    long_name: str
    aliases: tuple[str, ...] = ()


def _muscle_default(name: str) -> float:
    return float(getattr(QuadraticPressureMuscle.from_paper(), name))


#: One row per parameter: name, SI units, `pamdyn.units` dimension, Table 1
#: default (None: the alternative of another parameter), range, description and
#: aliases (see `Parameter`).
_PARAMETER_TABLE: tuple[tuple[str, str, str, float | None, Range, str, tuple[str, ...]], ...] = (
    ("mass", "kg", "mass", 6.0, "positive", "moving mass m (Eq. 1)", ("m", "system.mass")),
    (
        "stiffness",
        "N/m",
        "stiffness",
        12e3,
        "nonnegative",
        "spring stiffness k (Eq. 1)",
        ("k", "system.stiffness"),
    ),
    (
        "mu",
        "1",
        "dimensionless",
        0.02,
        "nonnegative",
        "nondimensional damping mu (Eq. 6)",
        ("system.mu",),
    ),
    (
        "c",
        "N*s/m",
        "damping coefficient",
        None,
        "nonnegative",
        "viscous damping coefficient c (Eq. 1), instead of mu",
        ("damping_coefficient", "system.c"),
    ),
    (
        "eps",
        "1",
        "dimensionless",
        0.1,
        "positive",
        "bookkeeping parameter epsilon of Eq. (7)",
        ("system.eps",),
    ),
    (
        "gravity",
        "m/s^2",
        "acceleration",
        STANDARD_GRAVITY,
        "finite",
        "gravity g along +x (Eq. 1)",
        ("g", "system.gravity"),
    ),
    *(
        (
            name,
            unit,
            dim,
            _muscle_default(name),
            "positive" if name == "lmax" else "finite",
            f"muscle constant {name} (Eq. 2)",
            (f"muscle.{name}",),
        )
        for name, unit, dim in (
            ("c1", "N", "force"),
            ("c2", "N/Pa", "force per pressure"),
            ("c3", "N/Pa^2", "force per pressure squared"),
            ("d1", "N", "force"),
            ("d2", "N/Pa", "force per pressure"),
            ("lmax", "m", "length"),
        )
    ),
    (
        "Pm",
        "Pa",
        "pressure",
        30e3,
        "finite",
        "mean gauge pressure Pm (Eq. 4)",
        ("mean_pressure", "pressure.mean"),
    ),
    (
        "P0",
        "Pa",
        "pressure",
        7e3,
        "nonnegative",
        "pressure amplitude P0 (Eq. 4)",
        ("pressure_amplitude", "pressure.amplitude"),
    ),
    (
        "frequency_hz",
        "Hz",
        "frequency",
        None,
        "positive",
        "excitation frequency (Eq. 4), in cycles per second, instead of frequency_ratio",
        ("frequency", "pressure.frequency"),
    ),
    (
        "frequency_ratio",
        "1",
        "dimensionless",
        1.0,
        "positive",
        "frequency ratio Omega = excitation frequency / omega0 (Eq. 6)",
        ("Omega", "pressure.frequency_ratio"),
    ),
)

#: The parameters a sweep may vary, by canonical name (defaults: Table 1 of [1]_).
PARAMETERS: dict[str, Parameter] = {
    row[0]: Parameter(
        name=row[0],
        units=row[1],
        dimension=row[2],
        default=row[3],
        range=row[4],
        long_name=row[5],
        aliases=row[6],
    )
    for row in _PARAMETER_TABLE
}

#: Pairs of parameters of which a sweep may give (vary or fix) at most one; the
#: second replaces the first.
EXCLUSIVE: tuple[tuple[str, str], ...] = (("mu", "c"), ("frequency_ratio", "frequency_hz"))

_ALIASES: dict[str, str] = {
    alias: p.name for p in PARAMETERS.values() for alias in (p.name, *p.aliases)
}


def canonical_name(name: str) -> str:
    """Return the canonical parameter name for `name` or one of its aliases.

    Parameters
    ----------
    name : str
        A key of `PARAMETERS` or one of its aliases (e.g. the case-file spelling
        ``"system.stiffness"``); case-sensitive.

    Returns
    -------
    str
        The key of `PARAMETERS`.

    Raises
    ------
    ValueError
        If `name` is not a known parameter; the message lists the allowed names.

    Examples
    --------
    >>> canonical_name("system.stiffness"), canonical_name("pressure.mean")
    ('stiffness', 'Pm')
    """
    try:
        return _ALIASES[name]
    except KeyError:
        import difflib

        close = difflib.get_close_matches(name, list(_ALIASES), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(
            f"unknown sweep parameter {name!r}; allowed: {', '.join(PARAMETERS)}{hint}"
        ) from None


def _check_values(name: str, values: _FloatArray) -> None:
    p = PARAMETERS[name]
    unit = "" if p.units == "1" else f" {p.units}"
    bad = ~np.isfinite(values)
    if p.range == "positive":
        bad |= values <= 0
    elif p.range == "nonnegative":
        bad |= values < 0
    if np.any(bad):
        value = float(values[np.flatnonzero(bad)[0]])
        rule = {"finite": "finite", "positive": "> 0", "nonnegative": ">= 0"}[p.range]
        raise ValueError(f"`{name}` must be {rule}{unit}; got {value!r}.")


def _clean_axes(values: Mapping[str, ArrayLike], what: str) -> dict[str, _FloatArray]:
    if not values:
        raise ValueError(f"a {what} needs at least one parameter; got none.")
    out: dict[str, _FloatArray] = {}
    for raw_name, raw in values.items():
        name = canonical_name(raw_name)
        if name in out:
            raise ValueError(f"parameter {name!r} is given twice (as {raw_name!r}).")
        arr = np.array(raw, dtype=np.float64).reshape(-1) if np.ndim(raw) <= 1 else None
        if arr is None:
            raise ValueError(
                f"`{name}` values must be a 1-D list; got an array of shape {np.shape(raw)}."
            )
        if arr.size == 0:
            raise ValueError(f"`{name}` needs at least one value; got none.")
        _check_values(name, arr)
        arr.setflags(write=False)
        out[name] = arr
    return out


@dataclass(frozen=True, slots=True, kw_only=True)
class Grid:
    """The outer product of 1-D axes: every combination of the values.

    Parameters
    ----------
    axes : mapping of str to array_like
        Parameter name -> 1-D values in SI units (see `PARAMETERS`).  The
        results have one dimension per axis, in this order.

    Examples
    --------
    >>> g = Grid(axes={"stiffness": [8e3, 12e3], "Pm": [20e3, 30e3, 40e3]})
    >>> g.shape, g.n_points
    ((2, 3), 6)
    """

    axes: Mapping[str, ArrayLike]

    def __post_init__(self) -> None:
        object.__setattr__(self, "axes", _clean_axes(self.axes, "Grid"))

    @property
    def names(self) -> tuple[str, ...]:
        """The varied parameters, in axis order."""
        return tuple(self.axes)

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimensions of the results: the axis names."""
        return self.names

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the results."""
        return tuple(np.size(v) for v in self.axes.values())

    @property
    def n_points(self) -> int:
        """Number of parameter sets."""
        return math.prod(self.shape)

    def values(self, start: int, stop: int) -> dict[str, _FloatArray]:
        """Return the varied parameters of points ``start .. stop - 1``, flat.

        Points are numbered in C order over the axes (the last axis varies
        fastest).

        Parameters
        ----------
        start, stop : int
            Flat point numbers, ``0 <= start <= stop <= n_points``.

        Returns
        -------
        dict of str to ndarray
            Parameter name -> values of shape ``(stop - start,)`` in SI units.

        Raises
        ------
        ValueError
            If the range is not within ``0 .. n_points``, or ``start > stop``.
        """
        _check_point_range(start, stop, self.n_points)
        idx = np.unravel_index(np.arange(start, stop), self.shape)
        return {
            name: np.asarray(np.asarray(axis)[i])
            for (name, axis), i in zip(self.axes.items(), idx, strict=True)
        }

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-compatible description (see `SweepSpec.to_dict`).

        Returns
        -------
        dict
            ``{"grid": {name: [values, ...]}}``, which `SweepSpec.from_dict` reads back.
        """
        return {"grid": {k: np.asarray(v).tolist() for k, v in self.axes.items()}}


def _check_point_range(start: int, stop: int, n_points: int) -> None:
    """Raise ValueError unless ``0 <= start <= stop <= n_points`` (whole numbers)."""
    ok = (
        isinstance(start, int | np.integer)
        and isinstance(stop, int | np.integer)
        and not isinstance(start, bool)
        and not isinstance(stop, bool)
        and 0 <= start <= stop <= n_points
    )
    if not ok:
        raise ValueError(
            f"point numbers must satisfy 0 <= start <= stop <= n_points ({n_points}); "
            f"got start={start!r}, stop={stop!r}."
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class PointList:
    """Explicit parameter sets: the i-th entries of all lists form point i.

    Parameters
    ----------
    points : mapping of str to array_like
        Parameter name -> 1-D values in SI units, all of the same length.
        The results have one dimension, ``point``.
    """

    points: Mapping[str, ArrayLike]

    def __post_init__(self) -> None:
        pts = _clean_axes(self.points, "PointList")
        lengths = {name: v.size for name, v in pts.items()}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"the lists of a PointList must have the same length; got {lengths}.")
        object.__setattr__(self, "points", pts)

    @property
    def names(self) -> tuple[str, ...]:
        """The varied parameters."""
        return tuple(self.points)

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimensions of the results: ``("point",)``."""
        return ("point",)

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the results."""
        return (int(np.size(next(iter(self.points.values())))),)

    @property
    def n_points(self) -> int:
        """Number of parameter sets."""
        return self.shape[0]

    def values(self, start: int, stop: int) -> dict[str, _FloatArray]:
        """Return the varied parameters of points ``start .. stop - 1``.

        Parameters
        ----------
        start, stop : int
            Flat point numbers, ``0 <= start <= stop <= n_points``.

        Returns
        -------
        dict of str to ndarray
            Parameter name -> values of shape ``(stop - start,)`` in SI units.

        Raises
        ------
        ValueError
            If the range is not within ``0 .. n_points``, or ``start > stop`` (as for
            `Grid.values`; a range beyond the list is not cut short).
        """
        _check_point_range(start, stop, self.n_points)
        return {name: np.asarray(v)[start:stop] for name, v in self.points.items()}

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-compatible description (see `SweepSpec.to_dict`).

        Returns
        -------
        dict
            ``{"points": {name: [values, ...]}}``, which `SweepSpec.from_dict` reads back.
        """
        return {"points": {k: np.asarray(v).tolist() for k, v in self.points.items()}}


SampleMethod: TypeAlias = Literal["sobol", "latin_hypercube"]


@dataclass(frozen=True, slots=True, kw_only=True)
class Sample:
    """A space-filling sample of a box of parameters (`scipy.stats.qmc`).

    Parameters
    ----------
    ranges : mapping of str to (float, float)
        Parameter name -> (lower, upper) bound in SI units, lower < upper.
    n : int
        Number of points.  For ``"sobol"`` it must be a power of 2 (the balance
        properties of Sobol' points hold only then).
    method : {"sobol", "latin_hypercube"}, optional
        Scrambled Sobol' sequence (default) or Latin hypercube.
    seed : int, optional
        Seed of the scrambling / permutation; the same seed gives the same
        points.  Default 0.

    Attributes
    ----------
    points : PointList
        The generated parameter sets, uniform on the box.
    """

    ranges: Mapping[str, tuple[float, float]]
    n: int
    method: SampleMethod = "sobol"
    seed: int = 0
    points: PointList = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from scipy.stats import qmc

        if self.method not in ("sobol", "latin_hypercube"):
            raise ValueError(
                f"`method` must be 'sobol' or 'latin_hypercube'; got {self.method!r}."
            )
        n = int(self.n)
        if n != self.n or n < 1:
            raise ValueError(f"`n` must be a whole number >= 1; got {self.n!r}.")
        if self.method == "sobol" and n & (n - 1):
            lo = 1 << (n.bit_length() - 1)
            raise ValueError(
                f"`n` must be a power of 2 for a Sobol' sample; got {n}. Use {lo} or "
                f"{2 * lo}, or method='latin_hypercube'."
            )
        if not self.ranges:
            raise ValueError("a Sample needs at least one parameter range; got none.")
        ranges: dict[str, tuple[float, float]] = {}
        for raw_name, bounds in self.ranges.items():
            name = canonical_name(raw_name)
            try:
                lo_, hi_ = (float(b) for b in bounds)
            except (TypeError, ValueError):
                raise ValueError(
                    f"the range of `{name}` must be (lower, upper); got {bounds!r}."
                ) from None
            _check_values(name, np.array([lo_, hi_]))
            if not hi_ > lo_:
                raise ValueError(
                    f"the range of `{name}` must have lower < upper; got ({lo_!r}, {hi_!r})."
                )
            ranges[name] = (lo_, hi_)
        engine: qmc.QMCEngine
        d = len(ranges)
        if self.method == "sobol":
            engine = qmc.Sobol(d, scramble=True, rng=self.seed)
        else:
            engine = qmc.LatinHypercube(d, rng=self.seed)
        unit = engine.random(n)
        lower = np.array([r[0] for r in ranges.values()])
        upper = np.array([r[1] for r in ranges.values()])
        box = qmc.scale(unit, lower, upper)
        object.__setattr__(self, "ranges", ranges)
        object.__setattr__(self, "n", n)
        object.__setattr__(
            self,
            "points",
            PointList(points={name: box[:, j] for j, name in enumerate(ranges)}),
        )

    @property
    def names(self) -> tuple[str, ...]:
        """The varied parameters."""
        return tuple(self.ranges)

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimensions of the results: ``("point",)``."""
        return ("point",)

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the results."""
        return (self.n,)

    @property
    def n_points(self) -> int:
        """Number of parameter sets."""
        return self.n

    def values(self, start: int, stop: int) -> dict[str, _FloatArray]:
        """Return the varied parameters of points ``start .. stop - 1``.

        The points are those of `points`, generated once from the seed.

        Parameters
        ----------
        start, stop : int
            Flat point numbers, ``0 <= start <= stop <= n_points``.

        Returns
        -------
        dict of str to ndarray
            Parameter name -> values of shape ``(stop - start,)`` in SI units.

        Raises
        ------
        ValueError
            If the range is not within ``0 .. n_points``, or ``start > stop`` (as for
            `Grid.values`).
        """
        _check_point_range(start, stop, self.n_points)
        return self.points.values(start, stop)

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-compatible description (see `SweepSpec.to_dict`).

        Returns
        -------
        dict
            ``{"sample": {"method": ..., "n": ..., "seed": ..., "ranges": {name:
            [lower, upper]}}}``, which `SweepSpec.from_dict` reads back (the
            points are regenerated from the seed, not stored).
        """
        return {
            "sample": {
                "method": self.method,
                "n": self.n,
                "seed": self.seed,
                "ranges": {k: list(v) for k, v in self.ranges.items()},
            }
        }


Design: TypeAlias = Grid | PointList | Sample


def _design_from_dict(data: Mapping[str, Any]) -> Design:
    if "grid" in data:
        return Grid(axes=data["grid"])
    if "points" in data:
        return PointList(points=data["points"])
    s = data["sample"]
    return Sample(
        ranges={k: (v[0], v[1]) for k, v in s["ranges"].items()},
        n=s["n"],
        method=s["method"],
        seed=s["seed"],
    )


@dataclass(frozen=True, slots=True, kw_only=True)
class SweepSpec:
    """A complete sweep: the design, fixed parameters, outputs and chunking.

    Parameters
    ----------
    design : Grid, PointList or Sample
        The varied parameters and their values.
    outputs : tuple of str, optional
        Names of outputs in the registry (`pamdyn.sweep.outputs.OUTPUTS`);
        default ``("static_offset",)``.
    fixed : mapping of str to float, optional
        Parameters held at a value other than Table 1's, in SI units.
    options : mapping of str to mapping, optional
        Output name -> keyword options of that output (e.g.
        ``{"transient": {"periods": 200, "window_periods": 20}}``).
    chunk_size : int, optional
        Points per chunk (one vectorised call, one stored file); default 1024.
    title : str, optional
        A title stored with the results.

    Raises
    ------
    ValueError
        For unknown parameters, outputs or output options, a parameter both varied and fixed,
        exclusive parameters given together (``mu`` and ``c``; ``frequency_ratio``
        and ``frequency_hz``), or values out of range.

    Examples
    --------
    >>> spec = SweepSpec(design=Grid(axes={"stiffness": [8e3, 12e3, 16e3]}),
    ...                  fixed={"P0": 5e3}, chunk_size=2)
    >>> spec.n_points, spec.n_chunks, spec.chunk_bounds(1)
    (3, 2, (2, 3))
    """

    design: Design
    outputs: tuple[str, ...] = ("static_offset",)
    fixed: Mapping[str, float] = field(default_factory=dict)
    options: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    chunk_size: int = 1024
    title: str = ""

    def __post_init__(self) -> None:
        from pamdyn.sweep.outputs import get_output

        if not isinstance(self.design, Grid | PointList | Sample):
            raise TypeError(
                f"`design` must be a Grid, PointList or Sample; got {type(self.design).__name__}."
            )
        fixed: dict[str, float] = {}
        for raw_name, value in self.fixed.items():
            name = canonical_name(raw_name)
            arr = np.array([value], dtype=np.float64)
            _check_values(name, arr)
            fixed[name] = float(arr[0])
        both = sorted(set(fixed) & set(self.design.names))
        if both:
            raise ValueError(
                f"parameter {both[0]!r} is both varied and fixed; remove it from `fixed`."
            )
        given = set(fixed) | set(self.design.names)
        for a, b in EXCLUSIVE:
            if a in given and b in given:
                raise ValueError(f"give either `{a}` or `{b}`, not both.")
        object.__setattr__(self, "fixed", fixed)
        outputs = tuple(self.outputs)
        if not outputs:
            raise ValueError("`outputs` must name at least one output; got none.")
        if len(set(outputs)) != len(outputs):
            raise ValueError(f"`outputs` lists an output twice; got {outputs}.")
        for name in outputs:
            get_output(name)  # raises for unknown names
        object.__setattr__(self, "outputs", outputs)
        unknown = sorted(set(self.options) - set(outputs))
        if unknown:
            raise ValueError(
                f"`options` given for {unknown[0]!r}, which is not in `outputs` {outputs}."
            )
        for name in outputs:
            get_output(name).options(self.options.get(name))  # raises for unknown options
        object.__setattr__(self, "options", {k: dict(v) for k, v in self.options.items()})
        size = int(self.chunk_size)
        if size != self.chunk_size or size < 1:
            raise ValueError(f"`chunk_size` must be a whole number >= 1; got {self.chunk_size!r}.")
        object.__setattr__(self, "chunk_size", size)

    # --------------------------------------------------------------- points
    @property
    def n_points(self) -> int:
        """Number of parameter sets."""
        return self.design.n_points

    @property
    def n_chunks(self) -> int:
        """Number of chunks of `chunk_size` consecutive points."""
        return -(-self.n_points // self.chunk_size)

    def chunk_bounds(self, index: int) -> tuple[int, int]:
        """Return ``(start, stop)`` of chunk `index` in the flat point numbering.

        Parameters
        ----------
        index : int
            Chunk number, ``0 <= index < n_chunks``.

        Returns
        -------
        start, stop : int
            The chunk holds points ``start .. stop - 1``; only the last chunk
            may hold fewer than `chunk_size` points.

        Raises
        ------
        ValueError
            If `index` is out of range.
        """
        if not 0 <= index < self.n_chunks:
            raise ValueError(f"`index` must be in [0, {self.n_chunks}); got {index!r}.")
        start = index * self.chunk_size
        return start, min(start + self.chunk_size, self.n_points)

    def constants(self) -> dict[str, float]:
        """Return every parameter that is not varied, at its fixed or Table 1 value.

        Returns
        -------
        dict of str to float
            Parameter name -> SI value: the `fixed` values, and the Table 1
            default of every other parameter that is neither varied nor
            excluded by a given parameter of an exclusive pair (see `EXCLUSIVE`).
        """
        given = set(self.fixed) | set(self.design.names)
        out: dict[str, float] = {}
        for name, p in PARAMETERS.items():
            if name in given:
                continue
            if p.default is None:
                continue
            if any(name == a and b in given for a, b in EXCLUSIVE):
                continue
            out[name] = p.default
        out.update(self.fixed)
        return out

    def chunk_parameters(self, index: int) -> dict[str, _FloatArray | float]:
        """Return all parameters of chunk `index`: varied (arrays) and constant (floats).

        Parameters
        ----------
        index : int
            Chunk number, ``0 <= index < n_chunks``.

        Returns
        -------
        dict of str to ndarray or float
            `constants` updated with the varied parameters of the chunk's points
            (arrays of shape ``(stop - start,)``), SI units; the input of
            `pamdyn.sweep.outputs.build_model`.

        Raises
        ------
        ValueError
            If `index` is out of range.
        """
        start, stop = self.chunk_bounds(index)
        params: dict[str, _FloatArray | float] = dict(self.constants())
        params.update(self.design.values(start, stop))
        return params

    # --------------------------------------------------------------- serialisation
    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-compatible description that `from_dict` turns back into the spec.

        Returns
        -------
        dict
            The design's entry (``"grid"``, ``"points"`` or ``"sample"``; see
            `Grid.to_dict`) and ``"outputs"``, ``"fixed"`` (SI), ``"options"``,
            ``"chunk_size"`` and ``"title"``.
        """
        return {
            **self.design.to_dict(),
            "outputs": list(self.outputs),
            "fixed": dict(self.fixed),
            "options": {k: dict(v) for k, v in self.options.items()},
            "chunk_size": self.chunk_size,
            "title": self.title,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SweepSpec:
        """Rebuild a spec from `to_dict` output (as stored in a sweep's manifest).

        Parameters
        ----------
        data : mapping
            As returned by `to_dict`; ``"fixed"``, ``"options"``, ``"chunk_size"``
            and ``"title"`` may be missing (defaults of `SweepSpec`).

        Returns
        -------
        SweepSpec
            The spec, validated again.

        Raises
        ------
        KeyError
            If `data` has no design entry or no ``"outputs"``.
        ValueError
            If the rebuilt spec is invalid (see `SweepSpec`).
        """
        return cls(
            design=_design_from_dict(data),
            outputs=tuple(data["outputs"]),
            fixed=data.get("fixed", {}),
            options=data.get("options", {}),
            chunk_size=data.get("chunk_size", 1024),
            title=data.get("title", ""),
        )

    def fingerprint(self) -> str:
        """Return a SHA-256 of the spec; a resumed sweep must have the same fingerprint.

        Returns
        -------
        str
            64 hexadecimal digits: the hash of `to_dict` as canonical JSON
            (sorted keys).  Every field that changes the results counts; the
            `title` does not, so a retitled sweep still resumes (the combined
            dataset carries the title of the spec it is combined with).
        """
        data = self.to_dict()
        del data["title"]
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()
