"""`pamdyn reproduce`: Table 2 and Figs. 3-4 of [1]_ side by side, and what the paper lacks.

`run_reproduction` computes the study of `pamdyn.paper` and writes into one folder:

- ``table2.csv`` and ``table2.md``: Table 2 side by side (paper, numerical, exact
  steady state, MMS paper and corrected variants, relative differences, Floquet, verdicts);
- ``figure3.png/.svg`` and ``figure4.png/.svg``: time response (numerical against MMS)
  and phase portrait of cases 1 and 2, titled after the paper's figures;
- ``stability_map.png/.svg``: Floquet stability of the Table 1 system over excitation
  frequency × P0, with the five cases marked;
- ``report.md`` and ``report.html`` (self-contained, figures embedded).

This module is shell, not core: it writes files and draws figures.  It prints
nothing; it reports progress through the optional callback and returns the
terminal table and the elapsed time in a `ReproductionResult`.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Tables 1-2, Figs. 3-4.
"""

from __future__ import annotations

import io
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pamdyn import paper
from pamdyn._validate import ModelValidityWarning

__all__ = ["DEFAULT_OUT_DIR", "FIGURE_PERIODS", "ReproductionResult", "run_reproduction"]

#: Where `run_reproduction` writes when no folder is given (relative to the working directory).
DEFAULT_OUT_DIR = Path("pamdyn-output")
#: Length of the time responses of Figs. 3-4, in excitation periods.
FIGURE_PERIODS = {"simple": 40, "principal": 80}
#: Grid of the stability map: frequencies (Hz) × P0 (Pa).
MAP_FREQUENCIES_HZ = np.linspace(0.5, 14.0, 271)
MAP_P0_PA = np.linspace(0.0, 76e3, 153)  # a little above case 3 (70 kPa), for its marker
#: Resolution of the PNG figures (dots per inch), kept low so the HTML report stays small.
FIGURE_DPI = 90
#: Length of the long direct integration of each case, in excitation periods.
LONG_RUN_PERIODS = paper.LONG_RUN_PERIODS
#: Window ends (tau) of the small definition search shown in the report.
SCORE_WINDOW_ENDS = tuple(np.arange(4.0, 40.01, 1.0).tolist())

Progress = Callable[[str, float], None]


@dataclass(frozen=True, slots=True, kw_only=True)
class ReproductionResult:
    """What `run_reproduction` computed and wrote.

    Attributes
    ----------
    out_dir : Path
        The folder written.
    files : tuple of Path
        Every file written, in order.
    results : tuple of CaseResult
        Simple-resonance rows then principal-resonance rows (`pamdyn.paper.CaseResult`).
    table : str
        The side-by-side Table 2 as plain text, for the terminal.
    unavailable : tuple of str
        Analyses that could not be run, with the reason (also in the report).
    elapsed_s : float
        Wall time of the run in s.
    """

    out_dir: Path
    files: tuple[Path, ...]
    results: tuple[paper.CaseResult, ...]
    table: str
    unavailable: tuple[str, ...]
    elapsed_s: float


@dataclass(frozen=True, slots=True, kw_only=True)
class _Row:
    """One member of a batched time response (t [s], tau, x [m], v [m/s])."""

    t: Any
    tau: Any
    x: Any
    v: Any


def _swing_note(x_m: Any, lmax_m: float) -> str:
    """Return a panel note if the plotted swing ``max - min`` of `x_m` (m) exceeds `lmax_m`."""
    x = np.asarray(x_m, dtype=np.float64)
    swing = float(np.max(x) - np.min(x))
    if swing <= lmax_m:
        return ""
    return (
        f"plotted swing max - min = {swing * 1e3:.0f} mm > lmax = {lmax_m * 1e3:.0f} mm: "
        "outside the muscle's range"
    )


def _growth_note(rate_per_s: float | None, turnaround_s: float) -> str:
    """Return the panel note of a Floquet-unstable case (growth rate 1/s, turnaround s)."""
    if rate_per_s is None or rate_per_s <= 0:
        return ""
    when = (
        f"the swing shrinks until t = {turnaround_s:.0f} s, then grows"
        if np.isfinite(turnaround_s)
        else "the growth is not yet visible after the periods integrated"
    )
    return (
        f"trivial state Floquet-unstable (growth rate {rate_per_s:+.3f} 1/s): "
        f"from the static position {when} without bound"
    )


