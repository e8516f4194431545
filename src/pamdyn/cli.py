"""The ``pamdyn`` command line: every analysis from the shell, driven by a case file.

A thin shell over the public Python API.  Each command reads an optional TOML
case file (`pamdyn.config`; the Table 1 defaults where the file is silent),
applies ``--set section.key=value`` overrides, calls the analysis, writes its data
(CSV, JSON, NetCDF for grids) and its figure (PNG/SVG) atomically into ``--out``,
and prints a summary -- or, with ``--json``, one JSON document -- to stdout.

Exit codes: 0 success, 2 bad input (case file, override or option; one line on
stderr naming the problem), 1 failure of the analysis or of writing the results.
``--debug`` shows the traceback.  Analyses are imported inside the commands so
that ``pamdyn --help`` stays fast.
"""

from __future__ import annotations

import contextlib
import json
import sys
import traceback
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn, TypeVar

import numpy as np
import typer

if TYPE_CHECKING:  # pragma: no cover
    from rich.console import Console

    from pamdyn.config import Case

__all__ = ["app", "main"]

T = TypeVar("T")

app = typer.Typer(
    name="pamdyn",
    help=(
        "Dynamic analysis of a mass on a spring, a damper and a pneumatic artificial muscle "
        "(Kalita & Dwivedy). Every command takes an optional TOML case file; keys it leaves "
        "out take the paper's Table 1 values. See docs/howto/case-files.md."
    ),
    epilog=(
        "\b\nExamples:\n"
        "  pamdyn case show examples/case.toml\n"
        "  pamdyn simulate examples/case.toml --set system.stiffness='8 N/mm' --out results\n"
        "  pamdyn simulate --help"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)
case_app = typer.Typer(
    help="Inspect case files: the resolved parameters and the derived ones.",
    no_args_is_help=True,
    rich_markup_mode=None,
)
app.add_typer(case_app, name="case")

# ------------------------------------------------------------ common options
CaseFile = Annotated[
    Path | None,
    typer.Argument(
        help="TOML case file; omit it for the Table 1 defaults.",
        show_default=False,
        metavar="[CASE.toml]",
    ),
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        "-s",
        metavar="KEY=VALUE",
        help="Override one case-file key, e.g. --set system.stiffness='8 N/mm'. Repeatable.",
        show_default=False,
    ),
]
OutOpt = Annotated[
    Path,
    typer.Option(
        "--out", "-o", metavar="DIR", help="Directory for the data and figure files (created)."
    ),
]
JsonOpt = Annotated[
    bool, typer.Option("--json", help="Print one machine-readable JSON document to stdout.")
]
QuietOpt = Annotated[
    bool, typer.Option("--quiet", "-q", help="No progress bars, no summary (errors still go).")
]
DebugOpt = Annotated[
    bool, typer.Option("--debug", help="Show the full traceback when something fails.")
]
FormatOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--format",
        "-f",
        metavar="FMT",
        help="Figure format(s): png, svg. Repeatable. Default png.",
        show_default=False,
    ),
]
NoPlotOpt = Annotated[bool, typer.Option("--no-plot", help="Write the data, not the figure.")]

_FIGURE_FORMATS = ("png", "svg")


def _examples(*lines: str) -> str:
    """Return an epilog that click prints verbatim (a backspace line stops rewrapping)."""
    return "\b\nExamples:\n" + "\n".join(f"  {line}" for line in lines)


# ------------------------------------------------------------ error handling
class _BadInputError(Exception):
    """Bad command-line input detected by the CLI itself (exit 2)."""


def _stderr() -> Console:
    from rich.console import Console

    return Console(stderr=True, highlight=False, soft_wrap=True)


def _stdout() -> Console:
    from rich.console import Console

    return Console(highlight=False, soft_wrap=True)


def _fail(code: int, message: str, debug: bool) -> NoReturn:
    if debug:
        traceback.print_exc(file=sys.stderr)
    first = " ".join(message.split())
    typer.echo(f"pamdyn: error: {first}", err=True)
    raise typer.Exit(code)


