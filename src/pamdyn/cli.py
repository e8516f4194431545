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
    """Time response: integrate the equation of motion with the [simulation] options.

    Integrates the canonical Eq. (7) (or the dimensional Eq. (3) with
    simulation.equation = 'eq3') and writes time_response.csv (t [s], x [m],
    v [m/s]), time_response.json (case, derived values, summary) and the time
    response with its phase portrait, time_response.png.
    """
    with _handled(debug):
        formats = _formats(fmt)
        case = _load(case_file, set_)
        outdir = _out_dir(out)
        from pamdyn.simulate import simulate as simulate_eq7
        from pamdyn.simulate import simulate_physical

        sim = case.simulation
        with _record_warnings() as caught, _progress("integrating", quiet):
            warnings.simplefilter("always")
            if sim.equation == "eq3":
                result = simulate_physical(
                    case.system,
                    case.pressure,
                    t_end=sim.duration,
                    periods=sim.periods,
                    samples_per_period=sim.samples_per_period,
                    initial=sim.initial,
                    rtol=sim.rtol,
                    eps=case.values["system"]["eps"],
                )
            else:
                osc = case.oscillator()
                tau_end = None if sim.duration is None else float(osc.to_tau(sim.duration))
                result = simulate_eq7(
                    osc,
                    tau_end=tau_end,
                    periods=sim.periods,
                    samples_per_period=sim.samples_per_period,
                    initial=sim.initial,
                    rtol=sim.rtol,
                )
        messages = _unique([*case.warnings, *(str(w.message) for w in caught)])
        document = _case_document(case)
        from pamdyn.metrics import Window, response_measures

        window = Window.last_periods(sim.window_periods)
        measured = response_measures(result, window=window)
        x = result.x
        summary = {
            "equation": result.equation,
            "initial": result.initial,
            "samples": int(result.t.size),
            "t_end": _q(float(result.t[-1]), "s"),
            "window": window.describe(),
            "mean": _q(float(measured.mean), "m"),
            "amplitude": _q(float(measured.amplitude), "m"),
            "peak_to_peak": _q(float(measured.peak_to_peak), "m"),
            "maximum": _q(float(measured.maximum), "m"),
            "minimum": _q(float(measured.minimum), "m"),
            "status": result.status,
            "message": result.message,
        }
        document["analysis"] = "simulate"
        document["summary"] = summary
        document["warnings"] = messages
        from pamdyn import io

        files = [
            io.write_csv(
                outdir / "time_response.csv",
                {"t [s]": result.t, "tau [1]": result.tau, "x [m]": x, "v [m/s]": result.v},
                comments=[f"pamdyn simulate: {result.equation}, case {case.source}"],
            )
        ]
        if not no_plot:
            files += _time_figure(result, outdir / "time_response", formats, case)
        document["files"] = [str(f) for f in files]
        files.append(io.write_json(outdir / "time_response.json", document))
        document["files"] = [str(f) for f in files]
        if json_:
            _print_json(document)
        elif not quiet:
            _print_simulate_summary(summary, files)
        _report_warnings(messages, quiet)


def _time_figure(result: Any, stem: Path, formats: tuple[str, ...], case: Case) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pamdyn import io
    from pamdyn.plotting.time import plot_phase_portrait, plot_time_response

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    try:
        plot_time_response(result, ax=ax1, label=f"numerical, {result.equation}")
        plot_phase_portrait(result, ax=ax2, label=f"numerical, {result.equation}")
        ax1.legend(loc="best", fontsize="small")
        fig.suptitle(case.title or case.source, fontsize="medium")
        return [io.write_figure(stem.with_suffix(f".{f}"), fig, dpi=150) for f in formats]
    finally:
        plt.close(fig)


def _print_simulate_summary(summary: dict[str, Any], files: list[Path]) -> None:
    from pamdyn.units import format_quantity

    def mm(entry: dict[str, Any]) -> str:
        return format_quantity(entry["value"], "mm", si="m")

    lines = [
        f"time response of {summary['equation']}, {summary['samples']} samples to "
        f"t = {format_quantity(summary['t_end']['value'], 's')}",
        f"  over {summary['window']}: mean {mm(summary['mean'])}, "
        f"amplitude {mm(summary['amplitude'])} "
        f"(min {mm(summary['minimum'])}, max {mm(summary['maximum'])})",
        *(f"  wrote {f}" for f in files),
    ]
    for line in lines:
        typer.echo(line)


def main(argv: list[str] | None = None) -> None:
    """Run the ``pamdyn`` command line (the console-script entry point)."""
    app(args=argv, prog_name="pamdyn")
