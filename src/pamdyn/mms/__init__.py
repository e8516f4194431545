r"""Method of multiple scales for Eq. (7) of [1]_ at Ω ≈ 1 and Ω ≈ 2 (Eqs. 8-14).

First-order multiple scales for simple resonance (:math:`\Omega = 1 +
\varepsilon\sigma`, `pamdyn.mms.simple`) and principal parametric resonance
(:math:`\Omega = 2 + \varepsilon\sigma`, `pamdyn.mms.principal`), derived
symbolically from Eq. (7) (`derive`, SymPy imported lazily) and corrected
against the paper (``docs/errata.md``); two treatments of the static offset
(``variant="offset"``, the default, or ``"paper"``); slow flows and their
exact solution, reconstructed time responses in physical units, fixed points
and stability, the frequency-response curve near Ω ≈ 1, and transition curves
of the trivial state at first order and, from Hill's determinant, second order.

Theory: ``docs/theory/mms.md``.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, "Dynamic analysis of a parametrically
   excited golden Muga silk embedded pneumatic artificial muscle", Eqs. (7)-(14).
"""

from pamdyn.mms._common import (
    DETUNING_LIMIT,
    EXPANSION_LIMIT,
    EffectiveForcing,
    effective_forcing,
)
from pamdyn.mms.response import MMSResponse, mms_response
from pamdyn.mms.slow_flow import SlowFlow, slow_flow
from pamdyn.mms.steady_states import (
    FixedPoints,
    MMSFrequencyResponse,
    fixed_points,
    frequency_response_mms,
)
from pamdyn.mms.symbolic import MMSDerivation, derive
from pamdyn.mms.transition import TransitionCurves, transition_curves, transition_frequencies

__all__ = [
    "DETUNING_LIMIT",
    "EXPANSION_LIMIT",
    "EffectiveForcing",
    "FixedPoints",
    "MMSDerivation",
    "MMSFrequencyResponse",
    "MMSResponse",
    "SlowFlow",
    "TransitionCurves",
    "derive",
    "effective_forcing",
    "fixed_points",
    "frequency_response_mms",
    "mms_response",
    "slow_flow",
    "transition_curves",
    "transition_frequencies",
]
