r"""The fluid-coupled shock response spectrum of a sampled record: the design quantities of §5.2–5.3
for any base acceleration.

The paper's Figs. 7–10 plot, against the beam's frequency W, the peak tip response to the sine shock
of Eq. (63). Here the same two quantities are computed for a record ẍ_i(t) (a :class:`fsilib.records.Record`,
its piecewise-linear interpolant, zero after the last sample t_K):

* ``max_tip_acceleration_ratio`` = max |ẍ_a(1, t)| / max |ẍ_i(t)|,
* ``max_tip_displacement`` = max |x(1, t)|,

over the window 0 ≤ t ≤ t_K + 3·(2π/(W λ₁²)) (:func:`record_window`; for the sine shock t_K = 2π,
peak ½: the window and the ratio of :func:`fsilib.responses.solve_shock`).

Method. By Eq. (42) the tip response is an exact superposition over the record's knots of four tip
basis functions, the tip projections φ(1)ᵀ of the ramp, step, impulse and impulse-derivative responses
R, U, H, H' (:mod:`fsilib.records`):

.. math:: x(1,t) = \sum_k S_k r(t-t_k) + J_k u(t-t_k),\qquad
          \ddot x(1,t) = \sum_k S_k h(t-t_k) + J_k h'(t-t_k),

with S_k the slope changes and J_k the end jumps of the interpolant. r, u, h, h' are closed forms of
the coupled modes (Eqs. 36–42 with a constant added mass: in vacuo, potential flow) or one Laplace
inversion of the tip-projected transforms on the fixed window (viscous, acoustic), so every W of a
sweep shares the fluid kernels (:class:`fsilib.inverted.SharedKernels`); the basis and its sums over
the knots are :class:`fsilib.tip_basis.TipEvaluator`. The maxima are sampled at 24 points per period
of the highest mode and each of the largest local maxima is refined by nested grid search (robust at
the kinks ẍ_a has at the knots).

Error estimate of each point (absolute, in the quantity's unit): the basis functions' own estimate at
the time of the maximum (inversion estimate or rounding) summed over the knots with weights |S_k|,
|J_k|; the rounding of the superposition; for the modal forms, the change of the maximum when every
added-mass entry moves by the fluid-mode series' tail bound (as :func:`fsilib.responses.solve_shock`).
The piecewise-linear interpolant *is* the input: no interpolation error enters the estimate.

Interpolation estimate (reported separately, ``interpolation_estimate``): if the record samples a
smooth signal g, the interpolant exceeds g by ½ g''(t − t_k)(t_{k+1} − t) on each interval, on average
h²g''/12. The response moves by the response to the record b_k = h̄_k² g''_k/12 (g''_k from the second
differences of the samples, 0 at the end knots), and ẍ_a in addition by the pointwise excess at the
time of the maximum: first order in h², the difference a record of a smooth signal makes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import beam
from .tip_basis import TipEvaluator

__all__ = ["record_window", "RecordShockResult", "record_shock", "interpolation_record", "TipEvaluator",
           "record_scales", "dimensional_spectrum", "FREQUENCY_UNITS", "classical_spectrum", "decaying_burst"]

#: local maxima of the sampled history refined per quantity
CANDIDATES = 6
#: nested grid search of a maximum: points per bracket and rounds (the bracket shrinks 5x per round:
#: after 12 rounds it is 2·0.2^12 ≈ 8e-9 of a sampling step, a value error ~ (2π/24·8e-9)²/2 ≈ 1e-18)
ZOOM_POINTS = 11
ZOOM_ROUNDS = 12
#: inverted fluids: lattice maxima refined, and Newton steps (from a lattice point, ω δt ≤ 0.13: the
#: error of the time falls ~ 0.13 → 1e-2 → 7e-5 → 1e-8 (ω units), the value's as its square)
NEWTON_CANDIDATES = 3
NEWTON_STEPS = 4
#: sampling pass: points per period of the highest coupled mode (as fsilib.responses)
PER_PERIOD = 24


def record_window(W, t_end):
    """t_K + 3·(2π/ω₁), ω₁ = W λ₁²: the record and three periods of the first in vacuo mode."""
    return float(t_end) + 3 * 2 * math.pi / (float(W) * float(beam.eigenvalue(1)) ** 2)


def interpolation_record(record):
    """(b, c): the record of the mean interpolation excess b_k = h̄_k² g''_k/12 and the curvatures g''_k.

    g''_k = 2 S_k/(h_{k−1} + h_k) (the second difference of the samples), h̄_k² = (h_{k−1}² + h_k²)/2, at
    the interior knots; 0 at the end knots (the signal's own start and stop, not a curvature).
    """
    from .records import Record

    h = np.diff(record.t)
    c = np.zeros(record.t.size)
    if record.t.size > 2:
        c[1:-1] = 2 * record.slope_changes[1:-1] / (h[:-1] + h[1:])
    hbar2 = np.zeros(record.t.size)
    hbar2[1:-1] = (h[:-1] ** 2 + h[1:] ** 2) / 2
    return Record(record.t, hbar2 * c / 12, record.name + " (interpolation excess)"), c


def _polynomial_max(grid, values, t0, points=9, degree=6):
    """max |f| of a smooth f near t0 from its lattice values: a degree-6 fit through the 9 lattice points
    around t0, maximised on a fine grid of the central ±2 steps."""
    i = int(np.clip(np.searchsorted(grid, t0), points // 2, grid.size - 1 - points // 2))
    sl = slice(i - points // 2, i + points // 2 + 1)
    dt = grid[1] - grid[0]
    u = (grid[sl] - grid[i]) / dt
    coef = np.polyfit(u, values[sl], degree)
    fine = np.linspace(-2, 2, 4001)
    return float(np.max(np.abs(np.polyval(coef, fine))))


def _newton_max(ev, record, grid, values, kind, t_window):
    """max |f| for an inverted evaluator: the largest lattice samples, each refined by Newton steps on
    f' (f', f'' from the basis at the delays); a step is kept within one lattice step, and a maximum
    at a kink (a knot of ẍ_a) stays at its sample. Returns (value, time)."""
    from .maxima import _candidates

    dt = float(grid[1] - grid[0])
    cand = _candidates(values, NEWTON_CANDIDATES)
    best_v, best_t = float(np.max(np.abs(values))), float(grid[int(np.argmax(np.abs(values)))])
    t = grid[cand].astype(float)
    start = t.copy()
    for _ in range(NEWTON_STEPS):
        f, f1, f2 = ev.derivatives(record, t, kind)
        i = int(np.argmax(np.abs(f)))
        if abs(f[i]) > best_v:
            best_v, best_t = float(abs(f[i])), float(t[i])
        with np.errstate(divide="ignore", invalid="ignore"):
            new = t - f1 / f2
        new = np.where(np.isfinite(new) & (np.abs(new - start) <= dt), new, t)
        new = np.clip(new, 0.0, t_window)
        if np.all(np.abs(new - t) <= 1e-12 * max(t_window, 1.0)):
            break
        t = new
    f = ev.derivatives(record, t, kind)[0]
    i = int(np.argmax(np.abs(f)))
    if abs(f[i]) > best_v:
        best_v, best_t = float(abs(f[i])), float(t[i])
    return best_v, best_t


def _sampling_grid(record, t_window, omega_max):
    """Uniform times 0..t_window, 24 per period of ω_max; on a uniform record a step dividing its own,
    so that the delays t_j − t_k lie on one lattice (few distinct delays for an inversion)."""
    n = max(2000, int(PER_PERIOD * omega_max * t_window / (2 * math.pi)) + 1)
    dt = t_window / (n - 1)
    h = np.diff(record.t)
    if np.all(np.abs(h - h[0]) <= 1e-9 * h[0]) and abs(record.t[0] / h[0] - round(record.t[0] / h[0])) < 1e-9:
        dt = h[0] / math.ceil(h[0] / dt)
    grid = dt * np.arange(int(math.floor(t_window / dt * (1 + 1e-12))) + 1)
    grid = grid[grid <= t_window]
    if grid[-1] < t_window:
        grid = np.append(grid, t_window)
    return grid


def _zoom_max(f, grid, values, t_window):
    """max |f| over [0, t_window]: the largest sampled local maxima, each refined by nested grid search.

    f maps an array of times to an array of values. Returns (value, time)."""
    from .maxima import _candidates

    cand = _candidates(values, CANDIDATES)
    lo = grid[np.maximum(cand - 1, 0)]
    hi = grid[np.minimum(cand + 1, grid.size - 1)]
    best_v, best_t = float(np.max(np.abs(values))), float(grid[int(np.argmax(np.abs(values)))])
    u = np.linspace(0.0, 1.0, ZOOM_POINTS)
    for _ in range(ZOOM_ROUNDS):
        pts = lo[:, None] + (hi - lo)[:, None] * u[None, :]
        pts = np.clip(pts, 0.0, t_window)
        v = np.abs(np.asarray(f(pts.ravel()), dtype=float)).reshape(pts.shape)
        j = np.argmax(v, axis=1)
        rows = np.arange(cand.size)
        top = v[rows, j]
        i = int(np.argmax(top))
        if top[i] > best_v:
            best_v, best_t = float(top[i]), float(pts[i, j[i]])
        lo = pts[rows, np.maximum(j - 1, 0)]
        hi = pts[rows, np.minimum(j + 1, ZOOM_POINTS - 1)]
    return best_v, best_t


def _peak_shortfall(record):
    """|peak of the parabola through the largest sample and its neighbours| − max|a_k| (≥ 0): by how
    much the samples miss the peak of the smooth signal they sample (0 at an end knot)."""
    k = int(np.argmax(np.abs(record.a)))
    if k == 0 or k == record.t.size - 1:
        return 0.0
    tt, aa = record.t[k - 1:k + 2] - record.t[k], record.a[k - 1:k + 2]
    c2, c1, c0 = np.polyfit(tt, aa, 2)
    if c2 == 0:
        return 0.0
    tv = -c1 / (2 * c2)
    if not tt[0] <= tv <= tt[2]:
        return 0.0
    return max(abs(c0 + c1 * tv + c2 * tv**2) - abs(record.a[k]), 0.0)


@dataclass(frozen=True)
class RecordShockResult:
    """The two design quantities of a record at one (fluid, W, M), with their error estimates.

    ``error_estimate`` and ``interpolation_estimate`` are dicts by quantity (absolute, in the
    quantity's unit; ``interpolation_estimate["max_tip_acceleration"]``: that of max|ẍ_a(1, t)| itself,
    the ratio's less the change of the record's peak); ``peak`` is max|ẍ_i| of the record; ``t_max``
    the window.
    """

    max_tip_displacement: float
    time_of_max_displacement: float
    max_tip_acceleration_ratio: float
    time_of_max_acceleration: float
    t_max: float
    peak: float
    modes: int
    method: str
    error_estimate: dict
    interpolation_estimate: dict
    settings: dict = field(default_factory=dict)


def record_shock(fluid, W, M, record, N=6, Q=None, method=None, kernels=None):
    """The shock response spectrum point of a record: tip maxima over 0 ≤ t ≤ :func:`record_window`.

    Parameters
    ----------
    fluid : FluidModel; W, M : Eq. (3); record : :class:`fsilib.records.Record`; N : beam modes
    Q : vertical fluid modes (None: automatic); method : "modal" or a Laplace method (None: as solve_shock)
    kernels : instantaneous kernels (modal) or a SharedKernels (inversion) shared across a sweep

    Returns
    -------
    RecordShockResult (the sine shock of Eq. (63) sampled finely gives solve_shock's values to its
    ``interpolation_estimate``)
    """
    from .validation import check_modes, check_real

    N = check_modes(N)
    W = float(check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency"))
    M = float(check_real("M", M, lo=0, what="density ratio"))
    peak = record.peak
    if not peak > 0:
        raise ValueError(f"{record.name}: every sample is 0: the acceleration ratio needs a record with max|a_k| > 0")
    t_window = record_window(W, record.end)
    ev = TipEvaluator(fluid, N, W, M, t_window, Q=Q, method=method, kernels=kernels)
    t_window = record_window(W, record.end)
    grid = _sampling_grid(record, t_window, ev.omega_max)
    if ev.method == "modal":
        first = ev.response(record, grid)
        xd, td = _zoom_max(lambda t: ev.response(record, t)["x"], grid, first["x"], t_window)
        xa, ta = _zoom_max(lambda t: ev.response(record, t)["acc"], grid, first["acc"], t_window)
    else:
        lattice = ev.lattice(record, float(grid[1] - grid[0]), t_window)
        if lattice is None:  # a record off any lattice: every delay evaluated directly
            first = ev.response(record, grid)
        else:
            grid, first = lattice
        xd, td = _newton_max(ev, record, grid, first["x"], "x", t_window)
        xa, ta = _newton_max(ev, record, grid, first["acc"], "acc", t_window)
    at = ev.response(record, np.array([td, ta]))
    err = {"max_tip_displacement": float(at["x_error"][0]) + 1e-15 * xd,
           "max_tip_acceleration_ratio": (float(at["acc_error"][1]) + 1e-15 * xa) / peak}
    shifted = ev.tail_shifted()
    if shifted is not None:  # first order in the added-mass change: the value moves as at the time of the maximum
        moved = shifted.response(record, np.array([td, ta]))
        err["max_tip_displacement"] += abs(abs(moved["x"][0]) - xd)
        err["max_tip_acceleration_ratio"] += abs(abs(moved["acc"][1]) - xa) / peak
    b, curvature = interpolation_record(record)
    db = ev.response(b, np.array([td]))
    # the acceleration of the smooth signal: the sampled history less the response to the interpolant's
    # excess (the scallops ½ g''(t − t_k)(t_{k+1} − t)), maximised near the sampled maximum
    if ev.method != "modal" and getattr(ev, "_lattice", None) is not None:
        corrected = first["acc"] - ev.lattice_scallop(record, curvature, grid)
        xa_smooth = _polynomial_max(grid, corrected, ta)
    else:
        h_loc = float(np.max(np.diff(record.t)))
        local = np.linspace(max(ta - 2 * h_loc, 0.0), min(ta + 2 * h_loc, t_window), 41)
        smooth = lambda t: ev.response(record, t)["acc"] - ev.scallop_acceleration(record, curvature, t)
        xa_smooth, _ = _zoom_max(smooth, local, smooth(local), t_window)
    interp = {"max_tip_displacement": abs(float(db["x"][0])),
              "max_tip_acceleration_ratio": abs(xa - xa_smooth + xa / peak * _peak_shortfall(record)) / peak,
              "max_tip_acceleration": abs(xa - xa_smooth)}
    return RecordShockResult(xd, td, xa / peak, ta, t_window, peak, N, ev.method, err, interp,
                             settings={"samples": int(grid.size), "max_frequency": ev.omega_max,
                                       "knots": int(record.t.size), "fluid_modes": ev.fluid_modes,
                                       "interpolation": "piecewise linear, zero outside [t_0, t_K] (exact input)"})


def decaying_burst(t_end=8.0, step=0.02, frequencies=(1.0, 2.6), amplitudes=(1.0, 0.6), decay=0.5, name="burst"):
    """A measured-like record, a decaying two-frequency burst: Σ_j A_j sin(ω_j t)·e^{−decay t} under a
    (1 − cos(2πt/t_end))/2 taper (zero at both ends), sampled with ``step`` on [0, t_end] (dimensionless,
    Table 1a)."""
    from .records import make_record

    t = np.linspace(0.0, t_end, int(round(t_end / step)) + 1)
    taper = (1 - np.cos(2 * np.pi * t / t_end)) / 2
    a = sum(A * np.sin(w * t) for A, w in zip(amplitudes, frequencies)) * np.exp(-decay * t) * taper
    return make_record(t, a, name=name)


#: the units a natural frequency is given in, and its factor to rad/s
FREQUENCY_UNITS = {"Hz": 2 * math.pi, "rad/s": 1.0}


def record_scales(record_si):
    """(ω_i, U_i) that make a record in s and m/s² dimensionless (Table 1a) as the sine shock is: its
    last time t_K maps to 2π (ω_i = 2π/t_K) and its peak to ½ (U_i = 2 a_peak/ω_i, as
    :mod:`fsilib.parameters` for the shock of Eq. 63)."""
    omega_i = 2 * math.pi / record_si.end
    return omega_i, 2 * record_si.peak / omega_i


def dimensional_spectrum(fluid, record_si, natural_frequencies, *, unit="Hz", M, alpha=None, gamma=None, R1=None,
                         nu=None, c_f=None, N=6, quantity="max_tip_acceleration_ratio", executor=None, progress=None,
                         closure=None):
    """A record's shock response spectrum from SI input, with SI outputs.

    Parameters
    ----------
    fluid : "vacuo", "potential", "viscous" or "acoustic"
    record_si : :class:`fsilib.records.Record` with t in s and ẍ_i in m/s² (``read_record(path)`` of a
        file in those units, or ``make_record``)
    natural_frequencies : the beam's first natural frequency in vacuo, ω₁ = W λ₁² ω_i, in ``unit``
    unit : "Hz" (cyclic, ω₁ = 2π f₁) or "rad/s"
    M, alpha, gamma : Eqs. (3), (16); R1 (m) with nu (m²/s, viscous: β = R₁²ω_i/ν, Eq. 16) or c_f
        (m/s, acoustic: Ω = R₁ω_i/c_f, Eq. 17)
    N, quantity, executor, progress, closure : as :func:`fsilib.sweeps.sweep`

    Returns
    -------
    xarray.DataArray over ``natural_frequency`` (in ``unit``), with coordinates W, ``error_estimate``
    and ``interpolation_estimate``: ``max_tip_acceleration_m_s2`` (max|ẍ_a(1, t)|, m/s²) or
    ``max_tip_displacement_m`` (max|x(1, t)|, m). The scales ω_i, U_i (:func:`record_scales`) are
    internal: the result does not depend on them.
    """
    from .parameters import compressibility_number, scales, stokes_number
    from .records import make_record
    from .sweeps import sweep
    from .validation import check_array, check_choice, check_real

    check_choice("unit", unit, tuple(FREQUENCY_UNITS))
    f = check_array("natural_frequencies", natural_frequencies, lo=0, lo_open=True, what="first natural frequency")
    omega_i, U_i = record_scales(record_si)
    k = scales(omega_i, U_i)
    record = make_record(record_si.t / k["time_s"], record_si.a / k["acceleration_m_s2"], name=record_si.name)
    W = f * FREQUENCY_UNITS[unit] / (omega_i * float(beam.eigenvalue(1)) ** 2)
    from .fluids import PARAMETERS

    check_choice("fluid", fluid, tuple(PARAMETERS))
    beta = Omega = None
    if "beta" in PARAMETERS[fluid]:  # the Stokes number from the record's time scale (Eq. 16)
        R1, nu = (check_real(n, v, lo=0, lo_open=True, what=w) for n, v, w in
                  (("R1", R1, "beam radius (m)"), ("nu", nu, "kinematic viscosity (m^2/s)")))
        beta = float(stokes_number(omega_i, R1, nu))
    if "Omega" in PARAMETERS[fluid]:  # the compressibility number from it (Eq. 17)
        R1, c_f = (check_real(n, v, lo=0, lo_open=True, what=w) for n, v, w in
                   (("R1", R1, "beam radius (m)"), ("c_f", c_f, "speed of sound (m/s)")))
        Omega = float(compressibility_number(omega_i, R1, c_f))
    curve = sweep(fluid, "W", W, M=M, alpha=alpha, gamma=gamma, beta=beta, Omega=Omega, N=N, quantity=quantity,
                  executor=executor, progress=progress, closure=closure, excitation=record)
    if quantity == "max_tip_displacement":
        factor, name = k["displacement_m"], "max_tip_displacement_m"
    else:  # the ratio to the record's peak, times the peak
        factor, name = record_si.peak, "max_tip_acceleration_m_s2"
    attrs = dict(curve.attrs, omega_i=omega_i, U_i=U_i, unit=unit, peak_acceleration_m_s2=record_si.peak,
                 window=f"0 <= t <= t_K + 3 periods of the first mode, t_K = {record_si.end!r} s")
    if beta is not None:
        attrs["beta"] = beta
    if Omega is not None:
        attrs["Omega"] = Omega
    # the peak acceleration in m/s² is max|ẍ_a| itself: its estimate without the change of the record's peak
    return _si_curve(curve, factor, name, f, attrs, "interpolation_estimate_response")


def _si_curve(curve, factor, name, f, attrs, estimate):
    """The dimensionless W curve as an SI curve over the natural frequency (values and estimates × factor)."""
    import xarray as xr

    return xr.DataArray(curve.values * factor, dims=("natural_frequency",), name=name, attrs=attrs,
                        coords={"natural_frequency": f, "W": ("natural_frequency", curve.coords["W"].values),
                                "error_estimate": ("natural_frequency", curve.error_estimate.values * factor),
                                "interpolation_estimate": ("natural_frequency",
                                                           curve[estimate].values * factor)})


def classical_spectrum(record, omega):
    """The classical (single-oscillator, undamped) shock response spectrum of a record: for each ω,
    max_t |z̈ + ẍ_i| / max|ẍ_i| with z̈ + ω² z = −ẍ_i from rest, over 0 ≤ t ≤ t_K + 3·2π/ω.

    The same exact superposition as :func:`record_shock` with one mode of frequency ω, unit
    participation and unit tip value (the beam in vacuo is this sum over its modes, weighted by φ_n⁰
    and φ_n(1)). Returns an array (len(omega),).
    """
    from .validation import check_array

    omega = check_array("omega", np.atleast_1d(omega), lo=0, lo_open=True, what="oscillator frequency")
    out = np.empty(omega.size)
    for i, w in enumerate(omega):
        ev = TipEvaluator.oscillator(float(w))
        t_window = record.end + 3 * 2 * math.pi / float(w)
        grid = _sampling_grid(record, t_window, max(float(w), 1.0))
        first = ev.response(record, grid)
        out[i] = _zoom_max(lambda t: ev.response(record, t)["acc"], grid, first["acc"], t_window)[0] / record.peak
    return out
