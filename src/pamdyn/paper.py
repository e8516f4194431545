r"""The paper as data (Tables 1-2, Figs. 3-4 of [1]_) and the study that reproduces it.

Table 1 (the system), the five cases of Table 2 with the means and amplitudes the
paper reports, the captions of Figs. 3-4 and a short errata list are stored in
the package data file ``pamdyn/data/paper.toml`` and loaded by `load_paper`.

The paper does not say how its Table 2 was measured: not the initial state, not
the time window, not the detuning, not whether its damping term is
:math:`2\varepsilon\mu\dot x` or :math:`2\mu\dot x`, not what "amplitude" means.
`TransientDefinition` makes each of these choices explicit, `transient_measures`
applies one to Eq. (7) of [1]_, and `search_definitions` scores a grid of them
against the printed amplitudes (``scripts/investigate_table2.py`` runs it).  The
definitions that reproduce the table best are `SIMPLE_DEFINITION` and
`PRINCIPAL_DEFINITION`; ``docs/reproduction.md`` gives the evidence.

`reproduce_case` puts, for one case and one resonance, the paper's numbers next
to pamdyn's: direct integration (under the paper's definition and as a long
run), the exact periodic steady state, the multiple-scales reconstructions (the
paper's variant and the offset-corrected one), the Floquet stability of the
trivial state, and a plain-language verdict.  Analyses that are not installed
are reported as not available, with the reason, never filled in.

All functions are pure: they return frozen records and never print or plot.
Lengths are in m, pressures in Pa, stiffnesses in N/m, time in τ unless a name
says otherwise.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, "Dynamic analysis of a parametrically
   excited golden Muga silk embedded pneumatic artificial muscle", Tables 1-2,
   Figs. 3-4, Eqs. (7)-(14).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing
import warnings
from dataclasses import dataclass
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import NDArray

from pamdyn import _validate
from pamdyn._validate import ModelValidityWarning
from pamdyn.mms import _common as _mms_common

#: The two resonances of Table 2 of [1]_, ``("simple", "principal")``: simple
#: (Ω = 1 + εσ, Eqs. 9-11) and principal parametric (Ω = 2 + εσ, Eqs. 12-14); the
#: same names as the multiple-scales analysis, whose tuple this is.
from pamdyn.mms._common import RESONANCES as RESONANCES
from pamdyn.mms._common import Resonance as Resonance
from pamdyn.oscillator import NondimensionalOscillator
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import NondimensionalDamping, PAMSystem

__all__ = [
    "LONG_RUN_PERIODS",
    "LONG_RUN_WINDOW",
    "MEASURES",
    "MEASURE_KEYS",
    "NOMINAL_OMEGA",
    "PRINCIPAL_DEFINITION",
    "RESONANCES",
    "SEARCH_CHOICES",
    "SIMPLE_DEFINITION",
    "CaseResult",
    "DefinitionScore",
    "Erratum",
    "FigureSpec",
    "FitEvidence",
    "PaperCase",
    "PaperData",
    "Table1",
    "Table1Entry",
    "TransientDefinition",
    "case_oscillator",
    "case_pressure",
    "case_system",
    "definition_grid",
    "fit_evidence",
    "load_paper",
    "paper_definition",
    "reproduce_table2",
    "search_definitions",
    "search_size",
    "swing_turnaround",
    "transient_measures",
    "verdicts",
]

_FloatArray: TypeAlias = NDArray[np.float64]

#: The nominal frequency ratio of each resonance of Table 2: Ω = 1 + εσ (Eqs. 9-11)
#: and Ω = 2 + εσ (Eqs. 12-14); the same centres as the multiple-scales analysis.
NOMINAL_OMEGA: dict[str, float] = _mms_common.CENTRE

Damping: TypeAlias = Literal["2*eps*mu", "2*mu"]
Initial: TypeAlias = Literal["equilibrium", "rest"]
F2Sign: TypeAlias = Literal["derived", "flipped"]
Forcing: TypeAlias = Literal["eq7", "uncoupled"]
Measure: TypeAlias = Literal[
    "half-range", "half-range-last-period", "max-minus-mean", "mean-minus-min", "max-deviation"
]
#: The amplitude measures that `transient_measures` knows, in words.
MEASURES: dict[str, str] = {
    "half-range": "(max - min)/2 over [0, T]",
    "half-range-last-period": "(max - min)/2 over the last excitation period before T",
    "max-minus-mean": "max - time average over [0, T]",
    "mean-minus-min": "time average - min over [0, T]",
    "max-deviation": "max |x - eps f1| over [0, T]",
}
#: The keys of `MEASURES` (the allowed values of `TransientDefinition.measure`), in the
#: order of the `Measure` type; the default measures of `definition_grid`.
MEASURE_KEYS: tuple[Measure, ...] = typing.get_args(Measure)
#: Short column labels of the measures: ``{T}`` stands for the window end in tau.
_MEASURE_LABELS: dict[str, str] = {
    "half-range": "(max - min)/2, first {T} tau",
    "half-range-last-period": "(max - min)/2, last period before {T} tau",
    "max-minus-mean": "max - mean, first {T} tau",
    "mean-minus-min": "mean - min, first {T} tau",
    "max-deviation": "max |x - eps f1|, first {T} tau",
}

# The allowed values of each reading, in the order of their Literal types.
_INITIALS: tuple[Initial, ...] = typing.get_args(Initial)
_DAMPINGS: tuple[Damping, ...] = typing.get_args(Damping)
_F2_SIGNS: tuple[F2Sign, ...] = typing.get_args(F2Sign)
_FORCINGS: tuple[Forcing, ...] = typing.get_args(Forcing)


# ============================================================== the paper as data
@dataclass(frozen=True, slots=True, kw_only=True)
class Table1Entry:
    """One parameter of Table 1 of [1]_: as printed, and in SI units.

    Parameters
    ----------
    name : str
        pamdyn's name (``"mass"``, ``"c1"``...).
    symbol : str
        The paper's symbol.
    printed : str
        Value and unit as typeset.
    si : float
        The value pamdyn uses, in `si_unit`.
    si_unit : str
        SI unit ("" for a pure number).
    note : str
        Why the SI value reads the printed one as it does, if not obvious.
    """

    name: str
    symbol: str
    printed: str
    si: float
    si_unit: str
    note: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "si", float(_validate.finite(self.name, self.si, self.si_unit)))


@dataclass(frozen=True, slots=True, kw_only=True)
class Table1:
    """Table 1 of [1]_ (the parameters of the system of Fig. 2).

    Parameters
    ----------
    entries : tuple of Table1Entry
        The parameters, in the order of the data file.
    """

    entries: tuple[Table1Entry, ...]

    def __getitem__(self, name: str) -> Table1Entry:
        for entry in self.entries:
            if entry.name == name:
                return entry
        names = ", ".join(e.name for e in self.entries)
        raise KeyError(f"Table 1 has no parameter {name!r}; it has {names}.")

    def si(self, name: str) -> float:
        """Return the SI value of parameter `name` (see `Table1Entry.si`).

        Parameters
        ----------
        name : str
            pamdyn's name of the parameter (`Table1Entry.name`, e.g. ``"mass"``).

        Returns
        -------
        float
            The value in the parameter's `Table1Entry.si_unit` (e.g. kg for
            ``"mass"``, N/Pa for ``"c2"``; a pure number for ``"mu"``, ``"eps"``).

        Raises
        ------
        KeyError
            If Table 1 has no parameter `name` (the message lists the names it has).
        """
        return self[name].si


@dataclass(frozen=True, slots=True, kw_only=True)
class PaperCase:
    """One row of Table 2 of [1]_: the parameters and the reported results.

    Parameters
    ----------
    number : int
        Case number, 1-5.
    stiffness : float
        Spring stiffness k in N/m.
    P0, Pm : float
        Pressure amplitude and mean in Pa (Eq. 4).
    mu : float
        Nondimensional damping μ (with ε of Table 1).
    simple_mean, simple_amplitude, principal_mean, principal_amplitude : float
        The printed means and amplitudes, in m.
    """

    number: int
    stiffness: float
    P0: float
    Pm: float
    mu: float
    simple_mean: float
    simple_amplitude: float
    principal_mean: float
    principal_amplitude: float

    def __post_init__(self) -> None:
        if self.number < 1:
            raise ValueError(f"`number` must be >= 1; got {self.number!r}.")
        object.__setattr__(
            self, "stiffness", float(_validate.positive("stiffness", self.stiffness, "N/m"))
        )
        object.__setattr__(self, "P0", float(_validate.nonnegative("P0", self.P0, "Pa")))
        object.__setattr__(self, "Pm", float(_validate.finite("Pm", self.Pm, "Pa")))
        object.__setattr__(self, "mu", float(_validate.nonnegative("mu", self.mu)))

    def reported_mean(self, resonance: Resonance) -> float:
        """Return the printed mean in m for `resonance` ("simple" or "principal").

        Parameters
        ----------
        resonance : {"simple", "principal"}
            Which columns of Table 2: simple (Ω = 1) or principal parametric (Ω = 2).

        Returns
        -------
        float
            `simple_mean` or `principal_mean`: the mean position in m, as printed.

        Raises
        ------
        ValueError
            If `resonance` is not ``"simple"`` or ``"principal"``.
        """
        _mms_common.check_resonance(resonance)
        return self.simple_mean if resonance == "simple" else self.principal_mean

    def reported_amplitude(self, resonance: Resonance) -> float:
        """Return the printed amplitude in m for `resonance` ("simple" or "principal").

        Parameters
        ----------
        resonance : {"simple", "principal"}
            Which columns of Table 2: simple (Ω = 1) or principal parametric (Ω = 2).

        Returns
        -------
        float
            `simple_amplitude` or `principal_amplitude`: the amplitude in m, as
            printed (a transient measure; see `TransientDefinition`).

        Raises
        ------
        ValueError
            If `resonance` is not ``"simple"`` or ``"principal"``.
        """
        _mms_common.check_resonance(resonance)
        return self.simple_amplitude if resonance == "simple" else self.principal_amplitude

    @property
    def pressure_goes_negative(self) -> bool:
        """True if :math:`P_m - P_0 < 0`: the gauge pressure of Eq. (4) drops below zero."""
        return self.Pm - self.P0 < 0.0

    def label(self) -> str:
        """Return a one-line description with units (for tables and captions).

        Returns
        -------
        str
            The case number and its parameters, k in N/mm, P0 and Pm in kPa and μ,
            e.g. ``"case 1: k = 12 N/mm, P0 = 7 kPa, Pm = 30 kPa, mu = 0.02"``.
        """
        return (
            f"case {self.number}: k = {self.stiffness / 1e3:g} N/mm, P0 = {self.P0 / 1e3:g} kPa, "
            f"Pm = {self.Pm / 1e3:g} kPa, mu = {self.mu:g}"
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class FigureSpec:
    """A figure of [1]_ that pamdyn redraws: its caption and the cases it shows.

    Parameters
    ----------
    key : str
        Name of the figure in the data file: ``"fig3"`` (Fig. 3, simple resonance)
        or ``"fig4"`` (Fig. 4, principal parametric resonance).
    title : str
        The figure's caption as printed, e.g. ``"Figure 3. Time response and phase
        portrait at simple resonance"``.
    cases : tuple of int
        The Table 2 cases (`PaperCase.number`) whose responses the figure shows, in
        panel order.
    panels : str
        The caption's description of the panels with their parameters as printed
        (k in kN/m, P0 and Pm in kPa).
    """

    key: str
    title: str
    cases: tuple[int, ...]
    panels: str


@dataclass(frozen=True, slots=True, kw_only=True)
class Erratum:
    """A departure from [1]_, in one sentence (the full evidence is in ``docs/errata.md``).

    Parameters
    ----------
    id : str
        The entry's identifier in ``docs/errata.md`` (``"E1"``, ``"M9"``, ``"F3"``...).
    where : str
        Where in [1]_ the departure is: the table, equation or section, e.g.
        ``"Table 1, mass"`` or ``"Eq. (6), f1 and f2"``.
    summary : str
        What is wrong and what pamdyn uses instead, in one sentence, with units.
    """

    id: str
    where: str
    summary: str


@dataclass(frozen=True, slots=True, kw_only=True)
class PaperData:
    """Everything pamdyn takes from [1]_: Table 1, Table 2, Figs. 3-4, errata summary.

    Built by `load_paper` from the package data file ``data/paper.toml``.

    Parameters
    ----------
    authors : str
        The paper's authors, as printed.
    title : str
        The paper's title.
    table1 : Table1
        Table 1: the parameters of the system of Fig. 2, printed and in SI units.
    cases : tuple of PaperCase
        The rows of Table 2 (cases 1-5, in order): parameters in SI units, printed
        means and amplitudes in m.
    figures : tuple of FigureSpec
        Figs. 3 and 4, in order (the order of `RESONANCES`).
    errata : tuple of Erratum
        The selection of ``docs/errata.md`` that the reproduction report prints.
    """

    authors: str
    title: str
    table1: Table1
    cases: tuple[PaperCase, ...]
    figures: tuple[FigureSpec, ...]
    errata: tuple[Erratum, ...]

    def case(self, number: int) -> PaperCase:
        """Return case `number` of Table 2.

        Parameters
        ----------
        number : int
            The case number as printed in Table 2 (`PaperCase.number`, 1-5).

        Returns
        -------
        PaperCase
            That row of Table 2.

        Raises
        ------
        ValueError
            If there is no case `number` (the message lists the case numbers).
        """
        for c in self.cases:
            if c.number == number:
                return c
        raise ValueError(
            f"`number` must be one of {[c.number for c in self.cases]}; got {number!r}."
        )


@functools.cache
def load_paper() -> PaperData:
    """Load the paper's tables from the package data file ``data/paper.toml``.

    Returns
    -------
    PaperData
        Table 1 (SI values with the printed ones), the five cases of Table 2
        (means and amplitudes in m), the captions of Figs. 3-4, the errata list.

    Examples
    --------
    >>> paper = load_paper()
    >>> paper.case(1).simple_amplitude * 1e3  # mm, as printed
    3.7
    >>> paper.table1["mass"].printed
    '6 N'
    """
    import tomllib
    from importlib.resources import files

    raw = tomllib.loads(files("pamdyn").joinpath("data/paper.toml").read_text("utf-8"))
    table1 = Table1(
        entries=tuple(
            Table1Entry(
                name=name,
                symbol=str(e["symbol"]),
                printed=str(e["printed"]),
                si=float(e["si"]),
                si_unit=str(e["si_unit"]),
                note=str(e.get("note", "")),
            )
            for name, e in raw["table1"].items()
        )
    )
    mm = 1e-3
    cases = tuple(
        PaperCase(
            number=int(row["case"]),
            stiffness=float(row["k_N_per_mm"]) * 1e3,
            P0=float(row["P0_kPa"]) * 1e3,
            Pm=float(row["Pm_kPa"]) * 1e3,
            mu=float(row["mu"]),
            simple_mean=float(row["simple_mean_mm"]) * mm,
            simple_amplitude=float(row["simple_amplitude_mm"]) * mm,
            principal_mean=float(row["principal_mean_mm"]) * mm,
            principal_amplitude=float(row["principal_amplitude_mm"]) * mm,
        )
        for row in raw["table2"]
    )
    figures = tuple(
        FigureSpec(
            key=key,
            title=str(f["title"]),
            cases=tuple(int(c) for c in f["cases"]),
            panels=str(f["panels"]),
        )
        for key, f in raw["figures"].items()
    )
    errata = tuple(
        Erratum(id=str(e["id"]), where=str(e["where"]), summary=str(e["summary"]))
        for e in raw["errata"]
    )
    return PaperData(
        authors=str(raw["source"]["authors"]),
        title=str(raw["source"]["title"]),
        table1=table1,
        cases=cases,
        figures=figures,
        errata=errata,
    )


# ==================================================== the cases as pamdyn objects
def case_system(case: PaperCase, *, table1: Table1 | None = None) -> PAMSystem:
    """Return the `PAMSystem` of one Table 2 case (Table 1 with k and μ of the case).

    Parameters
    ----------
    case : PaperCase
        The Table 2 row.
    table1 : Table1, optional
        Default: the paper's (`load_paper`).

    Returns
    -------
    PAMSystem
        Mass, muscle and ε from Table 1; stiffness and μ from the case.
    """
    from pamdyn.muscle import QuadraticPressureMuscle

    t1 = load_paper().table1 if table1 is None else table1
    muscle = QuadraticPressureMuscle(
        c1=t1.si("c1"),
        c2=t1.si("c2"),
        c3=t1.si("c3"),
        d1=t1.si("d1"),
        d2=t1.si("d2"),
        lmax=t1.si("lmax"),
    )
    return PAMSystem(
        mass=t1.si("mass"),
        stiffness=case.stiffness,
        muscle=muscle,
        damping=NondimensionalDamping(mu=case.mu, eps=t1.si("eps")),
    )


def case_pressure(
    case: PaperCase, resonance: Resonance, *, sigma: float = 0.0
) -> HarmonicPressure:
    r"""Return the pressure of a case tuned to Ω = Ω_nominal + εσ (Eq. 4 and Eq. 6).

    Parameters
    ----------
    case : PaperCase
        The Table 2 row.
    resonance : {"simple", "principal"}
        Ω ≈ 1 or Ω ≈ 2.
    sigma : float, optional
        Detuning σ; the frequency ratio is :math:`\Omega = \Omega_{nom} + \varepsilon\sigma`.

    Returns
    -------
    HarmonicPressure
        :math:`P_m + P_0\sin\bar\Omega t` with :math:`\bar\Omega = \Omega\omega_0`.
    """
    _mms_common.check_resonance(resonance)
    system = case_system(case)
    eps = load_paper().table1.si("eps")
    ratio = NOMINAL_OMEGA[resonance] + eps * float(_validate.finite("sigma", sigma))
    return system.tuned_pressure(mean=case.Pm, amplitude=case.P0, frequency_ratio=ratio)


def case_oscillator(
    case: PaperCase,
    resonance: Resonance,
    *,
    sigma: float = 0.0,
    damping: Damping = "2*eps*mu",
    f2_sign: F2Sign = "derived",
) -> NondimensionalOscillator:
    r"""Return Eq. (7) of [1]_ for one case, optionally with the paper's possible slips.

    Parameters
    ----------
    case : PaperCase
        The Table 2 row.
    resonance : {"simple", "principal"}
        Ω ≈ 1 or Ω ≈ 2.
    sigma : float, optional
        Detuning, :math:`\Omega = \Omega_{nom} + \varepsilon\sigma`.
    damping : {"2*eps*mu", "2*mu"}, optional
        The damping term of Eq. (7) as printed (:math:`2\varepsilon\mu\dot x`,
        default) or without ε (:math:`2\mu\dot x`, as if μ were the damping ratio).
    f2_sign : {"derived", "flipped"}, optional
        The sign of :math:`f_2` derived from Eq. (3) (default), or flipped
        relative to :math:`f_1` (one of the two printed sign slips of Eq. 6, E3).

    Returns
    -------
    NondimensionalOscillator
        The coefficients of Eq. (7) with the scales ω0 [rad/s] and L = 1 m.
    """
    _validate.choice("damping", damping, _DAMPINGS)
    _validate.choice("f2_sign", f2_sign, _F2_SIGNS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        osc = NondimensionalOscillator.from_system(
            case_system(case), case_pressure(case, resonance, sigma=sigma)
        )
        changes: dict[str, Any] = {}
        if damping == "2*mu":
            changes["mu"] = float(osc.mu) / float(osc.eps)  # 2*eps*mu' = 2*mu
        if f2_sign == "flipped":
            changes["f2"] = -float(osc.f2)
        return dataclasses.replace(osc, **changes) if changes else osc


# ============================================================= Table 2 definitions
@dataclass(frozen=True, slots=True, kw_only=True)
class TransientDefinition:
    r"""One reading of how Table 2 of [1]_ was measured.

    Parameters
    ----------
    initial : {"equilibrium", "rest"}
        Start at rest at the mean position :math:`\varepsilon f_1`, or at rest at x = 0.
    damping : {"2*eps*mu", "2*mu"}
        The damping term (see `case_oscillator`).
    f2_sign : {"derived", "flipped"}
        The sign of :math:`f_2` relative to :math:`f_1`.
    forcing : {"eq7", "uncoupled"}
        ``"eq7"``: Eq. (7) as it stands.  ``"uncoupled"``: the forcing that the
        paper's multiple-scales treatment keeps, in which the parametric terms
        act only on the motion :math:`y = x - \varepsilon f_1` about the static
        position, not on the offset itself:
        :math:`\ddot y + 2\varepsilon\mu\dot y + [1 + \varepsilon(p_1\sin\Omega\tau
        + p_2\cos 2\Omega\tau)]y = \varepsilon f_2\sin\Omega\tau`
        (Eq. 7 without the terms :math:`-\varepsilon^2 f_1(p_1\sin\Omega\tau +
        p_2\cos 2\Omega\tau)`).
    sigma : float
        Detuning σ of :math:`\Omega = \Omega_{nom} + \varepsilon\sigma`
        (nondimensional; :math:`\Omega_{nom}` from `NOMINAL_OMEGA`).
    window_end : float
        End T of the measured stretch of the response, in units of the
        nondimensional time :math:`\tau = \omega_0 t` (> 0).
    measure : str
        A key of `MEASURES`.
    """

    initial: Initial = "equilibrium"
    damping: Damping = "2*eps*mu"
    f2_sign: F2Sign = "derived"
    forcing: Forcing = "eq7"
    sigma: float = 0.0
    window_end: float
    measure: Measure = "half-range"

    def __post_init__(self) -> None:
        _validate.choice("initial", self.initial, _INITIALS)
        _validate.choice("damping", self.damping, _DAMPINGS)
        _validate.choice("f2_sign", self.f2_sign, _F2_SIGNS)
        _validate.choice("forcing", self.forcing, _FORCINGS)
        _validate.choice("measure", self.measure, tuple(MEASURES))
        object.__setattr__(self, "sigma", float(_validate.finite("sigma", self.sigma)))
        object.__setattr__(
            self, "window_end", float(_validate.positive("window_end", self.window_end))
        )

    @property
    def integration_key(self) -> tuple[str, str, str, str, float]:
        """The choices that need their own integration (all but window and measure)."""
        return (self.initial, self.damping, self.f2_sign, self.forcing, self.sigma)

    @property
    def amplitude_label(self) -> str:
        """The amplitude this reading measures, short enough for a column header.

        Examples
        --------
        >>> SIMPLE_DEFINITION.amplitude_label
        'mean - min, first 9 tau'
        """
        return _MEASURE_LABELS[self.measure].format(T=f"{self.window_end:g}")

    def describe(self) -> str:
        """Return the definition in words.

        Returns
        -------
        str
            One line naming every choice: the equation (Eq. 7 or its uncoupled
            form), the damping term, the sign of f2 if flipped, σ, the initial state
            and the amplitude measure with its window end T (in τ).
        """
        start = (
            "at rest at the mean position eps*f1"
            if self.initial == "equilibrium"
            else "at rest at x = 0"
        )
        slip = "" if self.f2_sign == "derived" else "; f2 sign flipped"
        forcing = (
            "Eq. (7)"
            if self.forcing == "eq7"
            else "Eq. (7) without the parametric action on the offset eps*f1"
        )
        stretch = MEASURES[self.measure].replace("T", f"T = {self.window_end:g}")
        return (
            f"{forcing}, damping {self.damping}*x'{slip}, sigma = {self.sigma:g}; "
            f"start {start}; amplitude = {stretch} (tau)"
        )


#: The reading of the simple-resonance columns that reproduces Table 2 best
#: (``scripts/investigate_table2.py``; evidence in ``docs/reproduction.md``).
SIMPLE_DEFINITION = TransientDefinition(
    initial="equilibrium",
    damping="2*mu",
    forcing="eq7",
    window_end=9.0,
    measure="mean-minus-min",
)
#: The reading of the principal-resonance columns that reproduces Table 2 best.
PRINCIPAL_DEFINITION = TransientDefinition(
    initial="equilibrium",
    damping="2*eps*mu",
    forcing="uncoupled",
    window_end=22.0,
    measure="mean-minus-min",
)


def paper_definition(resonance: Resonance) -> TransientDefinition:
    """Return `SIMPLE_DEFINITION` or `PRINCIPAL_DEFINITION`.

    Parameters
    ----------
    resonance : {"simple", "principal"}
        Which columns of Table 2 of [1]_: simple (Ω = 1) or principal parametric
        (Ω = 2) resonance.

    Returns
    -------
    TransientDefinition
        The reading of those columns that reproduces Table 2 best (see
        ``docs/reproduction.md``).

    Raises
    ------
    ValueError
        If `resonance` is not ``"simple"`` or ``"principal"``.
    """
    _mms_common.check_resonance(resonance)
    return SIMPLE_DEFINITION if resonance == "simple" else PRINCIPAL_DEFINITION


def _stretch(tau: _FloatArray, T: float, period: float, measure: str) -> NDArray[np.bool_]:
    """Return the samples of [0, T] (or of the last period before T) that `measure` uses."""
    sel = tau <= T + 1e-12
    if measure == "half-range-last-period":
        sel &= tau >= T - period - 1e-12
    return np.asarray(sel)


def _mean_amplitude(
    x: _FloatArray, tau: _FloatArray, x_eq: _FloatArray, T: float, period: float, measure: str
) -> tuple[_FloatArray, _FloatArray]:
    """Return (time average, amplitude by `measure`) of rows `x` (..., n) over the stretch."""
    xs = x[..., _stretch(tau, T, period, measure)]
    mean = np.asarray(xs.mean(-1))
    if measure in ("half-range", "half-range-last-period"):
        amp = 0.5 * (xs.max(-1) - xs.min(-1))
    elif measure == "max-minus-mean":
        amp = xs.max(-1) - mean
    elif measure == "mean-minus-min":
        amp = mean - xs.min(-1)
    else:
        amp = np.abs(xs - x_eq[..., None]).max(-1)
    return mean, np.asarray(amp)


def _integrate_key(
    cases: tuple[PaperCase, ...],
    resonance: Resonance,
    key: tuple[str, str, str, str, float],
    tau_end: float,
    samples_per_period: int,
) -> tuple[_FloatArray, _FloatArray, _FloatArray, float]:
    """Integrate all `cases` together for one integration key; return (x [m], tau, x_eq, T)."""
    from pamdyn.simulate import simulate

    initial, damping, f2_sign, forcing, sigma = key
    oscs = [
        case_oscillator(c, resonance, sigma=sigma, damping=damping, f2_sign=f2_sign)  # type: ignore[arg-type]
        for c in cases
    ]
    batch = _stack(oscs)
    x_eq = np.asarray(batch.static_offset, dtype=np.float64) * np.asarray(batch.length)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        if forcing == "eq7":
            r = simulate(
                batch,
                tau_end=tau_end,
                initial=initial,  # type: ignore[arg-type]
                samples_per_period=samples_per_period,
            )
            x = r.x
        else:  # y = x - eps*f1 obeys Eq. (7) with f1 = 0
            y0 = np.zeros_like(x_eq) if initial == "equilibrium" else -x_eq
            r = simulate(
                dataclasses.replace(batch, f1=np.zeros_like(x_eq)),
                tau_end=tau_end,
                initial=(y0, np.zeros_like(x_eq)),  # type: ignore[arg-type, unused-ignore]
                samples_per_period=samples_per_period,
            )
            x = r.x + x_eq[:, None]
    return np.asarray(x), np.asarray(r.tau), x_eq, float(oscs[0].period)


def transient_measures(
    case: PaperCase,
    resonance: Resonance,
    definition: TransientDefinition,
    *,
    samples_per_period: int = 512,
) -> tuple[float, float]:
    """Return (mean, amplitude) in m of one case, measured by `definition`.

    The mean is the time average over the same stretch as the amplitude.

    Parameters
    ----------
    case : PaperCase
        The Table 2 row.
    resonance : {"simple", "principal"}
        Ω ≈ 1 or Ω ≈ 2.
    definition : TransientDefinition
        How to start, integrate and measure.
    samples_per_period : int, optional
        Output samples per excitation period (extremes are sampled, not refined).

    Returns
    -------
    (float, float)
        Mean and amplitude in m.
    """
    x, tau, x_eq, period = _integrate_key(
        (case,),
        resonance,
        definition.integration_key,
        definition.window_end,
        samples_per_period,
    )
    mean, amp = _mean_amplitude(x, tau, x_eq, definition.window_end, period, definition.measure)
    return float(mean[0]), float(amp[0])


@dataclass(frozen=True, slots=True, kw_only=True)
class DefinitionScore:
    r"""How well one `TransientDefinition` reproduces Table 2 of [1]_.

    Attributes
    ----------
    resonance : str
        "simple" or "principal".
    definition : TransientDefinition
        The reading scored.
    cases : tuple of int
        The case numbers, in the order of the arrays.
    amplitudes, means : ndarray
        pamdyn's amplitudes and time-averaged means under `definition`, m.
    reported, reported_means : ndarray
        The paper's amplitudes and means, m.
    fit_cases : tuple of int
        The cases that enter the scores.
    score : float
        Root-mean-square of :math:`\ln(\text{ours}/\text{paper})` of the
        amplitudes over `fit_cases` (0.01 ≈ 1 % typical error).  Definitions are
        ranked by it.
    mean_score : float
        The same for the means (reported, not ranked: the means hardly depend
        on the definition).
    """

    resonance: str
    definition: TransientDefinition
    cases: tuple[int, ...]
    amplitudes: _FloatArray
    means: _FloatArray
    reported: _FloatArray
    reported_means: _FloatArray
    fit_cases: tuple[int, ...]
    score: float
    mean_score: float

    @property
    def relative_errors(self) -> _FloatArray:
        """Return ours/paper - 1 of the amplitudes, per case."""
        return np.asarray(self.amplitudes / self.reported - 1.0)

    @property
    def mean_relative_errors(self) -> _FloatArray:
        """Return ours/paper - 1 of the means, per case."""
        return np.asarray(self.means / self.reported_means - 1.0)


def definition_grid(
    *,
    initials: tuple[Initial, ...] = _INITIALS,
    dampings: tuple[Damping, ...] = _DAMPINGS,
    f2_signs: tuple[F2Sign, ...] = _F2_SIGNS,
    forcings: tuple[Forcing, ...] = _FORCINGS,
    sigmas: tuple[float, ...] = (0.0,),
    window_ends: tuple[float, ...] = tuple(np.arange(2.0, 60.01, 0.25).tolist()),
    measures: tuple[Measure, ...] = MEASURE_KEYS,
) -> tuple[TransientDefinition, ...]:
    """Return every combination of the given choices as `TransientDefinition` records.

    The defaults are the grid of ``scripts/investigate_table2.py`` (without
    detuning; the script adds σ = ±0.5, ±1).

    Parameters
    ----------
    initials : tuple of {"equilibrium", "rest"}, default both
        Initial states (`TransientDefinition.initial`).
    dampings : tuple of {"2*eps*mu", "2*mu"}, default both
        Damping terms (`TransientDefinition.damping`).
    f2_signs : tuple of {"derived", "flipped"}, default both
        Signs of :math:`f_2` (`TransientDefinition.f2_sign`).
    forcings : tuple of {"eq7", "uncoupled"}, default both
        Forms of the equation (`TransientDefinition.forcing`).
    sigmas : tuple of float, default (0.0,)
        Detunings σ (nondimensional).
    window_ends : tuple of float, default 2, 2.25, ..., 60
        Window ends T in τ (233 values, step 0.25).
    measures : tuple of str, default `MEASURE_KEYS`
        Amplitude measures, keys of `MEASURES`.

    Returns
    -------
    tuple of TransientDefinition
        One reading per combination, the product of the tuple lengths in all
        (see `search_size`), ordered with `initials` outermost and `measures`
        innermost.

    Raises
    ------
    ValueError
        If a value is not one `TransientDefinition` accepts.
    """
    return tuple(
        TransientDefinition(
            initial=i, damping=d, f2_sign=f, forcing=g, sigma=s, window_end=T, measure=m
        )
        for i in initials
        for d in dampings
        for f in f2_signs
        for g in forcings
        for s in sigmas
        for T in window_ends
        for m in measures
    )


#: The choices that ``scripts/investigate_table2.py`` searches (all readings of
#: `definition_grid` with these detunings and window ends), by keyword of `definition_grid`.
SEARCH_CHOICES: dict[str, tuple[Any, ...]] = {
    "initials": _INITIALS,
    "dampings": _DAMPINGS,
    "f2_signs": _F2_SIGNS,
    "forcings": _FORCINGS,
    "sigmas": (-1.0, -0.5, 0.0, 0.5, 1.0),
    "window_ends": tuple(float(T) for T in np.arange(2.0, 60.01, 0.25)),
    "measures": MEASURE_KEYS,
}


def search_size(choices: dict[str, tuple[Any, ...]] | None = None) -> int:
    """Return how many readings `definition_grid` makes of `choices` (default `SEARCH_CHOICES`).

    Parameters
    ----------
    choices : dict, optional
        Keyword arguments of `definition_grid`; missing keys take its defaults.

    Returns
    -------
    int
        The number of readings, counted without building them.

    Examples
    --------
    >>> search_size({"sigmas": (0.0,), "window_ends": (9.0,)}) == 2 * 2 * 2 * 2 * 5
    True
    """
    import inspect

    full = {k: v.default for k, v in inspect.signature(definition_grid).parameters.items()}
    full.update(SEARCH_CHOICES if choices is None else choices)
    return math.prod(len(v) for v in full.values())


def search_definitions(
    resonance: Resonance,
    definitions: tuple[TransientDefinition, ...],
    *,
    cases: tuple[PaperCase, ...] | None = None,
    fit_cases: tuple[int, ...] = (1, 2, 4, 5),
    samples_per_period: int = 256,
) -> tuple[DefinitionScore, ...]:
    """Score readings of Table 2 against the paper's amplitudes, best first.

    Definitions that differ only in window and measure share one integration:
    the oscillators of all cases are integrated together, to the longest window.

    Parameters
    ----------
    resonance : {"simple", "principal"}
        Which columns of Table 2.
    definitions : tuple of TransientDefinition
        The readings to score (see `definition_grid`).
    cases : tuple of PaperCase, optional
        Default: all five cases of Table 2.
    fit_cases : tuple of int, optional
        Cases that enter the score.  Default 1, 2, 4, 5: case 3 drives the
        pressure below zero (P0 > Pm), outside the model, and is reported apart.
    samples_per_period : int, optional
        Output samples per excitation period.

    Returns
    -------
    tuple of DefinitionScore
        Sorted by `DefinitionScore.score`, best first.
    """
    _mms_common.check_resonance(resonance)
    cs = load_paper().cases if cases is None else cases
    numbers = tuple(c.number for c in cs)
    fit_idx = [numbers.index(n) for n in fit_cases if n in numbers]
    fit = tuple(numbers[i] for i in fit_idx)
    reported = np.array([c.reported_amplitude(resonance) for c in cs])
    reported_means = np.array([c.reported_mean(resonance) for c in cs])
    groups: dict[tuple[str, str, str, str, float], list[TransientDefinition]] = {}
    for d in definitions:
        groups.setdefault(d.integration_key, []).append(d)
    out: list[DefinitionScore] = []
    for key, mine in groups.items():
        T_max = max(d.window_end for d in mine)
        x, tau, x_eq, period = _integrate_key(cs, resonance, key, T_max, samples_per_period)
        for d in mine:
            mean, amp = _mean_amplitude(x, tau, x_eq, d.window_end, period, d.measure)
            out.append(
                DefinitionScore(
                    resonance=resonance,
                    definition=d,
                    cases=numbers,
                    amplitudes=amp,
                    means=mean,
                    reported=reported,
                    reported_means=reported_means,
                    fit_cases=fit,
                    score=_rms_log(amp[fit_idx], reported[fit_idx]),
                    mean_score=_rms_log(mean[fit_idx], reported_means[fit_idx]),
                )
            )
    out.sort(key=lambda s: s.score)
    return tuple(out)


def _rms_log(ours: _FloatArray, theirs: _FloatArray) -> float:
    """Return the root-mean-square of ln(ours/theirs) (inf where ours <= 0)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        logs = np.log(np.where(ours > 0, ours, np.nan) / theirs)
    return float(np.sqrt(np.mean(logs**2))) if np.all(np.isfinite(logs)) else math.inf


