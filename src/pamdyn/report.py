"""Reports: the reproduction of Table 2 of [1]_ as Markdown, self-contained HTML and text.

A report is a list of blocks (`Heading`, `Paragraph`, `Bullets`, `Table`, `Image`) that
`render_markdown` and `render_html` turn into a Markdown file (figures referenced by file
name) or a single HTML page (figures embedded as base64, no external files).
`table2_columns`, `table2_table` and `terminal_table` lay out the side-by-side Table 2;
`reproduction_blocks` writes the whole reproduction report.

Every number carries its unit (mm, %, Hz, 1/s); values that an analysis could not
provide are written ``n/a``.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Table 2 and Figs. 3-4.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeAlias

if TYPE_CHECKING:  # pragma: no cover
    from pamdyn.paper import (
        CaseResult,
        DefinitionScore,
        Erratum,
        FitEvidence,
        Table1,
        TransientDefinition,
    )

__all__ = [
    "Bullets",
    "Heading",
    "Image",
    "Paragraph",
    "Table",
    "fit_notes",
    "render_html",
    "render_markdown",
    "reproduction_blocks",
    "table2_columns",
    "table2_table",
    "terminal_table",
]


@dataclass(frozen=True, slots=True, kw_only=True)
class Heading:
    """A section heading (level 1-4).

    Parameters
    ----------
    text : str
        The heading text; ``code`` spans in backticks are kept.
    level : int, default 2
        Heading level: 1 for the page title, 2 for a section, 3-4 below it.  Written as
        that many ``#`` in Markdown and as ``<h{level}>`` in HTML; not validated, so keep
        it within 1-6 (the levels HTML and Markdown have).
    """

    text: str
    level: int = 2


@dataclass(frozen=True, slots=True, kw_only=True)
class Paragraph:
    """A paragraph of plain text (``code`` spans in backticks are kept).

    Parameters
    ----------
    text : str
        The paragraph, one string.  Written as is in Markdown; HTML-escaped (except that
        backtick spans become ``<code>``) in HTML.
    """

    text: str


@dataclass(frozen=True, slots=True, kw_only=True)
class Bullets:
    """A bulleted list.

    Parameters
    ----------
    items : tuple of str
        The list items, in order, one string each (``code`` spans in backticks are kept).
    """

    items: tuple[str, ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class Table:
    """A table of strings; the header carries the units.

    Parameters
    ----------
    header : tuple of str
        Column headings, each with the unit of its column where it has one (for
        example ``"A paper (mm)"``).
    rows : tuple of tuple of str
        The table body, one tuple of already formatted cells per row, each as long as
        `header`; a value that could not be computed is written ``n/a``.
    """

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class Image:
    """A figure: a file name (for Markdown), its bytes and type (for HTML), a caption.

    Parameters
    ----------
    filename : str
        File name of the saved figure, relative to the Markdown file that links it
        (`render_markdown` only links it; it writes no file).
    data : bytes
        The encoded image, embedded as base64 by `render_html`.
    mime : str
        The MIME type of `data`, for example ``"image/png"``.
    caption : str
        Caption shown under the figure (and used as its alt text); name the units of
        the plotted quantities in it.
    """

    filename: str
    data: bytes
    mime: str
    caption: str


Block: TypeAlias = Heading | Paragraph | Bullets | Table | Image


# ------------------------------------------------------------------ renderers
def render_markdown(blocks: Sequence[Block]) -> str:
    r"""Return the blocks as GitHub-flavoured Markdown (figures linked by file name).

    Parameters
    ----------
    blocks : sequence of Heading, Paragraph, Bullets, Table or Image
        The report, in order.  A ``|`` inside a table body cell is escaped as ``\|``
        (header cells are not); all other text is written as given.

    Returns
    -------
    str
        The Markdown text: blocks separated by a blank line, ending with a newline.
        Figures are linked by `Image.filename`; the image files themselves are not
        written here.
    """
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            out.append(f"{'#' * b.level} {b.text}")
        elif isinstance(b, Paragraph):
            out.append(b.text)
        elif isinstance(b, Bullets):
            out.append("\n".join(f"- {item}" for item in b.items))
        elif isinstance(b, Table):
            lines = ["| " + " | ".join(b.header) + " |", "|" + "---|" * len(b.header)]
            lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in b.rows]
            out.append("\n".join(lines))
        else:
            out.append(f"![{b.caption}]({b.filename})\n\n*{b.caption}*")
    return "\n\n".join(out) + "\n"


def _inline(text: str) -> str:
    """Escape text for HTML and turn `code` spans into <code>."""
    parts = text.split("`")
    return "".join(
        f"<code>{html.escape(p)}</code>" if i % 2 else html.escape(p) for i, p in enumerate(parts)
    )


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;line-height:1.45;color:#222}
table{border-collapse:collapse;font-size:0.82em;margin:1em 0;display:block;overflow-x:auto}
th,td{border:1px solid #ccc;padding:3px 6px;text-align:right;white-space:nowrap}
th{background:#f3f3f3}td:last-child,th:last-child{text-align:left;white-space:normal}
figure{margin:1.5em 0}img{max-width:100%}figcaption{font-style:italic;color:#555}
code{background:#f5f5f5;padding:0 3px}
"""


