"""The comparison's figure: the histories, their difference and the reference's error band;
re-exported by :mod:`fsilib.compare`."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .._io import atomic_write


def figure(comp):
    """A matplotlib Figure (Agg canvas, no pyplot state): the histories overlaid, their difference with
    the reference's error band ±e, and |u − r| against e on a log scale."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rep = comp.report
    t, u, r, e = comp.t, comp.user, comp.reference, comp.error_estimate
    tu, vu = rep["units"]["time"], rep["units"]["value"]
    fig = Figure(figsize=(8, 7.5), dpi=80, layout="constrained")
    FigureCanvasAgg(fig)
    a, b, c = fig.subplots(3, 1, sharex=True)
    a.plot(t, r, "k-", lw=1.2, label="reference (fsilib)")
    a.plot(t, u, "C1--", lw=1.0, label=f"results ({os.path.basename(rep['against'])})")
    a.set_ylabel(f"{rep['column']}")
    a.legend(fontsize=8, loc="upper right")
    a.set_title(f"{rep['case']} ({rep['fluid']}, N = {rep['N']}): {rep['quantity']}", fontsize=10)
    b.fill_between(t, -e, e, color="C0", alpha=0.35, lw=0, label="reference error estimate ±e")
    b.plot(t, u - r, "C3-", lw=0.8, label="results − reference")
    b.set_ylabel(f"difference [{vu}]")
    b.legend(fontsize=8, loc="best")
    ad = np.abs(u - r)
    c.semilogy(t, np.where(ad > 0, ad, np.nan), "C3-", lw=0.8, label="|results − reference|")
    c.semilogy(t, np.where(e > 0, e, np.nan), "C0-", lw=0.8, label="reference error estimate e")
    exact = int(np.sum(ad == 0))
    if exact:  # zeros have no place on a log axis: say how many there are
        c.text(0.01, 0.04, f"results = reference exactly at {exact} of {t.size} points", transform=c.transAxes, fontsize=8)
    c.set_xlabel(f"t [{tu}]")
    c.set_ylabel(f"[{vu}]")
    c.legend(fontsize=8, loc="lower right")
    f = rep["figures"]
    c.set_title(f"max rel {f['max_rel_error']['value']:.3g} (ref. {f['max_rel_error']['reference_error_estimate']:.1e}), "
                f"L2 rel {f['l2_rel_error']['value']:.3g}, peak time {f['peak_time_error']['value']:.3g} {tu}"
                + (f", frequency {f['frequency_error']['value']:+.3g}" if f["frequency_error"]["value"] is not None else ""),
                fontsize=9)
    return fig


def _write_png(comp, out):
    """The figure as <case>_<quantity>_compare.png in ``out``, written under a temporary name first."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    final = out / f"{comp.report['case']}_{comp.report['quantity']}_compare.png"
    return atomic_write(final, lambda tmp: figure(comp).savefig(tmp, format="png"))