@contextlib.contextmanager
def _handled(debug: bool) -> Iterator[None]:
    """Turn exceptions into one readable line and an exit code (2 input, 1 failure)."""
    from pamdyn.config import CaseError

    try:
        yield
    except (typer.Exit, typer.Abort):
        raise
    except CaseError as exc:
        _fail(2, str(exc), debug)
    except _BadInputError as exc:
        _fail(2, str(exc), debug)
    except ValueError as exc:
        _fail(2, f"invalid input: {exc}", debug)
    except KeyboardInterrupt:
        _fail(130, "interrupted; no partial output files were left behind", debug)
    except OSError as exc:
        name = f" {exc.filename}" if exc.filename else ""
        _fail(1, f"cannot write{name}: {exc.strerror or exc}", debug)
    except Exception as exc:
        _fail(1, f"{type(exc).__name__}: {exc}", debug)


def _formats(values: list[str] | None) -> tuple[str, ...]:
    out: list[str] = []
    for v in values or ["png"]:
        for part in v.split(","):
            fmt = part.strip().lower().lstrip(".")
            if fmt not in _FIGURE_FORMATS:
                raise _BadInputError(
                    f"--format: expected one of {', '.join(_FIGURE_FORMATS)}; got {part!r}"
                )
            if fmt not in out:
                out.append(fmt)
    return tuple(out)


def _out_dir(path: Path) -> Path:
    if path.exists() and not path.is_dir():
        raise _BadInputError(f"--out: {path} exists and is not a directory")
    path.mkdir(parents=True, exist_ok=True)
    return path


@contextlib.contextmanager
def _progress(description: str, quiet: bool) -> Iterator[Callable[[float, float], None]]:
    """Show a transient rich progress bar on stderr; yield ``update(done, total)``."""
    if quiet:
        yield lambda done, total: None
        return
    from rich.progress import (
        BarColumn,
        Progress,
        SpinnerColumn,
        TextColumn,
        TimeElapsedColumn,
    )

    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        BarColumn(),
        TimeElapsedColumn(),
        console=_stderr(),
        transient=True,
    ) as bar:
        task = bar.add_task(description, total=None)

        def update(done: float, total: float) -> None:
            bar.update(task, completed=done, total=total)

        yield update


def _record_warnings() -> contextlib.AbstractContextManager[list[warnings.WarningMessage]]:
    cm = warnings.catch_warnings(record=True)
    return cm


def _report_warnings(messages: list[str], quiet: bool) -> None:
    if quiet:
        return
    for text in messages:
        typer.echo(f"pamdyn: warning: {' '.join(text.split())}", err=True)


def _unique(items: list[str]) -> list[str]:
    out: list[str] = []
    for item in items:
        if item not in out:
            out.append(item)
    return out


def _load(case_file: Path | None, sets: list[str] | None) -> Case:
    from pamdyn.config import load_case

    return load_case(case_file, overrides=sets or ())


def _scalar(value: Any) -> float:
    """Return the single element of a 0-d or one-element array as a float."""
    return float(np.asarray(value, dtype=np.float64).reshape(-1)[0])


def _q(value: float, unit: str) -> dict[str, Any]:
    """Return a quantity for JSON output: ``{"value": ..., "unit": ...}``."""
    return {"value": float(value), "unit": unit or "1"}


def _case_document(case: Case) -> dict[str, Any]:
    """Return the resolved case as JSON: parameters (SI, with units), derived values, warnings."""
    from pamdyn import units
    from pamdyn.config import SCHEMA, derived_parameters

    params: dict[str, dict[str, Any]] = {}
    for section, keys in case.values.items():
        params[section] = {}
        for key, value in keys.items():
            spec = SCHEMA[section][key]
            given = case.given.get(f"{section}.{key}")
            if spec.dimension in ("choice", "integer"):
                entry: dict[str, Any] = {"value": value}
            elif spec.dimension == "initial":
                if isinstance(value, tuple):
                    entry = {"value": {"x": _q(value[0], "m"), "v": _q(value[1], "m/s")}}
                else:
                    entry = {"value": value}
            else:
                entry = _q(value, units.dimension(spec.dimension).si)
            entry["from"] = given or "default"
            params[section][key] = entry
    derived = {
        name: {"value": v, "unit": u or "1", "description": d}
        for name, (v, u, d) in derived_parameters(case).items()
    }
    return {
        "source": case.source,
        "title": case.title,
        "parameters": params,
        "derived": derived,
        "warnings": list(case.warnings),
    }