def render_html(blocks: Sequence[Block], *, title: str) -> str:
    """Return the blocks as one self-contained HTML page (figures embedded as base64).

    Parameters
    ----------
    blocks : sequence of Heading, Paragraph, Bullets, Table or Image
        The report, in order.  Text is HTML-escaped; backtick spans become ``<code>``.
    title : str
        The page title (the HTML ``<title>``; not repeated in the body, so start
        `blocks` with a level-1 `Heading`).

    Returns
    -------
    str
        A complete HTML5 document with its stylesheet inline and every `Image`
        embedded as a ``data:`` URI, so it needs no other file.
    """
    body: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            body.append(f"<h{b.level}>{_inline(b.text)}</h{b.level}>")
        elif isinstance(b, Paragraph):
            body.append(f"<p>{_inline(b.text)}</p>")
        elif isinstance(b, Bullets):
            body.append("<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in b.items) + "</ul>")
        elif isinstance(b, Table):
            head = "".join(f"<th>{_inline(h)}</th>" for h in b.header)
            rows = "".join(
                "<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in b.rows
            )
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        else:
            src = f"data:{b.mime};base64,{base64.b64encode(b.data).decode('ascii')}"
            body.append(
                f'<figure><img src="{src}" alt="{html.escape(b.caption)}">'
                f"<figcaption>{_inline(b.caption)}</figcaption></figure>"
            )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>\n"
        + "\n".join(body)
        + "\n</body></html>\n"
    )


# --------------------------------------------------------------- Table 2 layout
def _mm(value: float | None, digits: int = 2) -> str:
    return "n/a" if value is None else f"{value * 1e3:.{digits}f}"


def _rel(ours: float | None, theirs: float) -> str:
    if ours is None or theirs == 0:
        return "n/a"
    return f"{(ours / theirs - 1.0) * 100:+.1f}"


def _rel_value(ours: float | None, theirs: float) -> float | None:
    return None if ours is None or theirs == 0 else ours / theirs - 1.0


