"""Shared helpers of the figure modules: a matplotlib Figure without pyplot's global state."""
from __future__ import annotations

import numpy as np


def new_figure(nrows=1, ncols=1, size=(6.4, 4.0)):
    """A Figure and its axes from the object API (no pyplot state, no rcParams changes)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(nrows, ncols)
    return fig, axes


def design_curve(fluid, W_values, M, N=6, quantity="max_tip_acceleration_ratio", progress=None):
    """max over the default window of a tip quantity, for each W (sine shock, Eqs. 63–64).

    The s-independent kernels of fluids without memory are computed once for the whole curve.
    """
    from ..modal import instantaneous_kernels
    from ..responses import solve_shock

    kernels = instantaneous_kernels(fluid, N) if fluid.instantaneous else None
    out = np.empty(len(W_values))
    for k, W in enumerate(W_values):
        out[k] = float(getattr(solve_shock(fluid, float(W), M, N=N, kernels=kernels), quantity))
        if progress is not None:
            progress.update(1)
    return out
