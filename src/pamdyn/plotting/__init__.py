"""Figures for pamdyn results (matplotlib; imported only when used).

Every function has the form ``plot_x(result, *, ax=None, **style) -> Axes``: it
draws on the given axes, or on new ones, and returns them.  The core modules
never import this package.
"""
