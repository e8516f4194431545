"""MkDocs hooks: run the code of the executable pages at build time and embed their output.

Every fenced block whose info string is exactly ``python`` on a page listed in
`EXECUTED_PAGES` is executed, in order, in one namespace per page (like a notebook),
with the working directory set to a temporary folder.  What a block prints is shown
under it, and every matplotlib figure it leaves open is saved as a PNG, added to the
site as a generated file and shown under the block.  A block that raises stops the
build, so no snippet in these pages can rot.  Blocks tagged ``python no-exec`` are shown
but not run (the tag is stripped).
"""

from __future__ import annotations

import contextlib
import io
import logging
import os
import pathlib
import posixpath
import re
import tempfile
import time
import traceback
import warnings
from typing import Any

log = logging.getLogger("mkdocs.hooks.pamdyn")

EXECUTED_PAGES = ("tutorial.md", "index.md", "howto/new-muscle-law.md")
FENCE = re.compile(r"^```(?P<info>[^\n]*)\n(?P<code>.*?)^```[ \t]*$", re.M | re.S)

#: page -> list of (block index, output text, [figure src_uri]) in block order.
_RESULTS: dict[str, list[tuple[str, list[str]]]] = {}


def _run_page(docs_dir: pathlib.Path, page: str) -> list[tuple[str, list[str], list[bytes]]]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    source = (docs_dir / page).read_text(encoding="utf-8")
    stem = page.removesuffix(".md").replace("/", "-")
    namespace: dict[str, Any] = {"__name__": "__main__"}
    out: list[tuple[str, list[str], list[bytes]]] = []
    here = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        try:
            for n, m in enumerate(
                b for b in FENCE.finditer(source) if b["info"].strip() == "python"
            ):
                buf = io.StringIO()
                start = time.perf_counter()
                with (
                    contextlib.redirect_stdout(buf),
                    contextlib.redirect_stderr(buf),
                    warnings.catch_warnings(),
                ):
                    warnings.simplefilter("always")
                    warnings.showwarning = lambda msg, cat, *a, **k: print(
                        f"{cat.__name__}: {msg}"
                    )
                    try:
                        exec(compile(m["code"], f"{page}[block {n + 1}]", "exec"), namespace)
                    except Exception as exc:
                        tb = traceback.format_exc()
                        raise RuntimeError(
                            f"docs: code block {n + 1} of {page} failed:\n{m['code']}\n{tb}"
                        ) from exc
                names: list[str] = []
                images: list[bytes] = []
                for k, num in enumerate(plt.get_fignums()):
                    fig = plt.figure(num)
                    png = io.BytesIO()
                    fig.savefig(png, format="png", dpi=90)
                    plt.close(fig)
                    names.append(f"figures/{stem}-{n + 1}-{k + 1}.png")
                    images.append(png.getvalue())
                log.info("%s block %d: %.1f s", page, n + 1, time.perf_counter() - start)
                out.append((buf.getvalue(), names, images))
        finally:
            os.chdir(here)
    return out


PYGMENTS_CSS = "css/pygments.css"


def on_config(config: Any) -> Any:
    """Add the syntax-highlighting style sheet (generated in `on_files`)."""
    config["extra_css"].append(PYGMENTS_CSS)
    return config


def on_files(files: Any, config: Any) -> Any:
    """Execute the pages' code and register the figures as generated files."""
    from mkdocs.structure.files import File
    from pygments.formatters import HtmlFormatter

    css = HtmlFormatter(style="default").get_style_defs(".highlight")
    files.append(File.generated(config, PYGMENTS_CSS, content=css))

    docs_dir = pathlib.Path(config["docs_dir"])
    _RESULTS.clear()
    for page in EXECUTED_PAGES:
        if not (docs_dir / page).exists():
            continue
        results = _run_page(docs_dir, page)
        _RESULTS[page] = [(text, names) for text, names, _ in results]
        for _, names, images in results:
            for name, data in zip(names, images, strict=True):
                files.append(File.generated(config, name, content=data))
    return files


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    """Insert each executed block's printed output and figures under it."""
    src = page.file.src_uri
    if src not in _RESULTS:
        return markdown.replace("```python no-exec\n", "```python\n")
    results = iter(_RESULTS[src])
    here = posixpath.dirname(src)

    def insert(m: re.Match[str]) -> str:
        if m["info"].strip() != "python":
            return m[0]
        text, names = next(results)
        extra = ""
        if text.strip():
            extra += "\n\n```text\n" + text.rstrip() + "\n```"
        for name in names:
            extra += f"\n\n![figure]({posixpath.relpath(name, here or '.')})"
        return m[0] + extra

    return FENCE.sub(insert, markdown).replace("```python no-exec\n", "```python\n")


RST_ROLE = re.compile(r":(?:math|meth|func|class|attr|mod|obj|data):(?=<code>)")


def on_page_content(html: str, page: Any, config: Any, files: Any) -> str:
    """Tidy reStructuredText leftovers of the docstrings (roles, ``.. math::``).

    The docstrings are numpydoc with Sphinx roles; mkdocstrings renders their content
    as code, so the role names are dropped and LaTeX is shown as source.
    """
    html = RST_ROLE.sub("", html)
    return html.replace("<p>.. math::</p>\n", "")
