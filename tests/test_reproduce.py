"""Tests of the `pamdyn reproduce` runner, the report builders and the Fig. 3-4 plots.

The runner is run once, at reduced sizes (short long-run, small stability map, short
figures), into a temporary folder.  Reference values: the file layout the issue asks
for; the paper's Table 2 (via the package data); the closed-form resonant amplitude of
a damped linear oscillator for the steady-state column.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np
import pytest

from pamdyn import paper, report, reproduce

EXPECTED_FILES = {
    "table2.csv",
    "table2.md",
    "figure3.png",
    "figure3.svg",
    "figure4.png",
    "figure4.svg",
    "stability_map.png",
    "stability_map.svg",
    "report.md",
    "report.html",
}


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> tuple[reproduce.ReproductionResult, list]:
    mp = pytest.MonkeyPatch()
    mp.setattr(reproduce, "LONG_RUN_PERIODS", 40)
    mp.setattr(reproduce, "FIGURE_PERIODS", {"simple": 6, "principal": 8})
    mp.setattr(reproduce, "MAP_FREQUENCIES_HZ", np.linspace(2.0, 14.0, 25))
    mp.setattr(reproduce, "MAP_P0_PA", np.linspace(0.0, 70e3, 8))
    mp.setattr(reproduce, "SCORE_WINDOW_ENDS", (9.0, 22.0))
    calls: list[tuple[str, float]] = []
    out = tmp_path_factory.mktemp("reproduce") / "out"
    try:
        result = reproduce.run_reproduction(out, progress=lambda d, f: calls.append((d, f)))
    finally:
        mp.undo()
    return result, calls


def test_writes_every_file(run: tuple[reproduce.ReproductionResult, list]) -> None:
    result, _ = run
    assert {p.name for p in result.files} == EXPECTED_FILES
    assert all(p.exists() and p.stat().st_size > 0 for p in result.files)


def test_progress_runs_from_0_to_1_in_order(
    run: tuple[reproduce.ReproductionResult, list],
) -> None:
    _, calls = run
    fractions = [f for _, f in calls]
    assert fractions[0] == 0.0
    assert fractions[-1] == 1.0
    assert fractions == sorted(fractions)


def test_returns_elapsed_time_and_both_resonances(
    run: tuple[reproduce.ReproductionResult, list],
) -> None:
    result, _ = run
    assert result.elapsed_s > 0
    assert [r.resonance for r in result.results] == ["simple"] * 5 + ["principal"] * 5
    assert "simple resonance" in result.table
    assert "principal resonance" in result.table


def test_csv_has_ten_rows_with_units_in_headers(
    run: tuple[reproduce.ReproductionResult, list],
) -> None:
    result, _ = run
    lines = [
        ln
        for ln in (result.out_dir / "table2.csv").read_text().splitlines()
        if not ln.startswith("#")
    ]
    rows = list(csv.DictReader(lines))
    assert len(rows) == 10
    assert float(rows[0]["paper amplitude [mm]"]) == pytest.approx(3.70)
    assert "numerical amplitude [mm]" in rows[0]
    assert "Floquet growth rate [1/s]" in rows[0]


def test_html_report_is_self_contained(run: tuple[reproduce.ReproductionResult, list]) -> None:
    result, _ = run
    text = (result.out_dir / "report.html").read_text()
    assert text.count("data:image/png;base64,") == 3
    assert "http://" not in text
    assert "https://" not in text
    assert "Errata" in text


def test_markdown_report_links_the_figures(
    run: tuple[reproduce.ReproductionResult, list],
) -> None:
    result, _ = run
    text = (result.out_dir / "report.md").read_text()
    for name in ("figure3.png", "figure4.png", "stability_map.png"):
        assert f"]({name})" in text
    assert "Definition that reproduces the simple-resonance columns" in text


def test_steady_column_matches_the_resonant_closed_form(
    run: tuple[reproduce.ReproductionResult, list],
) -> None:
    # closed form at Omega = 1: a damped oscillator with forcing eps*(f2 - p1*eps*f1) sin(tau)
    # (Eq. 7's parametric term acting on the offset) has amplitude |F|/(2*eps*mu); first order
    result, _ = run
    row = result.results[0]
    osc = paper.case_oscillator(row.case, "simple")
    e = float(osc.eps)
    F = e * float(osc.f2) - e * float(osc.p1) * float(osc.static_offset)
    if row.steady_amplitude is None:
        pytest.skip("pamdyn.steady not available")
    assert row.steady_amplitude == pytest.approx(abs(F) / (2 * e * float(osc.mu)), rel=0.02)


def test_missing_dependency_is_marked_not_available(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pamdyn.floquet", None)  # import now raises ImportError
    rows = paper.reproduce_table2(
        "principal", cases=(paper.load_paper().case(1),), long_periods=20, long_window=5
    )
    assert rows[0].floquet_stable is None
    assert rows[0].floquet_growth_rate is None
    assert any("Floquet" in why for why in rows[0].unavailable)
    table = report.table2_table(rows)
    assert "n/a" in table.rows[0]


def test_report_renderers_escape_and_embed() -> None:
    blocks = [
        report.Heading(text="A <b> & `code`", level=2),
        report.Table(header=("x [mm]",), rows=(("1|2",),)),
        report.Image(filename="f.png", data=b"\x89PNG", mime="image/png", caption="cap"),
    ]
    html = report.render_html(blocks, title="t")
    md = report.render_markdown(blocks)
    assert "&lt;b&gt; &amp; <code>code</code>" in html
    assert "data:image/png;base64,iVBORw==" in html
    assert "| 1\\|2 |" in md
    assert "![cap](f.png)" in md


def test_paper_figure_smoke(tmp_path: Path) -> None:
    import matplotlib.pyplot as plt

    from pamdyn import simulate
    from pamdyn.plotting.paper import FigurePanel, plot_case_markers, plot_paper_figure

    osc = paper.case_oscillator(paper.load_paper().case(1), "simple")
    r = simulate(osc, periods=3, samples_per_period=16)
    fig = plot_paper_figure(
        [FigurePanel(label="case 1", numerical=r, mms=(("same", r),), note="n")], title="T"
    )
    assert len(fig.axes) == 2
    assert fig.get_suptitle() == "T"
    ax = plot_case_markers([("1s", 6.4, 7.0, True), ("1p", 12.7, 7.0, False)])
    assert len(ax.collections) == 2
    fig.savefig(tmp_path / "f.png")
    plt.close("all")


@pytest.mark.parametrize(
    ("x_mm", "expected"),
    [
        ((10.0, 50.0, -30.0), "plotted swing max - min = 80 mm > lmax = 74 mm"),
        ((10.0, 50.0, -20.0), ""),  # 70 mm: within the length
    ],
)
def test_figure_panel_notes_a_swing_beyond_lmax(x_mm: tuple[float, ...], expected: str) -> None:
    # the swing is max - min of the plotted x; lmax = 74 mm is Table 1's value
    note = reproduce._swing_note(np.array(x_mm) * 1e-3, 0.074)
    assert note.startswith(expected)
    assert bool(note) == bool(expected)


def test_paper_figure_needs_a_panel() -> None:
    from pamdyn.plotting.paper import plot_paper_figure

    with pytest.raises(ValueError, match="panels"):
        plot_paper_figure([], title="T")
