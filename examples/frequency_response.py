"""Frequency-response curve of the Table 1 system (Pm = 30 kPa, P0 = 7 kPa), exact.

Harmonic-balance steady-state amplitude of Eq. (7) against excitation frequency in Hz,
Omega = 0.2 ... 4, with the unstable bands (Floquet, bisected) shaded and the
multiple-scales curve near Omega = 1 overlaid.  Saves ``frequency_response.png``.
Set ``PAMDYN_EXAMPLES_SMALL=1`` for a coarse grid.
"""

import os

import matplotlib

matplotlib.use("Agg")

from pamdyn import PAMSystem
from pamdyn.plotting.response import plot_frequency_response
from pamdyn.response import frequency_response

points = 101 if os.environ.get("PAMDYN_EXAMPLES_SMALL") else 1201

curve = frequency_response(PAMSystem.from_paper(), mean=30e3, amplitude=7e3, points=points)
ax = plot_frequency_response(curve)
ax.figure.savefig("frequency_response.png", dpi=110)
for lo, hi in curve.unstable_bands_hz:
    print(f"unstable band {lo:.3f}-{hi:.3f} Hz")
print(curve.at(curve.natural_frequency_hz))
print("wrote frequency_response.png")
