"""Run every docstring example in the package, so the documentation cannot rot."""

import doctest
import importlib
import pkgutil

import pytest

import pamdyn

MODULES = sorted(info.name for info in pkgutil.walk_packages(pamdyn.__path__, prefix="pamdyn."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"


def test_import_pamdyn_loads_no_heavy_dependency():
    # `import pamdyn` must stay fast: SciPy, SymPy, matplotlib, numba, pint, xarray and
    # dask load only when a function needs them. Checked in a fresh interpreter.
    import subprocess
    import sys

    code = (
        "import sys, pamdyn; heavy = [m for m in ('scipy', 'sympy', 'matplotlib', 'numba', "
        "'pint', 'xarray', 'dask', 'typer') if m in sys.modules]; print(','.join(heavy))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_every_public_name_resolves():
    # __all__ is the contract of the package: each name must be importable.
    missing = [name for name in pamdyn.__all__ if not hasattr(pamdyn, name)]
    assert missing == []