def table2_columns(results: Sequence[CaseResult]) -> dict[str, list[object]]:
    """Return Table 2 side by side as CSV columns (headers carry units; None = n/a).

    Parameters
    ----------
    results : sequence of CaseResult
        From `pamdyn.paper.reproduce_table2`, any resonances.

    Returns
    -------
    dict of str to list
        Column name -> values, one row per case and resonance.  Lengths in mm,
        relative differences as fractions (ours/paper - 1), rates in 1/s.
    """

    def mm(v: float | None) -> object:
        return "n/a" if v is None else v * 1e3

    def rel(v: float | None, ref: float) -> object:
        r = _rel_value(v, ref)
        return "n/a" if r is None else r

    cols: dict[str, list[object]] = {
        k: []
        for k in (
            "resonance",
            "case",
            "k [N/mm]",
            "P0 [kPa]",
            "Pm [kPa]",
            "mu",
            "Omega",
            "frequency [Hz]",
            "paper mean [mm]",
            "paper amplitude [mm]",
            "numerical mean [mm]",
            "numerical amplitude [mm]",
            "numerical mean rel. diff [1]",
            "numerical amplitude rel. diff [1]",
            "steady mean [mm]",
            "steady amplitude [mm]",
            "steady mean rel. diff [1]",
            "steady amplitude rel. diff [1]",
            "MMS paper mean [mm]",
            "MMS paper amplitude [mm]",
            "MMS paper amplitude rel. diff [1]",
            "MMS corrected mean [mm]",
            "MMS corrected amplitude [mm]",
            "MMS corrected amplitude rel. diff [1]",
            "static mean eps*f1 [mm]",
            "long-run mean [mm]",
            "long-run amplitude [mm]",
            "long-run growth per window [1]",
            "Floquet stable",
            "Floquet max |multiplier| [1]",
            "Floquet growth rate [1/s]",
            "verdict",
        )
    }
    for r in results:
        c = r.case
        row: list[object] = [
            r.resonance,
            c.number,
            c.stiffness / 1e3,
            c.P0 / 1e3,
            c.Pm / 1e3,
            c.mu,
            r.Omega,
            r.frequency_hz,
            c.reported_mean(r.resonance) * 1e3,  # type: ignore[arg-type]
            r.reported_amplitude * 1e3,
            mm(r.transient_mean),
            mm(r.transient_amplitude),
            rel(r.transient_mean, r.reported_mean),
            rel(r.transient_amplitude, r.reported_amplitude),
            mm(r.steady_mean),
            mm(r.steady_amplitude),
            rel(r.steady_mean, r.reported_mean),
            rel(r.steady_amplitude, r.reported_amplitude),
            mm(r.mms_paper_mean),
            mm(r.mms_paper_amplitude),
            rel(r.mms_paper_amplitude, r.reported_amplitude),
            mm(r.mms_offset_mean),
            mm(r.mms_offset_amplitude),
            rel(r.mms_offset_amplitude, r.reported_amplitude),
            mm(r.static_mean),
            mm(r.long_mean),
            mm(r.long_amplitude),
            r.long_growth,
            "n/a" if r.floquet_stable is None else r.floquet_stable,
            "n/a" if r.floquet_max_multiplier is None else r.floquet_max_multiplier,
            "n/a" if r.floquet_growth_rate is None else r.floquet_growth_rate,
            "; ".join(r.verdicts),
        ]
        for key, value in zip(cols, row, strict=True):
            cols[key].append(value)
    return cols


def _steady_amp(r: CaseResult, short: bool = False) -> str:
    """Return the steady amplitude in mm, marked where the steady state is unstable."""
    text = _mm(r.steady_amplitude, 1 if (r.steady_amplitude or 0) > 0.01 else 3)
    if r.steady_amplitude is None or r.floquet_stable is not False:
        return text
    return text + (" (u)" if short else " (unstable: not reached)")


def _amp_label(results: Sequence[CaseResult], definition: TransientDefinition | None) -> str:
    """Return the amplitude definition of the Table 2 reading of `results`."""
    if definition is None:
        if not results:
            return "Table 2 reading"
        from pamdyn.paper import paper_definition

        definition = paper_definition(results[0].resonance)  # type: ignore[arg-type]
    return definition.amplitude_label


def table2_table(
    results: Sequence[CaseResult], definition: TransientDefinition | None = None
) -> Table:
    """Return the side-by-side Table 2 of one resonance as a report `Table` (mm, %).

    Parameters
    ----------
    results : sequence of CaseResult
        The rows of one resonance.
    definition : TransientDefinition, optional
        The reading of the numerical and MMS columns, named in their headers;
        default `pamdyn.paper.paper_definition` of the rows' resonance.

    Returns
    -------
    Table
        One row per case.
    """
    label = _amp_label(results, definition)
    header = (
        "case",
        "paper mean [mm]",
        "ours [mm]",
        "diff [%]",
        "paper amp. [mm]",
        f"numerical amp. ({label}) [mm]",
        "diff [%]",
        "MMS paper [mm]",
        "diff [%]",
        "MMS corrected [mm]",
        "diff [%]",
        "steady mean [mm]",
        "steady amp. ((max - min)/2) [mm]",
        "Floquet",
        "verdict",
    )
    rows = []
    for r in results:
        floq = (
            "n/a"
            if r.floquet_stable is None
            else ("stable" if r.floquet_stable else "unstable")
            + ("" if r.floquet_growth_rate is None else f" ({r.floquet_growth_rate:+.2f} 1/s)")
        )
        rows.append(
            (
                str(r.case.number),
                _mm(r.reported_mean),
                _mm(r.transient_mean),
                _rel(r.transient_mean, r.reported_mean),
                _mm(r.reported_amplitude),
                _mm(r.transient_amplitude, 3),
                _rel(r.transient_amplitude, r.reported_amplitude),
                _mm(r.mms_paper_amplitude, 3),
                _rel(r.mms_paper_amplitude, r.reported_amplitude),
                _mm(r.mms_offset_amplitude, 3),
                _rel(r.mms_offset_amplitude, r.reported_amplitude),
                _mm(r.steady_mean),
                _steady_amp(r),
                floq,
                "; ".join(r.verdicts),
            )
        )
    return Table(header=header, rows=tuple(rows))


