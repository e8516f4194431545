"""Table 2 of the paper: means and amplitudes of the five cases, paper against pamdyn.

Both resonances (Omega = 1 and 2, sigma = 0), direct integration of Eq. (7) under the
reading of the paper's measurement documented in docs/reproduction.md, with the Floquet
stability of each case.  Writes ``table2.csv`` and ``table2.png`` (paper's amplitude
against ours).  Set ``PAMDYN_EXAMPLES_SMALL=1`` for a short long-run.
"""

import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from pamdyn.paper import reproduce_table2

small = bool(os.environ.get("PAMDYN_EXAMPLES_SMALL"))
options = {"long_periods": 8, "long_window": 2} if small else {}

fig, ax = plt.subplots(figsize=(5, 4.5), layout="constrained")
with open("table2.csv", "w", newline="") as f:
    out = csv.writer(f)
    out.writerow(["resonance", "case", "mean_paper_mm", "mean_mm", "amp_paper_mm", "amp_mm"])
    for marker, resonance in (("o", "simple"), ("s", "principal")):
        rows = reproduce_table2(resonance, **options)
        for r in rows:
            out.writerow(
                [
                    resonance,
                    r.case.number,
                    r.reported_mean * 1e3,
                    r.transient_mean * 1e3,
                    r.reported_amplitude * 1e3,
                    r.transient_amplitude * 1e3,
                ]
            )
            ax.annotate(
                str(r.case.number), (r.reported_amplitude * 1e3, r.transient_amplitude * 1e3)
            )
        ax.loglog(
            [r.reported_amplitude * 1e3 for r in rows],
            [r.transient_amplitude * 1e3 for r in rows],
            marker,
            label=resonance,
        )
ax.plot([0.4, 50], [0.4, 50], "k:", lw=0.8, label="equal")
ax.set(xlabel="amplitude, Table 2 [mm]", ylabel="amplitude, pamdyn [mm]", title="Table 2")
ax.legend()
fig.savefig("table2.png", dpi=110)
print("wrote table2.csv and table2.png")
