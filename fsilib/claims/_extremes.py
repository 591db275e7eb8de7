"""The verdicts and the extremes of the claims: :class:`Verdict`, the grid and located extremes of a
curve (:func:`find_extreme`, :func:`mode_extremes`, :func:`refine`) and the solver that locates them
(:class:`Refiner`); re-exported by :mod:`fsilib.claims`."""
from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import beam, cases

PASS, DIFFERS, NOT_RESOLVED = "PASS", "DIFFERS", "NOT RESOLVED"
#: the paper's "slightly" (Figs. 7(b), 8(b)) read as a relative change below this
SLIGHTLY = 0.15
#: relative error estimate below which a swept point is accurate enough: the claims compare values
#: that differ by ≥ 0.5 % (the tightest: Fig. 9(a)'s 0.5 % band, Fig. 10's hand-over)
TOLERANCE = 1e-3
#: suffix of the columns holding each point's error estimate (the value column ends in "_dimensionless")
ERROR_SUFFIX = "_error_dimensionless"


@dataclass(frozen=True)
class Verdict:
    """One claim of the paper and fsilib's verdict on it; ``details`` holds the numbers behind it."""

    where: str
    claim: str
    value: str
    verdict: str
    reason: str = ""
    details: dict = field(default_factory=dict, compare=False, repr=False)

    def __str__(self):
        return f"{self.where} | {self.claim} | {self.value} | {self.verdict} | {self.reason}"


def by_claim(verdicts):
    """{claim text: verdict} of a list of :class:`Verdict` (for asserts)."""
    return {v.claim: v.verdict for v in verdicts}


@dataclass(frozen=True)
class Extreme:
    """A peak (``kind="max"``) or minimum of a curve: where and how large, on the grid and located."""

    kind: str
    name: str
    x: float
    value: float
    grid_x: float
    grid_value: float
    evaluations: int = 0
    within: tuple | None = field(default=None, compare=False)

    resolved = True

    @property
    def on_grid(self):
        """The same extreme as found on the grid (the value compared when another extreme was not located)."""
        return Extreme(self.kind, self.name, self.grid_x, self.grid_value, self.grid_x, self.grid_value, within=self.within)

    @property
    def moved(self):
        """Relative shift of the abscissa from the grid point to the located extreme."""
        return self.x / self.grid_x - 1

    def describe(self):
        at = f"{self.value:.4f} at {self.name} = {self.x:.4g}"
        if not self.evaluations:
            return at + " (grid point)"
        return (at + f" (grid {self.grid_value:.4f} at {self.name} = {self.grid_x:.4g}; located with {self.evaluations} solves: "
                f"{self.name} {100 * self.moved:+.2f} %, value {100 * (self.value / self.grid_value - 1):+.2f} %)")


@dataclass(frozen=True)
class Unresolved:
    """An extreme the grid does not resolve, and why."""

    reason: str

    resolved = False

    def describe(self):
        return f"not resolved: {self.reason}"


def _short(name):
    return name.split("_")[0]


