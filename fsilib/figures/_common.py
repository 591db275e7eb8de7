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


def design_curve(fluid, W_values, M, N=6, quantity="max_tip_acceleration_ratio", progress=None):
    """max over the default window of a tip quantity, for each W (sine shock, Eqs. 63–64).

    The s-independent kernels of fluids without memory are computed once for the whole curve; for
    fluids with memory the W values are grouped into chunks sharing one s-grid and the kernels are
    computed once per chunk (:func:`fsilib.sweeps.design_curve_W`).
    """
    from ..sweeps import design_curve_W

    return design_curve_W(fluid, W_values, M, N=N, quantity=quantity, progress=progress)
