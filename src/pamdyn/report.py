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
    from pamdyn.paper import CaseResult, DefinitionScore, Erratum, Table1, TransientDefinition

__all__ = [
    "Bullets",
    "Heading",
    "Image",
    "Paragraph",
    "Table",
    "render_html",
    "render_markdown",
    "reproduction_blocks",
    "table2_columns",
    "table2_table",
    "terminal_table",
]


@dataclass(frozen=True, slots=True, kw_only=True)
class Heading:
    """A section heading (level 1-4)."""

    text: str
    level: int = 2


@dataclass(frozen=True, slots=True, kw_only=True)
class Paragraph:
    """A paragraph of plain text (``code`` spans in backticks are kept)."""

    text: str


@dataclass(frozen=True, slots=True, kw_only=True)
class Bullets:
    """A bulleted list."""

    items: tuple[str, ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class Table:
    """A table of strings; the header carries the units."""

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class Image:
    """A figure: a file name (for Markdown), its bytes and type (for HTML), a caption."""

    filename: str
    data: bytes
    mime: str
    caption: str


Block: TypeAlias = Heading | Paragraph | Bullets | Table | Image


# ------------------------------------------------------------------ renderers
def render_markdown(blocks: Sequence[Block]) -> str:
    """Return the blocks as GitHub-flavoured Markdown (figures linked by file name)."""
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
    """Return the blocks as one self-contained HTML page (figures embedded as base64)."""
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


def table2_table(results: Sequence[CaseResult]) -> Table:
    """Return the side-by-side Table 2 of one resonance as a report `Table` (mm, %)."""
    header = (
        "case",
        "paper mean [mm]",
        "ours [mm]",
        "diff [%]",
        "paper amp. [mm]",
        "numerical [mm]",
        "diff [%]",
        "MMS paper [mm]",
        "diff [%]",
        "MMS corrected [mm]",
        "diff [%]",
        "steady mean [mm]",
        "steady amp. [mm]",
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
                _mm(r.steady_amplitude, 1 if (r.steady_amplitude or 0) > 0.01 else 3),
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


def terminal_table(results: Sequence[CaseResult]) -> str:
    """Return a plain-text Table 2 side by side for the terminal (mm and %)."""
    lines: list[str] = []
    by_res: dict[str, list[CaseResult]] = {}
    for r in results:
        by_res.setdefault(r.resonance, []).append(r)
    for res, rows in by_res.items():
        omega = "Omega = 1" if res == "simple" else "Omega = 2"
        lines.append(f"Table 2, {res} resonance ({omega}); lengths in mm, differences in %")
        lines.append(
            f"{'case':>4} | {'mean: paper':>11} {'ours':>7} {'diff':>6} | "
            f"{'amp: paper':>10} {'numer.':>7} {'diff':>6} {'MMS-pap':>8} {'MMS-cor':>8} | "
            f"{'steady amp':>10} | verdict"
        )
        for r in rows:
            lines.append(
                f"{r.case.number:>4} | {_mm(r.reported_mean):>11} {_mm(r.transient_mean):>7} "
                f"{_rel(r.transient_mean, r.reported_mean):>6} | "
                f"{_mm(r.reported_amplitude):>10} {_mm(r.transient_amplitude, 3):>7} "
                f"{_rel(r.transient_amplitude, r.reported_amplitude):>6} "
                f"{_mm(r.mms_paper_amplitude, 3):>8} {_mm(r.mms_offset_amplitude, 3):>8} | "
                f"{_mm(r.steady_amplitude, 1 if (r.steady_amplitude or 0) > 0.01 else 3):>10} | "
                f"{'; '.join(_short_verdict(v) for v in r.verdicts)}"
            )
        lines.append("")
    lines.append(
        "ours/numer.: Eq. (7) integrated under pamdyn's reading of how Table 2 was measured "
        "(see report); MMS-pap/MMS-cor: multiple scales with the paper's and the corrected "
        "forcing, same reading; steady amp: exact periodic steady state of Eq. (7) as printed "
        "(the motion settles on it only where the verdict is not 'unstable')."
    )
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
        Bullets(
            items=(
                "Means: the mean position eps*f1 with m = 6 kg reproduces every printed mean "
                "of cases 1, 2, 4 and 5 within 1 % at both resonances.",
                "Simple-resonance amplitudes (3.70, 3.35, 7.45, 2.83 mm) are not steady "
                "amplitudes: Eq. (7) as printed (damping 2*eps*mu, a damping ratio eps*mu of "
                "0.002, 0.01 in case 5) has steady amplitudes of 48-489 mm at exact "
                "resonance. They are reproduced "
                "(within 5 %) by the first 9 tau (1.4 excitation cycles, about 0.23 s) of the "
                "response from the static position with damping 2*mu*x' instead of "
                "2*eps*mu*x'. The detuning is not determined by the table (sigma = +-1 fit "
                "as well); pamdyn states sigma = 0. Even under that damping the steady "
                "amplitudes would be 24, 22, 49 and 4.8 mm for cases 1, 2, 4, 5, all above the "
                "printed ones: the table holds the start of the motion, not its end.",
                "Principal-resonance amplitudes (0.58, 0.56, 1.01, 0.58 mm) are reproduced "
                "within 1 % by the paper's own multiple-scales forcing (the parametric "
                "terms acting on the motion about the static position only) over the first "
                "22 tau (7 excitation periods). The best reading of Eq. (7) itself misses case "
                "4 by 13 % and case 2 by 7 %: the parametric action on the offset "
                "(eps*p1*eps*f1), which the paper's forcing drops, raises the forcing of "
                "case 4 by 55 % but that of case 1 by only 32 %. The paper's own "
                "multiple-scales variant reproduces these four amplitudes within 1.1 % "
                "(column 'MMS paper'), so these columns come from its Eq. (14), not from a "
                "numerical solution of Eq. (7).",
                "At Omega = 2 the trivial state of cases 1-4 is unstable (Floquet): these "
                "motions grow without bound, so Table 2's principal-resonance amplitudes "
                "describe only an early transient. From the static position the free motion "
                "starts almost exactly on the decaying Floquet direction, which is why the "
                "growth shows only after hundreds of periods.",
                "Case 3 (P0 = 70 kPa > Pm = 30 kPa) drives the gauge pressure down to "
                "-40 kPa, outside the model, and is unstable at both resonances. Its "
                "amplitudes (35.22 and 6.14 mm) are missed by 7-10 % under the definitions "
                "that fit the other cases, and its simple-resonance mean (11.13 mm, 18 % "
                "below eps*f1 = 13.57 mm) by far more: the mean of a growing motion over a "
                "short window depends on the window, so these numbers cannot be "
                "reproduced under any one reasonable definition.",
                "The simple-resonance columns do not come from the paper's multiple scales: "
                "its variant (column 'MMS paper') is 19-34 % below them, while direct "
                "integration and the corrected multiple scales agree with each other "
                "within 2 %.",
            )
        ),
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
            table2_table(rows),
            Paragraph(
                text=(
                    "'ours' and 'numerical' are direct integration of Eq. (7) under the "
                    "definition below; the MMS columns use the same definition; 'steady' is "
                    "the exact periodic steady state of Eq. (7) as printed (damping "
                    "2*eps*mu), which exists for every case but attracts the motion only "
                    "where Floquet says stable."
                )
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
                "band is the stretch over which Table 2 was measured (9 tau at Omega = 1, "
                "22 tau at Omega = 2); at Omega = 1 the Table 2 reading uses damping 2*mu*x' "
                "instead, so within the band the curves here grow a little faster than the "
                "motion that reproduces the table."
            )
        ),
        *figures,
        Heading(text="Errata (summary)"),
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