def find_extreme(x, values, kind="max", within=None, name="W"):
    """The largest value (``kind="max"``) or the smallest of a curve, as an :class:`Extreme` at a grid
    point: over the whole grid (``within=None``) its global extreme, which must not be the grid's first
    or last point (the curve may go on beyond); over the grid points in ``within`` (lo, hi] the largest
    of the local maxima there (the smallest local minimum), so that the flank of a neighbouring
    extreme reaching into the interval is not taken for its extreme. :class:`Unresolved` otherwise,
    with the reason."""
    x, v = np.asarray(x, dtype=float), np.asarray(values, dtype=float)
    sel = np.ones(x.size, bool) if within is None else (x > within[0]) & (x <= within[1])
    if not sel.any():
        return Unresolved(f"no grid point in {name} ∈ ({within[0]:.3g}, {within[1]:.3g}]; the grid spans "
                          f"[{x[0]:.3g}, {x[-1]:.3g}]")
    sign = 1 if kind == "max" else -1
    idx = np.flatnonzero(sel)
    if within is None:
        local = [int(idx[np.argmax(sign * v[idx])])]
        local = [k for k in local if 0 < k < x.size - 1]
    else:
        local = [k for k in idx if 0 < k < x.size - 1 and sign * (v[k] - v[k - 1]) >= 0 and sign * (v[k] - v[k + 1]) >= 0]
    if local:
        k = max(local, key=lambda i: sign * v[i])
        return Extreme(kind, name, float(x[k]), float(v[k]), float(x[k]), float(v[k]), within=within)
    k = int(idx[np.argmax(sign * v[idx])])
    largest = "largest" if kind == "max" else "smallest"
    if k in (0, x.size - 1):
        return Unresolved(f"the {largest} value is at the grid's {'first' if k == 0 else 'last'} point {name} = {x[k]:.3g}")
    return Unresolved(f"no local {kind}imum in {name} ∈ ({within[0]:.3g}, {within[1]:.3g}] (its {largest} value, at "
                      f"{name} = {x[k]:.3g}, is on the flank of a neighbouring extreme)")


def _mode_windows(modes):
    """(lo, hi] of W around each mode's pseudo-resonance W_n = 1/λ_n² (geometric midpoints; mode 1 up to 4 W_1)."""
    centres = 1.0 / np.asarray(beam.eigenvalues(modes + 1), dtype=float) ** 2
    edges = np.concatenate(([4 * centres[0]], np.sqrt(centres[:-1] * centres[1:])))
    return [(float(edges[n + 1]), float(edges[n])) for n in range(modes)]


def mode_extremes(W, values, modes=5):
    """The pseudo-resonance peak of each beam mode n = 1..``modes`` on a design curve over W.

    Mode n resonates with the shock near ω_n = W λ_n² ≈ 1, i.e. W_n = 1/λ_n²; its peak is the
    largest value between the geometric midpoints of consecutive W_n (above W_1: up to 4 W_1), an
    :class:`Extreme` — or :class:`Unresolved` when no grid point lies there or the largest is at the
    grid's edge (:func:`find_extreme`).
    """
    return [find_extreme(W, values, "max", window) for window in _mode_windows(modes)]


def mode_peaks(W, values, modes=5):
    """The resolved mode peaks of :func:`mode_extremes` as (W, value) grid pairs, up to the first
    mode the grid does not resolve."""
    out = []
    for e in mode_extremes(W, values, modes):
        if not e.resolved:
            break
        out.append((e.x, e.value))
    return out


def _bracket(extreme, x, v, span):
    """(lo, hi): the grid indices :func:`refine` scans between (its docstring says which)."""
    k = int(np.flatnonzero(x == extreme.grid_x)[0])
    sign = 1.0 if extreme.kind == "max" else -1.0
    window = extreme.within

    def reach(step):
        j = k
        while abs(j + step - k) <= span and 0 <= j + step < x.size:
            nxt = j + step
            beyond = sign * (v[nxt] - v[k]) > 0 or (window is not None and not window[0] < x[nxt] <= window[1])
            if abs(nxt - k) > 1 and beyond:
                break
            j = nxt
        return j

    return reach(-1), reach(+1)


