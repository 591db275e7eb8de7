"""A record's fluid-coupled shock response spectrum: the design curves of Figs. 7–10 for any base
acceleration (fsilib.spectra), against the classical single-oscillator spectrum."""
from __future__ import annotations

import numpy as np

from .. import beam, cases
from ._common import new_figure, values_and_errors

#: the four fluid models and their parameters (the paper's β = 1000, Ω = 1 of Figs. 7–8)
MODELS = (("vacuo", {}), ("potential", {}), ("viscous", {"beta": 1000.0}), ("acoustic", {"Omega": 1.0}))


def record_spectrum(record=None, points=40, N=6, W_range=(0.05, 5.0), models=MODELS, executor=None, progress=None):
    """(fig, data): (a) the record ẍ_i(t); (b) max_t |ẍ_a(1, t)| / max|ẍ_i| over W for each model
    (α = 2, γ = 0.2, M = 1/8 of Fig. 7) and the classical spectrum of one oscillator at the beam's
    first in vacuo frequency ω₁ = W λ₁².

    ``record`` defaults to :func:`fsilib.spectra.decaying_burst`; ``executor`` as
    :func:`fsilib.sweeps.sweep` (None: serial, in this process).
    """
    from ..spectra import classical_spectrum, decaying_burst
    from ..sweeps import sweep

    record = decaying_burst() if record is None else record
    p = cases.FIG7
    W = np.geomspace(*W_range, points)
    fig, (a, b) = new_figure(1, 2, size=(11.0, 4.0))
    a.plot(record.t, record.a, "k-", lw=1)
    a.set_xlabel("t (dimensionless)")
    a.set_ylabel(r"$\ddot x_i(t)$")
    a.set_title(f"record: {record.name} ({record.t.size} samples)")
    data = {"W_dimensionless": W}
    for fluid, kw in models:
        curve = sweep(fluid, "W", W, M=p["M"], alpha=p["alpha"], gamma=p["gamma"], N=N, excitation=record,
                      executor=executor or "serial", progress=progress, **kw)
        v, e = values_and_errors(curve)
        label = fluid + "".join(f", {k} = {x:g}" for k, x in kw.items())
        b.semilogx(W, v, label=label)
        data[f"max_acc_ratio_{fluid}_dimensionless"] = v
        data[f"max_acc_ratio_{fluid}_error_dimensionless"] = e
        data[f"max_acc_ratio_{fluid}_interpolation_dimensionless"] = curve.interpolation_estimate.values
    classical = classical_spectrum(record, W * float(beam.eigenvalue(1)) ** 2)
    b.semilogx(W, classical, "k:", label=r"classical (one oscillator at $\omega_1$)")
    data["max_acc_ratio_classical_dimensionless"] = classical
    b.set_xlabel(r"$\mathcal{W}$")
    b.set_ylabel(r"$\max_t|\ddot x_a(1,t)|\,/\,\max|\ddot x_i|$")
    b.set_title(r"shock response spectrum, $\alpha=2$, $\gamma=0.2$, $\mathcal{M}=1/8$")
    b.legend(fontsize=8)
    return fig, data
