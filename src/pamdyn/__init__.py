"""pamdyn: dynamic analysis of pneumatic-artificial-muscle driven oscillators.

The model of Kalita & Dwivedy (Eqs. 1-7): a mass on a spring, a damper and a
pneumatic artificial muscle whose force is quadratic in pressure, driven by a
harmonic pressure.  The public names are listed in ``__all__``; importing the
package loads only numpy (SciPy, SymPy, matplotlib and the rest load when used).
"""

from pamdyn._validate import ModelValidityWarning
from pamdyn.muscle import QuadraticPressureMuscle
from pamdyn.oscillator import SMALLNESS_LIMIT, NondimensionalOscillator
from pamdyn.pressure import HarmonicPressure
from pamdyn.simulate import TimeResponse, simulate, simulate_physical
from pamdyn.system import (
    STANDARD_GRAVITY,
    DimensionalEquation,
    NondimensionalDamping,
    PAMSystem,
    ViscousDamping,
)

__version__ = "0.1.0"

__all__ = [
    "SMALLNESS_LIMIT",
    "STANDARD_GRAVITY",
    "DimensionalEquation",
    "HarmonicPressure",
    "ModelValidityWarning",
    "NondimensionalDamping",
    "NondimensionalOscillator",
    "PAMSystem",
    "QuadraticPressureMuscle",
    "TimeResponse",
    "ViscousDamping",
    "__version__",
    "simulate",
    "simulate_physical",
]