def refine(extreme, evaluate, x, values, scan=12, maxiter=10, xatol=2e-4, span=1):
    """Locate ``extreme`` (found at a grid point of the curve ``x``, ``values``) by the solver.

    ``evaluate(xs)`` returns the curve at the abscissae ``xs`` (an array; one call for the scan, one
    per step of the search). The curve is scanned at ``scan`` points log-spaced between the grid
    points up to ``span`` steps either side of the extreme's (1: its neighbours; a jagged curve can
    hide a narrow extreme between two grid points a few steps away) — beyond the neighbours only
    while the grid values stay below the extreme's (above, for a minimum) and inside the extreme's
    window, so the scan stays on this extreme and off a neighbouring one — then searched by a
    bounded scalar minimisation (Brent's, in log x, at most ``maxiter`` solves, to ``xatol`` in
    log x) between the neighbours of the best point scanned. ``maxiter=0`` stops after the scan.
    Returns an :class:`Extreme` with the number of solves.
    """
    if not extreme.resolved:
        return extreme
    from scipy.optimize import minimize_scalar

    x, v = np.asarray(x, dtype=float), np.asarray(values, dtype=float)
    sign = 1.0 if extreme.kind == "max" else -1.0
    window = extreme.within
    lo, hi = _bracket(extreme, x, v, span)
    xs, vs = list(x[lo:hi + 1]), list(v[lo:hi + 1])
    count = 0
    if scan:
        fine = np.geomspace(x[lo], x[hi], scan + 2)[1:-1]
        xs += list(fine)
        vs += list(np.asarray(evaluate(fine), dtype=float))
        count += len(fine)
    order = np.argsort(xs)
    xs, vs = np.asarray(xs)[order], np.asarray(vs)[order]
    j = int(np.argmax(sign * vs))
    best_x, best_v = float(xs[j]), float(vs[j])
    if maxiter and 0 < j < len(xs) - 1:
        calls = []

        def objective(u):
            val = float(np.asarray(evaluate(np.array([math.exp(u)])), dtype=float)[0])
            calls.append((math.exp(u), val))
            return -sign * val

        minimize_scalar(objective, bounds=(math.log(xs[j - 1]), math.log(xs[j + 1])), method="bounded",
                        options=dict(maxiter=maxiter, xatol=xatol))
        count += len(calls)
        for cx, cv in calls:
            if sign * cv > sign * best_v:
                best_x, best_v = cx, cv
    return Extreme(extreme.kind, extreme.name, best_x, best_v, extreme.grid_x, extreme.grid_value, count, window)


_COLUMN = re.compile(r"max_(acc|disp)_ratio_(vacuo|potential|viscous|acoustic)(?:_(beta|Omega|alpha)([0-9.e+-]+))?"
                     r"(?:_(two-wall))?_dimensionless$")


def closure_of(column):
    """The viscous closure of a design-curve column: ``"paper"`` unless the column ends in ``_<closure>_dimensionless``."""
    m = _COLUMN.match(column)
    return m.group(5) if m is not None and m.group(5) else "paper"


def _closure_label(column):
    """'' for the paper's closure, ', two-wall closure' for another (the text added to a claim's place)."""
    closure = closure_of(column)
    return "" if closure == "paper" else f", {closure} closure"


