"""Sensitivity indices against functions whose indices are known in closed form."""

import numpy as np
import pytest

from pamdyn.sweep.sensitivity import morris_indices, sobol_indices, sweep_sensitivity

PI = np.pi
A, B = 7.0, 0.1


def ishigami(p):
    """Ishigami & Homma (1990): sin x1 + a sin^2 x2 + b x3^4 sin x1 on [-pi, pi]^3."""
    return np.sin(p["x1"]) + A * np.sin(p["x2"]) ** 2 + B * p["x3"] ** 4 * np.sin(p["x1"])


# Analytic variances (Sobol' & Levitan 1999; Saltelli et al. 2008, Sec. 4.9):
V1 = 0.5 * (1 + B * PI**4 / 5) ** 2
V2 = A**2 / 8
V13 = 8 * B**2 * PI**8 / 225
V = V1 + V2 + V13  # = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2
S1_EXACT = {"x1": V1 / V, "x2": V2 / V, "x3": 0.0}
ST_EXACT = {"x1": (V1 + V13) / V, "x2": V2 / V, "x3": V13 / V}
RANGES = {name: (-PI, PI) for name in ("x1", "x2", "x3")}

# N = 4096 base points (20480 evaluations): the 95 % bootstrap half-widths are 0.03-0.05,
# so an absolute tolerance of 0.02 is about half a confidence interval.
TOL = 0.02


@pytest.fixture(scope="module")
def ishigami_sobol():
    return sobol_indices(ishigami, RANGES, n=4096, seed=1)


def test_ishigami_constants_match_the_literature():
    # the usual quoted values: S1 = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437
    assert S1_EXACT["x1"] == pytest.approx(0.3139, abs=5e-5)
    assert ST_EXACT["x3"] == pytest.approx(0.2437, abs=5e-5)


@pytest.mark.parametrize("name", ["x1", "x2", "x3"])
@pytest.mark.parametrize("index", ["S1", "ST"])
def test_ishigami_sobol_indices(ishigami_sobol, name, index):
    exact = (S1_EXACT if index == "S1" else ST_EXACT)[name]
    assert ishigami_sobol[index][name] == pytest.approx(exact, abs=TOL)
    # and the exact value lies inside the reported confidence interval
    assert abs(ishigami_sobol[index][name] - exact) <= ishigami_sobol[f"{index}_conf"][name]


def test_ishigami_ranking(ishigami_sobol):
    assert ishigami_sobol.ranking() == ("x1", "x2", "x3")  # ST: 0.558 > 0.442 > 0.244
    assert ishigami_sobol.n_evaluations == 4096 * (3 + 2)


def test_morris_on_a_linear_function_is_exact():
    # f = 2a - 3b + 0c: every elementary effect per unit normalised range is the slope
    # times the range, so mu* = (2 * 1, 3 * 2, 0) and sigma = 0 exactly
    r = morris_indices(
        lambda p: 2 * p["a"] - 3 * p["b"] + 0 * p["c"],
        {"a": (0.0, 1.0), "b": (1.0, 3.0), "c": (0.0, 5.0)},
        trajectories=16,
    )
    np.testing.assert_allclose(r.indices["mu_star"], [2.0, 6.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(r.indices["mu"], [2.0, -6.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(r.indices["sigma"], 0.0, atol=1e-12)
    assert r.ranking() == ("b", "a", "c")


def test_sobol_rejects_non_power_of_two():
    with pytest.raises(ValueError, match="power of 2"):
        sobol_indices(ishigami, RANGES, n=1000)


def test_non_finite_output_is_refused_with_the_place():
    with pytest.raises(ValueError, match="not finite at"):
        sobol_indices(lambda p: np.where(p["x"] > 0, 1.0, np.nan), {"x": (-1.0, 1.0)}, n=64)


# ------------------------------------------------------------ through the sweep engine
def test_static_offset_does_not_depend_on_the_frequency_ratio():
    # eps f1 L = (mg - d1 - d2 Pm) / K: the frequency ratio does not enter, so its
    # total index is exactly 0, and d1 and Pm carry all the variance
    r = sweep_sensitivity(
        {"d1": (-120.0, -80.0), "Pm": (2e4, 4e4), "frequency_ratio": (0.5, 2.5)},
        "static_offset",
        n=256,
    )
    assert r["ST"]["frequency_ratio"] == 0.0
    assert r["S1"]["frequency_ratio"] == 0.0
    assert r.units == "m"
    assert set(r.ranking()[:2]) == {"d1", "Pm"}


def test_morris_on_the_offset_is_the_derivative_times_the_range():
    # only d1 varies (with a dummy): d(offset)/d(d1) = -1/K, K = 12000 - 2407.43... N/m at
    # the Table 1 point (muscle stiffness from Eq. 2), so mu* = 40 N / K exactly
    K = 12e3 + (-234.25 + 1.96e-3 * 3e4 - 3e-9 * (3e4**2 + 0.5 * 7e3**2)) / 0.074
    r = sweep_sensitivity(
        {"d1": (-120.0, -80.0), "frequency_ratio": (0.5, 2.5)},
        "static_offset",
        method="morris",
        n=8,
    )
    assert r["mu_star"]["d1"] == pytest.approx(40.0 / K, rel=1e-10)
    assert r["mu"]["d1"] == pytest.approx(-40.0 / K, rel=1e-10)
    assert r["mu_star"]["frequency_ratio"] == 0.0


def test_sensitivity_result_to_xarray():
    r = morris_indices(lambda p: p["a"], {"a": (0.0, 2.0)}, trajectories=4, units="m")
    ds = r.to_xarray()
    assert list(ds["parameter"].values) == ["a"]
    assert ds["mu_star"].attrs["units"] == "m"
    assert float(ds["upper"][0]) == 2.0


def test_unknown_variable_is_refused():
    with pytest.raises(ValueError, match="unknown output variable 'swing'"):
        sweep_sensitivity({"Pm": (2e4, 4e4)}, "swing")


def test_to_xarray_gives_every_range_its_unit():
    # d1 is a force (N) and the frequency ratio a pure number: Eq. (2) and Eq. (7)
    r = sweep_sensitivity(
        {"d1": (-120.0, -80.0), "frequency_ratio": (0.5, 2.5)},
        "static_offset",
        method="morris",
        n=4,
    )
    ds = r.to_xarray()
    assert list(ds["parameter_units"].values) == ["N", "1"]
    for bound in ("lower", "upper"):
        assert ds[bound].attrs["units_coordinate"] == "parameter_units"
    assert ds["mu_star"].attrs["units"] == "m"


@pytest.mark.parametrize(("given", "expected"), [(None, ["1", "1"]), ({"a": "Pa"}, ["Pa", "1"])])
def test_generic_indices_store_the_units_they_are_given(given, expected):
    r = morris_indices(
        lambda p: p["a"] + p["b"],
        {"a": (0.0, 2.0), "b": (0.0, 1.0)},
        trajectories=4,
        parameter_units=given,
    )
    assert list(r.to_xarray()["parameter_units"].values) == expected
