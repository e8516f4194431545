r"""Calibrate the muscle law of Eq. (2) of [1]_ from measurements, and carry the uncertainty on.

The paper says the constants :math:`c_1, c_2, c_3, d_1, d_2` of Eq. (2) "should be
determined from experiments".  This package does that, with the statistics a
designer needs to know how far to trust them:

* `fit_muscle` fits the five constants to measured (pressure, displacement,
  force) triples by linear least squares, with standard errors, covariance,
  t-based confidence intervals, R², residuals and the condition number, and
  refuses (``ValueError``) or warns (`CalibrationWarning`) when the data cannot
  identify the constants;
* `read_muscle_csv` / `fit_muscle_csv` read the data from a CSV file whose
  header carries the units (``pressure [kPa],displacement [mm],force [N]``);
* `propagate_uncertainty` samples the fitted constants from their sampling
  distribution and reports intervals on the static offset, the steady
  amplitude and the largest Floquet multiplier at an operating point.

Eq. (2) is linear in the constants,

.. math::

    F = c_1\frac{x}{l_{max}} + c_2\frac{P x}{l_{max}} + c_3\frac{P^2 x}{l_{max}}
        + d_1 + d_2 P ,

so the fit is ordinary least squares with the design-matrix columns
:math:`x/l_{max},\ P x/l_{max},\ P^2 x/l_{max},\ 1,\ P`.  :math:`l_{max}` is not
fitted: it only sets the scale of :math:`c_1, c_2, c_3` and must be given.

All quantities are SI (Pa, m, N) except where a function says otherwise; the
CSV reader is the boundary where units are converted (by `pamdyn.units`).

References
----------
.. [1] B. Kalita and S. K. Dwivedy, "Dynamic analysis of a parametrically excited
   golden Muga silk embedded pneumatic artificial muscle", Eq. (2) and Table 1.
"""

from pamdyn.calibration.data import MuscleData, fit_muscle_csv, read_muscle_csv
from pamdyn.calibration.fit import (
    CONSTANT_NAMES,
    CONSTANT_UNITS,
    ILL_CONDITIONED,
    CalibrationWarning,
    LackOfFit,
    MuscleFit,
    design_matrix,
    displacement_from_length,
    fit_muscle,
)
from pamdyn.calibration.uncertainty import (
    QuantityInterval,
    ResponseUncertainty,
    propagate_uncertainty,
)

__all__ = [
    "CONSTANT_NAMES",
    "CONSTANT_UNITS",
    "ILL_CONDITIONED",
    "CalibrationWarning",
    "LackOfFit",
    "MuscleData",
    "MuscleFit",
    "QuantityInterval",
    "ResponseUncertainty",
    "design_matrix",
    "displacement_from_length",
    "fit_muscle",
    "fit_muscle_csv",
    "propagate_uncertainty",
    "read_muscle_csv",
]
