"""Which definitions reproduce Table 2 of Kalita & Dwivedy?  A rerunnable search.

The paper does not state its initial state, its time window, its detuning, whether its
damping term is 2*eps*mu*x' or 2*mu*x', or how it measured the amplitude.  This script
integrates Eq. (7) for the five cases of Table 2 under every combination of

- initial state: at rest at the mean position eps*f1, or at rest at x = 0;
- damping term: 2*eps*mu*x' (as printed) or 2*mu*x';
- sign of f2 relative to f1: as derived from Eq. (3), or flipped (a slip of Eq. 6);
- forcing: Eq. (7) as it stands, or without the parametric action on the static offset
  (the forcing the paper's multiple-scales treatment keeps);
- detuning sigma in {-1, -0.5, 0, 0.5, 1} (Omega = Omega_nominal + eps*sigma);
- end of the measured stretch T in tau, 2 ... 60 in steps of 0.25;
- amplitude measure: (max-min)/2 over [0, T] or over the last period, max - mean,
  mean - min, max |x - eps*f1|;

and ranks them by the root-mean-square log error against the printed amplitudes of cases
1, 2, 4, 5 (case 3 drives the pressure negative and is reported apart).  It also prints
the checks that need no search: the static mean eps*f1 against the printed means, and
the steady amplitudes at exact resonance.

Run:  python scripts/investigate_table2.py            (full grid, about 2 minutes)
      python scripts/investigate_table2.py --quick    (sigma = 0 only, coarser T)
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from pamdyn import ModelValidityWarning, paper


def _mm(values: np.ndarray) -> str:
    return " ".join(f"{v * 1e3:8.3f}" for v in values)


def _pct(values: np.ndarray) -> str:
    return " ".join(f"{v * 100:+7.1f}%" for v in values)


def static_means() -> None:
    """Print the static mean eps*f1 of each case against the printed means."""
    data = paper.load_paper()
    print("Static mean eps*f1 (mm) against the printed means (mm):")
    print("case   eps*f1   simple  (diff)   principal (diff)")
    for c in data.cases:
        osc = paper.case_oscillator(c, "simple")
        m = float(osc.static_offset)
        print(
            f"{c.number:4d} {m * 1e3:8.3f} {c.simple_mean * 1e3:8.2f} "
            f"({(m / c.simple_mean - 1) * 100:+5.2f}%) {c.principal_mean * 1e3:8.2f} "
            f"({(m / c.principal_mean - 1) * 100:+5.2f}%)"
        )


def steady_amplitudes() -> None:
    """Print the exact steady amplitudes at exact resonance against the printed ones."""
    try:
        from pamdyn.steady import periodic_steady_state
    except ImportError as exc:
        print(f"(exact steady state not available: {exc})")
        return
    data = paper.load_paper()
    print("\nExact periodic steady state at sigma = 0, Eq. (7) as printed (2*eps*mu damping):")
    print("case  simple amp (mm)  principal amp (mm)   printed simple / principal (mm)")
    for c in data.cases:
        amps = []
        for res in paper.RESONANCES:
            s = periodic_steady_state(paper.case_oscillator(c, res), check_stability=False)
            amps.append(float(np.asarray(s.amplitude)) * float(np.asarray(s.oscillator.length)))
        print(
            f"{c.number:4d} {amps[0] * 1e3:15.2f} {amps[1] * 1e3:18.3f}   "
            f"{c.simple_amplitude * 1e3:.2f} / {c.principal_amplitude * 1e3:.2f}"
        )


def search(resonance: paper.Resonance, quick: bool, top: int) -> None:
    """Score the grid of definitions for one resonance and print the best."""
    choices = dict(paper.SEARCH_CHOICES)  # the grid the report counts (paper.search_size)
    if quick:
        choices["sigmas"] = (0.0,)
        choices["window_ends"] = tuple(float(T) for T in np.arange(2.0, 60.01, 0.5))
    grid = paper.definition_grid(**choices)
    t0 = time.perf_counter()
    scores = paper.search_definitions(resonance, grid)
    elapsed = time.perf_counter() - t0
    rep = scores[0].reported
    print(
        f"\n=== {resonance} resonance: {len(grid)} definitions scored in {elapsed:.1f} s; "
        f"printed amplitudes (mm): {_mm(rep)}"
    )
    print(f"Top {top} (score = rms log error over cases 1, 2, 4, 5):")
    for s in scores[:top]:
        print(f"  {s.score:.4f}  {s.definition.describe()}")
        print(f"          ours (mm): {_mm(s.amplitudes)}   vs paper: {_pct(s.relative_errors)}")
    print("Best of each family (forcing, damping):")
    for forcing in ("eq7", "uncoupled"):
        for damping in ("2*eps*mu", "2*mu"):
            best = next(
                s
                for s in scores
                if s.definition.forcing == forcing and s.definition.damping == damping
            )
            print(f"  {forcing:9s} {damping:8s} {best.score:.4f}  {_pct(best.relative_errors)}")
    chosen = paper.paper_definition(resonance)
    mine = next((s for s in scores if s.definition == chosen), None)
    print(f"pamdyn's stated definition: {chosen.describe()}")
    if mine is None:
        print("  (not on this grid)")
    else:
        rank = scores.index(mine) + 1
        print(
            f"  rank {rank} of {len(scores)}, score {mine.score:.4f}; amplitudes vs paper "
            f"{_pct(mine.relative_errors)}; means vs paper {_pct(mine.mean_relative_errors)}"
        )


def main() -> None:
    """Run the whole investigation."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="sigma = 0 only, T step 0.5")
    parser.add_argument("--top", type=int, default=8, help="how many best definitions to print")
    args = parser.parse_args()
    warnings.simplefilter("ignore", ModelValidityWarning)
    t0 = time.perf_counter()
    static_means()
    steady_amplitudes()
    for resonance in paper.RESONANCES:
        search(resonance, args.quick, args.top)
    print(f"\nTotal {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
