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
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import numpy as np
import typer

if TYPE_CHECKING:  # pragma: no cover
    from rich.console import Console

    from pamdyn.config import Case

__all__ = ["app", "main"]

#: The ``pamdyn`` Typer application: the commands ``case init``, ``case show``,
#: ``simulate``, ``steady``, ``response``, ``stability``, ``sweep``, ``fit`` and
#: ``reproduce``.  Call it through `main`, or test it with ``typer.testing.CliRunner``.
app = typer.Typer(
    name="pamdyn",
    help=(
        "Dynamic analysis of a mass on a spring, a damper and a pneumatic artificial muscle "
        "(Kalita & Dwivedy). Every command takes an optional TOML case file; keys it leaves "
        "out take the paper's Table 1 values. See docs/howto/case-files.md."
    ),
    epilog=(
        "\b\nExamples:\n"
        "  pamdyn case init my-case.toml        # a case file at the Table 1 values\n"
        "  pamdyn case show my-case.toml        # resolved and derived parameters\n"
        "  pamdyn simulate  my-case.toml --set system.stiffness='8 N/mm' --out results\n"
        "  pamdyn stability my-case.toml --out results\n"
        "  pamdyn response  my-case.toml --out results\n"
        "  pamdyn COMMAND --help                # options and examples of each command"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)
case_app = typer.Typer(
    help="Case files: write a template (init), show the resolved parameters (show).",
    no_args_is_help=True,
    rich_markup_mode=None,
)
app.add_typer(case_app, name="case")


def _version(value: bool) -> None:
    if value:
        from pamdyn import __version__

        typer.echo(f"pamdyn {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """Dynamic analysis of a mass on a spring, a damper and a pneumatic artificial muscle."""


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
    bool,
    typer.Option(
        "--quiet",
        "-q",
        help="No progress bar, summary or warnings on the terminal (the JSON file keeps the "
        "warnings); errors are still printed.",
    ),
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

    console = Console(highlight=False)
    if not console.is_terminal:  # a pipe or a file: wide enough not to wrap the tables
        console = Console(highlight=False, width=140)
    return console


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
        _fail(130, "interrupted (files are written atomically: none is left half-written)", debug)
    except FileNotFoundError as exc:
        _fail(2, f"no such file or directory: {exc.filename or exc}", debug)
    except OSError as exc:
        name = f": {exc.filename}" if exc.filename else ""
        _fail(1, f"{exc.strerror or exc}{name}", debug)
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
def _progress(description: str, quiet: bool) -> Iterator[Callable[..., None]]:
    """Show a transient rich progress bar on stderr; yield ``update(done, total, text=None)``."""
    if quiet:
        yield lambda done, total, text=None: None
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        SpinnerColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=_stderr(),
        transient=True,
    ) as bar:
        task = bar.add_task(description, total=None)

        def update(done: float, total: float, text: str | None = None) -> None:
            bar.update(task, completed=done, total=total, description=text or description)

        yield update


class _Run:
    """What `_analysis` yields: the progress callback, and afterwards the recorded warnings."""

    def __init__(self, update: Callable[..., None], caught: list[warnings.WarningMessage]):
        self.update = update
        self.caught = caught

    def messages(self, first: Iterable[str] = ()) -> list[str]:
        """Return the texts of `first`, then of the recorded warnings, each once."""
        return _unique([*first, *(str(w.message) for w in self.caught)])


@contextlib.contextmanager
def _analysis(description: str | None, quiet: bool) -> Iterator[_Run]:
    """Record every warning the analysis inside raises; show a progress bar if described.

    The warnings are printed one line each and kept in the JSON document; the bar
    (none without a `description`, or with `quiet`) is on stderr and transient.
    """
    with (
        warnings.catch_warnings(record=True) as caught,
        _progress(description or "", quiet or description is None) as update,
    ):
        warnings.simplefilter("always")
        yield _Run(update, caught)


def _report_warnings(messages: Iterable[str], quiet: bool, kind: str = "warning") -> None:
    if quiet:
        return
    for text in messages:
        typer.echo(f"pamdyn: {kind}: {' '.join(text.split())}", err=True)


def _unique(items: list[str]) -> list[str]:
    out: list[str] = []
    for item in items:
        if item not in out:
            out.append(item)
    return out


def _load(case_file: Path | None, sets: list[str] | None) -> Case:
    from pamdyn.config import CaseError, load_case

    try:
        return load_case(case_file, overrides=sets or ())
    except CaseError as exc:
        if exc.key != "system.stiffness" or "too soft" not in exc.problem:
            raise
        bare = _bare_stiffness(case_file, sets)
        if bare is None:
            raise
        hint = f' (bare numbers are SI: did you mean "{bare} N/mm"?).'
        raise CaseError(exc.source, exc.key, exc.problem.rstrip(". ") + hint) from None


def _bare_stiffness(case_file: Path | None, sets: list[str] | None) -> str | None:
    """Return the text of system.stiffness if it was given as a bare number (N/m), else None.

    The last ``--set system.stiffness=...`` wins over the case file, as in `load_case`.
    """
    for item in reversed(sets or []):
        key, sep, value = item.partition("=")
        if sep and key.strip() == "system.stiffness":
            text = value.strip().strip("'\"").strip()
            try:
                float(text)
            except ValueError:
                return None
            return text
    if case_file is None:
        return None
    import tomllib

    try:
        data = tomllib.loads(case_file.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return None
    value = data.get("system", {}).get("stiffness")
    if isinstance(value, int | float) and not isinstance(value, bool):
        return f"{value:g}"
    return None


def _cli_wording(text: str, instead: str) -> str:
    """Return `text` with the API advice "pass order=2" replaced by the CLI's `instead`."""
    return text.replace("pass order=2", instead)


def _prepare(
    fmt: list[str] | None, case_file: Path | None, sets: list[str] | None, out: Path
) -> tuple[tuple[str, ...], Case, Path]:
    """Check the figure formats, load the case with its overrides, create ``--out``."""
    formats = _formats(fmt)
    case = _load(case_file, sets)
    return formats, case, _out_dir(out)


def _scalar(value: Any) -> float:
    """Return the single element of a 0-d or one-element array as a float."""
    return float(np.asarray(value, dtype=np.float64).reshape(-1)[0])


def _q(value: float, unit: str) -> dict[str, Any]:
    """Return a quantity for JSON output: ``{"value": ..., "unit": ...}``."""
    return {"value": float(value), "unit": unit or "1"}


def _case_document(case: Case) -> dict[str, Any]:
    """Return the resolved case as JSON: parameters (SI, with units), derived values, warnings."""
    from pamdyn.config import derived_parameters

    params: dict[str, dict[str, Any]] = {}
    for section, keys in case.values.items():
        params[section] = {}
        for key, value in keys.items():
            entry, _ = _render(case, section, key, value)
            entry["from"] = case.given.get(f"{section}.{key}") or "default"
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


#: Display units for SI units in human-readable output.
_DISPLAY = {"m": "mm", "N/m": "N/mm", "Pa": "kPa", "m/s": "mm/s"}


def _render(case: Case, section: str, key: str, value: Any) -> tuple[dict[str, Any], str]:
    """Return a resolved case value as a JSON entry (SI, with unit) and as display text."""
    from pamdyn import units
    from pamdyn.config import SCHEMA, range_unit

    spec = SCHEMA[section][key]
    dim = spec.dimension
    if dim in ("choice", "integer", "bool", "orders"):
        text = (
            str(list(value))
            if dim == "orders"
            else str(value).lower()
            if dim == "bool"
            else str(value)
        )
        return {"value": list(value) if dim == "orders" else value}, text
    if dim == "initial":
        if not isinstance(value, tuple):
            return {"value": value}, str(value)
        entry = {"value": {"x": _q(value[0], "m"), "v": _q(value[1], "m/s")}}
        text = (
            f"x = {units.format_quantity(value[0], 'mm', si='m')}, "
            f"v = {units.format_quantity(value[1], 'mm/s', si='m/s')}"
        )
        return entry, text

    def show(v: float, si: str, display: str = "") -> str:
        if si == "rad/s":
            return (
                f"{units.format_quantity(v, 'rad/s')} "
                f"({units.format_quantity(v, 'Hz', si='rad/s')})"
            )
        if not si:
            return units.format_quantity(v, "")
        return units.format_quantity(v, display or _DISPLAY.get(si, si), si=si)

    if dim.startswith("range:"):
        si = range_unit(spec, case.values[section])
        lo, hi = value
        return {
            "value": [float(lo), float(hi)],
            "unit": si or "1",
        }, f"{show(lo, si)} to {show(hi, si)}"
    si = units.dimension(dim).si
    return _q(value, si), show(value, si, spec.display)


def _print_json(document: Any) -> None:
    from pamdyn.io import to_jsonable

    typer.echo(json.dumps(to_jsonable(document), indent=2, ensure_ascii=False))


def _case_result(
    case: Case,
    analysis: str,
    summary: dict[str, Any],
    messages: list[str],
    notes: list[str] | None = None,
) -> dict[str, Any]:
    """Return the JSON document of an analysis of `case`: the case, then the results."""
    document = _case_document(case)
    document["analysis"] = analysis
    document["summary"] = summary
    document["warnings"] = messages
    if notes is not None:
        document["notes"] = notes
    return document


def _finish(
    document: dict[str, Any],
    files: Iterable[Path],
    json_path: Path | None,
    *,
    json_: bool,
    quiet: bool,
    lines: Callable[[], Iterable[str]],
    messages: Iterable[str],
    notes: Iterable[str] = (),
    footer: Iterable[str] = (),
) -> None:
    """Write the results document and report: the shared last steps of every analysis.

    Writes `document` to `json_path` (if given) with ``files`` listing `files` and the
    JSON file itself; prints the document with ``--json``, or else (unless `quiet`)
    the summary `lines`, a "wrote" line per file and `footer`; then the warnings and
    notes, one line each on stderr (unless `quiet`).
    """
    files = list(files)
    if json_path is not None:
        from pamdyn import io

        files.append(json_path)
        document["files"] = [str(f) for f in files]
        io.write_json(json_path, document)
    if json_:
        _print_json(document)
    elif not quiet:
        for line in [*lines(), *(f"  wrote {f}" for f in files), *footer]:
            typer.echo(line)
    _report_warnings(messages, quiet)
    _report_warnings(notes, quiet, kind="note")


def _show_case(case: Case, console: Console) -> None:
    from rich.table import Table

    from pamdyn import units
    from pamdyn.config import SCHEMA, derived_parameters

    title = f"{case.source}" + (f" — {case.title}" if case.title else "")
    table = Table(title=title, show_lines=False, title_justify="left")
    table.add_column("key", no_wrap=True)
    table.add_column("value", justify="right", no_wrap=True)
    table.add_column("from", no_wrap=True)
    table.add_column("meaning")
    for section, keys in case.values.items():
        for key, value in keys.items():
            spec = SCHEMA[section][key]
            _, shown = _render(case, section, key, value)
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
    coefficient, the static offset, the ε-scaled coefficients of Eq. (7), then a
    check at the case's own excitation frequency (the exact steady swing against
    the muscle length lmax, P0 against Pm, the Floquet verdict on the trivial
    state) and the model-validity warnings (on stderr, as "pamdyn: warning:").
    """
    with _handled(debug):
        case = _load(case_file, set_)
        with _analysis(None, quiet=True) as run:
            check = _operating_point_check(case)
        messages = run.messages(case.warnings)
        messages = _unique([*messages, *check.pop("warnings")])
        if json_:
            document = _case_document(case)
            document["operating_point_check"] = check
            document["warnings"] = messages
            _print_json(document)
        else:
            _show_case(case, _stdout())
            for line in _check_lines(check):
                typer.echo(line)
        _report_warnings(messages, quiet=False)


def _operating_point_check(case: Case) -> dict[str, Any]:
    """Return the steady-state check of a case at its own excitation frequency.

    The exact steady state (`pamdyn.steady.steady_state_physical`, with the [steady]
    options) and the Floquet verdict on the trivial state at the case's Pm, P0 and
    excitation frequency: the swing against lmax, P0 against Pm.  The returned
    ``"warnings"`` entry lists what makes the model invalid there.
    """
    from pamdyn.floquet import floquet_analysis
    from pamdyn.steady import STATUS_MESSAGES, steady_state_physical

    opts = case.values["steady"]
    state = steady_state_physical(
        case.system,
        case.pressure,
        eps=case.values["system"]["eps"],
        tol=opts["tol"],
        max_harmonics=opts["max_harmonics"],
        linear_fraction=opts["linear_fraction"],
    )
    verdict = _floquet_verdict(floquet_analysis(case.oscillator()))
    L = float(case.oscillator().length)
    status = int(_scalar(state.status))
    lmax = float(case.system.muscle.lmax)
    ptp = _scalar(state.peak_to_peak) * L
    has_state = bool(np.isfinite(ptp))
    summary: dict[str, Any] = {
        "label": "check at the case's excitation frequency",
        "frequency_hz": _q(float(case.pressure.frequency_hz), "Hz"),
        "Omega": _q(float(case.oscillator().Omega), "1"),
        "status": status,
        "status_message": STATUS_MESSAGES[status],
        "peak_to_peak": _q(ptp, "m") if has_state else None,
        "lmax": _q(lmax, "m"),
        "linear_fraction": _q(float(state.linear_fraction), "1"),
        "swing_exceeds_lmax": bool(has_state and ptp > lmax),
        "beyond_linear_range": bool(has_state and ptp > state.linear_fraction * lmax),
        "negative_pressure": bool(float(case.pressure.amplitude) > float(case.pressure.mean)),
        "mean": _q(float(case.pressure.mean), "Pa"),
        "amplitude": _q(float(case.pressure.amplitude), "Pa"),
        "floquet": verdict,
    }
    at = f"at the case's excitation frequency ({_hz(float(case.pressure.frequency_hz))})"
    found = [f"{at}: {w}" for w in _steady_warnings(summary, case, case.warnings)]
    if not verdict["stable"]:
        found.append(
            f"{at}: parametric instability: the motion grows without bound (growth rate "
            f"{verdict['growth_rate']['value']:+#.3g} 1/s); there is no periodic steady state"
        )
    summary["warnings"] = found
    return summary


def _check_lines(check: dict[str, Any]) -> list[str]:
    """Return the text lines of `_operating_point_check`."""
    freq = _hz(check["frequency_hz"]["value"])
    verdict = check["floquet"]
    rate = f"{verdict['growth_rate']['value']:+#.3g} 1/s"
    mult = f"{verdict['max_abs_multiplier']['value']:.4g}"
    lines = [
        f"{check['label']} ({freq}, Omega = {check['Omega']['value']:.4g}), by harmonic balance "
        "and Floquet analysis:",
        f"  trivial state {'stable' if verdict['stable'] else 'UNSTABLE'} "
        f"(max |Floquet multiplier| {mult}, growth rate {rate})",
    ]
    lmax = _mm(check["lmax"]["value"])
    if check["peak_to_peak"] is None:
        lines.append(f"  no periodic steady state: {check['status_message']}")
    else:
        ptp = _mm(check["peak_to_peak"]["value"])
        lines.append(
            f"  steady swing (max - min) {ptp} — exceeds the muscle length lmax = {lmax}"
            if check["swing_exceeds_lmax"]
            else f"  steady swing (max - min) {ptp}, within the muscle length lmax = {lmax}"
        )
    P0, Pm = _kpa(check["amplitude"]["value"]), _kpa(check["mean"]["value"])
    lines.append(
        f"  pressure amplitude P0 = {P0} > Pm = {Pm}: P(t) goes negative"
        if check["negative_pressure"]
        else f"  pressure amplitude P0 = {P0} <= Pm = {Pm}: P(t) stays non-negative"
    )
    return lines


@case_app.command(
    "init",
    epilog=_examples(
        "pamdyn case init my-case.toml         # then edit it",
        "pamdyn case init > my-case.toml",
    ),
)
def case_init(
    path: Annotated[
        Path | None,
        typer.Argument(help="File to write; omit it to print to stdout.", show_default=False),
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
    debug: DebugOpt = False,
) -> None:
    """Write a case file with every key at its default (Table 1), one comment per key."""
    with _handled(debug):
        from pamdyn.config import case_template

        text = case_template()
        if path is None:
            typer.echo(text, nl=False)
            return
        if path.exists() and not force:
            raise _BadInputError(f"{path} exists; pass --force to overwrite it")
        from pamdyn import io

        io.write_text(path, text)
        typer.echo(f"wrote {path}", err=True)


@app.command(
    short_help="Time response (numerical and multiple scales) and phase portrait.",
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
    out: OutOpt = Path("pamdyn-output"),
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
    over the last simulation.window_periods periods, the Floquet verdict on the
    trivial state) and the time response with its phase portrait
    (time_response.png and/or .svg).  Warns when the swing over the window
    exceeds the muscle length lmax, and when the trivial state is parametrically
    unstable (then the window shows a transient that grows without bound).
    """
    with _handled(debug):
        formats, case, outdir = _prepare(fmt, case_file, set_, out)
        sim = case.simulation
        with _analysis("integrating the time response", quiet) as run:
            result = _integrate(case)
            mms = _mms(case, result) if sim.mms is not None else None
            from pamdyn.floquet import floquet_analysis

            floquet = floquet_analysis(case.oscillator())
        messages = run.messages(case.warnings)
        summary: dict[str, Any] = {"numerical": _time_summary(result, case)}
        if mms is not None:
            summary["mms"] = _time_summary(mms, case)
        lmax = float(case.system.muscle.lmax)
        extra: list[str] = []
        numerical = summary["numerical"]
        if numerical["swing_exceeds_lmax"]:
            extra.append(
                _swing_beyond_lmax(
                    numerical["peak_to_peak"]["value"],
                    lmax,
                    "the simulated swing",
                    f" over {numerical['window']}",
                )
            )
        verdict = _floquet_verdict(floquet)
        if not verdict["stable"]:
            extra.append(
                "parametric instability: the motion grows without bound (growth rate "
                f"{verdict['growth_rate']['value']:+#.3g} 1/s); the window shows a transient"
            )
        messages = _unique([*messages, *extra])
        document = _case_result(case, "simulate", summary | {"floquet": verdict}, messages)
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
        _finish(
            document, files, outdir / "time_response.json", json_=json_, quiet=quiet,
            lines=lambda: _time_lines(summary), messages=messages,
        )  # fmt: skip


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
        "lmax": _q(float(case.system.muscle.lmax), "m"),
        "swing_exceeds_lmax": bool(float(m.peak_to_peak) > float(case.system.muscle.lmax)),
    }
    if hasattr(response, "status"):
        out |= {"status": response.status, "message": response.message}
    return out