def _stack(oscs: list[NondimensionalOscillator]) -> NondimensionalOscillator:
    """Return one array-valued oscillator holding `oscs` (same Ω required by `simulate`)."""
    names = ("eps", "mu", "p1", "p2", "f1", "f2", "Omega", "omega0", "length")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        return NondimensionalOscillator(
            **{n: np.array([float(getattr(o, n)) for o in oscs]) for n in names}
        )


# ============================================================ how much was fitted
@dataclass(frozen=True, slots=True, kw_only=True)
class FitEvidence:
    r"""How much of the Table 2 match of one resonance is a fit, and what it costs to undo.

    The stated reading (`paper_definition`) was chosen from the `SEARCH_CHOICES`
    readings of ``scripts/investigate_table2.py`` as the one that best matches the
    printed amplitudes of `DefinitionScore.fit_cases`; the match is therefore
    evidence about how the paper measured, not an independent validation.

    Attributes
    ----------
    resonance : str
        "simple" or "principal".
    stated : DefinitionScore
        The stated reading.
    printed_best : DefinitionScore
        The best reading of Eq. (7) as printed (damping 2εμẋ, Eq. 7 forcing) over
        detuning, window end and measure, from the stated initial state and f2 sign.
    printed_same_window : DefinitionScore
        Eq. (7) as printed under the stated initial state, detuning, window and measure:
        the cost of the stated departures in damping and forcing alone.
    searched : int
        Readings of the full search (`SEARCH_CHOICES`) the stated one was chosen from.
    searched_here : int
        Readings scored to find `printed_best`.
    choices : tuple of str
        The choices of the stated reading, in words; those that depart from Eq. (7)
        as printed say so.
    """

    resonance: str
    stated: DefinitionScore
    printed_best: DefinitionScore
    printed_same_window: DefinitionScore
    searched: int
    searched_here: int
    choices: tuple[str, ...]


