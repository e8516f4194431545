"""Chunk-by-chunk persistence of a sweep: resumable, atomic, with a log.

A sweep whose results go to ``maps.nc`` keeps its work in the directory
``maps.nc.parts/``:

``manifest.json``
    The spec (`SweepSpec.to_dict`), its fingerprint, the number of points and
    chunks, the pamdyn version and the creation time.
``chunk-000012.nc``
    The results of chunk 12 (NetCDF-3 for speed, NetCDF-4 if a value needs it),
    written to a temporary file and moved into place with `os.replace`, so a chunk
    file is either complete or absent -- an interrupted sweep never leaves half a
    chunk.
``log.jsonl``
    One JSON line per event (``created``, ``resumed``, ``written``,
    ``finished``...), appended and flushed to disk.  It is a record for humans and
    tests; the chunk files themselves are the source of truth for resuming.

When every chunk is present the chunks are combined into ``maps.nc``, one
labelled `xarray.Dataset` (see `SweepStore.combine`), also written atomically.
The parts directory is kept: delete it once ``maps.nc`` exists if the space is
needed.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import tempfile
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from pamdyn.sweep.outputs import STATUS_FAILED, STATUS_MEANINGS, get_output
from pamdyn.sweep.spec import PARAMETERS, Grid, SweepSpec

__all__ = [
    "FORMAT",
    "SweepStore",
    "decode_messages",
    "encode_messages",
    "netcdf_engine",
    "open_sweep",
]

#: Identifies the layout of the parts directory (stored in the manifest).
FORMAT = "pamdyn-sweep/1"

_CHUNK = re.compile(r"^chunk-(\d{6,})\.nc$")


@contextlib.contextmanager
def _atomic(path: Path) -> Iterator[Path]:
    """Yield a temporary path next to `path`; on success fsync it and move it onto `path`."""
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def netcdf_engine() -> Literal["h5netcdf", "scipy"]:
    """Return the xarray engine used to write NetCDF files.

    ``"h5netcdf"`` (NetCDF-4) when h5py is installed, else ``"scipy"`` (NetCDF-3
    64-bit offset; SciPy is always there).  Both are read back by `open_sweep`.

    Returns
    -------
    {"h5netcdf", "scipy"}
        The ``engine`` argument for `xarray.Dataset.to_netcdf`.
    """
    import importlib.util

    return "h5netcdf" if importlib.util.find_spec("h5py") is not None else "scipy"


def _chunk_engine(dataset: Any) -> Literal["h5netcdf", "scipy"]:
    """Return the engine for a chunk file: NetCDF-3 (SciPy) unless a value needs NetCDF-4.

    Chunk files are internal; SciPy's NetCDF-3 writer is about 25 times faster than
    h5netcdf for small files, which matters when a chunk takes 0.1 s to compute.
    NetCDF-3 has no 64-bit integers, so a chunk with an int64 value outside the int32
    range is written as NetCDF-4 (the reader tells the formats apart).
    """
    i32 = np.iinfo(np.int32)
    for var in dataset.variables.values():
        a = np.asarray(var.values)
        if a.dtype == np.int64 and a.size and (a.min() < i32.min or a.max() > i32.max):
            return netcdf_engine()
    return "scipy"


def _read_engine(path: Path) -> Literal["h5netcdf", "scipy"]:
    with open(path, "rb") as fh:
        magic = fh.read(4)
    return "scipy" if magic[:3] == b"CDF" else "h5netcdf"


def encode_messages(messages: Any) -> tuple[np.ndarray, list[str]]:
    """Return int32 codes into a table of the unique `messages` and the table (``[0] == ""``).

    Parameters
    ----------
    messages : sequence of str
        One message per point; ``""`` for none.

    Returns
    -------
    codes : ndarray of int32, shape (len(messages),)
        Index of each message in `table`.
    table : list of str
        The distinct messages in order of first appearance, after ``""`` (code 0).
    """
    table = [""]
    index = {"": 0}
    codes = np.empty(len(messages), dtype=np.int32)
    for i, text in enumerate(messages):
        code = index.get(text)
        if code is None:
            code = index[text] = len(table)
            table.append(str(text))
        codes[i] = code
    return codes, table


def open_sweep(path: str | Path) -> Any:
    """Open a sweep's NetCDF file as an `xarray.Dataset`, with ``message`` decoded.

    On disk the per-point messages are stored compactly as ``message_code``
    (int32) with the table of distinct messages in its ``messages`` attribute
    (JSON list; code 0 is the empty message).  This function adds the decoded
    ``message`` variable (str per point); plain `xarray.open_dataset` works too.

    Parameters
    ----------
    path : str or Path
        The file written by `run_sweep`.

    Returns
    -------
    xarray.Dataset
        Loaded into memory (the file is closed).
    """
    import xarray as xr

    p = Path(path)
    with xr.open_dataset(p, engine=_read_engine(p)) as ds:
        loaded = ds.load()
    return decode_messages(loaded)


def decode_messages(dataset: Any) -> Any:
    """Return `dataset` with a ``message`` (str) variable decoded from ``message_code``.

    Parameters
    ----------
    dataset : xarray.Dataset
        A sweep result or chunk: ``message_code`` (integer codes) with the JSON
        list of messages in its ``messages`` attribute.

    Returns
    -------
    xarray.Dataset
        A new dataset with ``message`` (str, the dimensions of
        ``message_code``) added; `dataset` itself if it has no ``message_code``.
    """
    if "message_code" not in dataset:
        return dataset
    table = np.array(json.loads(dataset["message_code"].attrs["messages"]), dtype=object)
    codes = dataset["message_code"].values
    text = table[codes].astype(str)
    return dataset.assign(
        message=(
            dataset["message_code"].dims,
            text,
            {"long_name": "why a point failed or is outside the model's validity"},
        )
    )


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pamdyn")
    except PackageNotFoundError:  # pragma: no cover - source checkout without install
        return "unknown"


def _described(spec: SweepSpec) -> dict[str, Any]:
    """Return `spec.to_dict()`, with a long point list replaced by a pointer to the coordinates."""
    out = spec.to_dict()
    if "points" in out and spec.n_points > 1000:
        out["points"] = {
            "n": spec.n_points,
            "names": list(out["points"]),
            "values": "stored as the coordinates along `point` (and in the manifest)",
        }
    return out


@dataclass(frozen=True, slots=True)
class SweepStore:
    """The on-disk state of one sweep (see the module docstring for the layout).

    Parameters
    ----------
    path : str or Path
        The final NetCDF file; the work directory is ``path + ".parts"``.
    """

    path: Path

    def __init__(self, path: str | Path) -> None:
        object.__setattr__(self, "path", Path(path))

    # ------------------------------------------------------------------ layout
    @property
    def parts(self) -> Path:
        """The work directory holding the manifest, chunk files and log."""
        return self.path.with_name(self.path.name + ".parts")

    @property
    def manifest_path(self) -> Path:
        """The manifest file."""
        return self.parts / "manifest.json"

    @property
    def log_path(self) -> Path:
        """The event log (JSON lines)."""
        return self.parts / "log.jsonl"

    def chunk_path(self, index: int) -> Path:
        """Return the file of chunk `index`.

        Parameters
        ----------
        index : int
            Chunk number, ``0 <= index < n_chunks`` of the spec (not checked).

        Returns
        -------
        Path
            ``parts / "chunk-<index, 6 digits>.nc"``; it may not exist yet.
        """
        return self.parts / f"chunk-{index:06d}.nc"

    @property
    def exists(self) -> bool:
        """True if a manifest exists (the sweep was started)."""
        return self.manifest_path.is_file()

    # ------------------------------------------------------------------ manifest
    def create(self, spec: SweepSpec, *, overwrite: bool = False) -> None:
        """Start a new store for `spec`.

        Writes the manifest and logs ``created``.

        Parameters
        ----------
        spec : SweepSpec
            The sweep to store.
        overwrite : bool, optional
            Delete an existing final file and the files of an existing parts
            directory first (default False).

        Raises
        ------
        FileExistsError
            If the store or the final file exists and `overwrite` is False.
        """
        if (self.exists or self.path.exists()) and not overwrite:
            raise FileExistsError(
                f"{self.path} (or its parts directory {self.parts}) already exists; pass "
                "resume=True to continue that sweep, or overwrite=True to start again."
            )
        if self.parts.exists():
            for f in self.parts.iterdir():
                if f.is_file():
                    f.unlink()
        with contextlib.suppress(FileNotFoundError):
            self.path.unlink()
        self.parts.mkdir(parents=True, exist_ok=True)
        manifest = {
            "format": FORMAT,
            "fingerprint": spec.fingerprint(),
            "n_points": spec.n_points,
            "n_chunks": spec.n_chunks,
            "pamdyn_version": _version(),
            "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "spec": spec.to_dict(),
        }
        with _atomic(self.manifest_path) as tmp:
            tmp.write_text(json.dumps(manifest, indent=1), encoding="utf-8")
        self.log("created", n_points=spec.n_points, n_chunks=spec.n_chunks)

    def manifest(self) -> dict[str, Any]:
        """Return the manifest; raise `FileNotFoundError` if the sweep was never started.

        Returns
        -------
        dict
            ``format``, ``fingerprint``, ``n_points``, ``n_chunks``,
            ``pamdyn_version``, ``created`` (UTC, ISO 8601) and ``spec``
            (`SweepSpec.to_dict`).

        Raises
        ------
        FileNotFoundError
            If there is no manifest.
        ValueError
            If the manifest has another `FORMAT`.
        """
        try:
            data: dict[str, Any] = json.loads(self.manifest_path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise FileNotFoundError(
                f"no sweep to resume at {self.path}: {self.manifest_path} does not exist."
            ) from None
        if data.get("format") != FORMAT:
            raise ValueError(
                f"{self.manifest_path} has format {data.get('format')!r}; expected {FORMAT!r}."
            )
        return data

    def spec(self) -> SweepSpec:
        """Return the spec stored in the manifest (to resume without the spec file).

        Returns
        -------
        SweepSpec
            `SweepSpec.from_dict` of the manifest's ``spec``.

        Raises
        ------
        FileNotFoundError
            If there is no manifest.
        """
        return SweepSpec.from_dict(self.manifest()["spec"])

    def check_spec(self, spec: SweepSpec) -> None:
        """Raise `ValueError` unless `spec` is the spec this store was created for.

        Parameters
        ----------
        spec : SweepSpec
            The spec to compare, by `SweepSpec.fingerprint`.

        Raises
        ------
        ValueError
            If the fingerprints differ.
        FileNotFoundError
            If there is no manifest.
        """
        stored = self.manifest()["fingerprint"]
        if stored != spec.fingerprint():
            raise ValueError(
                f"the sweep at {self.path} was started with a different spec (fingerprint "
                f"{stored[:12]} vs {spec.fingerprint()[:12]}); resume it with its own spec "
                "(SweepStore(path).spec()) or start again with overwrite=True."
            )

    # ------------------------------------------------------------------ log
    def log(self, event: str, **data: Any) -> None:
        """Append one event to the log and flush it to disk.

        Parameters
        ----------
        event : str
            The event name (``"created"``, ``"resumed"``, ``"written"``, ...).
        **data
            Further JSON-serialisable fields of the record; the record also gets
            ``time`` (Unix time, s) and ``pid``.
        """
        record = {"time": time.time(), "event": event, "pid": os.getpid(), **data}
        with open(self.log_path, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(record) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    def events(self) -> list[dict[str, Any]]:
        """Return the logged events, oldest first.

        Returns
        -------
        list of dict
            One record per readable line of the log (a line cut short by a kill
            is skipped); empty if there is no log.
        """
        try:
            lines = self.log_path.read_text(encoding="utf-8").splitlines()
        except FileNotFoundError:
            return []
        out = []
        for line in lines:
            with contextlib.suppress(json.JSONDecodeError):  # a line cut by a kill
                out.append(json.loads(line))
        return out

    # ------------------------------------------------------------------ chunks
    def done_chunks(self) -> set[int]:
        """Return the indices of the chunks whose file is present.

        Returns
        -------
        set of int
            Chunk numbers of the complete chunk files (files are written
            atomically, so a present file is complete); empty if there is no
            parts directory.
        """
        if not self.parts.is_dir():
            return set()
        out = set()
        for f in self.parts.iterdir():
            m = _CHUNK.match(f.name)
            if m:
                out.add(int(m.group(1)))
        return out

    def clean_temporary(self) -> int:
        """Remove temporary files left by an interrupted write; return how many.

        Returns
        -------
        int
            The number of ``.*.tmp`` files removed from the parts directory.
        """
        count = 0
        if self.parts.is_dir():
            for f in self.parts.glob(".*.tmp"):
                with contextlib.suppress(FileNotFoundError):
                    f.unlink()
                    count += 1
        return count

    def write_chunk(
        self,
        spec: SweepSpec,
        index: int,
        result: Mapping[str, Any],
        *,
        seconds: float = 0.0,
        cpu_seconds: float = 0.0,
    ) -> None:
        """Write the result of chunk `index` (from `evaluate_chunk`) atomically and log it.

        `seconds` and `cpu_seconds` (wall-clock and CPU time of the computation, s) go
        into the log entry.

        Parameters
        ----------
        spec : SweepSpec
            The sweep (gives the chunk's point numbers).
        index : int
            Chunk number, ``0 <= index < spec.n_chunks``.
        result : mapping
            ``{"values": {variable: array (n,)}, "status": array (n,),
            "message": sequence of str (n,), "warnings": sequence of str}``
            (``warnings`` optional), n the number of points of the chunk.
        seconds, cpu_seconds : float, optional
            Wall-clock and CPU time of the computation in s (default 0).

        Raises
        ------
        ValueError
            If `index` is out of range, or the arrays of `result` do not have
            one entry per point of the chunk.
        """
        import xarray as xr

        start, stop = spec.chunk_bounds(index)
        n = stop - start
        data: dict[str, Any] = {
            name: ("point", np.asarray(a)) for name, a in result["values"].items()
        }
        data["status"] = ("point", np.asarray(result["status"], dtype=np.int8))
        codes, table = encode_messages(result["message"])
        data["message_code"] = ("point", codes, {"messages": json.dumps(table)})
        ds = xr.Dataset(
            data,
            coords={"point": np.arange(start, stop, dtype=np.int32)},
            attrs={
                "chunk": index,
                "warnings": json.dumps(list(result.get("warnings", []))),
            },
        )
        if ds.sizes["point"] != n:  # pragma: no cover - guarded by evaluate_chunk
            raise ValueError(f"chunk {index} has {ds.sizes['point']} points; expected {n}.")
        with _atomic(self.chunk_path(index)) as tmp:
            ds.to_netcdf(tmp, engine=_chunk_engine(ds))
        n_failed = int(np.count_nonzero(np.asarray(result["status"]) == STATUS_FAILED))
        self.log(
            "written",
            chunk=index,
            points=n,
            failed=n_failed,
            seconds=round(seconds, 6),
            cpu_seconds=round(cpu_seconds, 6),
        )

    def read_chunk(self, index: int) -> Any:
        """Return chunk `index` as a loaded `xarray.Dataset`.

        Parameters
        ----------
        index : int
            Chunk number, ``0 <= index < n_chunks`` of the spec.

        Returns
        -------
        xarray.Dataset
            The chunk's variables, ``status`` and ``message_code`` over
            ``point`` (flat point numbers), loaded into memory.

        Raises
        ------
        FileNotFoundError
            If the chunk file does not exist.
        """
        import xarray as xr

        path = self.chunk_path(index)
        with xr.open_dataset(path, engine=_read_engine(path)) as ds:
            return ds.load()

    # ------------------------------------------------------------------ combining
    def combine(self, spec: SweepSpec) -> Any:
        """Combine all chunk files into one labelled `xarray.Dataset`.

        The dataset has one dimension per `Grid` axis (or ``point`` for lists and
        samples), the varied parameters as coordinates and the constant ones as
        scalar coordinates -- all with a ``units`` attribute -- one variable per
        output variable (``units``, ``long_name``), ``status`` (int8, see the
        ``status_meanings`` attribute) and ``message_code`` per point (codes into
        its ``messages`` attribute; `decode_messages` turns them into
        ``message``), and the full spec (JSON), its fingerprint and the pamdyn
        version as attributes.

        Parameters
        ----------
        spec : SweepSpec
            The spec the chunks were computed for; it must have the manifest's
            fingerprint (`check_spec`), so chunks of another spec are never combined.

        Returns
        -------
        xarray.Dataset
            The combined results, in memory.

        Raises
        ------
        ValueError
            If `spec` is not the spec the sweep was started with.
        FileNotFoundError
            If there is no manifest.
        RuntimeError
            If a chunk is missing.
        """
        import xarray as xr

        self.check_spec(spec)

        missing = sorted(set(range(spec.n_chunks)) - self.done_chunks())
        if missing:
            raise RuntimeError(
                f"{len(missing)} of {spec.n_chunks} chunks are not computed yet (first: "
                f"{missing[0]}); resume the sweep to finish them."
            )
        parts = [self.read_chunk(i) for i in range(spec.n_chunks)]
        names = [v.name for o in spec.outputs for v in get_output(o).variables]
        flat = {
            name: np.concatenate([p[name].values for p in parts]) for name in (*names, "status")
        }
        table: list[str] = [""]
        where = {"": 0}
        codes = []
        for p in parts:  # merge the chunks' message tables into one
            local = json.loads(p["message_code"].attrs["messages"])
            remap = np.empty(len(local), dtype=np.int32)
            for j, text in enumerate(local):
                if text not in where:
                    where[text] = len(table)
                    table.append(text)
                remap[j] = where[text]
            codes.append(remap[p["message_code"].values])
        flat["message_code"] = np.concatenate(codes)
        warn: list[str] = []
        for p in parts:
            for w in json.loads(p.attrs.get("warnings", "[]")):
                if w not in warn:
                    warn.append(w)
        design = spec.design
        dims = design.dims
        shape = design.shape

        def shaped(a: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
            return dims, np.asarray(a).reshape(shape)

        data_vars: dict[str, Any] = {}
        for out_name in spec.outputs:
            for var in get_output(out_name).variables:
                data_vars[var.name] = xr.Variable(
                    *shaped(flat[var.name]),
                    attrs={"units": var.units, "long_name": var.long_name, "output": out_name},
                )
        data_vars["status"] = xr.Variable(
            *shaped(flat["status"].astype(np.int8)),
            attrs={
                "long_name": "per-point status",
                "units": "1",
                "flag_values": np.array(sorted(STATUS_MEANINGS), dtype=np.int8),
                "flag_meanings": " ".join(
                    STATUS_MEANINGS[k].split(" ")[0].strip(",") for k in sorted(STATUS_MEANINGS)
                ),
                "status_meanings": json.dumps({str(k): v for k, v in STATUS_MEANINGS.items()}),
            },
        )
        data_vars["message_code"] = xr.Variable(
            *shaped(flat["message_code"]),
            attrs={
                "long_name": "index into the `messages` attribute: why a point failed or is "
                "outside the model's validity (0: no message); pamdyn.sweep.open_sweep decodes "
                "it into `message`",
                "units": "1",
                "messages": json.dumps(table),
            },
        )
        coords: dict[str, Any] = {}

        def attrs_of(name: str) -> dict[str, str]:
            p = PARAMETERS[name]
            return {"units": p.units, "long_name": p.long_name}

        if isinstance(design, Grid):
            for name, axis in design.axes.items():
                coords[name] = xr.Variable(name, np.asarray(axis), attrs=attrs_of(name))
        else:
            coords["point"] = xr.Variable(
                "point", np.arange(spec.n_points, dtype=np.int32), attrs={"units": "1"}
            )
            for name, values in design.values(0, spec.n_points).items():
                coords[name] = xr.Variable("point", values, attrs=attrs_of(name))
        for name, value in spec.constants().items():
            coords[name] = xr.Variable((), value, attrs=attrs_of(name))
        manifest = self.manifest()
        n_failed = int(np.count_nonzero(flat["status"] == STATUS_FAILED))
        ds = xr.Dataset(
            data_vars,
            coords=coords,
            attrs={
                "title": spec.title or "pamdyn parameter sweep",
                "source": f"pamdyn {manifest['pamdyn_version']} (pamdyn.sweep)",
                "created": manifest["created"],
                "outputs": " ".join(spec.outputs),
                "output_options": json.dumps(
                    {o: get_output(o).options(spec.options.get(o)) for o in spec.outputs}
                ),
                "spec": json.dumps(_described(spec)),
                "spec_fingerprint": spec.fingerprint(),
                "n_points": spec.n_points,
                "n_failed": n_failed,
                "warnings": json.dumps(warn),
                "references": "B. Kalita and S. K. Dwivedy, Eqs. (1)-(7)",
            },
        )
        return ds

    def write_result(self, dataset: Any) -> Path:
        """Write the combined dataset to `path` atomically (NetCDF-4, h5netcdf).

        Falls back to NetCDF-3 (SciPy) when h5py is missing (see `netcdf_engine`).

        Parameters
        ----------
        dataset : xarray.Dataset
            The dataset from `combine`.

        Returns
        -------
        Path
            `path`; its parent directory is created if needed.
        """
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with _atomic(self.path) as tmp:
            dataset.to_netcdf(tmp, engine=netcdf_engine())
        return self.path
