"""Fig. 4 of the paper: time response and phase portrait at principal resonance (Omega = 2).

Cases 1 and 2 of Table 2 (Table 1 system, P0 = 7 kPa, Pm = 30 and 50 kPa), numerical
solution of Eq. (7) against first-order multiple scales in the paper's variant and the
offset-corrected one; the trivial state is unstable, so both cases
grow.  Saves ``figure4_principal_resonance.png``.
Set ``PAMDYN_EXAMPLES_SMALL=1`` for a short run.
"""

import os

import matplotlib

matplotlib.use("Agg")

from pamdyn import simulate
from pamdyn.mms import mms_response
from pamdyn.paper import case_oscillator, load_paper
from pamdyn.plotting.paper import FigurePanel, plot_paper_figure

periods = 16 if os.environ.get("PAMDYN_EXAMPLES_SMALL") else 80

panels = []
for number in (1, 2):
    case = load_paper().case(number)
    osc = case_oscillator(case, "principal")  # Eq. (7) for this row of Table 2, sigma = 0
    numerical = simulate(osc, periods=periods)
    mms = tuple(
        (label, mms_response(osc, "principal", variant=variant, tau=numerical.tau))
        for variant, label in (("paper", "MMS, paper's variant"), ("offset", "MMS, corrected"))
    )
    panels.append(FigurePanel(label=case.label(), numerical=numerical, mms=mms))

fig = plot_paper_figure(panels, title="Fig. 4: principal parametric resonance, Omega = 2")
fig.savefig("figure4_principal_resonance.png", dpi=110)
print(f"{periods} excitation periods per case; wrote figure4_principal_resonance.png")