def _choices_in_words(d: TransientDefinition) -> tuple[str, ...]:
    """Return the fitted choices of `d` in words (departures from Eq. 7 marked)."""
    return (
        f"damping {d.damping}*x'"
        + (" (Eq. 7 prints 2*eps*mu*x')" if d.damping != "2*eps*mu" else " (as printed)"),
        "forcing: "
        + (
            "Eq. (7) as printed"
            if d.forcing == "eq7"
            else "no parametric action on the offset eps*f1 (departs from Eq. 7)"
        ),
        f"window end T = {d.window_end:g} tau",
        f"amplitude = {MEASURES[d.measure].replace('T', f'T = {d.window_end:g} tau')}",
        f"detuning sigma = {d.sigma:g}",
        "start at rest at eps*f1" if d.initial == "equilibrium" else "start at rest at x = 0",
    )


def fit_evidence(resonance: Resonance, *, samples_per_period: int = 128) -> FitEvidence:
    """Return how much of the Table 2 match at one resonance was fitted (see `FitEvidence`).

    Scores the stated reading, and searches the readings of Eq. (7) as printed
    (damping 2εμẋ, Eq. 7 forcing) over the detunings, window ends and measures
    of `SEARCH_CHOICES` (a few seconds).

    Parameters
    ----------
    resonance : {"simple", "principal"}
        Which columns of Table 2.
    samples_per_period : int, optional
        Output samples per excitation period of the search of Eq. (7) as printed.

    Returns
    -------
    FitEvidence
        The stated reading's score, the best one of Eq. (7) as printed, and counts.
    """
    stated = paper_definition(resonance)
    same = dataclasses.replace(stated, damping="2*eps*mu", forcing="eq7")
    choices: dict[str, tuple[Any, ...]] = {
        **SEARCH_CHOICES,
        "initials": (stated.initial,),
        "dampings": ("2*eps*mu",),
        "f2_signs": (stated.f2_sign,),
        "forcings": ("eq7",),
    }
    grid = definition_grid(**choices)
    scores = search_definitions(resonance, (*grid, same), samples_per_period=samples_per_period)
    same_score = next(s for s in scores if s.definition == same)
    return FitEvidence(
        resonance=resonance,
        # same sampling as the Table 2 columns of `reproduce_table2`, so the numbers agree
        stated=search_definitions(resonance, (stated,), samples_per_period=512)[0],
        printed_best=scores[0],
        printed_same_window=same_score,
        searched=search_size(),
        searched_here=len(grid),
        choices=_choices_in_words(stated),
    )


