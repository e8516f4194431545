"""Calibration of the muscle law, Eq. (2), from (pressure, displacement, force) data.

Fits c1, c2, c3, d1, d2 to the synthetic data set ``examples/data/synthetic_muscle.csv``
(generated from the Table 1 constants with 1.5 N noise) and draws force against pressure
with the fitted law and its 95 % band (docs/howto/calibrate.md).
Saves ``calibrate_muscle.png``.  Fast at any size (the switch PAMDYN_EXAMPLES_SMALL is
not needed).
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from pamdyn import QuadraticPressureMuscle
from pamdyn.calibration import fit_muscle_csv
from pamdyn.plotting.calibration import plot_muscle_fit

data = Path(__file__).resolve().parent / "data" / "synthetic_muscle.csv"
fit = fit_muscle_csv(data, lmax="74 mm")
ax = plot_muscle_fit(fit)
ax.figure.savefig("calibrate_muscle.png", dpi=110)
table1 = QuadraticPressureMuscle.from_paper()
for name in ("c1", "c2", "c3", "d1", "d2"):
    value, _, low, high = fit.estimate(name)
    print(
        f"{name} = {value:.6g} [{low:.6g}, {high:.6g}] (SI); Table 1: {getattr(table1, name):.6g}"
    )
print("wrote calibrate_muscle.png")
