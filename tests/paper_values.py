"""Numbers printed in the paper (Kalita & Dwivedy), for tests that compare with it.

Source: Table 2 of the paper: (k N/mm, P0 kPa, Pm kPa, mu) and the reported means and
amplitudes in mm, for simple resonance (Omega ~ 1) and principal parametric resonance
(Omega ~ 2).  Typed from the paper's text; not computed by pamdyn.
"""

TABLE2 = {
    1: {
        "k": 12.0,
        "P0": 7.0,
        "Pm": 30.0,
        "mu": 0.02,
        "simple": (13.37, 3.70),
        "principal": (13.43, 0.58),
    },
    2: {
        "k": 12.0,
        "P0": 7.0,
        "Pm": 50.0,
        "mu": 0.02,
        "simple": (10.80, 3.35),
        "principal": (10.82, 0.56),
    },
    3: {
        "k": 12.0,
        "P0": 70.0,
        "Pm": 30.0,
        "mu": 0.02,
        "simple": (11.13, 35.22),
        "principal": (13.30, 6.14),
    },
    4: {
        "k": 8.0,
        "P0": 7.0,
        "Pm": 30.0,
        "mu": 0.02,
        "simple": (22.86, 7.45),
        "principal": (23.02, 1.01),
    },
    5: {
        "k": 12.0,
        "P0": 7.0,
        "Pm": 30.0,
        "mu": 0.1,
        "simple": (13.40, 2.83),
        "principal": (13.43, 0.58),
    },
}
