"""Tests of the quadratic-pressure muscle force law, Eq. (2) of the paper."""

import numpy as np
import pytest

from pamdyn import QuadraticPressureMuscle


def test_from_paper_constants_are_table1_in_si():
    # Source: Table 1 of the paper, converted by hand (1 kPa = 1e3 Pa, 74 mm = 0.074 m).
    m = QuadraticPressureMuscle.from_paper()
    assert (m.c1, m.c2, m.c3, m.d1, m.d2, m.lmax) == (
        -234.25,
        1.96e-3,
        -3.0e-9,
        -100.0,
        1.0e-3,
        0.074,
    )


def test_force_is_eq2_at_a_hand_computed_point():
    # Source: Eq. (2) evaluated by hand at P = 30 kPa, x = 10 mm:
    # (c1 + c2 P + c3 P^2) x / lmax + d1 + d2 P = (-234.25 + 58.8 - 2.7) * 0.01/0.074 - 100 + 30
    m = QuadraticPressureMuscle.from_paper()
    expected = (-234.25 + 58.8 - 2.7) * 0.01 / 0.074 - 70.0
    assert m.force(0.01, 30e3) == pytest.approx(expected, rel=1e-14)


def test_force_is_linear_in_displacement_with_stiffness_and_offset():
    # Eq. (2) is affine in x: F = stiffness(P) x + offset(P).
    m = QuadraticPressureMuscle.from_paper()
    P = np.linspace(0.0, 100e3, 7)[:, None]
    x = np.linspace(-0.02, 0.05, 5)[None, :]
    F = np.asarray(m.force(x, P))
    assert F.shape == (7, 5)
    np.testing.assert_allclose(
        F, np.asarray(m.stiffness(P)) * x + np.asarray(m.offset(P)), rtol=1e-13
    )


def test_muscle_softens_the_spring_at_the_papers_pressures():
    # Source: Eq. (2) with Table 1: c1 + c2 P + c3 P^2 < 0 below its smaller root
    # P = (-c2 + sqrt(c2^2 - 4 c1 c3)) / (2 c3) = 157.5 kPa, so on the paper's 0-100 kPa.
    m = QuadraticPressureMuscle.from_paper()
    P = np.linspace(0.0, 100e3, 101)
    assert np.all(np.asarray(m.stiffness(P)) < 0)


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("lmax", 0.0, r"`lmax` must be > 0 m; got 0.0"),
        ("lmax", -0.074, r"`lmax` must be > 0 m; got -0.074"),
        ("c1", float("nan"), r"`c1` must be a finite number N; got nan"),
        ("c3", float("inf"), r"`c3` must be a finite number N/Pa\^2; got inf"),
        ("d2", "abc", r"`d2` must be a finite number"),
    ],
)
def test_invalid_constants_are_rejected_with_the_field_named(field, value, match):
    kwargs = {"c1": -234.25, "c2": 1.96e-3, "c3": -3e-9, "d1": -100.0, "d2": 1e-3, "lmax": 0.074}
    kwargs[field] = value
    with pytest.raises(ValueError, match=match):
        QuadraticPressureMuscle(**kwargs)
