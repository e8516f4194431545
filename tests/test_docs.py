"""The documentation is complete and current.

1. Every public name (listed in a module's ``__all__``) has a numpydoc docstring: a summary
   line; for a function or method, a ``Parameters`` section naming every parameter and a
   ``Returns``/``Yields`` section unless it returns None; for a class, every field or
   constructor parameter under ``Parameters`` or ``Attributes`` and a docstring on every
   public method and property; for a constant, a ``#:`` comment (or a string) at its
   assignment.
2. The validation page lists exactly the checks that ``scripts/make_validation_page.py``
   runs now, and every check passes (slow: it reruns them all).
3. The documentation site builds with ``mkdocs build --strict`` (slow; skipped if MkDocs is
   not installed, or if ``PAMDYN_DOCS_BUILT=1`` says that CI has just built it).
"""

from __future__ import annotations

import dataclasses
import enum
import importlib
import importlib.util
import inspect
import os
import pathlib
import pkgutil
import re
import subprocess
import sys
import typing

import pytest

import pamdyn

ROOT = pathlib.Path(__file__).resolve().parents[1]
MODULES = sorted(
    info.name
    for info in pkgutil.walk_packages(pamdyn.__path__, prefix="pamdyn.")
    if not info.name.rsplit(".", 1)[-1].startswith("_")
)
SECTION = re.compile(r"^(\w[\w ]*)\n-{3,}\s*$", re.M)


def _public_names() -> list[tuple[str, str]]:
    out: set[tuple[str, str]] = set()
    for modname in ["pamdyn", *MODULES]:
        module = importlib.import_module(modname)
        for name in getattr(module, "__all__", ()):
            if name.startswith("__"):
                continue
            obj = inspect.unwrap(getattr(module, name))
            home = getattr(obj, "__module__", None) if _documentable(obj) else None
            # Document each object once, where it is defined (re-exports share the check).
            out.add((home if home and home.startswith("pamdyn") else modname, name))
    return sorted(out)


def _documentable(obj: object) -> bool:
    return inspect.isclass(obj) or inspect.isfunction(obj)


def _sections(doc: str) -> dict[str, str]:
    doc = inspect.cleandoc(doc)
    heads = list(SECTION.finditer(doc))
    return {
        m[1].strip(): doc[m.end() : heads[i + 1].start() if i + 1 < len(heads) else len(doc)]
        for i, m in enumerate(heads)
    }


def _documented_names(section: str) -> set[str]:
    names: set[str] = set()
    for line in section.splitlines():
        if not line or line[0].isspace():
            continue
        head = line.split(" : ", 1)[0].rstrip(":")
        names |= {n.strip().lstrip("*") for n in head.split(",") if n.strip()}
    return names


def _parameters(fn: typing.Any, *, skip_first: bool) -> list[str]:
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        return []
    params = list(sig.parameters.values())
    if skip_first and params:
        params = params[1:]
    return [p.name for p in params]


def _returns_none(fn: typing.Any) -> bool:
    ann = inspect.signature(fn).return_annotation
    return ann in (None, "None", type(None))


def _function_problems(fn: typing.Any, *, skip_first: bool) -> list[str]:
    doc = inspect.getdoc(fn)
    if not doc:
        return ["no docstring"]
    problems = []
    sections = _sections(doc)
    params = _parameters(fn, skip_first=skip_first)
    if params:
        documented = _documented_names(sections.get("Parameters", ""))
        missing = [p for p in params if p not in documented]
        if missing:
            problems.append(f"parameters not under 'Parameters': {missing}")
    if not _returns_none(fn) and not ({"Returns", "Yields"} & sections.keys()):
        problems.append("no 'Returns' section")
    return problems


def _class_problems(cls: type) -> list[str]:
    doc = inspect.getdoc(cls) if cls.__doc__ else None
    if not doc:
        return ["no docstring"]
    problems = []
    sections = _sections(doc)
    documented = _documented_names(sections.get("Parameters", "")) | _documented_names(
        sections.get("Attributes", "")
    )
    if dataclasses.is_dataclass(cls):
        fields = [f.name for f in dataclasses.fields(cls) if not f.name.startswith("_")]
    elif issubclass(cls, (Exception, enum.Enum)) or cls.__init__ is object.__init__:
        fields = []
    else:
        fields = _parameters(cls.__init__, skip_first=True)
        fields = [f for f in fields if f not in ("args", "kwargs")]
    missing = [f for f in fields if f not in documented]
    if missing:
        problems.append(f"fields not under 'Parameters'/'Attributes': {missing}")
    for name, member in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(member, property):
            if not member.__doc__:
                problems.append(f"property {name}: no docstring")
        elif isinstance(member, (staticmethod, classmethod)) or inspect.isfunction(member):
            fn = member.__func__ if isinstance(member, (staticmethod, classmethod)) else member
            skip = not isinstance(member, staticmethod)
            problems += [f"{name}: {p}" for p in _function_problems(fn, skip_first=skip)]
    return problems


