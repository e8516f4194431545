"""Smoke tests of the MMS plots (Agg backend): they draw, label their units and return axes."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from pamdyn import HarmonicPressure, NondimensionalOscillator, PAMSystem, simulate
from pamdyn.mms import frequency_response_mms, mms_response, transition_curves
from pamdyn.plotting.mms import (
    plot_frequency_response_mms,
    plot_mms_comparison,
    plot_transition_curves,
)


def table1(ratio: float) -> NondimensionalOscillator:
    system = PAMSystem.from_paper()
    p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=ratio)
    return NondimensionalOscillator.from_system(system, p)


@pytest.mark.parametrize(("resonance", "ratio"), [("simple", 1.0), ("principal", 2.0)])
def test_plot_mms_comparison(resonance: str, ratio: float) -> None:
    osc = table1(ratio)
    num = simulate(osc, periods=20)
    mms = mms_response(osc, resonance, tau=num.tau)
    ax_t, ax_p = plot_mms_comparison(mms, num)
    assert "[s]" in ax_t.get_xlabel()
    assert "[mm]" in ax_t.get_ylabel()
    assert "[mm/s]" in ax_p.get_ylabel()
    assert len(ax_t.lines) == 2
    np.testing.assert_allclose(ax_t.lines[1].get_ydata(), mms.x * 1e3)
    plt.close("all")


def test_plot_mms_comparison_on_given_axes() -> None:
    fig, axs = plt.subplots(1, 2)
    mms = mms_response(table1(1.0), "simple", periods=5)
    out = plot_mms_comparison(mms, axes=(axs[0], axs[1]))
    assert out[0] is axs[0]
    assert out[1] is axs[1]
    plt.close(fig)


def test_plot_frequency_response_mms() -> None:
    ax = plot_frequency_response_mms(frequency_response_mms(table1(1.0), n_points=51))
    assert "[Hz]" in ax.get_xlabel()
    assert "[mm]" in ax.get_ylabel()
    plt.close("all")


def test_plot_frequency_response_marks_unstable_part() -> None:
    osc = NondimensionalOscillator(eps=0.1, mu=0.01, p1=0.0, p2=0.8, f1=0.0, f2=-0.1, Omega=1.0)
    ax = plot_frequency_response_mms(frequency_response_mms(osc, n_points=51))
    assert len(ax.lines) == 2
    plt.close("all")


def test_plot_transition_curves() -> None:
    system = PAMSystem.from_paper()
    P0 = np.linspace(2e3, 20e3, 5)
    osc = NondimensionalOscillator.from_system(
        system, HarmonicPressure(mean=30e3, amplitude=P0, angular_frequency=80.0)
    )
    ax = plot_transition_curves(
        transition_curves(osc, "principal", 2), P0 / 1e3, parameter_label="P0 [kPa]"
    )
    assert ax.get_ylabel() == "P0 [kPa]"
    assert len(ax.lines) == 1
    plt.close("all")