def _short_verdict(verdict: str) -> str:
    """Return a verdict in a few words, for the terminal."""
    if verdict.startswith("grows without bound"):
        return "unstable: grows without bound"
    if verdict.startswith("steady swing exceeds"):
        return "steady swing > lmax" + verdict[verdict.find(" (") :].replace("max - min = ", "")
    if verdict.startswith("pressure goes negative"):
        return "P < 0 in each cycle"
    if verdict.startswith("bounded periodic"):
        return "bounded, within the model"
    return verdict


def _pcts(score: DefinitionScore) -> str:
    return ", ".join(
        f"case {n} {e * 100:+.1f} %"
        for n, e in zip(score.cases, score.relative_errors, strict=True)
    )


def fit_notes(evidence: dict[str, FitEvidence]) -> tuple[str, ...]:
    """Return, per resonance, one paragraph saying how much of the amplitude match is a fit.

    Parameters
    ----------
    evidence : dict
        Resonance -> `pamdyn.paper.fit_evidence` of it.

    Returns
    -------
    tuple of str
        One paragraph per resonance: readings searched, the fitted choices, the
        stated reading's error, and the best reading of Eq. (7) as printed.
    """
    out = []
    for res, ev in evidence.items():
        st, pb, pw = ev.stated, ev.printed_best, ev.printed_same_window
        d = pb.definition
        out.append(
            f"{res} resonance, amplitude diff columns are a FIT, not an independent "
            f"validation: the reading ({'; '.join(ev.choices)}) was chosen for this half "
            f"of Table 2 alone, from {ev.searched:,} readings "
            "(scripts/investigate_table2.py), as the best match to the "
            f"{len(st.fit_cases)} printed amplitudes of cases "
            f"{', '.join(map(str, st.fit_cases))}; the window end T = "
            f"{st.definition.window_end:g} tau and the amplitude definition were fitted "
            "too. The match is evidence about how the paper measured. "
            f"Stated reading: rms log error {st.score:.3f} ({_pcts(st)}). "
            f"Eq. (7) as printed (damping 2*eps*mu*x', Eq. 7 forcing) under the same "
            f"window and measure: {pw.score:.3f} ({_pcts(pw)}); best of {ev.searched_here:,} "
            f"readings of Eq. (7) as printed (sigma = {d.sigma:g}, amplitude = "
            f"{d.amplitude_label}): {pb.score:.3f} ({_pcts(pb)})."
        )
    return tuple(out)


