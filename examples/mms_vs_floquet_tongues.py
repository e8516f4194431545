"""Instability tongues at Omega ~ 1 and Omega ~ 2: multiple scales against exact Floquet.

Zoomed stability charts of the Table 1 system (Pm = 30 kPa) over the frequency ratio
Omega and P0, with the first- and second-order multiple-scales transition curves
(docs/theory/mms.md, section 5): at Omega ~ 2 first order fits; at Omega ~ 1 the tongue is
a second-order effect and only the second-order curves follow it.
Saves ``mms_vs_floquet_tongues.png``.  Set ``PAMDYN_EXAMPLES_SMALL=1`` for coarse grids.
"""

import os
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from pamdyn import ModelValidityWarning, PAMSystem
from pamdyn.charts import stability_chart
from pamdyn.plotting.stability import plot_stability_chart

n = 41 if os.environ.get("PAMDYN_EXAMPLES_SMALL") else 301
system = PAMSystem.from_paper()

fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), layout="constrained")
for ax, (lo, hi) in zip(axes, ((0.985, 1.01), (1.9, 2.1)), strict=True):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)  # P0 > Pm at the top
        chart = stability_chart(
            system,
            x=("frequency_ratio", np.linspace(lo, hi, n)),
            y=("amplitude", np.linspace(0.0, 70e3, n)),  # P0 in Pa
            mean=30e3,
            mms_orders=(1, 2),
        )
    plot_stability_chart(chart, ax=ax, tongue_labels=0)
    ax.set_title(f"Omega = {lo:g} ... {hi:g}", fontsize="small")
fig.savefig("mms_vs_floquet_tongues.png", dpi=110)
print(f"{n} x {n} grids; wrote mms_vs_floquet_tongues.png")
