"""Time response of the Table 1 system at simple resonance (the setting of Fig. 3a,b).

Builds the paper's system (Table 1, case 1 of Table 2: k = 12 N/mm, Pm = 30 kPa,
P0 = 7 kPa, mu = 0.02), drives it at Omega = 1 and integrates both the dimensional
Eq. (3) and the nondimensional Eq. (7); the two curves lie on top of each other.
Saves ``time_response_table1.png``.  Set ``PAMDYN_EXAMPLES_SMALL=1`` for a short run.
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from pamdyn import NondimensionalOscillator, PAMSystem, simulate, simulate_physical
from pamdyn.plotting.time import plot_phase_portrait, plot_time_response

periods = 5 if os.environ.get("PAMDYN_EXAMPLES_SMALL") else 40

system = PAMSystem.from_paper()
pressure = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=1.0)
eq3 = simulate_physical(system, pressure, periods=periods)
eq7 = simulate(NondimensionalOscillator.from_system(system, pressure), periods=periods)

fig, (ax_t, ax_p) = plt.subplots(1, 2, figsize=(10, 4))
plot_time_response(eq3, ax=ax_t, label="Eq. (3), dimensional")
plot_time_response(eq7, ax=ax_t, label="Eq. (7), nondimensional", linestyle="--")
plot_phase_portrait(eq3, ax=ax_p)
ax_t.legend()
fig.suptitle(f"Table 1 system at Omega = 1 ({pressure.frequency_hz:.3f} Hz), from equilibrium")
fig.tight_layout()
fig.savefig("time_response_table1.png", dpi=120)
print(f"mean {eq3.x.mean() * 1e3:.3f} mm over {periods} periods; wrote time_response_table1.png")