def terminal_table(
    results: Sequence[CaseResult], *, evidence: dict[str, FitEvidence] | None = None
) -> str:
    """Return a plain-text Table 2 side by side for the terminal (mm and %).

    Parameters
    ----------
    results : sequence of CaseResult
        From `pamdyn.paper.reproduce_table2`, any resonances.
    evidence : dict, optional
        Resonance -> `pamdyn.paper.fit_evidence`; if given, the footnote says how
        much of the amplitude match is a fit (`fit_notes`).

    Returns
    -------
    str
        The table and its footnotes.
    """
    lines: list[str] = []
    by_res: dict[str, list[CaseResult]] = {}
    for r in results:
        by_res.setdefault(r.resonance, []).append(r)
    for res, rows in by_res.items():
        omega = "Omega = 1" if res == "simple" else "Omega = 2"
        lines.append(f"Table 2, {res} resonance ({omega}); lengths in mm, differences in %")
        lines.append(
            f"numer./MMS amp. = {_amp_label(rows, None)} (Table 2's reading); "
            "steady amp. = (max - min)/2"
        )
        lines.append(
            f"{'case':>4} | {'mean: paper':>11} {'ours':>7} {'diff':>6} | "
            f"{'amp: paper':>10} {'numer.':>7} {'diff':>6} {'MMS-pap':>8} {'MMS-cor':>8} | "
            f"{'steady amp':>11} | verdict"
        )
        for r in rows:
            lines.append(
                f"{r.case.number:>4} | {_mm(r.reported_mean):>11} {_mm(r.transient_mean):>7} "
                f"{_rel(r.transient_mean, r.reported_mean):>6} | "
                f"{_mm(r.reported_amplitude):>10} {_mm(r.transient_amplitude, 3):>7} "
                f"{_rel(r.transient_amplitude, r.reported_amplitude):>6} "
                f"{_mm(r.mms_paper_amplitude, 3):>8} {_mm(r.mms_offset_amplitude, 3):>8} | "
                f"{_steady_amp(r, short=True):>11} | "
                f"{'; '.join(_short_verdict(v) for v in r.verdicts)}"
            )
        lines.append("")
    lines.append(
        "ours/numer.: Eq. (7) integrated under pamdyn's reading of how Table 2 was measured "
        "(see report); MMS-pap/MMS-cor: multiple scales with the paper's and the corrected "
        "forcing, same reading; steady amp: exact periodic steady state of Eq. (7) as printed "
        "(the motion settles on it only where the verdict is not 'unstable'; (u): the steady "
        "state exists but is unstable, so no motion reaches it)."
    )
    if evidence:
        lines += ["", *fit_notes(evidence)]
    return "\n".join(lines)


# ----------------------------------------------------------- the whole report
def _definition_items(defn: TransientDefinition) -> tuple[str, ...]:
    return (
        "forcing: Eq. (7) as printed"
        if defn.forcing == "eq7"
        else "forcing: Eq. (7) without the parametric action on the static offset "
        "(what the paper's multiple-scales treatment keeps)",
        f"damping term: {defn.damping}*dx/dtau",
        f"detuning: sigma = {defn.sigma:g}",
        "initial state: at rest at the mean position eps*f1"
        if defn.initial == "equilibrium"
        else "initial state: at rest at x = 0",
        f"amplitude: {defn.describe().split('amplitude = ')[1]}",
        "mean: time average over the same stretch",
    )


def _pct_range(values: Sequence[float]) -> str:
    lo, hi = min(values) * 100, max(values) * 100
    return f"{lo:+.0f} %" if round(lo) == round(hi) else f"{lo:+.0f} to {hi:+.0f} %"


def _worst(values: Sequence[float]) -> float:
    return max(abs(v) for v in values) * 100


