"""Benchmarks of the exact steady state and the fast long responses (issue 5).

Run:  python benchmarks/bench_steady.py

Prints, with units, the throughput of harmonic balance (parameter sets per second
for mean and amplitude at tol 1e-10, with and without the Floquet verdict) against
a shooting baseline (solve_ivp DOP853 per point) measured in the same run, and the
time of a response over tau = 0...2000 by the monodromy method against full-span
DOP853.  Targets: >= 10,000 sets/s; <= 50 ms for the long response.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from pamdyn import ModelValidityWarning, NondimensionalOscillator, PAMSystem, simulate
from pamdyn.steady import periodic_steady_state, shooting_steady_state


def best_of(fn, repeat=5):
    times = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def family(n, seed=0):
    """n random Table-1-like cases: Pm 20-60 kPa, P0 2-40 kPa, Omega 0.2-4."""
    rng = np.random.default_rng(seed)
    system = PAMSystem.from_paper()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        p = system.tuned_pressure(
            mean=rng.uniform(20e3, 60e3, n),
            amplitude=rng.uniform(2e3, 40e3, n),
            frequency_ratio=rng.uniform(0.2, 4.0, n),
        )
        return NondimensionalOscillator.from_system(system, p)


def first(osc, n):
    """The first n points of a one-dimensional family."""
    names = ("eps", "mu", "p1", "p2", "f1", "f2", "Omega", "omega0", "length")
    fields = {k: np.broadcast_to(np.asarray(getattr(osc, k), float), osc.shape)[:n] for k in names}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        return NondimensionalOscillator(**fields)


def bench_harmonic_balance(n=10_000, n_baseline=40):
    osc = family(n)
    periodic_steady_state(osc)  # warm-up (numba compile of the Floquet kernel)
    t_hb, s = best_of(lambda: periodic_steady_state(osc, check_stability=False))
    t_hbf, sf = best_of(lambda: periodic_steady_state(osc))
    sub = first(osc, n_baseline)
    t0 = time.perf_counter()
    ref = shooting_steady_state(sub)  # baseline: solve_ivp DOP853 per point
    t_shoot = (time.perf_counter() - t0) / n_baseline
    ref_mean = ref.mean
    ref_amp = ref.amplitude
    err_mean = np.max(np.abs(s.mean[:n_baseline] - ref_mean) / np.abs(ref_mean))
    err_amp = np.max(np.abs(s.amplitude[:n_baseline] - ref_amp) / ref_amp)
    rate = n / t_hb
    rate_f = n / t_hbf
    print(f"harmonic balance, {n} parameter sets, tol 1e-10 (mean and amplitude):")
    print(f"  HB only                 {t_hb * 1e3:8.1f} ms  -> {rate:10.0f} sets/s")
    print(
        f"  HB + Floquet verdict    {t_hbf * 1e3:8.1f} ms  -> {rate_f:10.0f} sets/s"
        f"  ({int(np.count_nonzero(~sf.stable))} unstable)"
    )
    print(
        f"  baseline: shooting      {t_shoot * 1e3:8.2f} ms per set -> {1 / t_shoot:10.0f} sets/s"
    )
    print(
        f"  speed-up vs shooting    {t_shoot * rate:8.0f} x (HB only), "
        f"{t_shoot * rate_f:.0f} x (with Floquet)"
    )
    print(
        f"  max rel. difference vs shooting on {n_baseline} sets: mean {err_mean:.2e}, "
        f"amplitude {err_amp:.2e} (dimensionless)"
    )
    print(
        f"  harmonics used: {np.unique(s.n_harmonics).tolist()}; target >= 10000 sets/s: "
        f"{'met' if rate_f >= 1e4 else 'NOT met'}"
    )


def bench_long_response(tau_end=2000.0):
    system = PAMSystem.from_paper()
    p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=1.0)
    osc = NondimensionalOscillator.from_system(system, p)
    simulate(osc, tau_end=10.0, method="monodromy")  # warm-up (imports)
    t_fast, fast = best_of(lambda: simulate(osc, tau_end=tau_end, method="monodromy", rtol=1e-11))
    t_full, full = best_of(lambda: simulate(osc, tau_end=tau_end, rtol=1e-11), repeat=1)
    err = np.max(np.abs(fast.x - full.x)) / np.max(np.abs(full.x))
    print(
        f"response over tau = 0...{tau_end:g} ({fast.x.size} samples, rtol 1e-11), Table 1 "
        "at Omega = 1:"
    )
    print(f"  monodromy method        {t_fast * 1e3:8.1f} ms")
    print(f"  baseline: full DOP853   {t_full * 1e3:8.1f} ms")
    print(
        f"  speed-up                {t_full / t_fast:8.0f} x; max rel. difference "
        f"{err:.2e} (dimensionless); target <= 50 ms: {'met' if t_fast <= 0.05 else 'NOT met'}"
    )


if __name__ == "__main__":
    bench_harmonic_balance()
    print()
    bench_long_response()
