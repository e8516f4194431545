"""Helpers shared by the plotting modules (private; matplotlib imported when used)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes


def get_axes(ax: Axes | None, **figure: Any) -> Axes:
    """Return `ax`, or new axes from ``plt.subplots(**figure)`` if it is None."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    new: Axes = plt.subplots(**figure)[1]
    return new


def rows(arr: Any) -> np.ndarray:
    """Return `arr` as float rows of shape (members, samples); the last axis is time."""
    a = np.asarray(arr, dtype=np.float64)
    return a.reshape(-1, a.shape[-1]) if a.ndim > 1 else a[None, :]


def first_row(arr: Any) -> np.ndarray:
    """Return the first member of a family, as floats (the last axis is time)."""
    first: np.ndarray = rows(arr)[0]
    return first


def plot_rows(axes: Axes, xs: np.ndarray, ys: np.ndarray, label: str | None, **style: Any) -> None:
    """Draw one line per row of `ys` against the matching row of `xs`.

    `xs` may have a single row shared by all; only the first line gets `label`.
    """
    for i in range(ys.shape[0]):
        axes.plot(xs[min(i, xs.shape[0] - 1)], ys[i], label=label if i == 0 else None, **style)