def _constant_documented(modname: str, name: str) -> bool:
    # A constant cannot carry a docstring: look for "#:" before its assignment, or a
    # string literal right after it, in the module that assigns it.  A constant that the
    # module re-exports from a private module (``from pamdyn._x import NAME as NAME``) is
    # documented by a "#:" comment before that import line.
    candidates = [importlib.import_module(modname)]
    for info in pkgutil.walk_packages(pamdyn.__path__, prefix="pamdyn."):
        if info.name.startswith(modname + "."):
            candidates.append(importlib.import_module(info.name))
    n = re.escape(name)
    pattern = re.compile(rf"^{n}\s*(:[^=]*)?=|^from [\w.]+ import {n} as {n}$", re.M)
    for mod in candidates:
        try:
            src = inspect.getsource(mod)
        except (OSError, TypeError):
            continue
        for m in pattern.finditer(src):
            before = src[: m.start()].rstrip("\n").rsplit("\n", 1)[-1]
            after = src[m.end() :]
            stmt_end = after.find("\n\n")
            tail = after[stmt_end:].lstrip("\n") if stmt_end >= 0 else ""
            if before.lstrip().startswith("#:") or tail.startswith(('"""', 'r"""')):
                return True
    return False


#: Public names whose docstrings were incomplete when this test was written (reported to
#: the owners). Each is an xfail(strict=True): completing the docstring makes the test
#: XPASS, which fails, so the name must then be removed from this set. New names are
#: checked strictly.  Empty now: every public name is complete; add a name here only
#: with a note to its owner.
KNOWN_INCOMPLETE: frozenset[str] = frozenset()


def _param(module: str, name: str):
    marks = ()
    if f"{module}.{name}" in KNOWN_INCOMPLETE:
        marks = (pytest.mark.xfail(strict=True, reason="docstring known incomplete"),)
    return pytest.param(module, name, id=f"{module}.{name}", marks=marks)


PUBLIC = [_param(m, n) for m, n in _public_names()]


def test_known_incomplete_names_are_public_names():
    # A name that moved (its home module changed) or was removed would otherwise stay
    # listed forever without being checked.
    stale = KNOWN_INCOMPLETE - {f"{m}.{n}" for m, n in _public_names()}
    assert not stale, f"not public names (moved or removed?): {sorted(stale)}"


@pytest.mark.parametrize(("module", "name"), PUBLIC)
def test_public_name_has_numpydoc_docstring(module, name):
    obj = inspect.unwrap(getattr(importlib.import_module(module), name))
    if inspect.isclass(obj):
        problems = _class_problems(obj)
    elif inspect.isfunction(obj):
        problems = _function_problems(obj, skip_first=False)
    else:
        problems = [] if _constant_documented(module, name) else ["constant without '#:' doc"]
    assert not problems, f"{module}.{name}: " + "; ".join(problems)


def test_every_module_has_a_docstring():
    missing = [m for m in ["pamdyn", *MODULES] if not importlib.import_module(m).__doc__]
    assert not missing


def _load_validation_script():
    spec = importlib.util.spec_from_file_location(
        "make_validation_page", ROOT / "scripts" / "make_validation_page.py"
    )
    assert spec
    assert spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_validation_page_is_current_and_every_check_passes(recwarn):
    script = _load_validation_script()
    rows = script.run_checks()
    failed = [r.what for r in rows if not r.passed]
    assert not failed, f"validation checks failed: {failed}"
    page = (ROOT / "docs" / "validation.md").read_text(encoding="utf-8")
    assert script.check_names(page) == script.check_names(script.render(rows)), (
        "docs/validation.md is out of date: run python scripts/make_validation_page.py"
    )


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("mkdocs") is None, reason="mkdocs not installed")
@pytest.mark.skipif(
    os.environ.get("PAMDYN_DOCS_BUILT") == "1", reason="CI built the docs already (.ci/run)"
)
def test_docs_build_strict(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert out.returncode == 0, out.stderr[-4000:]