def _figure_panels(
    resonance: paper.Resonance,
    cases: tuple[int, ...],
    results: tuple[paper.CaseResult, ...] = (),
) -> tuple[list[Any], list[str]]:
    """Return the FigurePanel rows of Fig. 3 or 4 and the analyses that were missing.

    `results` (the Table 2 rows) supply the Floquet growth rate of each case; a panel of
    an unstable case says when its growth becomes visible.
    """
    from pamdyn.plotting.paper import FigurePanel
    from pamdyn.simulate import simulate

    data = paper.load_paper()
    panels: list[Any] = []
    missing: list[str] = []
    chosen = [data.case(number) for number in cases]
    batch = paper._stack([paper.case_oscillator(c, resonance) for c in chosen])
    both = simulate(
        batch, periods=FIGURE_PERIODS[resonance], samples_per_period=32, rtol=1e-9, atol=1e-10
    )
    rates = {r.case.number: r.floquet_growth_rate for r in results if r.resonance == resonance}
    unstable = [i for i, c in enumerate(chosen) if (rates.get(c.number) or 0.0) > 0]
    turnaround = np.full(len(chosen), np.nan)
    if unstable:
        turnaround = np.broadcast_to(paper.swing_turnaround(batch), (len(chosen),))
    for i, case in enumerate(chosen):
        osc = paper.case_oscillator(case, resonance)
        t_row = both.t[i] if np.ndim(both.t) > 1 else both.t
        num = _Row(t=t_row, tau=both.tau, x=both.x[i], v=both.v[i])
        mms: list[tuple[str, Any]] = []
        note = ""
        try:
            from pamdyn.mms import mms_response

            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ModelValidityWarning)
                for variant, label in (
                    ("paper", "MMS, paper's variant"),
                    ("offset", "MMS, corrected"),
                ):
                    mms.append(
                        (label, mms_response(osc, resonance, variant=variant, tau=both.tau))
                    )
        except Exception as exc:  # MMS missing or failing: draw the rest, say so
            note = f"MMS not available: {type(exc).__name__}"
            missing.append(f"Figs. 3-4 MMS curves: {type(exc).__name__}: {exc}")
        swing = _swing_note(num.x, data.table1.si("lmax"))
        growth = (
            _growth_note(rates.get(case.number), float(turnaround[i])) if i in unstable else ""
        )
        note = "; ".join(n for n in (note, swing, growth) if n)
        label = (
            f"k = {case.stiffness / 1e3:g} kN/m, P0 = {case.P0 / 1e3:g} kPa, "
            f"Pm = {case.Pm / 1e3:g} kPa (case {case.number})"
        )
        window_s = paper.paper_definition(resonance).window_end / float(osc.omega0)
        panels.append(
            FigurePanel(label=label, numerical=num, mms=tuple(mms), note=note, window_s=window_s)
        )
    return panels, missing


def _stability_map(results: tuple[paper.CaseResult, ...]) -> tuple[Any, str | None]:
    """Return the stability-map figure (or None) and why it is missing (or None)."""
    import matplotlib.pyplot as plt

    try:
        from pamdyn.charts import stability_chart
        from pamdyn.plotting.stability import plot_stability_chart
    except ImportError as exc:
        return None, f"stability map: pamdyn.charts not available ({exc})"
    from pamdyn.plotting.paper import plot_case_markers

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ModelValidityWarning)
            chart = stability_chart(
                paper.case_system(paper.load_paper().case(1)),
                x=("frequency", MAP_FREQUENCIES_HZ),
                y=("amplitude", MAP_P0_PA),
                mean=30e3,
            )
        fig, ax = plt.subplots(figsize=(10, 5.5), layout="constrained")
        plot_stability_chart(chart, ax=ax, rasterized=True)
    except Exception as exc:
        return None, f"stability map failed: {type(exc).__name__}: {exc}"
    points = [
        (
            f"{r.case.number}{'s' if r.resonance == 'simple' else 'p'}",
            r.frequency_hz,
            r.case.P0 / 1e3,
            r.floquet_stable,
        )
        for r in results
    ]
    _mark_negative_pressure(ax, paper.load_paper().case(1).Pm / 1e3)
    plot_case_markers(points, ax=ax)
    ax.set_title(
        "Stability of the trivial state, Table 1 system (k = 12 N/mm, Pm = 30 kPa, mu = 0.02)",
        fontsize="small",
        pad=14,
    )
    return fig, None