def _findings(
    simple: Sequence[CaseResult],
    principal: Sequence[CaseResult],
    definitions: dict[str, TransientDefinition],
    evidence: dict[str, FitEvidence] | None,
) -> tuple[str, ...]:
    """Return the 'findings in brief', every number computed from the results given."""
    import math

    from pamdyn.paper import case_oscillator

    fit: tuple[int, ...] = (1, 2, 4, 5)
    if evidence:
        fit = next(iter(evidence.values())).stated.fit_cases
    names = ", ".join(map(str, fit[:-1])) + f" and {fit[-1]}" if len(fit) > 1 else str(fit)
    out: list[str] = []

    def rel(ours: float | None, theirs: float) -> float | None:
        return None if ours is None or theirs == 0 else ours / theirs - 1.0

    def fitted(rows: Sequence[CaseResult], attr: str) -> list[float]:
        vals = [rel(getattr(r, attr), r.reported_amplitude) for r in rows if r.case.number in fit]
        return [v for v in vals if v is not None]

    means = [
        abs(r.static_mean / r.reported_mean - 1.0)
        for r in (*simple, *principal)
        if r.case.number in fit
    ]
    if means:
        out.append(
            f"Means: the mean position eps*f1 with m = 6 kg reproduces every printed mean of "
            f"cases {names} within {max(means) * 100:.1f} % at both resonances (not fitted)."
        )
    for res, rows in (("simple", simple), ("principal", principal)):
        if not rows:
            continue
        d = definitions[res]
        osc = case_oscillator(rows[0].case, res)  # type: ignore[arg-type]
        cycles = d.window_end / (2 * math.pi / float(osc.Omega))
        seconds = d.window_end / float(osc.omega0)
        printed = ", ".join(
            f"{r.reported_amplitude * 1e3:.2f}" for r in rows if r.case.number in fit
        )
        num = fitted(rows, "transient_amplitude")
        text = (
            f"{res.capitalize()}-resonance amplitudes ({printed} mm): the stated reading "
            f"({d.amplitude_label}, i.e. {cycles:.1f} excitation periods or {seconds:.2f} s; "
            f"damping {d.damping}*x'; "
            + ("Eq. (7) forcing" if d.forcing == "eq7" else "no parametric action on eps*f1")
            + f") reproduces them within {_worst(num):.1f} %, but it was fitted to them"
        )
        if evidence and res in evidence:
            ev = evidence[res]
            pb = ev.printed_best
            errs = [
                float(e) for n, e in zip(pb.cases, pb.relative_errors, strict=True) if n in fit
            ]
            text += (
                f" (chosen from {ev.searched:,} readings). The best reading of Eq. (7) as "
                f"printed misses them by up to {_worst(errs):.0f} % (rms log error "
                f"{pb.score:.3f} against {ev.stated.score:.3f})"
            )
        out.append(text + ".")
        if res == "simple":
            steady = [
                r.steady_amplitude
                for r in rows
                if r.steady_amplitude is not None and r.floquet_stable is not False
            ]
            none = [str(r.case.number) for r in rows if r.floquet_stable is False]
            oscs = [case_oscillator(r.case, "simple") for r in rows]
            ratios = [float(o.eps * o.mu) for o in oscs]
            if steady:
                out.append(
                    "These are not steady amplitudes: Eq. (7) as printed (damping ratios "
                    f"eps*mu = {min(ratios):g}-{max(ratios):g}) has exact steady amplitudes "
                    f"of {min(steady) * 1e3:.0f}-{max(steady) * 1e3:.0f} mm at exact resonance"
                    + (
                        f"; case {', '.join(none)} has none (Floquet-unstable: the motion "
                        "grows without bound)."
                        if none
                        else "."
                    )
                )
            mp = fitted(rows, "mms_paper_amplitude")
            agree = [
                abs(r.transient_amplitude / r.mms_offset_amplitude - 1.0)
                for r in rows
                if r.case.number in fit and r.mms_offset_amplitude
            ]
            if mp and agree:
                out.append(
                    "The simple-resonance columns do not come from the paper's multiple "
                    f"scales: its variant (column 'MMS paper') is {_pct_range(mp)} off them, "
                    "while direct integration and the corrected multiple scales agree with "
                    f"each other within {max(agree) * 100:.1f} %."
                )
        else:
            by = {r.case.number: r for r in rows}
            if 1 in by and 4 in by:
                raise_ = []
                for n in (4, 1):
                    o = case_oscillator(by[n].case, res)  # type: ignore[arg-type]
                    f2, p1, off = float(o.f2), float(o.p1), float(o.static_offset)
                    raise_.append(abs(f2 - p1 * off) / abs(f2) - 1.0)
                out.append(
                    "Eq. (7) also contains the parametric action on the offset "
                    "(eps*p1*eps*f1 sin(Omega tau)), which the paper's forcing drops: it raises "
                    f"the Omega-forcing of case 4 by {raise_[0] * 100:.0f} % but that of case 1 "
                    f"by only {raise_[1] * 100:.0f} %."
                )
            mp = fitted(rows, "mms_paper_amplitude")
            if mp:
                out.append(
                    "The paper's own multiple-scales variant (column 'MMS paper') matches "
                    f"the principal-resonance amplitudes within {_worst(mp):.1f} %, so these "
                    "columns most likely come from its Eq. (14), not from a numerical "
                    "solution of Eq. (7)."
                )
            unstable = [r for r in rows if r.floquet_stable is False]
            if unstable:
                rates = ", ".join(
                    f"{r.case.number} ({r.floquet_growth_rate:+.3f} 1/s)"
                    for r in unstable
                    if r.floquet_growth_rate is not None
                )
                out.append(
                    "At Omega = 2 the trivial state is Floquet-unstable for cases "
                    f"{rates}: these motions grow without bound, so Table 2's "
                    "principal-resonance amplitudes describe only an early transient (Fig. 4 "
                    "notes when the growth becomes visible)."
                )
    for r3 in (r for r in simple if r.case.pressure_goes_negative):
        p3 = next((r for r in principal if r.case.number == r3.case.number), None)
        unst = [r.resonance for r in (r3, p3) if r is not None and r.floquet_stable is False]
        misses = [
            v
            for v in (
                rel(r3.transient_amplitude, r3.reported_amplitude),
                None if p3 is None else rel(p3.transient_amplitude, p3.reported_amplitude),
            )
            if v is not None
        ]
        out.append(
            f"Case {r3.case.number} (P0 = {r3.case.P0 / 1e3:g} kPa > Pm = "
            f"{r3.case.Pm / 1e3:g} kPa) drives the gauge pressure down to "
            f"{(r3.case.Pm - r3.case.P0) / 1e3:g} kPa, outside the model"
            + (f", and is unstable at {' and '.join(unst)} resonance" if unst else "")
            + f". The stated readings miss its amplitudes by {_pct_range(misses)}, and its "
            f"simple-resonance mean ({r3.reported_mean * 1e3:.2f} mm) lies "
            f"{(1 - r3.reported_mean / r3.static_mean) * 100:.0f} % below eps*f1 = "
            f"{r3.static_mean * 1e3:.2f} mm: the mean of a growing motion over a short window "
            "depends on the window, so these numbers cannot be reproduced under any one "
            "reasonable reading."
        )
    return tuple(out)