def _floquet_verdict(result: Any) -> dict[str, Any]:
    """Return the Floquet verdict on the trivial state of a one-point `FloquetResult`."""
    return {
        "method": "Floquet multipliers of the homogeneous Eq. (7)",
        "stable": bool(_scalar(result.stable)),
        "max_abs_multiplier": _q(_scalar(result.max_abs_multiplier), "1"),
        "growth_rate": _q(_scalar(result.growth_rate_per_s), "1/s"),
        "message": result.message,
    }


def _figure_title(case: Case, sets: list[str] | None) -> str:
    title = case.title or case.source
    return title + "".join(f"; {o}" for o in sets or ())


def _save_figure(
    draw: Callable[..., None],
    stem: Path,
    formats: tuple[str, ...],
    title: str,
    *,
    figsize: tuple[float, float],
    ncols: int = 1,
) -> list[Path]:
    """Draw a figure with the Agg backend and write it atomically in each format.

    ``draw(ax)`` (or ``draw(ax1, ax2)`` for ``ncols=2``) fills the axes; the
    figure gets `title`, is written as ``stem.<format>`` at 150 dpi and is closed
    even when drawing or writing fails.  Returns the files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pamdyn import io

    fig, axes = plt.subplots(1, ncols, figsize=figsize, layout="constrained", squeeze=False)
    try:
        draw(*axes[0])
        fig.suptitle(title, fontsize="medium")
        return [io.write_figure(stem.with_suffix(f".{f}"), fig, dpi=150) for f in formats]
    finally:
        plt.close(fig)


def _time_figure(
    result: Any,
    mms: Any,
    stem: Path,
    formats: tuple[str, ...],
    case: Case,
    sets: list[str] | None,
) -> list[Path]:
    from pamdyn.plotting.time import plot_phase_portrait, plot_time_response

    def draw(ax1: Any, ax2: Any) -> None:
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

    title = _figure_title(case, sets)
    return _save_figure(draw, stem, formats, title, figsize=(11, 4.2), ncols=2)


def _time_lines(summary: dict[str, Any]) -> list[str]:
    from pamdyn.units import format_quantity

    def mm(entry: dict[str, Any]) -> str:
        return format_quantity(entry["value"], "mm", si="m")

    return [
        f"{part['method']}: {part['samples']} samples to "
        f"t = {format_quantity(part['t_end']['value'], 's')}; over {part['window']}: "
        f"mean {mm(part['mean'])}, amplitude {mm(part['amplitude'])} "
        f"(min {mm(part['minimum'])}, max {mm(part['maximum'])})"
        + (
            f" — swing exceeds the muscle length lmax = {mm(part['lmax'])}"
            if part["swing_exceeds_lmax"]
            else ""
        )
        for part in summary.values()
    ]


@app.command(
    short_help="Exact periodic steady state of one case (harmonic balance).",
    epilog=_examples(
        "pamdyn steady                         # Table 1 at simple resonance",
        "pamdyn steady case.toml --set pressure.frequency_ratio=1.5 --json",
        "pamdyn steady --set steady.tol=1e-8 --format svg --out results",
    ),
)
def steady(
    case_file: CaseFile = None,
    set_: SetOpt = None,
    out: OutOpt = Path("pamdyn-output"),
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
        formats, case, outdir = _prepare(fmt, case_file, set_, out)
        opts = case.values["steady"]
        from pamdyn.steady import STATUS_MESSAGES, steady_state_physical

        with _analysis("harmonic balance", quiet) as run:
            state = steady_state_physical(
                case.system,
                case.pressure,
                eps=case.values["system"]["eps"],
                tol=opts["tol"],
                max_harmonics=opts["max_harmonics"],
                linear_fraction=opts["linear_fraction"],
            )
        messages = run.messages(case.warnings)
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
        summary["lmax"] = _q(float(case.system.muscle.lmax), "m")
        summary["linear_fraction"] = _q(float(state.linear_fraction), "1")
        messages = _unique([*messages, *_steady_warnings(summary, case, messages)])
        document = _case_result(case, "steady", summary, messages)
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
            files += _steady_figure(state, outdir / "steady_state", formats, case, set_)
        _finish(
            document, files, outdir / "steady_state.json", json_=json_, quiet=quiet,
            lines=lambda: [_steady_line(summary)], messages=messages,
        )  # fmt: skip


def _mm(value_m: float) -> str:
    """Return a length in m as display text in mm."""
    from pamdyn.units import format_quantity

    return format_quantity(value_m, "mm", si="m")


def _kpa(value_pa: float) -> str:
    """Return a pressure in Pa as display text in kPa."""
    from pamdyn.units import format_quantity

    return format_quantity(value_pa, "kPa", si="Pa")


def _swing_beyond_lmax(swing_m: float, lmax_m: float, what: str, where: str = "") -> str:
    """Return the warning that a swing (max - min) exceeds the muscle length lmax."""
    return (
        f"{what} (max - min){where}, {_mm(swing_m)}, exceeds the muscle length lmax = "
        f"{_mm(lmax_m)}: the muscle cannot move that far, so the model (Eq. 2) is not valid "
        "there and the amplitude is not physical"
    )


def _steady_warnings(summary: dict[str, Any], case: Case, given: Iterable[str]) -> list[str]:
    """Return the validity flags of a one-point steady state (`_steady` summary) as warnings.

    The negative-pressure flag is left out when `given` (the case's warnings) already
    says that P0 exceeds Pm.
    """
    out: list[str] = []
    ptp = (summary["peak_to_peak"] or {"value": float("nan")})["value"]
    lmax = summary["lmax"]["value"]
    frac = summary["linear_fraction"]["value"]
    if summary.get("swing_exceeds_lmax"):
        out.append(_swing_beyond_lmax(ptp, lmax, "the steady swing"))
    if summary.get("beyond_linear_range"):
        out.append(
            f"the steady swing (max - min), {_mm(ptp)}, exceeds {frac:g} lmax = "
            f"{_mm(frac * lmax)}: beyond the range where the force law of Eq. (2) is linear "
            "in x, so the amplitude is only indicative"
        )
    if summary.get("negative_pressure") and not any("P0 exceeds" in g for g in given):
        out.append(
            f"the pressure amplitude P0 = {_kpa(float(case.pressure.amplitude))} exceeds the "
            f"mean pressure Pm = {_kpa(float(case.pressure.mean))}: P(t) goes negative"
        )
    return out


def _steady_line(summary: dict[str, Any]) -> str:
    from pamdyn.units import format_quantity

    freq = format_quantity(summary["frequency_hz"]["value"], "Hz")
    if summary["status"] in (1, 3):  # unstable or singular: no steady state
        return f"no periodic steady state at {freq}: {summary['status_message']}"

    def mm(name: str) -> str:
        return format_quantity(summary[name]["value"], "mm", si="m")

    return (
        f"steady state at {freq} (Omega = {summary['Omega']['value']:.4g}): mean {mm('mean')}, "
        f"amplitude {mm('amplitude')}, peak-to-peak {mm('peak_to_peak')}"
        + (
            f" — exceeds the muscle length lmax = {mm('lmax')}"
            if summary.get("swing_exceeds_lmax")
            else ""
        )
        + f" (min {mm('minimum')}, max {mm('maximum')}); {summary['n_harmonics']} harmonics; "
        f"{summary['status_message']}"
    )


def _steady_figure(
    state: Any, stem: Path, formats: tuple[str, ...], case: Case, sets: list[str] | None
) -> list[Path]:
    from pamdyn.plotting.response import plot_steady_orbit

    def draw(ax: Any) -> None:
        plot_steady_orbit(state, ax=ax, periods=case.values["steady"]["periods"])

    return _save_figure(draw, stem, formats, _figure_title(case, sets), figsize=(7, 4))


@app.command(
    short_help="Frequency-response curve with its unstable bands.",
    epilog=_examples(
        "pamdyn response                       # Table 1, Omega = 0.2 ... 4",
        "pamdyn response case.toml --set system.stiffness='8 N/mm' --out results",
        'pamdyn response --set response.frequency_range=\'["2 Hz", "15 Hz"]\' --json',
        "pamdyn response --set response.quantity=mean --format svg",
    ),
)
def response(
    case_file: CaseFile = None,
    set_: SetOpt = None,
    out: OutOpt = Path("pamdyn-output"),
    fmt: FormatOpt = None,
    no_plot: NoPlotOpt = False,
    json_: JsonOpt = False,
    quiet: QuietOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Frequency-response curve: the exact steady state over a sweep of the frequency.

    Sweeps the excitation frequency over response.ratio_range (Ω = Ω̄/ω0) or
    response.frequency_range (Hz or rad/s) at the case's Pm and P0 (the
    case's own frequency is not used), with harmonic balance at each frequency
    (tolerance and truncation from [steady]) and the unstable bands located by
    Floquet analysis (pamdyn.response.frequency_response).  Writes
    frequency_response.csv (Omega [1], frequency [Hz], mean, amplitude and
    peak-to-peak [m], stable [1]), frequency_response.json (natural frequency,
    unstable bands in Hz, peak, notes) and the curve, frequency_response.png.
    """
    with _handled(debug):
        formats, case, outdir = _prepare(fmt, case_file, set_, out)
        opts = case.values["response"]
        osc = case.oscillator()
        if "frequency_range" in opts:
            lo, hi = opts["frequency_range"]
            ratio_range = (lo / float(osc.omega0), hi / float(osc.omega0))
        else:
            ratio_range = opts["ratio_range"]
        from pamdyn.response import frequency_response

        with _analysis("frequency response", quiet) as run:
            fr = frequency_response(
                case.system,
                mean=float(case.pressure.mean),
                amplitude=float(case.pressure.amplitude),
                ratio_range=(float(ratio_range[0]), float(ratio_range[1])),
                points=opts["points"],
                tol=case.values["steady"]["tol"],
                max_harmonics=case.values["steady"]["max_harmonics"],
                eps=case.values["system"]["eps"],
                band_tol=opts["band_tol"],
                mms=opts["mms"],
            )
        instead = "the second-order tongues are drawn as well"
        messages = [_cli_wording(m, instead) for m in run.messages(case.warnings)]
        notes = [_cli_wording(n, instead) for n in fr.notes]
        stable = (
            np.ones(fr.Omega.shape, dtype=bool) if fr.stable is None else np.asarray(fr.stable)
        )
        amp = np.asarray(fr.amplitude_mm)
        summary: dict[str, Any] = {
            "method": "harmonic balance at each frequency, unstable bands by Floquet analysis",
            "points": int(fr.Omega.size),
            "ratio_range": {"value": [float(fr.Omega[0]), float(fr.Omega[-1])], "unit": "1"},
            "frequency_range": {
                "value": [float(fr.frequency_hz[0]), float(fr.frequency_hz[-1])],
                "unit": "Hz",
            },
            "natural_frequency": _q(fr.omega0, "rad/s"),
            "natural_frequency_hz": _q(fr.natural_frequency_hz, "Hz"),
            "unstable_bands": [
                {
                    "lower": _q(float(lo_hz), "Hz"),
                    "upper": _q(float(hi_hz), "Hz"),
                    "lower_Omega": _q(float(lo_w), "1"),
                    "upper_Omega": _q(float(hi_w), "1"),
                }
                for (lo_hz, hi_hz), (lo_w, hi_w) in zip(
                    fr.unstable_bands_hz, fr.unstable_bands_Omega, strict=True
                )
            ],
            "mms_bands": [
                {
                    "label": band.label,
                    "lower": _q(band.lower_hz, "Hz"),
                    "upper": _q(band.upper_hz, "Hz"),
                }
                for band in fr.mms_bands
            ],
            "message": fr.steady.message,
        }
        summary["no_steady_state"] = _no_steady_state(fr.unstable_bands_hz)
        lmax = float(case.system.muscle.lmax)
        ptp_m = np.asarray(fr.peak_to_peak_mm, dtype=np.float64) * 1e-3
        summary["lmax"] = _q(lmax, "m")
        summary["swing_exceeds_lmax_bands"] = [
            {"lower": _q(lo_hz, "Hz"), "upper": _q(hi_hz, "Hz")}
            for lo_hz, hi_hz in _runs(np.asarray(fr.frequency_hz), ptp_m > lmax)
        ]
        if np.any(np.isfinite(amp)):
            j = int(np.nanargmax(amp))
            summary["peak"] = {
                "frequency": _q(float(fr.frequency_hz[j]), "Hz"),
                "Omega": _q(float(fr.Omega[j]), "1"),
                "amplitude": _q(float(amp[j]) * 1e-3, "m"),
                "peak_to_peak": _q(float(ptp_m[j]), "m"),
                "mean": _q(float(fr.mean_mm[j]) * 1e-3, "m"),
                "swing_exceeds_lmax": bool(ptp_m[j] > lmax),
            }
        if np.any(ptp_m > lmax):
            k = int(np.nanargmax(ptp_m))
            bands = ", ".join(
                f"{_hz(b['lower']['value'])} to {_hz(b['upper']['value'])}"
                for b in summary["swing_exceeds_lmax_bands"]
            )
            messages = _unique(
                [
                    *messages,
                    _swing_beyond_lmax(
                        float(ptp_m[k]),
                        lmax,
                        "the largest steady swing",
                        f" at {_hz(float(fr.frequency_hz[k]))}",
                    )
                    + f" (the swing exceeds lmax at the sampled frequencies from {bands})",
                ]
            )
        document = _case_result(case, "response", summary, messages, notes)
        from pamdyn import io

        files = [
            io.write_csv(
                outdir / "frequency_response.csv",
                {
                    "Omega [1]": fr.Omega,
                    "frequency [Hz]": fr.frequency_hz,
                    "mean [m]": np.asarray(fr.mean_mm) * 1e-3,
                    "amplitude [m]": amp * 1e-3,
                    "peak_to_peak [m]": np.asarray(fr.peak_to_peak_mm) * 1e-3,
                    "stable [1]": stable.astype(int),
                },
                comments=[
                    "pamdyn response: exact periodic steady state (harmonic balance); "
                    f"empty where unstable (Floquet); case {case.source}"
                ],
            )
        ]
        if not no_plot:
            files += _response_figure(fr, outdir / "frequency_response", formats, case, set_)
        _finish(
            document, files, outdir / "frequency_response.json", json_=json_, quiet=quiet,
            lines=lambda: _response_lines(summary), messages=messages, notes=notes,
        )  # fmt: skip


def _response_figure(
    fr: Any, stem: Path, formats: tuple[str, ...], case: Case, sets: list[str] | None
) -> list[Path]:
    from pamdyn.plotting.response import plot_frequency_response

    def draw(ax: Any) -> None:
        opts = case.values["response"]
        plot_frequency_response(fr, ax=ax, quantity=opts["quantity"], mms=opts["mms"])

    return _save_figure(draw, stem, formats, _figure_title(case, sets), figsize=(8, 5))


def _hz(value: float) -> str:
    from pamdyn.units import format_quantity

    return format_quantity(value, "Hz")


def _runs(x: np.ndarray[Any, Any], flag: np.ndarray[Any, Any]) -> list[tuple[float, float]]:
    """Return (first, last) of `x` over each run of consecutive True in `flag`."""
    out: list[tuple[float, float]] = []
    start: int | None = None
    for i, f in enumerate([*flag.tolist(), False]):
        if f and start is None:
            start = i
        elif not f and start is not None:
            out.append((float(x[start]), float(x[i - 1])))
            start = None
    return out


def _no_steady_state(bands_hz: Any) -> str:
    """Return where the sweep has no periodic steady state (its unstable bands in Hz)."""
    bands = np.asarray(bands_hz, dtype=np.float64).reshape(-1, 2)
    if not bands.size:
        return "a periodic steady state exists at every frequency of the sweep"
    where = ", ".join(f"{_hz(lo)} to {_hz(hi)}" for lo, hi in bands)
    return (
        f"no periodic steady state (the trivial state is unstable, the motion grows) from {where}"
    )


def _response_lines(summary: dict[str, Any]) -> list[str]:
    from pamdyn.units import format_quantity

    lo, hi = summary["frequency_range"]["value"]
    lines = [
        f"frequency response: {summary['points']} frequencies from "
        f"{format_quantity(lo, 'Hz')} to {format_quantity(hi, 'Hz')}; natural frequency "
        f"{format_quantity(summary['natural_frequency_hz']['value'], 'Hz')}"
    ]
    if "peak" in summary:
        peak = summary["peak"]
        lines.append(
            f"  largest amplitude {format_quantity(peak['amplitude']['value'], 'mm', si='m')} "
            f"at {format_quantity(peak['frequency']['value'], 'Hz')} "
            f"(Omega = {peak['Omega']['value']:.4g})"
            + (
                f" — its swing (max - min) {_mm(peak['peak_to_peak']['value'])} exceeds the "
                f"muscle length lmax = {_mm(summary['lmax']['value'])}"
                if peak["swing_exceeds_lmax"]
                else ""
            )
        )
    for band in summary["unstable_bands"]:
        lines.append(
            f"  unstable (no steady state) from {format_quantity(band['lower']['value'], 'Hz')} "
            f"to {format_quantity(band['upper']['value'], 'Hz')}"
        )
    if not summary["unstable_bands"]:
        lines.append(f"  {summary['no_steady_state']}")
    return lines


@app.command(
    short_help="Floquet stability chart over two parameters.",
    epilog=_examples(
        "pamdyn stability                      # frequency 0.5-14 Hz by P0 0-30 kPa",
        "pamdyn stability case.toml --set system.stiffness='8 N/mm' --out results",
        "pamdyn stability --set stability.y=stiffness --set stability.x_points=200 --json",
        "pamdyn stability --set stability.x=frequency_ratio --set stability.x_range='[1.5, 2.5]'",
    ),
)
def stability(
    case_file: CaseFile = None,
    set_: SetOpt = None,
    out: OutOpt = Path("pamdyn-output"),
    fmt: FormatOpt = None,
    no_plot: NoPlotOpt = False,
    json_: JsonOpt = False,
    quiet: QuietOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Stability chart: exact Floquet stability over two parameters (pamdyn.charts).

    Sweeps stability.x and stability.y (any two of frequency, frequency_ratio,
    amplitude, mean, stiffness, mu, mass) over their ranges; the others are the
    case's.  Every grid point is a Floquet analysis of the homogeneous Eq. (7),
    so every tongue the grid resolves appears, with the multiple-scales
    transition curves for comparison.  Writes stability_chart.nc (the grid,
    NetCDF, with units), stability_chart.csv (one row per point),
    stability_chart.json (summary) and the chart, stability_chart.png.
    """
    with _handled(debug):
        formats, case, outdir = _prepare(fmt, case_file, set_, out)
        opts = case.values["stability"]
        axes = {}
        for axis in ("x", "y"):
            name = opts[axis]
            lo, hi = opts[f"{axis}_range"]
            values = np.linspace(lo, hi, opts[f"{axis}_points"])
            if name == "frequency":
                values = values / (2 * np.pi)  # the chart's frequency axis is in Hz
            axes[axis] = (name, values)
        fixed_frequency = (
            float(case.pressure.frequency_hz) if "frequency" in case.values["pressure"] else None
        )
        from pamdyn.charts import CHART_PARAMETERS, stability_chart

        with _analysis("Floquet stability chart", quiet) as run:
            chart = stability_chart(
                case.system,
                x=axes["x"],
                y=axes["y"],
                mean=float(case.pressure.mean),
                amplitude=float(case.pressure.amplitude),
                frequency=fixed_frequency,
                frequency_ratio=float(case.values["pressure"].get("frequency_ratio", 1.0)),
                eps=case.values["system"]["eps"],
                rtol=opts["rtol"],
                mms_orders=opts["mms_orders"],
            )
        instead = (
            "the second-order curves are drawn as well"
            if 2 in opts["mms_orders"]
            else "set stability.mms_orders=[1, 2] to draw the second-order curves"
        )
        messages = [_cli_wording(m, instead) for m in run.messages(case.warnings)]
        notes = [_cli_wording(n, instead) for n in chart.notes]
        notes = [n for n in _unique(notes) if n not in messages]
        dataset = chart.to_xarray()
        xs, xlabel = chart.display("x")
        ys, ylabel = chart.display("y")
        px, py = CHART_PARAMETERS[chart.x_name], CHART_PARAMETERS[chart.y_name]
        summary: dict[str, Any] = {
            "method": "Floquet multipliers of the homogeneous Eq. (7) at every grid point",
            "x": {"name": chart.x_name, "label": xlabel, "unit": px.display_unit,
                  "range": [float(xs[0]), float(xs[-1])], "points": int(xs.size)},
            "y": {"name": chart.y_name, "label": ylabel, "unit": py.display_unit,
                  "range": [float(ys[0]), float(ys[-1])], "points": int(ys.size)},
            "unstable_fraction": _q(chart.unstable_fraction, "1"),
            "largest_growth_rate": _q(float(np.max(chart.growth_rate_per_s)), "1/s"),
            "fixed": {
                name: _q(value * CHART_PARAMETERS[name].display_scale,
                         CHART_PARAMETERS[name].display_unit)
                for name, value in chart.fixed
            },
            "message": chart.floquet.message,
        }  # fmt: skip
        document = _case_result(case, "stability", summary, messages, notes)
        from pamdyn import io

        X, Y = np.meshgrid(xs, ys)
        ux = "" if px.display_unit == "1" else px.display_unit
        uy = "" if py.display_unit == "1" else py.display_unit
        files = [
            io.write_netcdf(outdir / "stability_chart.nc", dataset),
            io.write_csv(
                outdir / "stability_chart.csv",
                {
                    f"{chart.y_name} [{uy or '1'}]": Y,
                    f"{chart.x_name} [{ux or '1'}]": X,
                    "stable [1]": np.asarray(chart.stable).astype(int),
                    "max_abs_multiplier [1]": chart.max_abs_multiplier,
                    "growth_rate [1/s]": chart.growth_rate_per_s,
                },
                comments=[f"pamdyn stability: Floquet stability of Eq. (7); case {case.source}"],
            ),
        ]
        if not no_plot:
            files += _stability_figure(chart, outdir / "stability_chart", formats, case, set_)
        line = (
            f"stability chart: {ys.size} x {xs.size} points over {ylabel} (y) by {xlabel} (x); "
            f"{100 * chart.unstable_fraction:.3g} % unstable; {chart.floquet.message}"
        )
        _finish(
            document, files, outdir / "stability_chart.json", json_=json_, quiet=quiet,
            lines=lambda: [line], messages=messages, notes=notes,
        )  # fmt: skip


def _stability_figure(
    chart: Any, stem: Path, formats: tuple[str, ...], case: Case, sets: list[str] | None
) -> list[Path]:
    from pamdyn.plotting.stability import plot_stability_chart

    def draw(ax: Any) -> None:
        plot_stability_chart(chart, ax=ax)

    return _save_figure(draw, stem, formats, _figure_title(case, sets), figsize=(8, 5.5))


@app.command(
    short_help="Parameter sweep into NetCDF: resumable, on all cores or Dask.",
    epilog=_examples(
        "pamdyn sweep examples/sweep.toml --out results",
        "pamdyn sweep examples/sweep.toml --out results --resume    # after an interruption",
        "pamdyn sweep examples/sweep.toml --executor processes --overwrite",
        "pamdyn sweep examples/sweep.toml --set chunk_size=256 --set fixed.mu=0.1 --json",
    ),
)
def sweep(
    sweep_file: Annotated[
        Path,
        typer.Argument(help="TOML sweep file (see docs/howto/sweeps.md).", metavar="SWEEP.toml"),
    ],
    set_: Annotated[
        list[str] | None,
        typer.Option(
            "--set",
            "-s",
            metavar="KEY=VALUE",
            help="Override a sweep-file key, e.g. --set fixed.mu=0.1 or --set chunk_size=256.",
            show_default=False,
        ),
    ] = None,
    out: OutOpt = Path("pamdyn-output"),
    executor: Annotated[
        str,
        typer.Option(
            help="Where to compute: serial, processes (all cores), dask (local cluster) or a "
            "Dask scheduler address tcp://host:8786."
        ),
    ] = "serial",
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue an interrupted sweep in --out.")
    ] = False,
    overwrite: Annotated[
        bool, typer.Option("--overwrite", help="Delete an existing sweep in --out and restart.")
    ] = False,
    json_: JsonOpt = False,
    quiet: QuietOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Parameter sweep: grids or samples of parameters, resumable, on all cores or Dask.

    Reads the sweep file (pamdyn.sweep.specfile), computes it chunk by chunk
    with pamdyn.sweep.run_sweep and writes <SWEEP>.nc (one labelled NetCDF
    dataset, every variable with its units, a status per point) and
    <SWEEP>.json (summary).  Finished chunks are kept in <SWEEP>.nc.parts/, so
    an interrupted sweep continues with --resume.
    """
    with _handled(debug):
        from pamdyn.config import apply_overrides

        if resume and overwrite:
            raise _BadInputError("give at most one of --resume and --overwrite")
        if executor not in ("serial", "processes", "dask") and "://" not in executor:
            raise _BadInputError(
                "--executor: expected serial, processes, dask or a scheduler address such as "
                f"tcp://host:8786; got {executor!r}"
            )
        data = _read_sweep_file(sweep_file)
        from pamdyn.sweep.specfile import parse_sweep_spec

        spec = parse_sweep_spec(apply_overrides(data, set_ or ()), source=str(sweep_file))
        outdir = _out_dir(out)
        target = outdir / f"{sweep_file.stem}.nc"
        from pamdyn.sweep import run_sweep

        with _analysis(f"sweep of {spec.n_points} points", quiet) as run:
            try:
                dataset = run_sweep(
                    spec,
                    target,
                    executor=executor,
                    resume=resume,
                    overwrite=overwrite,
                    progress=run.update,
                )
            except FileExistsError as exc:
                raise _BadInputError(
                    f"{target} already exists: pass --resume to continue that sweep or "
                    "--overwrite to start again"
                ) from exc
        messages = run.messages()
        status = np.asarray(dataset["status"].values).reshape(-1)
        variables = {
            name: {
                "unit": str(var.attrs.get("units", "")) or "1",
                "long_name": str(var.attrs.get("long_name", "")),
                "dims": list(var.dims),
            }
            for name, var in dataset.data_vars.items()
        }
        meanings = json.loads(str(dataset["status"].attrs.get("status_meanings", "{}")))
        summary: dict[str, Any] = {
            "title": spec.title,
            "points": int(spec.n_points),
            "chunks": int(spec.n_chunks),
            "outputs": list(spec.outputs),
            "executor": executor,
            "status_counts": {
                meanings.get(str(code), str(code)): int(np.count_nonzero(status == code))
                for code in sorted(set(status.tolist()))
            },
            "variables": variables,
            "coordinates": {
                name: {"unit": str(c.attrs.get("units", "")) or "1", "size": int(c.size)}
                for name, c in dataset.coords.items()
            },
        }
        document = {
            "source": str(sweep_file),
            "overrides": list(set_ or ()),
            "analysis": "sweep",
            "summary": summary,
            "warnings": messages,
        }
        counts = ", ".join(f"{n} {k}" for k, n in summary["status_counts"].items())
        line = (
            f"sweep: {spec.n_points} points in {spec.n_chunks} chunks, outputs "
            f"{', '.join(spec.outputs)}; {counts}"
        )
        _finish(
            document, [target], target.with_suffix(".json"), json_=json_, quiet=quiet,
            lines=lambda: [line], messages=messages,
        )  # fmt: skip


def _read_sweep_file(path: Path) -> dict[str, Any]:
    """Return the TOML table of a sweep file; `pamdyn.config.CaseError` if it is unusable."""
    import tomllib

    from pamdyn.config import CaseError

    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CaseError(str(path), "", "no such sweep file") from None
    except IsADirectoryError:
        raise CaseError(str(path), "", "is a directory, not a sweep file") from None
    except UnicodeDecodeError:
        raise CaseError(str(path), "", "is not UTF-8 text") from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(str(path), "", f"is not valid TOML: {exc}") from None


@app.command(
    short_help="Fit the muscle force law (Eq. 2) to measured forces.",
    epilog=_examples(
        "pamdyn fit examples/data/synthetic_muscle.csv --lmax '74 mm' --out calib",
        "pamdyn fit rig.csv --lmax '74 mm' --reference-length '80 mm' --convention contraction",
        "pamdyn fit data.csv --case case.toml --json      # lmax from the case file",
        "pamdyn case show calib/muscle.toml               # the fitted muscle as a case",
    ),
)
def fit(
    data_file: Annotated[
        Path,
        typer.Argument(
            help="CSV of measured muscle forces, units in the header (docs/howto/calibrate.md).",
            metavar="DATA.csv",
        ),
    ],
    lmax: Annotated[
        str | None,
        typer.Option(
            help="Maximum muscle length, e.g. '74 mm'. Default: muscle.lmax of the case.",
            show_default=False,
        ),
    ] = None,
    reference_length: Annotated[
        str | None,
        typer.Option(
            help="For length data: the muscle length at x = 0, e.g. '80 mm'.", show_default=False
        ),
    ] = None,
    convention: Annotated[
        str | None,
        typer.Option(help="For length data: extension or contraction.", show_default=False),
    ] = None,
    level: Annotated[float, typer.Option(help="Confidence level of the intervals.")] = 0.95,
    case_file: Annotated[
        Path | None,
        typer.Option("--case", help="Case file whose muscle.lmax is the default --lmax."),
    ] = None,
    set_: SetOpt = None,
    out: OutOpt = Path("pamdyn-output"),
    fmt: FormatOpt = None,
    no_plot: NoPlotOpt = False,
    json_: JsonOpt = False,
    quiet: QuietOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Fit the muscle constants c1, c2, c3, d1, d2 of Eq. (2) to measured forces.

    Least squares with standard errors and confidence intervals
    (pamdyn.calibration.fit_muscle_csv).  Writes muscle.toml (a [muscle]
    section for a case file, with the statistics as comments), muscle_fit.json
    (estimates, intervals, fit statistics) and muscle_fit.png (data and fitted
    force against pressure, and the residuals).
    """
    with _handled(debug):
        formats = _formats(fmt)
        if convention is not None and convention not in ("extension", "contraction"):
            raise _BadInputError(
                f"--convention: expected extension or contraction; got {convention!r}"
            )
        if not 0.0 < level < 1.0:
            raise _BadInputError(f"--level: must be between 0 and 1; got {level!r}")
        from pamdyn import units

        if lmax is None:
            case = _load(case_file, set_)
            lmax_m = float(case.system.muscle.lmax)
        else:
            try:
                lmax_m = units.parse_quantity(lmax, "length")
            except units.UnitError as exc:
                raise _BadInputError(f"--lmax: {exc}") from None
            if not lmax_m > 0:
                raise _BadInputError(f"--lmax: must be > 0 m; got {lmax!r}")
        outdir = _out_dir(out)
        from pamdyn.calibration import fit_muscle_csv

        with _analysis(None, quiet) as run:
            result = fit_muscle_csv(
                data_file,
                lmax=lmax_m,
                reference_length=reference_length,
                convention=convention,  # type: ignore[arg-type]
                level=level,
            )
        messages = run.messages()
        from pamdyn import io

        document: dict[str, Any] = {
            "source": str(data_file),
            "analysis": "fit",
            "summary": result.to_dict(),
            "text": result.summary(),
            "warnings": messages,
        }
        files = [io.write_text(outdir / "muscle.toml", result.to_case_fragment())]
        if not no_plot:
            files += _fit_figure(result, outdir / "muscle_fit", formats)
        _finish(
            document, files, outdir / "muscle_fit.json", json_=json_, quiet=quiet,
            lines=lambda: [result.summary()], messages=messages,
        )  # fmt: skip


def _fit_figure(result: Any, stem: Path, formats: tuple[str, ...]) -> list[Path]:
    from pamdyn.plotting.calibration import plot_fit_residuals, plot_muscle_fit

    def draw(ax1: Any, ax2: Any) -> None:
        plot_muscle_fit(result, ax=ax1)
        plot_fit_residuals(result, ax=ax2)

    title = f"Eq. (2) fitted to {result.source}"
    return _save_figure(draw, stem, formats, title, figsize=(11, 4.2), ncols=2)


@app.command(
    short_help="Reproduce Table 2 and Figs. 3-4 of the paper, with a report.",
    epilog=_examples(
        "pamdyn reproduce                      # writes ./pamdyn-output/",
        "pamdyn reproduce --out paper --json",
    ),
)
def reproduce(
    out: OutOpt = Path("pamdyn-output"),
    json_: JsonOpt = False,
    quiet: QuietOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Reproduce Table 2 and Figs. 3-4 of Kalita & Dwivedy side by side with pamdyn's answers.

    Runs the study of pamdyn.paper through pamdyn.reproduce.run_reproduction
    (numerical, exact steady state, multiple scales with the paper's and the
    corrected forcing, Floquet stability, a verdict per case) and writes
    table2.csv, table2.md, figure3/figure4 and stability_map (PNG and SVG),
    report.md and a self-contained report.html.  The cases are the paper's, so
    this command takes no case file.
    """
    with _handled(debug):
        outdir = _out_dir(out)
        from pamdyn.reproduce import run_reproduction

        with _analysis("reproducing Table 2", quiet) as run:

            def step(description: str, fraction: float) -> None:
                run.update(round(100.0 * fraction), 100, f"{description} (%)")

            result = run_reproduction(outdir, progress=step)
        messages = run.messages()
        document = {
            "analysis": "reproduce",
            "out_dir": str(result.out_dir),
            "files": [str(f) for f in result.files],
            "unavailable": list(result.unavailable),
            "elapsed": _q(result.elapsed_s, "s"),
            "table": result.table,
            "warnings": messages,
        }
        _finish(
            document, result.files, None, json_=json_, quiet=quiet,
            lines=lambda: [result.table, *(f"not available: {t}" for t in result.unavailable)],
            messages=messages, footer=[f"done in {result.elapsed_s:.3g} s"],
        )  # fmt: skip


def main(argv: list[str] | None = None) -> None:
    """Run the ``pamdyn`` command line (the console-script entry point).

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name, e.g. ``["simulate", "case.toml"]``;
        None (the default) reads them from ``sys.argv[1:]``.

    Raises
    ------
    SystemExit
        Always, when the command finishes: code 0 on success, 2 on bad input (case
        file, override or option), 1 if the analysis or writing its results fails.
    """
    app(args=argv, prog_name="pamdyn")