def _mark_negative_pressure(ax: Any, pm_kpa: float) -> None:
    """Hatch the region P0 > Pm of a frequency × P0 (kPa) map and label it."""
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    top = max(y1, pm_kpa)
    ax.axhspan(pm_kpa, top, facecolor="none", edgecolor="0.25", hatch="//", lw=0.0, zorder=3)
    ax.axhline(pm_kpa, color="0.25", lw=0.8, ls="--", zorder=3)
    ax.text(
        x0 + 0.01 * (x1 - x0),
        pm_kpa + 0.01 * (top - y0),
        "P0 > Pm: pressure goes negative (model extrapolated)",
        fontsize="x-small",
        va="bottom",
        ha="left",
        zorder=4,
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "alpha": 0.85, "lw": 0},
    )
    ax.set_ylim(y0, top)


def _palette_png(png: bytes, colors: int = 96) -> bytes:
    """Return `png` as a palette PNG of `colors` colours (smaller), or unchanged without PIL."""
    try:
        from PIL import Image as PILImage
    except ImportError:  # pragma: no cover - Pillow comes with matplotlib
        return png
    im = PILImage.open(io.BytesIO(png)).convert("RGB")
    buf = io.BytesIO()
    im.quantize(colors=colors, method=PILImage.Quantize.MEDIANCUT).save(
        buf, format="PNG", optimize=True
    )
    small = buf.getvalue()
    return small if len(small) < len(png) else png


def _save(
    fig: Any, out: Path, stem: str, files: list[Path], *, palette: bool = False
) -> tuple[bytes, str]:
    """Write PNG and SVG of `fig`; return the PNG bytes for embedding.

    With `palette` the PNG is stored with a reduced palette (line figures: the
    dense phase portraits otherwise make PNGs of about 1 MB).
    """
    import matplotlib.pyplot as plt

    from pamdyn.io import write_bytes, write_figure

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=FIGURE_DPI)
    png = _palette_png(buf.getvalue()) if palette else buf.getvalue()
    files.append(write_bytes(out / f"{stem}.png", png))
    files.append(write_figure(out / f"{stem}.svg", fig))
    plt.close(fig)
    return png, f"{stem}.png"


def _family_scores(resonance: paper.Resonance) -> dict[str, float]:
    """Best score of each (forcing, damping) family on a small grid (seconds, not minutes)."""
    grid = paper.definition_grid(
        initials=("equilibrium",),
        f2_signs=("derived",),
        window_ends=SCORE_WINDOW_ENDS,
        measures=("half-range", "mean-minus-min", "max-deviation"),
    )
    scores = paper.search_definitions(resonance, grid, samples_per_period=128)
    out: dict[str, float] = {}
    for s in scores:
        d = s.definition
        key = f"{'Eq. (7)' if d.forcing == 'eq7' else 'uncoupled'}, {d.damping}"
        out.setdefault(key, s.score)
    return out


