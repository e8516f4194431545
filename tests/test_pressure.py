"""Tests of the harmonic pressure input, Eq. (4) of the paper."""

import math

import numpy as np
import pytest

from pamdyn import HarmonicPressure, ModelValidityWarning


def test_from_hz_converts_to_angular_frequency():
    # Source: definition, omega = 2 pi f.
    p = HarmonicPressure.from_hz(mean=30e3, amplitude=7e3, frequency_hz=6.4)
    assert p.angular_frequency == pytest.approx(2 * math.pi * 6.4, rel=1e-15)
    assert p.frequency_hz == pytest.approx(6.4, rel=1e-15)
    assert p.period == pytest.approx(1 / 6.4, rel=1e-15)


def test_pressure_is_eq4():
    # Source: Eq. (4), P = Pm + P0 sin(Omega t), at quarter and half periods.
    p = HarmonicPressure(mean=30e3, amplitude=7e3, angular_frequency=2.0)
    t = np.array([0.0, math.pi / 4, math.pi / 2])
    np.testing.assert_allclose(p(t), [30e3, 37e3, 30e3], rtol=1e-12, atol=1e-9)


def test_negative_pressure_is_flagged():
    with pytest.warns(ModelValidityWarning, match="P0 exceeds the mean pressure"):
        p = HarmonicPressure(mean=30e3, amplitude=70e3, angular_frequency=40.0)
    assert p.goes_negative


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"amplitude": -1.0}, r"`amplitude` must be >= 0 Pa; got -1.0"),
        ({"angular_frequency": 0.0}, r"`angular_frequency` must be > 0 rad/s; got 0.0"),
        ({"angular_frequency": -3.0}, r"`angular_frequency` must be > 0 rad/s; got -3.0"),
        ({"mean": float("nan")}, r"`mean` must be a finite number Pa; got nan"),
        (
            {"amplitude": np.array([1.0, np.inf])},
            r"`amplitude` must be a finite number Pa; got inf",
        ),
    ],
)
def test_invalid_pressure_is_rejected(kwargs, match):
    base = {"mean": 30e3, "amplitude": 7e3, "angular_frequency": 40.0}
    with pytest.raises(ValueError, match=match):
        HarmonicPressure(**(base | kwargs))


def test_non_positive_frequency_in_hz_is_rejected():
    with pytest.raises(ValueError, match=r"`frequency_hz` must be > 0 Hz; got -6.4"):
        HarmonicPressure.from_hz(mean=30e3, amplitude=7e3, frequency_hz=-6.4)