def swing_turnaround(
    osc: NondimensionalOscillator, *, periods: int = 4000, samples_per_period: int = 16
) -> _FloatArray:
    """Return when the swing from the static position stops shrinking, in s, per case.

    From rest at the mean position, the free motion of a Floquet-unstable case first
    decays (its decaying Floquet component dominates) and only later grows. This is
    the time of the smallest swing (max - min over one excitation period) of Eq. (7)
    integrated over `periods` periods (monodromy propagation, exact for this linear
    equation); NaN where the swing is still shrinking at the end.

    Parameters
    ----------
    osc : NondimensionalOscillator
        Scalar or array-valued (one excitation frequency).
    periods : int, optional
        Excitation periods integrated.
    samples_per_period : int, optional
        Output samples per period.

    Returns
    -------
    ndarray
        Time in s of the smallest per-period swing, shape of `osc` (NaN: not reached).
    """
    from pamdyn.simulate import simulate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        r = simulate(
            osc,
            periods=periods,
            samples_per_period=samples_per_period,
            initial="equilibrium",
            method="monodromy",
        )
    x = np.asarray(r.x, dtype=np.float64)
    t = np.broadcast_to(np.asarray(r.t, dtype=np.float64), x.shape)
    n = periods * samples_per_period
    per = x[..., :n].reshape(*x.shape[:-1], periods, samples_per_period)
    swing = per.max(-1) - per.min(-1)
    i = np.argmin(swing, axis=-1)
    t_start = t[..., :n].reshape(per.shape)[..., 0]
    when = np.take_along_axis(t_start, i[..., None], axis=-1)[..., 0]
    return np.asarray(np.where(i < periods - 1, when, np.nan), dtype=np.float64)


