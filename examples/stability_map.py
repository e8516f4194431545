"""Stability map of the Table 1 system: Floquet instability tongues over frequency x P0.

The map of ``pamdyn reproduce`` (Pm = 30 kPa, k = 12 N/mm, mu = 0.02): the exact Floquet
verdict of the homogeneous Eq. (7) over excitation frequency (0.5-14 Hz) and pressure
amplitude P0 (0-70 kPa), with the first-order multiple-scales transition curves.
Saves ``stability_map.png``.  Set ``PAMDYN_EXAMPLES_SMALL=1`` for a coarse grid.
"""

import os

import matplotlib

matplotlib.use("Agg")
import numpy as np

from pamdyn import PAMSystem
from pamdyn.charts import stability_chart
from pamdyn.plotting.stability import plot_stability_chart

nf, na = (68, 36) if os.environ.get("PAMDYN_EXAMPLES_SMALL") else (400, 400)

chart = stability_chart(
    PAMSystem.from_paper(),
    x=("frequency", np.linspace(0.5, 14.0, nf)),  # Hz
    y=("amplitude", np.linspace(0.0, 70e3, na)),  # P0 in Pa
    mean=30e3,
)
ax = plot_stability_chart(chart)
ax.figure.savefig("stability_map.png", dpi=110)
print(f"{nf} x {na} grid, {chart.unstable_fraction:.1%} unstable; wrote stability_map.png")
