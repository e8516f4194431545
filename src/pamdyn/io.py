"""Atomic writes of result files: CSV, JSON, NetCDF and figures (PNG, SVG).

Every writer writes into a temporary file in the destination directory and then
renames it over the destination with `os.replace`, which is atomic on POSIX and
Windows.  An interrupted run therefore leaves either the previous file or no file
-- never a half-written file under the final name.  Temporary files are named
``.<name>.<random>.tmp`` and removed if the writer fails.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "atomic_path",
    "to_jsonable",
    "write_bytes",
    "write_csv",
    "write_figure",
    "write_json",
    "write_netcdf",
    "write_text",
]


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to `path`; on success, move it onto `path`.

    Parameters
    ----------
    path : str or Path
        The final destination.  Its directory must exist.

    Yields
    ------
    Path
        A temporary file in the same directory, to be written by the caller.

    Notes
    -----
    The temporary file is flushed to disk (``fsync``) before `os.replace`, so
    that after a crash the destination holds either the old or the new content.
    If the body raises, the temporary file is removed and `path` is untouched.
    """
    dest = Path(path)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    # mkstemp makes the file private (0600); give it the permissions of a normal new file
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, dest)
        _fsync_directory(dest.parent)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def _fsync_directory(directory: Path) -> None:
    """Flush the rename to disk where the platform allows it (POSIX); best effort."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:  # pragma: no cover - e.g. Windows cannot open a directory
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover - some file systems refuse
        pass
    finally:
        os.close(fd)


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write `data` to `path` atomically and return the path.

    Parameters
    ----------
    path : str or Path
        The destination; its directory must exist.  An existing file is replaced.
    data : bytes
        The complete file content.

    Returns
    -------
    Path
        `path`, as a `Path`.
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path: str | Path, text: str) -> Path:
    """Write UTF-8 `text` to `path` atomically and return the path.

    Parameters
    ----------
    path : str or Path
        The destination; its directory must exist.  An existing file is replaced.
    text : str
        The complete file content, encoded as UTF-8 (no newline translation).

    Returns
    -------
    Path
        `path`, as a `Path`.
    """
    return write_bytes(path, text.encode("utf-8"))


def to_jsonable(value: Any) -> Any:
    """Return `value` with numpy scalars/arrays and paths turned into JSON types.

    Non-finite floats become None (JSON has no NaN).

    Parameters
    ----------
    value : object
        A mapping (keys are turned into str), sequence, set, numpy array or scalar,
        Python number, bool, str, `Path` or None, nested to any depth.

    Returns
    -------
    object
        The same structure built only of dict, list, str, int, float, bool and
        None, ready for `json.dumps`.

    Raises
    ------
    TypeError
        If `value` contains an object of any other type.
    """
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, str | bool) or value is None:
        return value
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        f = float(value)
        return f if math.isfinite(f) else None
    if isinstance(value, np.ndarray):
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, Sequence | set | frozenset):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.bool_):
        return bool(value)
    raise TypeError(f"cannot write {type(value).__name__} to JSON: {value!r}")


def write_json(path: str | Path, data: Any) -> Path:
    """Write `data` as indented JSON to `path` atomically (see `to_jsonable`).

    Parameters
    ----------
    path : str or Path
        The destination; its directory must exist.  An existing file is replaced.
    data : object
        Anything `to_jsonable` accepts; non-finite floats are written as ``null``.

    Returns
    -------
    Path
        `path`, as a `Path`.

    Raises
    ------
    TypeError
        If `data` contains a value that has no JSON form (see `to_jsonable`).
    """
    text = json.dumps(to_jsonable(data), indent=2, ensure_ascii=False, allow_nan=False)
    return write_text(path, text + "\n")


def write_csv(
    path: str | Path,
    columns: Mapping[str, ArrayLike],
    *,
    comments: Sequence[str] = (),
) -> Path:
    """Write equal-length columns to a CSV file atomically.

    Parameters
    ----------
    path : str or Path
        Destination.
    columns : mapping of str to array_like
        Column header (with its unit, e.g. ``"x [mm]"``) -> 1-d values.
    comments : sequence of str, optional
        Lines written first, each prefixed with ``# `` (readers such as
        ``numpy.loadtxt`` and ``pandas.read_csv(comment="#")`` skip them).

    Returns
    -------
    Path
        `path`.

    Raises
    ------
    ValueError
        If the columns are not 1-d or differ in length.
    """
    arrays = {name: np.asarray(col).reshape(-1) for name, col in columns.items()}
    lengths = {a.size for a in arrays.values()}
    if len(lengths) > 1:
        raise ValueError(f"CSV columns must have equal lengths; got {sorted(lengths)}.")
    buf = io.StringIO()
    for line in comments:
        buf.write(f"# {line}\n")
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(list(arrays))
    for row in zip(*arrays.values(), strict=True):
        writer.writerow([_cell(v) for v in row])
    return write_text(path, buf.getvalue())


def _cell(value: Any) -> str:
    if isinstance(value, float | np.floating):
        return repr(float(value))
    return str(value)


def write_netcdf(path: str | Path, dataset: Any) -> Path:
    """Write an `xarray.Dataset` (or DataArray) to a NetCDF file atomically.

    NetCDF-4 (HDF5) through the h5netcdf engine when its HDF5 backend (h5py)
    is installed, otherwise classic NetCDF-3 through SciPy; xarray, netCDF4
    and the NetCDF tools read both.  Boolean variables are stored as 0/1 bytes
    with xarray's ``dtype: bool`` attribute, so they read back as booleans.

    Parameters
    ----------
    path : str or Path
        The destination; its directory must exist.  An existing file is replaced.
    dataset : xarray.Dataset or xarray.DataArray
        The data to write, through its ``to_netcdf`` method.

    Returns
    -------
    Path
        `path`.
    """
    import importlib.util

    engine = "h5netcdf" if importlib.util.find_spec("h5py") is not None else "scipy"
    with atomic_path(path) as tmp:
        dataset.to_netcdf(tmp, engine=engine)
    return Path(path)


def write_figure(path: str | Path, figure: Any, **savefig: Any) -> Path:
    """Save a matplotlib figure atomically; the format follows the suffix (.png, .svg).

    Parameters
    ----------
    path : str or Path
        The destination; its directory must exist.  Its suffix (``.png``,
        ``.svg``, ``.pdf``, ...) names the format; no suffix means PNG.
    figure : matplotlib.figure.Figure
        The figure to save.
    **savefig
        Passed on to `matplotlib.figure.Figure.savefig` (e.g. ``dpi=150``).

    Returns
    -------
    Path
        `path`, as a `Path`.
    """
    dest = Path(path)
    fmt = dest.suffix.lstrip(".").lower() or "png"
    with atomic_path(dest) as tmp:
        figure.savefig(tmp, format=fmt, **savefig)
    return dest


def write_with(path: str | Path, writer: Callable[[IO[bytes]], None]) -> Path:
    """Call ``writer(fh)`` on a binary handle to a temporary file, then move it onto `path`."""
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        writer(fh)
    return Path(path)