# ================================================================ the full study
#: Options of the long direct integration of `reproduce_table2`: its length in
#: excitation periods (:math:`2\pi/\Omega` each, in τ), started at the static
#: equilibrium.
LONG_RUN_PERIODS = 200
#: The number of excitation periods at the end of the long run over which
#: `reproduce_table2` takes the long-run mean and half-range amplitude (both in m); the
#: growth ratio divides that amplitude by the one over the window just before.
LONG_RUN_WINDOW = 10
_LONG_RUN_RTOL = 1e-8
_LONG_RUN_ATOL = 1e-9  # m: the swings are >= 0.3 mm


@dataclass(frozen=True, slots=True, kw_only=True)
class CaseResult:
    r"""pamdyn's answers for one case and one resonance, next to the paper's.

    All lengths in m.  A value that an analysis could not provide is None, and
    `unavailable` says why; it is never filled with a number from elsewhere.

    Attributes
    ----------
    case : PaperCase
        The Table 2 row (with the paper's numbers).
    resonance : str
        "simple" or "principal".
    Omega : float
        Frequency ratio used (nominal, σ = 0).
    frequency_hz : float
        Excitation frequency :math:`\Omega\omega_0/2\pi` in Hz.
    static_mean : float
        :math:`\varepsilon f_1`, the mean position of Eq. (7).
    transient_mean, transient_amplitude : float
        Direct integration under the paper's definition (`paper_definition`).
    mms_paper_mean, mms_paper_amplitude, mms_offset_mean, mms_offset_amplitude : float or None
        Multiple-scales reconstructions (the paper's variant and the
        offset-corrected one) measured by the same definition.
    steady_mean, steady_amplitude : float or None
        Exact periodic steady state of Eq. (7) as printed (harmonic balance);
        it exists for every case, but where the trivial state is unstable no
        motion approaches it.
    steady_swing : float or None
        Peak-to-peak excursion (max - min) of that steady state.
    long_mean, long_amplitude : float
        Direct integration of Eq. (7) as printed from equilibrium: the last
        `LONG_RUN_WINDOW` of `LONG_RUN_PERIODS` excitation periods.
    long_growth : float
        Amplitude over the last window divided by the one over the window before.
    floquet_stable : bool or None
        Stability of the trivial state of the homogeneous Eq. (7).
    floquet_max_multiplier, floquet_growth_rate : float or None
        Largest Floquet multiplier modulus, and the growth rate in 1/s.
    verdicts : tuple of str
        Plain-language verdicts (see `verdicts`).
    unavailable : tuple of str
        One line per analysis that could not be run, with the reason.
    """

    case: PaperCase
    resonance: str
    Omega: float
    frequency_hz: float
    static_mean: float
    transient_mean: float
    transient_amplitude: float
    mms_paper_mean: float | None
    mms_paper_amplitude: float | None
    mms_offset_mean: float | None
    mms_offset_amplitude: float | None
    steady_mean: float | None
    steady_amplitude: float | None
    steady_swing: float | None
    long_mean: float
    long_amplitude: float
    long_growth: float
    floquet_stable: bool | None
    floquet_max_multiplier: float | None
    floquet_growth_rate: float | None
    verdicts: tuple[str, ...]
    unavailable: tuple[str, ...]

    @property
    def reported_mean(self) -> float:
        """The paper's mean, m."""
        return self.case.reported_mean(self.resonance)  # type: ignore[arg-type]

    @property
    def reported_amplitude(self) -> float:
        """The paper's amplitude, m."""
        return self.case.reported_amplitude(self.resonance)  # type: ignore[arg-type]