class Refiner:
    """Evaluates the design curves of Figs. 7–9 at new abscissae with the solver
    (:func:`fsilib.sweeps.sweep`, the figures' own parameters), to locate their extremes (:func:`refine`).

    The defaults scan 24 points over three grid steps either side and search with 8 solves: on the
    full Fig. 9(b) grid (200 points over [0.01, 100]) the α = 2 minimum, 0.8702 at the grid point
    Ω = 0.4449, is 0.8595 at Ω = 0.4387 between its neighbours (span 1, 8 points) and 0.8530 at
    Ω = 0.4985 two and a half steps away (span 3), measured.

    ``N``: beam modes (those of the figure data); ``executor``: as for :func:`fsilib.sweeps.sweep` (the
    scan runs on it, the search in this process); ``scan``, ``maxiter``, ``xatol``, ``span``: as for :func:`refine`;
    ``fluids``: the fluid models whose extremes are located (None: all; the others stay at their grid point).
    """

    def __init__(self, N=6, executor="serial", scan=24, maxiter=8, xatol=2e-4, span=3, fluids=None):
        self.N, self.executor, self.scan, self.maxiter, self.xatol, self.span = N, executor, scan, maxiter, xatol, span
        self.fluids = fluids
        self._references = {}

    @classmethod
    def quick(cls, N=6, executor="serial"):
        """The coarse-grid setting (``reproduce --quick``, the notebooks' fast mode): 6 points between the
        grid point's neighbours and 4 search steps, the acoustic extremes left at their grid points
        (an acoustic solve costs 2-7 s at W = 0.3, measured)."""
        return cls(N, executor, scan=6, maxiter=4, span=1, fluids=("vacuo", "potential", "viscous"))

    def curve(self, x_name, column, bracket=None):
        """``evaluate(xs)`` of the curve ``column`` over ``x_name`` (names as in the figures' data).

        ``bracket`` (lo, hi): the range of W every ``xs`` lies in. A W curve of a fluid with memory
        whose sweeps share kernels (``chunk_ratio`` > 1: the acoustic model) is then solved on the
        bracket's one s-grid (the larger window and the higher coverage of lo and hi, as a chunk of
        :func:`fsilib.sweeps.chunk_W` takes its members'): the scan in contiguous parts, one per
        worker, and each single point of the search in this process, where the bracket's kernels are
        computed once for all of them.
        """
        from ..sweeps import _cached_fluid, sweep
        from ..warnings import ValidityWarning

        m = _COLUMN.match(column)
        if m is None:
            raise ValueError(f"column {column!r} is not a design curve of Figs. 7-9")
        quantity, fluid, key, number, closure = m.groups()
        param = _short(x_name)
        if quantity == "acc":  # Figs. 7-8: over W at alpha = 2, gamma = 0.2, M = 1/8
            fixed = dict(M=cases.FIG7["M"], alpha=cases.FIG7["alpha"], gamma=cases.FIG7["gamma"])
            if key is not None:
                fixed[key] = float(number)
            scale = 1.0
            name = "max_tip_acceleration_ratio"
        else:  # Fig. 9: over beta or Omega at W = 0.3, normalised by the potential-flow value
            alpha = float(number)
            fixed = dict(W=cases.FIG9["W"], M=cases.FIG9["M"], alpha=alpha, gamma=cases.FIG9["gamma"])
            scale = 1.0 / self._reference(alpha)
            name = "max_tip_displacement"

        if closure is not None:
            fixed["closure"] = closure
        params = {k: v for k, v in fixed.items() if k not in ("W", "M")}
        if quantity == "acc" and bracket is not None:  # a W curve: its fluid is made of the fixed parameters alone
            model = _cached_fluid(fluid, params)
            if not model.instantaneous and model.chunk_ratio > 1:
                return self._bracket_curve(fluid, model, params, fixed["M"], name, bracket)

        def evaluate(xs):
            ex = self.executor if len(xs) > 1 else "serial"
            with warnings.catch_warnings():  # the figure's own points near these carry the same validity warnings
                warnings.simplefilter("ignore", ValidityWarning)
                return np.asarray(sweep(fluid, param, np.asarray(xs, dtype=float), N=self.N, quantity=name, executor=ex,
                                        progress=False, **fixed).values) * scale

        return evaluate

    def _bracket_curve(self, fluid, model, params, M, quantity, bracket):
        """``evaluate(xs)`` over W in ``bracket`` on the bracket's one s-grid (see :meth:`curve`);
        ``fluid`` the model's name and ``params`` its parameters (for the workers), ``model`` the instance."""
        from ..inverted import SharedKernels
        from ..parallel import cores, process_pool
        from ..sweeps import _chunk, _solve_point, _Serial, _window_and_coverage
        from ..warnings import ValidityWarning

        (t_lo, w_lo), (t_hi, w_hi) = (_window_and_coverage(b, self.N) for b in bracket)
        t_max, max_frequency = max(t_lo, t_hi), max(w_lo, w_hi)
        shared = SharedKernels(model, self.N, t_max, max_frequency)  # nothing is computed until a solve asks

        def scan(xs, ex):
            parts = np.array_split(np.arange(len(xs)), 1 if isinstance(ex, _Serial) else min(cores(), len(xs)))
            futures = [ex.submit(_chunk, fluid, params, [xs[i] for i in part], M, self.N, quantity, t_max,
                                 max_frequency) for part in parts if part.size]
            return np.array([value for f in futures for value, _ in f.result()])

        def evaluate(xs):
            xs = np.asarray(xs, dtype=float)
            if not np.all((xs >= bracket[0] * (1 - 1e-12)) & (xs <= bracket[1] * (1 + 1e-12))):
                raise ValueError(f"W = {xs} is outside the bracket [{bracket[0]:.6g}, {bracket[1]:.6g}] of this curve")
            # the search's exp(log W) may leave the bracket by an ulp: clipped, so that its window stays the bracket's
            xs = [float(w) for w in np.clip(xs, *bracket)]
            with warnings.catch_warnings():  # the figure's own points near these carry the same validity warnings
                warnings.simplefilter("ignore", ValidityWarning)
                if len(xs) > 1:
                    if self.executor is None:  # as sweep: a pool of its own for this call
                        with process_pool(min(cores(), len(xs))) as pool:
                            return scan(xs, pool)
                    return scan(xs, _Serial() if self.executor == "serial" else self.executor)
                return np.array([_solve_point(model, xs[0], M, self.N, quantity, shared)[0]])

        return evaluate

    def _reference(self, alpha):
        if alpha not in self._references:
            from ..responses import solve_shock
            from ..sweeps import _cached_fluid

            p = cases.FIG9
            fluid = _cached_fluid("potential", {"alpha": alpha, "gamma": p["gamma"]})
            self._references[alpha] = float(solve_shock(fluid, p["W"], p["M"], N=self.N).max_tip_displacement)
        return self._references[alpha]

    def locates(self, column):
        """True when the extremes of the design curve ``column`` are located (its fluid is one of ``fluids``)."""
        m = _COLUMN.match(column)
        return self.fluids is None or m is None or m.group(2) in self.fluids

    def __call__(self, extreme, x_name, column, x, values):
        if not self.locates(column):
            return extreme
        bracket = None
        if extreme.resolved:
            xv = np.asarray(x, dtype=float)
            lo, hi = _bracket(extreme, xv, np.asarray(values, dtype=float), self.span)
            bracket = (float(xv[lo]), float(xv[hi]))
        return refine(extreme, self.curve(x_name, column, bracket), x, values, self.scan, self.maxiter, self.xatol,
                      self.span)


