"""The paper's quantitative claims, checked on fsilib's figure data: one function per figure.

Each function takes the data of a figure function of :mod:`fsilib.figures` (dicts of columns) and
returns a list of :class:`Verdict`: where, the claim, fsilib's value, the verdict and its reason.

* PASS: the claim holds; DIFFERS: fsilib's value does not bear the text out (the numbers are given);
  NOT RESOLVED: the feature the claim is about is not inside the computed range or sits at its edge
  (an extreme at the first or last grid point, a limit claimed beyond the last point), so the data
  cannot decide — the reason says where the grid stops.
* Extremes of the design curves (peaks, minima) are found on the grid and, given a :class:`Refiner`,
  located in the swept parameter by the solver (:func:`refine`): the curves are maxima over a fixed
  window of undamped histories, jagged on any grid, so a grid point is not the extreme.

``python -m fsilib reproduce`` writes these verdicts into REPORT.md; the notebooks assert them.
"""
from __future__ import annotations

# the names outside __all__ (closure_of, half_percent_bound, ERROR_SUFFIX, the private ones) are read as claims.<name>
from ._extremes import (  # noqa: F401
    _COLUMN, DIFFERS, ERROR_SUFFIX, NOT_RESOLVED, PASS, SLIGHTLY, TOLERANCE, Extreme, Refiner, Unresolved, Verdict, _mode_windows,
    by_claim, closure_of, find_extreme, locate, mode_extremes, mode_peaks, refine)
from ._figures import (  # noqa: F401
    _half_percent_bound, eigenvalues, estimates, fig2a, fig2b, fig5, fig7a, fig7b, fig8, fig9, fig10, half_percent_bound,
    viscous_coefficient)

__all__ = ["PASS", "DIFFERS", "NOT_RESOLVED", "Verdict", "Extreme", "Unresolved", "Refiner", "find_extreme",
           "mode_extremes", "mode_peaks", "refine", "locate", "eigenvalues", "fig2a", "fig2b", "fig5", "fig7a", "fig7b",
           "fig8", "fig9", "fig10", "estimates", "viscous_coefficient", "by_claim", "SLIGHTLY", "TOLERANCE"]