def verdicts(
    case: PaperCase,
    *,
    stable: bool | None,
    steady_swing: float | None,
    long_growth: float,
    lmax: float,
) -> tuple[str, ...]:
    """Return the plain-language verdicts on one case's motion.

    Parameters
    ----------
    case : PaperCase
        The Table 2 row (for the pressure check).
    stable : bool or None
        Floquet stability of the trivial state (None: unknown).
    steady_swing : float or None
        Peak-to-peak excursion of the steady state in m (None: unknown).
    long_growth : float
        Amplitude growth over the last windows of the long run (see `CaseResult`).
    lmax : float
        Muscle length in m (Table 1).

    Returns
    -------
    tuple of str
        Every verdict that applies, or "bounded periodic swing within the
        model's range" if none does.

    Examples
    --------
    >>> case = load_paper().case(3)
    >>> verdicts(case, stable=False, steady_swing=None, long_growth=2.0, lmax=0.074)[0]
    'grows without bound: parametric instability'
    """
    out: list[str] = []
    if stable is False:
        out.append("grows without bound: parametric instability")
    elif stable is None and long_growth > 1.01:
        out.append("still growing at the end of the long run (no Floquet check available)")
    if steady_swing is not None and stable is not False and steady_swing > lmax:
        out.append(
            f"steady swing exceeds the muscle length (max - min = {steady_swing * 1e3:.0f} mm"
            f" > lmax = {lmax * 1e3:.0f} mm)"
        )
    if case.pressure_goes_negative:
        out.append(f"pressure goes negative (down to {(case.Pm - case.P0) / 1e3:g} kPa)")
    if not out:
        out.append("bounded periodic swing within the model's range")
    return tuple(out)