def locate(data, column, kind="max", within=None, refiner=None):
    """The extreme of ``data[column]`` over the data's first column (its abscissa): on the grid
    (:func:`find_extreme`), then located by ``refiner`` (a :class:`Refiner`; None: the grid point)."""
    x_name = next(iter(data))
    x, v = data[x_name], data[column]
    e = find_extreme(x, v, kind, within, _short(x_name))
    return refiner(e, x_name, column, x, v) if refiner is not None and e.resolved else e


def _mode_peaks(data, column, refiner, modes=5):
    x_name = next(iter(data))
    found = mode_extremes(data[x_name], data[column], modes)
    if refiner is None:
        return found
    return [refiner(e, x_name, column, data[x_name], data[column]) if e.resolved else e for e in found]


def _same_footing(*extremes):
    """The extremes of one comparison, all located or all on the grid: when one of them was left at its
    grid point (a :class:`Refiner` restricted to some fluids), the others are compared at theirs too
    (a located peak is never below its grid value, so mixing the two biases the comparison)."""
    if all(e.evaluations for e in extremes) or not any(e.evaluations for e in extremes):
        return extremes
    return tuple(e.on_grid for e in extremes)


def _curves(data):
    """(column, values) of a figure's data without its error-estimate columns."""
    return [(k, v) for k, v in data.items() if not k.endswith(ERROR_SUFFIX)]


def _column(data, prefix, contains=""):
    return next(k for k, _ in _curves(data) if k.startswith(prefix) and contains in k)


def _unresolved(where, claim, items, grid, details=None):
    """A NOT RESOLVED verdict: ``items`` are (label, Unresolved) pairs; ``grid`` the abscissa's array and name."""
    x, name = grid
    value = f"grid {name} ∈ [{x[0]:.3g}, {x[-1]:.3g}], {len(x)} points"
    return Verdict(where, claim, value, NOT_RESOLVED, "; ".join(f"{label}: {u.reason}" for label, u in items), details or {})


def _points(n):
    return f"{n} point{'s' if n != 1 else ''}"