def reproduction_blocks(
    *,
    simple: Sequence[CaseResult],
    principal: Sequence[CaseResult],
    definitions: dict[str, TransientDefinition],
    scores: dict[str, DefinitionScore | None],
    family_scores: dict[str, dict[str, float]],
    figures: Sequence[Image],
    errata: Sequence[Erratum],
    unavailable: Sequence[str],
    files: Sequence[str],
    elapsed_s: float | None,
    table1: Table1 | None = None,
    evidence: dict[str, FitEvidence] | None = None,
) -> list[Block]:
    """Return the blocks of the reproduction report (see `pamdyn.reproduce`).

    Parameters
    ----------
    simple, principal : sequence of CaseResult
        `pamdyn.paper.reproduce_table2` at each resonance.
    definitions : dict
        Resonance -> the definition stated for its Table 2 columns.
    scores : dict
        Resonance -> the score of that definition (or None if not scored).
    family_scores : dict
        Resonance -> {family label: best score of that family}.
    figures : sequence of Image
        The figures, in report order.
    errata : sequence of Erratum
        The errata summary (package data).
    unavailable : sequence of str
        Analyses that could not be run, with the reason.
    files : sequence of str
        The files written (relative names).
    elapsed_s : float or None
        Wall time of the run in s (None: not known yet).
    table1 : Table1, optional
        Table 1 of the paper, printed as used.
    evidence : dict, optional
        Resonance -> `pamdyn.paper.fit_evidence`: how much of the match was fitted
        (printed under each table and used in the findings).

    Returns
    -------
    list of Block
        Render with `render_markdown` or `render_html`.
    """
    blocks: list[Block] = [
        Heading(text="pamdyn reproduction of Kalita & Dwivedy, Table 2 and Figs. 3-4", level=1),
        Paragraph(
            text=(
                "This report puts the paper's Table 2 next to pamdyn's numbers for both "
                "resonance conditions and all five cases: direct integration of Eq. (7), the "
                "exact periodic steady state (harmonic balance), and first-order multiple "
                "scales in the paper's variant and in the offset-corrected one. It then adds "
                "what the paper does not show: the Floquet stability of each case, a verdict "
                "in plain words, and a stability map of the Table 1 system. "
                "Relative differences are ours/paper - 1."
            )
        ),
        Heading(text="Findings in brief"),
        Paragraph(
            text=(
                "Every number in this list is computed by this run. The amplitude "
                "readings were fitted to the printed numbers (see the note under each "
                "table); the means were not."
            )
        ),
        Bullets(items=_findings(simple, principal, definitions, evidence)),
    ]
    if table1 is not None:
        blocks += [
            Heading(text="Table 1 as used (package data)"),
            Table(
                header=("parameter", "printed", "SI value", "note"),
                rows=tuple(
                    (e.symbol, e.printed, f"{e.si:g} {e.si_unit}".strip(), e.note)
                    for e in table1.entries
                ),
            ),
        ]
    for res, rows in (("simple", simple), ("principal", principal)):
        omega = "1" if res == "simple" else "2"
        defn = definitions[res]
        score = scores.get(res)
        blocks += [
            Heading(text=f"Table 2, {res} resonance (Omega = {omega}, sigma = 0)"),
            table2_table(rows, defn),
            Paragraph(
                text=(
                    "'ours' and 'numerical' are direct integration of Eq. (7) under the "
                    "definition below; the MMS columns use the same definition; 'steady' is "
                    "the exact periodic steady state of Eq. (7) as printed (damping "
                    "2*eps*mu), which exists for every case but attracts the motion only "
                    "where Floquet says stable."
                )
            ),
            *(
                [Paragraph(text=note) for note in fit_notes({res: evidence[res]})]
                if evidence and res in evidence
                else []
            ),
            Heading(text=f"Definition that reproduces the {res}-resonance columns", level=3),
            Bullets(items=_definition_items(defn)),
        ]
        if score is not None:
            errs = ", ".join(
                f"case {n}: {e * 100:+.1f} %"
                for n, e in zip(score.cases, score.relative_errors, strict=True)
            )
            blocks.append(
                Paragraph(
                    text=(
                        f"Evidence: rms log error {score.score:.4f} over cases "
                        f"{', '.join(map(str, score.fit_cases))} (amplitudes {errs})."
                    )
                )
            )
        fam = family_scores.get(res, {})
        if fam:
            blocks.append(
                Paragraph(
                    text="Best rms log error of each family of definitions (reduced grid "
                    "searched at run time; the full search is scripts/investigate_table2.py): "
                    + "; ".join(f"{k}: {v:.3f}" for k, v in fam.items())
                    + "."
                )
            )
    blocks += [
        Heading(text="Figures 3 and 4"),
        Paragraph(
            text=(
                "Time response and phase portrait of cases 1 and 2, numerical (Eq. 7 as "
                "printed, damping 2*eps*mu, from the static position) against the "
                "multiple-scales reconstructions, titled after the paper's figures. The grey "
                "band is the stretch over which Table 2 was measured "
                f"({definitions['simple'].window_end:g} tau at Omega = 1, "
                f"{definitions['principal'].window_end:g} tau at Omega = 2); at Omega = 1 "
                f"the Table 2 reading uses damping {definitions['simple'].damping}*x' "
                "instead, so within the band the curves here differ from the motion that "
                "reproduces the table. The numerical curve is drawn solid and thick, the "
                "MMS curves dashed and thin on top of it."
            )
        ),
        *figures,
        Heading(text="Errata (selection)"),
        Paragraph(
            text=(
                "The entries that matter for this reproduction, with their numbers in the "
                "full errata list (docs/errata.md in the pamdyn repository: E1-E9 the model, "
                "M1-M12 the multiple scales, F1-F3 the instability regions, T1-T7 Table 2). "
                "Entries not listed here (typesetting, and most of M and F) do not change "
                "any number of this report."
            )
        ),
        Table(
            header=("id", "where", "what"),
            rows=tuple((e.id, e.where, e.summary) for e in errata),
        ),
        Heading(text="Not available in this run"),
        Bullets(items=tuple(unavailable) if unavailable else ("nothing: every analysis ran",)),
        Heading(text="Files"),
        Bullets(items=tuple(files)),
    ]
    if elapsed_s is not None:
        blocks.append(Paragraph(text=f"Computed in {elapsed_s:.1f} s."))
    return blocks