def _print_json(document: Any) -> None:
    from pamdyn.io import to_jsonable

    typer.echo(json.dumps(to_jsonable(document), indent=2, ensure_ascii=False))


def _show_case(case: Case, console: Console) -> None:
    from rich.table import Table

    from pamdyn import units
    from pamdyn.config import SCHEMA, derived_parameters

    title = f"{case.source}" + (f" — {case.title}" if case.title else "")
    table = Table(title=title, show_lines=False, title_justify="left")
    table.add_column("key", no_wrap=True)
    table.add_column("value", justify="right")
    table.add_column("from", no_wrap=True)
    table.add_column("meaning")
    for section, keys in case.values.items():
        for key, value in keys.items():
            spec = SCHEMA[section][key]
            if spec.dimension in ("choice", "integer"):
                shown = str(value)
            elif spec.dimension == "initial":
                shown = (
                    f"x = {units.format_quantity(value[0], 'mm', si='m')}, "
                    f"v = {units.format_quantity(value[1], 'mm/s', si='m/s')}"
                    if isinstance(value, tuple)
                    else str(value)
                )
            elif spec.dimension == "frequency":
                shown = (
                    f"{units.format_quantity(value, 'rad/s')} "
                    f"({units.format_quantity(value, 'Hz', si='rad/s')})"
                )
            elif spec.display:
                si = units.dimension(spec.dimension).si
                shown = units.format_quantity(value, spec.display, si=si)
            else:
                shown = units.format_quantity(value, "")
            origin = case.given.get(f"{section}.{key}", "default")
            if origin == case.source:
                origin = "file"
            elif origin.startswith("--set"):
                origin = "--set"
            table.add_row(f"{section}.{key}", shown, origin, spec.help)
    console.print(table)
    derived = Table(title="derived", title_justify="left")
    derived.add_column("quantity", no_wrap=True)
    derived.add_column("value", justify="right")
    display = {"m": "mm", "N/m": "N/mm", "N*s/m": "N*s/m"}
    for _name, (value, unit, description) in derived_parameters(case).items():
        shown_unit = display.get(unit, unit)
        derived.add_row(
            description,
            units.format_quantity(value, shown_unit, si=unit if unit else None),
        )
    console.print(derived)
    for text in case.warnings:
        console.print(f"warning: {' '.join(text.split())}")