def _try_floquet(
    osc: NondimensionalOscillator, n: int
) -> tuple[list[bool | None], list[float | None], list[float | None], str | None]:
    """Return per-case (stable, max |multiplier|, growth rate 1/s) and why-unavailable."""
    none: list[Any] = [None] * n
    try:
        from pamdyn.floquet import floquet_analysis
    except ImportError as exc:
        return none, none, none, f"Floquet stability: pamdyn.floquet not available ({exc})"
    try:
        res = floquet_analysis(osc)
        st = np.broadcast_to(np.asarray(res.stable), (n,))
        mx = np.broadcast_to(np.asarray(res.max_abs_multiplier, dtype=float), (n,))
        gr = np.broadcast_to(np.asarray(res.growth_rate_per_s, dtype=float), (n,))
        return [bool(v) for v in st], [float(v) for v in mx], [float(v) for v in gr], None
    except Exception as exc:  # another module's failure is data here, not a crash
        return none, none, none, f"Floquet stability failed: {type(exc).__name__}: {exc}"


def _try_steady(
    osc: NondimensionalOscillator, n: int
) -> tuple[list[float | None], list[float | None], list[float | None], str | None]:
    """Return per-case (mean, amplitude, swing) in m of the exact steady state, and why not."""
    none: list[float | None] = [None] * n
    try:
        from pamdyn.steady import periodic_steady_state
    except ImportError as exc:
        return none, none, none, f"exact steady state: pamdyn.steady not available ({exc})"
    try:
        res = periodic_steady_state(osc, check_stability=False)
        L = np.broadcast_to(np.asarray(osc.length, dtype=float), (n,))
        out = []
        for field_ in (res.mean, res.amplitude, res.peak_to_peak):
            vals = np.broadcast_to(np.asarray(field_, dtype=float), (n,)) * L
            out.append([float(v) if np.isfinite(v) else None for v in vals])
        return out[0], out[1], out[2], None
    except Exception as exc:
        return none, none, none, f"exact steady state failed: {type(exc).__name__}: {exc}"


