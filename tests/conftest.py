"""Shared test configuration: headless plots and a deterministic hypothesis profile."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

from hypothesis import settings

settings.register_profile("pamdyn", deadline=None, max_examples=50, derandomize=True)
settings.load_profile("pamdyn")
