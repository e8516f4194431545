"""Points per second of a steady-state-and-stability sweep on each executor.

    python benchmarks/bench_sweep.py                 # 10^6 points (takes a while)
    python benchmarks/bench_sweep.py --points 50000  # smaller

The sweep is a Latin hypercube over (k, Pm, P0, Omega) around the Table 1 system of
Kalita & Dwivedy, computing the outputs ``stability`` (Floquet) and ``steady`` (harmonic
balance), written chunk by chunk to NetCDF like any sweep.  Each executor first runs a
small warm-up sweep (process start, imports, numba cache load), which is not timed.
The report gives points/s, the speed-up over the in-process run measured in the same
invocation, and the scaling efficiency speed-up / workers.

numba's and OpenBLAS's thread pools are limited to one thread (NUMBA_NUM_THREADS=1,
OPENBLAS_NUM_THREADS=1, OMP_NUM_THREADS=1, unless set), so that "in-process" means one core
and the efficiency measures the executors, not the libraries' threads.  The load average
is printed before and after: on a machine busy with other work the ratios mean little.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path

for _var in ("NUMBA_NUM_THREADS", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


def _spec(n: int, chunk_size: int):
    from pamdyn.sweep import Sample, SweepSpec

    return SweepSpec(
        design=Sample(
            ranges={
                "stiffness": (8e3, 16e3),
                "Pm": (2e4, 4e4),
                "P0": (1e3, 1e4),
                "frequency_ratio": (0.5, 2.5),
            },
            n=n,
            method="latin_hypercube",
            seed=0,
        ),
        outputs=("stability", "steady"),
        chunk_size=chunk_size,
    )


def _run(name: str, executor, n: int, chunk_size: int, root: Path, workers: int) -> float:
    from pamdyn.sweep import SweepStore, run_sweep

    run_sweep(_spec(2 * chunk_size, chunk_size), root / f"warm-{name}.nc", executor=executor)
    t0 = time.perf_counter()
    ds = run_sweep(_spec(n, chunk_size), root / f"{name}.nc", executor=executor)
    seconds = time.perf_counter() - t0
    failed = int(ds.attrs["n_failed"])
    written = [e for e in SweepStore(root / f"{name}.nc").events() if e["event"] == "written"]
    cpu = sum(e["cpu_seconds"] for e in written)
    # busy: the share of the run's wall-clock time x workers that the workers spent on
    # CPU in the chunks; below 100 % means waiting (other processes, I/O, scheduling)
    print(
        f"  {name:<22} {n / seconds:12.0f} points/s  ({seconds:8.2f} s, {failed} failed; "
        f"{cpu / n * 1e6:6.1f} CPU-us/point in the chunks, workers busy "
        f"{cpu / (seconds * workers):6.1%})"
    )
    return n / seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000, help="points (default 1e6)")
    parser.add_argument("--chunk-size", type=int, default=4096, help="points per chunk")
    parser.add_argument("--workers", type=int, default=2, help="processes / Dask workers")
    args = parser.parse_args()

    from pamdyn.sweep import DaskExecutor, ProcessPoolExecutor, SerialExecutor

    w = args.workers
    print(
        f"steady + stability sweep, {args.points} points, chunks of {args.chunk_size}; "
        f"{os.cpu_count()} cores, Python {platform.python_version()}, "
        f"NUMBA_NUM_THREADS={os.environ['NUMBA_NUM_THREADS']}"
    )
    load0 = os.getloadavg()[0]
    print(f"load average before: {load0:.2f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory(prefix="pamdyn-bench-") as tmp:
        root = Path(tmp)
        base = _run("in-process (serial)", SerialExecutor(), args.points, args.chunk_size, root, 1)
        rates = {}
        with ProcessPoolExecutor(max_workers=w) as pool:
            rates[f"{w} processes"] = _run(
                f"{w} processes", pool, args.points, args.chunk_size, root, w
            )
        with DaskExecutor(n_workers=w, threads_per_worker=1, processes=True) as dask:
            rates[f"Dask LocalCluster x{w}"] = _run(
                f"Dask LocalCluster x{w}", dask, args.points, args.chunk_size, root, w
            )
    load1 = os.getloadavg()[0]
    print(f"load average after: {load1:.2f} on {os.cpu_count()} cores")
    if max(load0, load1) > 0.5 * (os.cpu_count() or 1):
        print("WARNING: the machine was busy with other work; the ratios below are not the")
        print("executors' scaling. Run again on an idle machine.")
    print("speed-up over in-process, and scaling efficiency (speed-up / workers):")
    for name, rate in rates.items():
        print(f"  {name:<22} x{rate / base:5.2f}   efficiency {rate / base / w:6.1%}")


if __name__ == "__main__":
    main()