def _try_mms(
    cases: tuple[PaperCase, ...],
    resonance: Resonance,
    definition: TransientDefinition,
    variant: str,
) -> tuple[list[float | None], list[float | None], str | None]:
    """Return per-case MMS (mean, amplitude) in m under `definition`, and why-unavailable."""
    n = len(cases)
    none: list[float | None] = [None] * n
    try:
        from pamdyn.mms import mms_response
    except ImportError as exc:
        return none, none, f"MMS ({variant} variant): pamdyn.mms not available ({exc})"
    try:
        oscs = [
            case_oscillator(
                c,
                resonance,
                sigma=definition.sigma,
                damping=definition.damping,
                f2_sign=definition.f2_sign,
            )
            for c in cases
        ]
        batch = _stack(oscs)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ModelValidityWarning)
            r = mms_response(
                batch,
                resonance,
                variant=variant,
                tau_end=definition.window_end,
                samples_per_period=256,
                initial=definition.initial,
            )
        x = np.asarray(r.x, dtype=float).reshape(n, -1)
        x_eq = np.asarray(batch.static_offset, dtype=float) * np.asarray(batch.length)
        mean, amp = _mean_amplitude(
            x,
            np.asarray(r.tau, dtype=float).reshape(-1),
            x_eq,
            definition.window_end,
            float(oscs[0].period),
            definition.measure,
        )
        return (
            [float(v) if np.isfinite(v) else None for v in mean],
            [float(v) if np.isfinite(v) else None for v in amp],
            None,
        )
    except Exception as exc:
        return none, none, f"MMS ({variant} variant) failed: {type(exc).__name__}: {exc}"


def _long_run(
    osc: NondimensionalOscillator, periods: int, window: int, samples_per_period: int
) -> tuple[_FloatArray, _FloatArray, _FloatArray]:
    """Return per-case (mean, amplitude, growth) of the last `window` periods of a long run."""
    from pamdyn.simulate import simulate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        r = simulate(
            osc,
            periods=periods,
            initial="equilibrium",
            samples_per_period=samples_per_period,
            rtol=_LONG_RUN_RTOL,
            atol=_LONG_RUN_ATOL,
        )
    n_win = window * samples_per_period
    last = r.x[..., -n_win - 1 :]
    before = r.x[..., -2 * n_win - 1 : -n_win]
    amp = 0.5 * (last.max(-1) - last.min(-1))
    amp_before = 0.5 * (before.max(-1) - before.min(-1))
    with np.errstate(divide="ignore", invalid="ignore"):
        growth = np.where(amp_before > 0, amp / amp_before, np.inf)
    return np.asarray(last[..., :-1].mean(-1)), np.asarray(amp), np.asarray(growth)


def reproduce_table2(
    resonance: Resonance,
    *,
    cases: tuple[PaperCase, ...] | None = None,
    long_periods: int = LONG_RUN_PERIODS,
    long_window: int = LONG_RUN_WINDOW,
    samples_per_period: int = 32,
) -> tuple[CaseResult, ...]:
    """Return every answer pamdyn has for the cases of Table 2 of [1]_ at one resonance.

    All cases are computed together (one integration per kind of answer).

    Parameters
    ----------
    resonance : {"simple", "principal"}
        Ω = 1 or Ω = 2 (σ = 0).
    cases : tuple of PaperCase, optional
        Default: the five cases of Table 2.
    long_periods : int, optional
        Length of the long direct integration, in excitation periods.
    long_window : int, optional
        Periods measured at the end of the long run (``2*long_window <= long_periods``).
    samples_per_period : int, optional
        Output samples per period of the long run.

    Returns
    -------
    tuple of CaseResult
        The paper's numbers next to pamdyn's, with verdicts and a list of
        analyses that were not available.

    Raises
    ------
    ValueError
        If `long_periods` < 2 * `long_window`.
    """
    _mms_common.check_resonance(resonance)
    if long_window < 1 or long_periods < 2 * long_window:
        raise ValueError(
            f"`long_periods` must be >= 2*long_window = {2 * long_window} (and long_window "
            f">= 1); got long_periods={long_periods!r}, long_window={long_window!r}."
        )
    data = load_paper()
    cs = data.cases if cases is None else cases
    n = len(cs)
    oscs = [case_oscillator(c, resonance) for c in cs]
    batch = _stack(oscs)
    definition = paper_definition(resonance)
    x, tau, x_eq, period = _integrate_key(
        cs, resonance, definition.integration_key, definition.window_end, 512
    )
    t_mean, t_amp = _mean_amplitude(
        x, tau, x_eq, definition.window_end, period, definition.measure
    )
    l_mean, l_amp, growth = _long_run(batch, long_periods, long_window, samples_per_period)
    missing: list[str] = []
    stable, mult, rate, why = _try_floquet(batch, n)
    if why:
        missing.append(why)
    s_mean, s_amp, s_swing, why = _try_steady(batch, n)
    if why:
        missing.append(why)
    mp_mean, mp_amp, why = _try_mms(cs, resonance, definition, "paper")
    if why:
        missing.append(why)
    mo_mean, mo_amp, why = _try_mms(cs, resonance, definition, "offset")
    if why:
        missing.append(why)
    lmax = data.table1.si("lmax")
    return tuple(
        CaseResult(
            case=c,
            resonance=resonance,
            Omega=float(oscs[i].Omega),
            frequency_hz=float(oscs[i].excitation_frequency) / (2.0 * math.pi),
            static_mean=float(oscs[i].static_offset) * float(oscs[i].length),
            transient_mean=float(t_mean[i]),
            transient_amplitude=float(t_amp[i]),
            mms_paper_mean=mp_mean[i],
            mms_paper_amplitude=mp_amp[i],
            mms_offset_mean=mo_mean[i],
            mms_offset_amplitude=mo_amp[i],
            steady_mean=s_mean[i],
            steady_amplitude=s_amp[i],
            steady_swing=s_swing[i],
            long_mean=float(l_mean[i]),
            long_amplitude=float(l_amp[i]),
            long_growth=float(growth[i]),
            floquet_stable=stable[i],
            floquet_max_multiplier=mult[i],
            floquet_growth_rate=rate[i],
            verdicts=verdicts(
                c,
                stable=stable[i],
                steady_swing=s_swing[i],
                long_growth=float(growth[i]),
                lmax=lmax,
            ),
            unavailable=tuple(missing),
        )
        for i, c in enumerate(cs)
    )
