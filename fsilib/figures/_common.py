"""Shared helpers of the figure modules: a matplotlib Figure without pyplot's global state."""
from __future__ import annotations

import numpy as np


def new_figure(nrows=1, ncols=1, size=(6.4, 4.0)):
    """A Figure and its axes from the object API (no pyplot state, no rcParams changes)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(nrows, ncols)
    return fig, axes


def values_and_errors(curve):
    """(values, error estimates) of a design curve from :func:`fsilib.sweeps.sweep` (numpy arrays)."""
    return np.asarray(curve.values), np.asarray(curve.coords["error_estimate"].values)
