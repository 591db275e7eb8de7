"""Convergence control: choose the number of beam modes N to a requested tolerance (paper §4.1).

The truncated modal system of Eqs. (37)–(42) keeps the first N beam modes. The paper uses "three
to nine" modes without a convergence criterion. :func:`converged_shock` adds modes one at a time,
re-solving the sine-wave shock of Eqs. (63)–(64) with :func:`fsilib.responses.solve_shock`, until
the design quantities (§5.2–5.3)

* ``max_tip_displacement``        max_t |x(1, t)|,
* ``max_tip_acceleration_ratio``  max_t |ẍ_a(1, t)| / ½,

change by less than ``tol`` (relative to their size) for ``confirm`` consecutive increments of N,
and then checks that the solution's own error estimate (inversion error, truncation of the
vertical fluid-mode series; :class:`fsilib.responses.ShockResult`) is below ``tol`` too — for a
Laplace inversion after doubling its frequency coverage up to ``COVERAGE_DOUBLINGS`` times if
needed (the acoustic model at small W: ``solve_shock(max_frequency=)``). When either
fails within ``N_max`` modes a :class:`fsilib.errors.ConvergenceError` says what was reached (N, the
last changes, the error estimate) — the function never returns an unconverged result.

Rates measured (``tests/test_convergence.py``, ``benchmarks/convergence_in_N.py``): the tip displacement
converges fast (relative changes ~1e-9 by N ≈ 10 for W = 0.3 and 1), the tip acceleration slowly:
its changes stay at 1e-5–1e-4 up to N = 20, because every mode answers the slope jumps of ẍ_i at
t = 0 and 2π with a free vibration whose acceleration at the tip decays only algebraically in n.
Ask for the acceleration with a loose tolerance (1e-3), or for the displacement alone.

``python -m fsilib solve`` uses it by default (``--tol``, default 1e-3: met at N = 6 in vacuo, 7 for
potential and viscous flow, 5 for the acoustic model, W = 0.3, M = 1/8, alpha = 2, gamma = 0.2,
beta = 1000, Omega = 1; a ConvergenceError is exit code 3 there).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .errors import ConvergenceError
from .precision import warned
from .validation import MAX_MODES, check_digits, check_int, check_real

__all__ = ["converged_shock", "ConvergedShock", "DESIGN_QUANTITIES", "N_MAX_DEFAULT", "DEFAULT_TOL"]

#: the design quantities of §5.2–5.3 monitored by default
DESIGN_QUANTITIES = ("max_tip_displacement", "max_tip_acceleration_ratio")
#: default largest number of beam modes tried (cost grows like N^3 per solve; N = 20 ≈ 7 s modal)
N_MAX_DEFAULT = 20
#: relative tolerance of the automatic N of the command line (solve, design): met at N = 5-7 for the
#: four fluids at W = 0.3 (M = 1/8, alpha = 2, gamma = 0.2), where 1e-4 needs N = 10-13 at 2-4x the
#: cost and 1e-5 is not reached by N = 20 (benchmarks/convergence_in_N.py)
DEFAULT_TOL = 1e-3
#: when N is converged but the inversion's error estimate is not below tol, the frequency coverage
#: (``solve_shock(max_frequency=)``, default max(ω_N, 1)) is doubled up to this many times: the
#: acoustic model's undamped poles at every frequency make its inversion error fall like
#: coverage^-3 (acceleration) to ^-5 (displacement), measured at W = 0.1, 0.3, N = 3
COVERAGE_DOUBLINGS = 4


@dataclass(frozen=True)
class ConvergedShock:
    """A sine-shock solution whose design quantities are converged in N.

    Attributes
    ----------
    result : ShockResult
        The solution at the final N.
    N : int
        Number of beam modes of ``result``.
    tol : float
        The tolerance that was met (relative change and relative error estimate).
    last_change : dict
        Relative change of each monitored quantity at the last increment N−1 → N.
    history : list of dict
        One entry per N tried: ``{"N": n, quantity: value, ...}`` (floats), then one per doubling
        of the inversion's frequency coverage, if any (with ``"max_frequency"``).
    quantities : tuple of str
        The monitored quantities.
    """

    result: object
    N: int
    tol: float
    last_change: dict
    history: list = field(default_factory=list)
    quantities: tuple = DESIGN_QUANTITIES

    def __getattr__(self, name):  # the design quantities of the final result, e.g. .max_tip_displacement
        if name in ("result", "__setstate__", "__getstate__"):
            raise AttributeError(name)
        return getattr(self.result, name)


def _widen_coverage(result, errors, tol, quantities, history, fluid, W, M, N, t_max, digits, Q, method,
                    kernels=None):
    """Double the inversion's frequency coverage (≤ COVERAGE_DOUBLINGS times) until, for every
    quantity, the error estimate *and* the change from the previous coverage are below tol (relative);
    ``errors`` returned are the larger of the two per quantity. The last result is returned either
    way (the caller raises). The change is needed because the acoustic estimate alone is not always a
    bound at small W (measured: the comment of fsilib.sweeps.POINT_TOL). ``kernels``: the
    :class:`~fsilib.inverted.SharedKernels` of the first solve (a sweep chunk's), whose wider
    coverages (:meth:`~fsilib.inverted.SharedKernels.at_coverage`) the chunk's points then share."""
    from .responses import solve_shock

    coverage = float(result.settings["max_frequency"])
    for _ in range(COVERAGE_DOUBLINGS):
        coverage *= 2
        previous = result
        shared = None if kernels is None else kernels.at_coverage(coverage)
        result = solve_shock(fluid, W, M, N=N, t_max=t_max, digits=digits, Q=Q, method=method,
                             max_frequency=coverage, kernels=shared)
        errors = {q: max(_relative_error(result, q), _relative_change(result, previous, q)) for q in quantities}
        history = history + [dict(N=N, max_frequency=coverage, **{q: float(getattr(result, q)) for q in quantities})]
        if max(errors.values()) < tol:
            break
    return result, errors, history


def _relative_change(result, previous, quantity):
    value = abs(float(getattr(result, quantity)))
    change = abs(float(getattr(result, quantity)) - float(getattr(previous, quantity)))
    return change / value if value > 0 else change


def _relative_error(result, quantity):
    value = abs(float(getattr(result, quantity)))
    err = float(result.error_estimate.get(quantity, float("inf")))
    return err / value if value > 0 else err


def converged_shock(fluid, W, M, tol=1e-8, N_max=N_MAX_DEFAULT, digits=None, *, N_start=1, confirm=2,
                    quantities=DESIGN_QUANTITIES, Q=None, t_max=None, method=None):
    """The sine-wave shock (Eqs. 63–64) with N chosen so that the design quantities are converged.

    Parameters
    ----------
    fluid : FluidModel
        ``InVacuo``, ``Potential``, ``Viscous`` or ``Acoustic``.
    W, M : float or decimal string
        Dimensionless frequency (> 0) and density ratio (≥ 0), Eq. (3). They, ``t_max`` and the
        fluid's parameters accept decimal strings; with digits they are taken exactly (a float that
        is not an exact decimal issues one PrecisionWarning, :mod:`fsilib.precision`).
    tol : float
        Relative tolerance, 0 < tol < 1: the monitored quantities must change by less than
        ``tol``·|value| for ``confirm`` consecutive increments of N, and the error estimate of the
        final result must be below ``tol``·|value|.
    N_max : int
        Largest number of beam modes tried (≥ N_start + confirm).
    digits : int, optional
        None (double precision: tol ≥ 1e-13 is meaningful) or mpmath digits (≥ 15).
    N_start : int
        First N (≥ 1).
    confirm : int
        Number of consecutive increments whose change must be below tol (≥ 1; 2 by default, since
        the change is not monotone in N: a mode can contribute little by accident).
    quantities : tuple of str
        Subset of :data:`DESIGN_QUANTITIES` to monitor.
    Q, t_max, method : passed to :func:`fsilib.responses.solve_shock` (the same window for every N:
        ``t_max=None`` is the default window of W, which does not depend on N).

    Returns
    -------
    ConvergedShock

    Raises
    ------
    ValueError
        Bad arguments.
    ConvergenceError
        The changes did not fall below tol by N_max, or they did but the error estimate of the
        solution exceeds tol (``exc.reached``: N, last_change, error_estimate, history).
    """
    from .responses import _inputs, default_window

    if digits is not None:
        digits = check_digits(digits)
    v = _inputs(digits, fluid, W=W, M=M, t_max=t_max)  # warns once: the solves below run under warned()
    W, M, t_max = v["W"], v["M"], v["t_max"]
    tol = check_real("tol", tol, lo=0, hi=1, lo_open=True, hi_open=True, what="relative tolerance")
    N_start = check_int("N_start", N_start, lo=1, what="first number of beam modes")
    confirm = check_int("confirm", confirm, lo=1, what="consecutive increments of N below tol")
    N_max = check_int("N_max", N_max, lo=N_start + confirm, hi=MAX_MODES,
                      what=f"largest number of beam modes, at least N_start + confirm = {N_start + confirm}")
    if isinstance(quantities, str):
        quantities = (quantities,)
    quantities = tuple(quantities)
    if not quantities or any(q not in DESIGN_QUANTITIES for q in quantities):
        raise ValueError(f"quantities = {quantities!r} is not valid: quantities must be a non-empty subset "
                         f"of {DESIGN_QUANTITIES}")
    if t_max is None:  # one window for every N (default_window validates W itself)
        W = check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency")
        t_max = default_window(W, digits)

    with warned():
        return _converge_in_N(fluid, W, M, tol, N_start, N_max, confirm, quantities, Q, t_max, digits, method)


def _converge_in_N(fluid, W, M, tol, N_start, N_max, confirm, quantities, Q, t_max, digits, method):
    """The loop of :func:`converged_shock` over N, on validated and converted inputs."""
    from .responses import solve_shock

    history, previous, below, changes = [], None, 0, {}
    result = None
    for N in range(N_start, N_max + 1):
        result = solve_shock(fluid, W, M, N=N, t_max=t_max, digits=digits, Q=Q, method=method)
        values = {q: float(getattr(result, q)) for q in quantities}
        history.append(dict(N=N, **values))
        if previous is not None:
            changes = {q: abs(values[q] - previous[q]) / max(abs(values[q]), 1e-300) for q in quantities}
            below = below + 1 if max(changes.values()) < tol else 0
            if below >= confirm:
                errors = {q: _relative_error(result, q) for q in quantities}
                if max(errors.values()) >= tol and result.method != "modal":
                    result, errors, history = _widen_coverage(result, errors, tol, quantities, history,
                                                              fluid, W, M, N, t_max, digits, Q, method)
                if max(errors.values()) >= tol:
                    worst = max(errors, key=errors.get)
                    raise ConvergenceError(
                        f"converged in N (N = {N}, last relative change {changes[worst]:.2e} of {worst}) but the "
                        f"solution's relative error estimate {errors[worst]:.2e} is not below tol = {tol:g} "
                        f"(method {result.method}, Q = {result.fluid_modes}, digits = {digits}, frequency "
                        f"coverage {result.settings.get('max_frequency', float('nan')):.4g}): "
                        "raise digits or Q, or loosen tol",
                        reached=dict(N=N, last_change=changes, error_estimate=errors, tol=tol, history=history),
                        result=result)
                return ConvergedShock(result, N, tol, changes, history, quantities)
        previous = values
    worst = max(changes, key=changes.get)
    errors = {q: _relative_error(result, q) for q in quantities}
    raise ConvergenceError(
        f"not converged in N: N_max = {N_max} beam modes reached with last relative change "
        f"{changes[worst]:.2e} of {worst} (tol = {tol:g}, {below} of {confirm} consecutive changes below tol; "
        f"relative error estimate {max(errors.values()):.2e}); raise N_max or loosen tol"
        + (" (the tip acceleration converges slowly in N)" if worst == "max_tip_acceleration_ratio" else ""),
        reached=dict(N=N_max, last_change=changes, error_estimate=errors, tol=tol, history=history),
        result=result)