# ------------------------------------------------------------------ commands
@case_app.command(
    "show",
    epilog=_examples(
        "pamdyn case show                      # the Table 1 defaults",
        "pamdyn case show examples/case.toml",
        "pamdyn case show case.toml --set pressure.frequency_ratio=2 --json",
    ),
)
def case_show(
    case_file: CaseFile = None,
    set_: SetOpt = None,
    json_: JsonOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Print the resolved parameters of a case and the derived ones.

    Shows every parameter in its unit and whether it came from the file or from
    Table 1, then ω0 (rad/s and Hz), the excitation frequency, the damping
    coefficient, the static offset, the ε-scaled coefficients of Eq. (7) and the
    model-validity warnings.
    """
    with _handled(debug):
        case = _load(case_file, set_)
        if json_:
            _print_json(_case_document(case))
        else:
            _show_case(case, _stdout())


@app.command(
    epilog=_examples(
        "pamdyn simulate                       # Table 1, simple resonance",
        "pamdyn simulate case.toml --out results",
        "pamdyn simulate case.toml --set system.stiffness='8 N/mm' --set simulation.periods=100",
        "pamdyn simulate --set simulation.equation=eq3 --format png --format svg --json",
    ),
)
def simulate(
    case_file: CaseFile = None,
    set_: SetOpt = None,
    out: OutOpt = Path("pamdyn-out"),
    fmt: FormatOpt = None,
    no_plot: NoPlotOpt = False,
    json_: JsonOpt = False,
    quiet: QuietOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Time response: integrate the equation of motion, with its multiple-scales partner.

    Integrates the canonical Eq. (7) (or the dimensional Eq. (3) with
    simulation.equation = 'eq3') from the [simulation] options, and by default
    the first-order multiple-scales response of the nearest resonance
    (simulation.mms = 'auto' | 'simple' | 'principal' | 'none').  Writes
    time_response.csv (t [s], tau [1], x [m], v [m/s], and x_mms, v_mms),
    time_response.json (the resolved case, derived values, mean and amplitude
    over the last simulation.window_periods periods) and the time response with
    its phase portrait (time_response.png and/or .svg).
    """
    with _handled(debug):
        formats = _formats(fmt)
        case = _load(case_file, set_)
        outdir = _out_dir(out)
        sim = case.simulation
        with _record_warnings() as caught, _progress("integrating the time response", quiet):
            warnings.simplefilter("always")
            result = _integrate(case)
            mms = _mms(case, result) if sim.mms is not None else None
        messages = _unique([*case.warnings, *(str(w.message) for w in caught)])
        document = _case_document(case)
        document["analysis"] = "simulate"
        document["summary"] = {"numerical": _time_summary(result, case)}
        if mms is not None:
            document["summary"]["mms"] = _time_summary(mms, case)
        document["warnings"] = messages
        from pamdyn import io

        columns: dict[str, Any] = {
            "t [s]": result.t,
            "tau [1]": result.tau,
            "x [m]": result.x,
            "v [m/s]": result.v,
        }
        if mms is not None:
            columns |= {"x_mms [m]": mms.x, "v_mms [m/s]": mms.v}
        files = [
            io.write_csv(
                outdir / "time_response.csv",
                columns,
                comments=[
                    f"pamdyn simulate: numerical {result.equation}"
                    + (f", first-order MMS ({sim.mms} resonance)" if mms is not None else "")
                    + f"; case {case.source}"
                    + "".join(f"; --set {o}" for o in set_ or ())
                ],
            )
        ]
        if not no_plot:
            files += _time_figure(result, mms, outdir / "time_response", formats, case, set_)
        files.append(outdir / "time_response.json")
        document["files"] = [str(f) for f in files]
        io.write_json(outdir / "time_response.json", document)
        if json_:
            _print_json(document)
        elif not quiet:
            _print_time_summary(document["summary"], files)
        _report_warnings(messages, quiet)


def _integrate(case: Case) -> Any:
    """Call `pamdyn.simulate.simulate` (Eq. 7) or `simulate_physical` (Eq. 3)."""
    from pamdyn.simulate import simulate as simulate_eq7
    from pamdyn.simulate import simulate_physical

    sim = case.simulation
    if sim.equation == "eq3":
        return simulate_physical(
            case.system,
            case.pressure,
            t_end=sim.duration,
            periods=sim.periods,
            samples_per_period=sim.samples_per_period,
            initial=sim.initial,
            rtol=sim.rtol,
            eps=case.values["system"]["eps"],
        )
    osc = case.oscillator()
    tau_end = None if sim.duration is None else float(osc.to_tau(sim.duration))
    return simulate_eq7(
        osc,
        tau_end=tau_end,
        periods=sim.periods,
        samples_per_period=sim.samples_per_period,
        initial=sim.initial,
        rtol=sim.rtol,
    )


def _mms(case: Case, result: Any) -> Any:
    """Call `pamdyn.mms.response.mms_response` on the numerical run's τ samples."""
    from pamdyn.mms.response import mms_response

    sim = case.simulation
    assert sim.mms is not None
    return mms_response(
        case.oscillator(),
        sim.mms,
        variant=sim.mms_variant,
        tau=result.tau,
        initial=sim.initial,
    )


def _time_summary(response: Any, case: Case) -> dict[str, Any]:
    """Mean and amplitude of a response over the window (`pamdyn.metrics.measures`)."""
    from pamdyn.metrics import Window, measures

    window = Window.last_periods(case.simulation.window_periods)
    m = measures(response.x, response.t, window=window, period=float(case.pressure.period))
    out: dict[str, Any] = {
        "method": (
            f"numerical {response.equation}"
            if hasattr(response, "equation")
            else f"first-order MMS, {response.resonance} resonance ({response.variant})"
        ),
        "initial": response.initial,
        "samples": int(np.size(response.t)),
        "t_end": _q(float(response.t[-1]), "s"),
        "window": window.describe(),
        "mean": _q(float(m.mean), "m"),
        "amplitude": _q(float(m.amplitude), "m"),
        "peak_to_peak": _q(float(m.peak_to_peak), "m"),
        "maximum": _q(float(m.maximum), "m"),
        "minimum": _q(float(m.minimum), "m"),
    }
    if hasattr(response, "status"):
        out |= {"status": response.status, "message": response.message}
    return out


def _figure_title(case: Case, sets: list[str] | None) -> str:
    title = case.title or case.source
    return title + "".join(f"; {o}" for o in sets or ())


def _time_figure(
    result: Any,
    mms: Any,
    stem: Path,
    formats: tuple[str, ...],
    case: Case,
    sets: list[str] | None,
) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pamdyn import io
    from pamdyn.plotting.time import plot_phase_portrait, plot_time_response

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    try:
        label = f"numerical, {result.equation}"
        plot_time_response(result, ax=ax1, label=label, lw=1.0)
        plot_phase_portrait(result, ax=ax2, label=label, lw=0.8)
        if mms is not None:
            mlabel = f"MMS, {mms.resonance} resonance"
            plot_time_response(mms, ax=ax1, label=mlabel, lw=1.0, ls="--")
            plot_phase_portrait(mms, ax=ax2, label=mlabel, lw=0.8, ls="--")
        t_end = float(result.t[-1])
        start = max(0.0, t_end - case.simulation.window_periods * float(case.pressure.period))
        ax1.axvspan(start, t_end, color="0.9", zorder=0, label="measurement window")
        ax1.legend(loc="best", fontsize="small")
        fig.suptitle(_figure_title(case, sets), fontsize="medium")
        return [io.write_figure(stem.with_suffix(f".{f}"), fig, dpi=150) for f in formats]
    finally:
        plt.close(fig)


def _print_time_summary(summary: dict[str, Any], files: list[Path]) -> None:
    from pamdyn.units import format_quantity

    def mm(entry: dict[str, Any]) -> str:
        return format_quantity(entry["value"], "mm", si="m")

    for part in summary.values():
        typer.echo(
            f"{part['method']}: {part['samples']} samples to "
            f"t = {format_quantity(part['t_end']['value'], 's')}; over {part['window']}: "
            f"mean {mm(part['mean'])}, amplitude {mm(part['amplitude'])} "
            f"(min {mm(part['minimum'])}, max {mm(part['maximum'])})"
        )
    for f in files:
        typer.echo(f"  wrote {f}")


@app.command(
    epilog=_examples(
        "pamdyn steady                         # Table 1 at simple resonance",
        "pamdyn steady case.toml --set pressure.frequency_ratio=1.5 --json",
        "pamdyn steady --set steady.tol=1e-8 --format svg --out results",
    ),
)
def steady(
    case_file: CaseFile = None,
    set_: SetOpt = None,
    out: OutOpt = Path("pamdyn-out"),
    fmt: FormatOpt = None,
    no_plot: NoPlotOpt = False,
    json_: JsonOpt = False,
    quiet: QuietOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Exact periodic steady state of one case by harmonic balance (pamdyn.steady).

    Solves for the T-periodic solution of Eq. (7) with the truncation chosen
    automatically to the [steady] tolerance, checks the stability of the trivial
    state by Floquet analysis (where it is unstable there is no steady state and
    the command says so), and writes steady_state.json (mean, amplitude,
    extremes, status, validity flags), steady_state.csv (the orbit over
    steady.periods periods: t [s], x [m]), steady_harmonics.csv (k, amplitude
    [m], phase [rad]) and the orbit, steady_state.png; where there is no steady
    state only the JSON is written.
    """
    with _handled(debug):
        formats = _formats(fmt)
        case = _load(case_file, set_)
        outdir = _out_dir(out)
        opts = case.values["steady"]
        from pamdyn.steady import STATUS_MESSAGES, steady_state_physical

        with _record_warnings() as caught, _progress("harmonic balance", quiet):
            warnings.simplefilter("always")
            state = steady_state_physical(
                case.system,
                case.pressure,
                eps=case.values["system"]["eps"],
                tol=opts["tol"],
                max_harmonics=opts["max_harmonics"],
                linear_fraction=opts["linear_fraction"],
            )
        messages = _unique([*case.warnings, *(str(w.message) for w in caught)])
        L = float(case.oscillator().length)
        status = int(_scalar(state.status))
        summary: dict[str, Any] = {
            "method": "harmonic balance of Eq. (7), stability by Floquet analysis",
            "status": status,
            "status_message": STATUS_MESSAGES[status],
            "message": state.message,
            "stable": None if state.stable is None else bool(_scalar(state.stable)),
            "max_abs_multiplier": (
                None if state.max_abs_multiplier is None else _scalar(state.max_abs_multiplier)
            ),
            "frequency": _q(float(case.pressure.angular_frequency), "rad/s"),
            "frequency_hz": _q(_scalar(state.frequency_hz), "Hz"),
            "Omega": _q(float(case.oscillator().Omega), "1"),
            "n_harmonics": int(_scalar(state.n_harmonics)),
            "error_estimate": _q(_scalar(state.error_estimate), "1"),
        }
        for name in ("mean", "amplitude", "peak_to_peak", "maximum", "minimum"):
            summary[name] = _q(_scalar(getattr(state, name)) * L, "m")
        for flag in ("swing_exceeds_lmax", "negative_pressure", "beyond_linear_range"):
            value = getattr(state, flag)
            summary[flag] = None if value is None else bool(_scalar(value))
        document = _case_document(case)
        document["analysis"] = "steady"
        document["summary"] = summary
        document["warnings"] = messages
        from pamdyn import io

        period = float(case.pressure.period)
        n = int(opts["samples_per_period"] * opts["periods"]) + 1
        t = np.linspace(0.0, opts["periods"] * period, n)
        x = np.asarray(state.displacement_mm(t)).reshape(-1) * 1e-3
        k = np.arange(state.harmonics.shape[-1])
        has_state = bool(np.all(np.isfinite(x)))
        files = []
        if has_state:
            files += [
                io.write_csv(
                    outdir / "steady_state.csv",
                    {"t [s]": t, "x [m]": x},
                    comments=[f"pamdyn steady: {STATUS_MESSAGES[status]}; case {case.source}"],
                ),
                io.write_csv(
                    outdir / "steady_harmonics.csv",
                    {
                        "k [1]": k,
                        "amplitude [m]": np.asarray(state.harmonic_amplitudes).reshape(-1) * L,
                        "phase [rad]": np.asarray(state.harmonic_phases).reshape(-1),
                    },
                    comments=["x = c0 + sum_k amplitude_k cos(k Omega_bar t + phase_k)"],
                ),
            ]
        if not no_plot and has_state:
            files += _steady_figure(t, x, state, outdir / "steady_state", formats, case, set_)
        files.append(outdir / "steady_state.json")
        document["files"] = [str(f) for f in files]
        io.write_json(outdir / "steady_state.json", document)
        if json_:
            _print_json(document)
        elif not quiet:
            typer.echo(_steady_line(summary))
            for f in files:
                typer.echo(f"  wrote {f}")
        _report_warnings(messages, quiet)


def _steady_line(summary: dict[str, Any]) -> str:
    from pamdyn.units import format_quantity

    freq = format_quantity(summary["frequency_hz"]["value"], "Hz")
    if summary["status"] in (1, 3):  # unstable or singular: no steady state
        return f"no periodic steady state at {freq}: {summary['status_message']}"

    def mm(name: str) -> str:
        return format_quantity(summary[name]["value"], "mm", si="m")

    return (
        f"steady state at {freq} (Omega = {summary['Omega']['value']:.4g}): mean {mm('mean')}, "
        f"amplitude {mm('amplitude')}, peak-to-peak {mm('peak_to_peak')} "
        f"(min {mm('minimum')}, max {mm('maximum')}); {summary['n_harmonics']} harmonics; "
        f"{summary['status_message']}"
    )


def _steady_figure(
    t: Any,
    x: Any,
    state: Any,
    stem: Path,
    formats: tuple[str, ...],
    case: Case,
    sets: list[str] | None,
) -> list[Path]:
    import types

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pamdyn import io
    from pamdyn.plotting.time import plot_time_response

    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    try:
        orbit = types.SimpleNamespace(t=t, x=x)
        plot_time_response(orbit, ax=ax, label="periodic steady state (harmonic balance)")
        ax.axhline(_scalar(state.mean_mm), color="0.5", lw=0.8, ls=":", label="mean")
        ax.legend(loc="best", fontsize="small")
        fig.suptitle(_figure_title(case, sets), fontsize="medium")
        return [io.write_figure(stem.with_suffix(f".{f}"), fig, dpi=150) for f in formats]
    finally:
        plt.close(fig)


def main(argv: list[str] | None = None) -> None:
    """Run the ``pamdyn`` command line (the console-script entry point)."""
    app(args=argv, prog_name="pamdyn")