def run_reproduction(
    out_dir: str | Path = DEFAULT_OUT_DIR, *, progress: Progress | None = None
) -> ReproductionResult:
    """Reproduce Table 2 and Figs. 3-4 of [1]_ and write tables, figures and a report.

    Parameters
    ----------
    out_dir : str or Path, optional
        Folder to write into (created if needed); default ``./pamdyn-output``.
    progress : callable, optional
        Called as ``progress(description, fraction)`` with fraction in [0, 1] as the
        run advances.

    Returns
    -------
    ReproductionResult
        Files written, the rows of Table 2 side by side, the terminal table,
        the analyses that were not available, and the elapsed time in s.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    from pamdyn import report
    from pamdyn.io import write_csv, write_text
    from pamdyn.plotting.paper import plot_paper_figure

    t0 = time.perf_counter()

    def step(text: str, fraction: float) -> None:
        if progress is not None:
            progress(text, fraction)

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = paper.load_paper()
    files: list[Path] = []
    missing: list[str] = []

    step("Table 2, simple resonance (Omega = 1)", 0.0)
    simple = paper.reproduce_table2("simple", long_periods=LONG_RUN_PERIODS)
    step("Table 2, principal parametric resonance (Omega = 2)", 0.25)
    principal = paper.reproduce_table2("principal", long_periods=LONG_RUN_PERIODS)
    results = simple + principal
    for r in results:
        for why in r.unavailable:
            if why not in missing:
                missing.append(why)

    step("scoring the definitions of Table 2", 0.45)
    family: dict[str, dict[str, float]] = {res: _family_scores(res) for res in paper.RESONANCES}
    definitions: dict[str, paper.TransientDefinition] = {
        res: paper.paper_definition(res) for res in paper.RESONANCES
    }
    evidence: dict[str, paper.FitEvidence] = {
        res: paper.fit_evidence(res) for res in paper.RESONANCES
    }
    scores: dict[str, paper.DefinitionScore | None] = {
        res: evidence[res].stated for res in paper.RESONANCES
    }

    step("Figures 3 and 4", 0.6)
    images: list[report.Image] = []
    for fig_spec, res in zip(data.figures, paper.RESONANCES, strict=True):
        panels, fig_missing = _figure_panels(res, fig_spec.cases, results)
        missing += [w for w in fig_missing if w not in missing]
        fig = plot_paper_figure(panels, title=f"{fig_spec.title} (pamdyn)")
        stem = "figure3" if fig_spec.key == "fig3" else "figure4"
        png, name = _save(fig, out, stem, files, palette=True)
        images.append(
            report.Image(
                filename=name,
                data=png,
                mime="image/png",
                caption=f"{fig_spec.title}: {fig_spec.panels}",
            )
        )

    step("stability map (frequency x P0)", 0.75)
    fig, why_map = _stability_map(results)
    if fig is None:
        assert why_map is not None
        missing.append(why_map)
    else:
        png, name = _save(fig, out, "stability_map", files)
        images.append(
            report.Image(
                filename=name,
                data=png,
                mime="image/png",
                caption=(
                    "Floquet stability map of the Table 1 system (colour: growth rate, 1/s). "
                    "Markers: the Table 2 cases at Omega = 1 (s) and Omega = 2 (p), white if "
                    "the case's own trivial state is stable, red if unstable (cases 2, 4, 5 "
                    "differ from Table 1 in Pm, k or mu, so their colour is their own); "
                    "cases at the same point are concentric rings, the first named outermost"
                ),
            )
        )

    step("writing tables and report", 0.9)
    cols = report.table2_columns(results)
    files.append(
        write_csv(
            out / "table2.csv",
            {k: np.asarray(v, dtype=object) for k, v in cols.items()},
            comments=(
                "Table 2 of Kalita & Dwivedy side by side with pamdyn (lengths in mm; rel. diff "
                "= ours/paper - 1; n/a = not available).",
                f"numerical (simple): {definitions['simple'].describe()}",
                f"numerical (principal): {definitions['principal'].describe()}",
                *report.fit_notes(evidence),
                "numerical/MMS amplitude columns: Table 2's reading above "
                f"(simple: {definitions['simple'].amplitude_label}; principal: "
                f"{definitions['principal'].amplitude_label}); steady and long-run "
                "amplitudes are (max - min)/2, as everywhere else in pamdyn.",
                "steady mean/amplitude: the exact periodic steady state of Eq. (7); where "
                "'Floquet stable' is False it exists but is unstable, so no motion reaches it.",
                f"long-run growth per window: amplitude over the last {paper.LONG_RUN_WINDOW} "
                f"of {LONG_RUN_PERIODS} excitation periods / over the {paper.LONG_RUN_WINDOW} "
                "before, from the static position; it can be below 1 for a Floquet-unstable "
                "case because the decaying free motion still dominates then (the growth shows "
                "later: see the note in Fig. 4).",
            ),
        )
    )
    md_tables = report.render_markdown(
        [
            report.Heading(text="Table 2 side by side", level=1),
            report.Heading(text="Simple resonance (Omega = 1)"),
            report.table2_table(simple),
            report.Heading(text="Principal parametric resonance (Omega = 2)"),
            report.table2_table(principal),
        ]
    )
    files.append(write_text(out / "table2.md", md_tables))
    names = [p.name for p in files] + ["report.md", "report.html"]
    elapsed = time.perf_counter() - t0
    blocks = report.reproduction_blocks(
        simple=simple,
        principal=principal,
        definitions=definitions,
        scores=scores,
        family_scores=family,
        evidence=evidence,
        figures=images,
        errata=data.errata,
        unavailable=missing,
        files=names,
        elapsed_s=elapsed,
        table1=data.table1,
    )
    files.append(write_text(out / "report.md", report.render_markdown(blocks)))
    files.append(
        write_text(
            out / "report.html",
            report.render_html(blocks, title="pamdyn: reproduction of Kalita & Dwivedy"),
        )
    )
    elapsed = time.perf_counter() - t0
    step("done", 1.0)
    return ReproductionResult(
        out_dir=out,
        files=tuple(files),
        results=results,
        table=report.terminal_table(results, evidence=evidence),
        unavailable=tuple(missing),
        elapsed_s=elapsed,
    )
