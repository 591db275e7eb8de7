r"""Numerical inverse Laplace transforms on a whole time grid (paper Eq. 40).

The coupled modal system of the paper (Eqs. 37–40) is solved in the Laplace domain; the modal
coefficients x_n(t) = L⁻¹[x̂_n(s)](t) are then obtained "by a FFT-based algorithm together with a
quotient-difference algorithm" (paper §5, Brancik 2001, 2003). This module provides that inversion
behind one interface::

    invert(F, t, method=..., digits=None, **settings) -> Inversion(values, error_estimate, method, settings)

and states, for each method, where it is valid. ``F`` is *vectorised*: it is called with a 1-D array
of Laplace variables s (complex128 numpy in double precision, numpy object array of ``mpmath.mpc``
when ``digits=D``) and returns an array whose first axis runs over s (further axes allowed: a
vector of modes (len(s), N), a matrix (len(s), N, N) ...). All the samples a method needs are
requested in **one call** of F (batching matters when F costs ~1 ms per s in double and ~1 s per s
at 30 digits).

Methods and their validity
--------------------------
``"dehoog"`` (double and mpmath precision) — de Hoog, Knight & Stokes (1982).
    The Bromwich integral discretised as the Fourier series on [0, 2T] with damping a,

    .. math:: f(t) \approx \frac{e^{a t}}{T}\,\Re \sum_{k\ge 0}{}' \hat f\!\left(a + \frac{i k \pi}{T}\right) z^k,
              \qquad z = e^{i\pi t/T}

    (prime: the k = 0 term halved), the power series in z summed by its continued fraction
    (quotient-difference table, *independent of t*: one table serves every t that shares T) with the
    published improved remainder

    .. math:: R_{2M}(z) = -h_{2M}\left[1 - \sqrt{1 + d_{2M} z / h_{2M}^2}\right],\qquad
              h_{2M} = \tfrac12\left[1 + (d_{2M-1} - d_{2M}) z\right].

    (mpmath 1.3 divides by h instead of h² in the square root: not the published formula, and a
    derivation from the 2-periodic tail r = d_{2M} z / (1 + d_{2M-1} z/(1 + r)) gives h².)
    Valid for any F analytic for Re s > ``sigma`` (default 0): poles on the imaginary axis
    (undamped responses), branch cuts on the negative real axis (1/√s), jumps in time
    (e^{-τs}, acoustic kernels) — *provided* the series covers the frequencies of the response:
    the QD table of a series whose terms still resonate (k π/T below the highest frequency
    ω_max) breaks down in double precision (measured: see ``QD_DOUBLE_MAX_COVERAGE``), so with
    ``max_frequency=ω_max`` the first K₀ = ⌈ω_max T/π⌉ + ``HEAD_MARGIN`` terms are summed
    directly (the "head") and the continued fraction accelerates only the smooth tail
    Σ_j a_{K₀+j} z^j, i.e. the result is the Padé approximant [K₀+M/M] of the series instead of
    [M/M]. K₀ = 0 (``max_frequency=0``, the default) is the published algorithm.
``"fourier"`` (double precision) — the same Fourier series (Durbin, Crump, Brancik) with its
    partial sums evaluated for the whole grid by an FFT (uniform grids, with T adjusted so that
    2T is a whole number of grid steps; a direct sum otherwise) and accelerated by Wynn's ε
    algorithm (breakdown guard: see :func:`_wynn`) on the partial sums S_{K₀} ... S_{K₀+2p}
    (K₀ ≥ 10 always). ε on partial sums gives the Padé approximants [K₀+p/p] of the series, the
    same family as the QD continued fraction. Same validity and frequency-coverage rule as
    "dehoog".
``"talbot"`` (mpmath precision only) — the fixed Talbot contour s(θ) = r θ (cot θ + i) per t
    (Abate & Valkó 2004), the samples of all t batched in one call of F. Valid only when F is
    analytic outside the region the contour encloses: singularities on the negative real axis,
    and poles on the imaginary axis only if bounded, |Im s| ≤ ``poles_bound`` = ω_max; the contour
    crosses the imaginary axis at ±i r π/2 and the rule enforced is r ≥ ``TALBOT_POLE_FACTOR`` ·
    ω_max, so the degree grows like ω_max t (M ≥ 2.5 ω_max t) and the working precision like
    0.17 M digits. Per-t contours rather than one contour for a window: each t gets the optimal
    r = 2M/(5t) and there is no t_max to get wrong (mpmath 1.3's ``tmax`` bug); the cost is
    len(t)·2M samples, fine for "a handful of points" at high precision. Refused (ValueError naming "dehoog") when
    ``singularities="imaginary-axis-infinite"`` (acoustic kernels: infinitely many poles on the
    axis), ``singularities="delay"`` or ``delay > 0`` (e^{-τs} grows on the left half of the
    contour: shift the time instead, see :func:`invert_delayed`), or
    ``singularities="imaginary-axis"`` without ``poles_bound``.

Time windows, t = 0
-------------------
A Fourier series with one T converges slowly where z = e^{iπt/T} is near 1 (t ≪ T: the jump of
the periodic extension at t = 0). The Fourier methods therefore split the positive t of the grid
into bands (t_top/``band_ratio``, t_top], t_top = t_max, t_max/2, ..., and use T = ``scale``·t_top
in each band: each band has its own sample set (all bands' samples still go to F in one call);
the highest band dominates the cost (samples ≈ 2 · 2 · (ω_max T/π + 10 + 2M+1) per band, the
first 2 for the second series of the error estimate). The bands depend only on ``t_max``, so
calls sharing ``t_max`` (e.g. the delayed pieces of :func:`invert_delayed`) draw the same s.
At t = 0 a Fourier series converges to the mean of the jump of its periodic extension, not to
f(0+); t = 0 is therefore computed by the initial-value theorem f(0+) = lim_{s→∞} s F(s), Neville-
extrapolated in 1/s from s F(s) at real s = S_0 4^j (S_0 = 1e3·max(1, ω_max)); an infinite f(0+)
(1/√s) is reported with error_estimate = inf.

Error estimate
--------------
Fourier methods (``estimate="midpoint"``, the default): the same method run a second time on the
frequencies (k + ½)π/T (twice the samples). Its aliasing error has the opposite sign and its
rounding and truncation errors are independent draws of the same size, so |f_trap − f_mid|
measures the error of f_trap; the larger of that and |f_M − f_{M−2}| (a lower accelerator order on
the same samples, which sees a failing accelerator) is replaced by its running maximum over ±8
neighbouring times (the difference crosses zero where the error does not) and doubled. Measured
on the test pairs: max(estimate)/max(error) = 2–9, estimate ≥ error at ≥ 99 % of the points.
When F has infinitely many poles on the axis (``singularities="imaginary-axis-infinite"``:
acoustic kernels), both series at one frequency coverage share the error of the poles beyond it (no
sign change, unlike aliasing): the second series then covers ``check_coverage`` (default
``CHECK_COVERAGE_INFINITE`` = 2) times ``max_frequency`` with its own head, so that
|f_trap − f_mid| also measures the coverage error of f_trap (the value returned); the extra cost is
the longer head of the second series.
``estimate="order"`` uses only the order difference plus a priori rounding and aliasing bounds
(same samples, cheaper, less reliable). When |a_k| shows a resonance peak inside the accelerated
tail (a pole above ``max_frequency``; ``singularities="imaginary-axis-infinite"``) no accelerator
applies: the band is flagged (``settings["bands"][i]["tail_resonance"]`` = the frequency) and the
bound 2 a max|a_k| of the missed modes is added. Poles beyond the sampled range are invisible to
every estimate: ``max_frequency`` is the caller's responsibility.
Talbot: trapezoid (the result) and midpoint rule on the same contour (twice the samples).

Prepared inversions
-------------------
``prepare(F, t_max, method, digits=None, **settings)`` draws the samples of every band of the
window [0, t_max] in one call of F and keeps the t-independent work (halved series, QD
coefficients, resonance checks); the returned :class:`PreparedInversion` evaluates any t in
[0, t_max] (``estimate=False`` for a sampling pass, ``order`` for a lower accelerator order,
``derivative=m`` for L⁻¹[s^m F] from the same samples; ``lazy_estimate=True`` draws the second
series of the error estimate per band only when a call first asks for an estimate there — the
sine-shock maxima ask at two times, which halves the acoustic samples). ``invert(F, t)`` is
``prepare(F, max t, grid=t)(t)``; ``prepare_delayed`` / :class:`PreparedDelayed` do the same for
delayed pieces. Talbot has one contour per t: its prepared form inverts at each call. Bands below
the pre-drawn ones and the t = 0 initial-value nodes are drawn when first asked for.

Callers' duties
---------------
* Delays e^{-τ s}: pass the pieces to :func:`invert_delayed` (each piece inverted on its own
  shifted grid, u(t-τ) applied exactly) rather than leaving e^{-τs} inside F.
* Instantaneous parts: a transform that does not decay as s → ∞ (e.g. the absolute tip
  acceleration s² Ĥ(s) ẍ̂_i(s), docs/errata.md) carries a Dirac or a jump at t = 0 the series cannot
  represent: subtract lim_{s→∞} of the transform (times the known time function) analytically
  before calling :func:`invert`, and add it back afterwards.
* Jumps at t = τ inside the window: a *finite* number of them (e^{-τs} left inside F, no poles
  above max_frequency) is handled by the accelerator away from the jump (measured: box
  (1−e^{-s})/s, max_frequency=100: 1e-12 at ≥ 0.2 from the jump, 4e-10 at 0.1, 8e-8 at 0.05).
  Infinitely many poles on the axis (acoustic reflections at every t = k; the square wave
  1/(s(1+e^{-s}))) are not: every pole above max_frequency that falls into the tail breaks the
  accelerator and the result is only as good as the plain Fourier partial sum up to
  max_frequency (square wave on [0, 20], max_frequency=100: 1.5e-2 at ≥ 0.2 from the jumps —
  flagged, see the error estimate). Subtract the known jumps (as u(t−k) pieces, or as
  e^{-ks}/s terms via :func:`invert_delayed`) before inverting.
* Double-precision floor: near a resonance the terms F(a + ikπ/T) are ~ ω/a times more sensitive to
  the rounding of s than elsewhere, and e^{a t} amplifies: sin(200t)/200 over [0, 100] stops at
  ~5e-11 of the peak (1e-12 for ω = 1). ``scale=3`` gives ~1e-11 for 1.5x the samples.

References
----------
de Hoog, Knight & Stokes (1982), SIAM J. Sci. Stat. Comput. 3, 357–366.
Brancik (2001, 2003), the paper's references. Wynn (1956), Math. Tables Aids Comput. 10, 91–96.
Abate & Valkó (2004), Int. J. Numer. Meth. Engng 60, 979–993.
"""
from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field

import mpmath
import numpy as np

from fsilib.validation import check_array, check_digits, check_int, check_real

__all__ = ["Inversion", "invert", "invert_delayed", "prepare", "prepare_delayed", "PreparedInversion",
           "PreparedDelayed", "METHODS", "SINGULARITIES"]

METHODS = ("dehoog", "fourier", "talbot")
#: what the caller declares about the singularities of F (Talbot needs it; informative otherwise)
SINGULARITIES = ("negative-real-axis", "imaginary-axis", "imaginary-axis-infinite", "delay")

# ---------------------------------------------------------------------------------------------
# Empirical constants (each measured with benchmarks/laplace_accuracy.py and tests/test_laplace.py)
# ---------------------------------------------------------------------------------------------
#: T = SCALE * t_top: the period 2T of the series is 4 t_top. Aliasing e^{-2aT} ~ tol and the
#: rounding amplification e^{a t_top} = tol^(-1/(2 SCALE)) balance at error ~ eps^(4/5) for
#: SCALE = 2 (3e-13 in double, measured for 1/(s+1)); SCALE = 1 halves the samples but leaves
#: ~3e-11 (measured).
SCALE = 2.0
#: consecutive bands of t share one T: t in (t_top/BAND_RATIO, t_top]; then θ = πt/T ∈ (π/4, π/2]
BAND_RATIO = 2.0
#: terms summed directly beyond the resonance index ω_max T/π, so that the tail handed to the
#: continued fraction / ε algorithm is smooth: the resonance has width aT/π = ln(1/tol)/(2π) ≈ 5
#: terms in k; 10 extra terms were enough in every measurement (ω = 1 ... 200).
HEAD_MARGIN = 10
#: QD order M (2M+1 tail terms) in double precision: the error at θ ∈ [π/4, π/2] reaches the
#: rounding floor (~1e-13) at M ≈ 16-24 (measured with 1/(s+1) and 1/(s²+ω²)); beyond it rounding
#: in the QD table makes the result drift slowly upwards again.
M_DOUBLE = 24
#: measured (benchmarks/laplace_accuracy.py, one band t ∈ (T/4, T/2], T = 40, sin(ωt)/ω): in double
#: precision a *pure* QD table (no head) reaches the 1e-12 floor only while the resonance index
#: c = ω T/π is below ~10; beyond it the error plateaus, whatever M (M = 30 ... 150, i.e. 60-300
#: terms: rows past ~60 terms add nothing): c = 12: 2e-11, 14: 4e-10, 16: 5e-9, 20: 2e-7,
#: 24: 3e-4, 30: 2e-2 of the peak — about 0.6 digits lost per unit of c. Hence the head.
QD_DOUBLE_MAX_COVERAGE = 10
#: singularities="imaginary-axis-infinite": the second series of the error estimate covers this many
#: times max_frequency. Both series at one coverage miss the poles above it alike (measured, acoustic
#: tip response α = 2, γ = 0.2, Ω = 1, W = 0.1, N = 3: error of max|x| 1.4e-6 against a converged
#: reference, trapezoid-midpoint estimate 1.6e-7; the error falls like coverage^-3 to ^-5 — 1.4e-6,
#: 4.4e-7, 2.9e-8, 9e-10 at 1, 2, 4, 8 x ω_N — so one doubling sees it)
CHECK_COVERAGE_INFINITE = 2.0
#: Wynn ε order p (2p+1 partial sums) for "fourier" in double precision
P_DOUBLE = 20  # measured: p = 12 leaves 1.6e-10 at ω = 50, p ≥ 16 reaches the 1e-11 floor
#: mpmath: QD order M per target digit, and guard digits for the QD table
M_PER_DIGIT = 1.2
QD_GUARD_DIGITS = 25
#: the error estimate |setting 1 − setting 2| vanishes where the two cross: it is replaced by its
#: running maximum over ±ENVELOPE_WIDTH neighbouring times
ENVELOPE_WIDTH = 8
#: the envelope is multiplied by this factor: measured min(estimate/error) over 2e4 points was 0.25-0.5
#: without it (rounding noise is random; the two series' errors are independent draws)
ERROR_SAFETY = 2.0
#: t = 0 by the initial-value theorem: first node S_0 = IVT_S0 · max(1, ω_max) and IVT_NODES nodes
#: S_0 4^j (Neville extrapolation of s F(s) in 1/s); measured: ≤ 1e-13 for e^{-t}, sin(ωt)/ω
#: (ω ≤ 200), erfc(1/2√t); 1/√s (f(0+) = ∞) is flagged by a huge error estimate
IVT_S0 = 1e3
#: a pole at iω inside the accelerated tail shows as a peak of |a_k| of half-width aT/π = ln(1/tol)/(2π)
#: ≈ 4.6 terms, i.e. −Δ² log|a_k| ≈ (π/aT)² ≈ 0.047 at the peak; a delay e^{-τs} makes |a_k| oscillate
#: with −Δ² log|a_k| ≤ 0.025 (max over τ/T). Threshold in between (a heuristic: documented as such).
RESONANCE_CURVATURE = 0.035
IVT_NODES = 6
#: a prepared inversion without a grid hint draws the bands t_top = t_max/ratio^j, j ≤ DEFAULT_BANDS, at once
DEFAULT_BANDS = 16
#: Talbot: contour parameter r >= TALBOT_POLE_FACTOR * poles_bound (crossing of the imaginary axis
#: at r π/2 = 1.57 ω_max·TALBOT_POLE_FACTOR). Measured at 30 digits, sin(ωt)/ω, ωt = 50 ... 100:
#: factor 0.5 (poles outside): 1e-2 errors *with tiny error estimates*; 2/π (poles on the contour):
#: 1e-3; 0.7: 7e-8 ... 5e-14; 0.8: 2e-16 ... 1e-31; 1.0: ≤ 1e-37 in all three cases.
TALBOT_POLE_FACTOR = 1.0
#: Talbot with poles on the imaginary axis converges more slowly than the 0.6 digits per node of
#: Abate & Valkó: measured 0.31 (r ≈ ω) to 0.44 (r ≈ 1.3 ω) digits per node for 1/(s²+1), so the
#: node count from the precision is (D + 2)/0.3 when poles_bound > 0 (M = 54 at t = 17 left 1e-24)
TALBOT_RATE_POLES = 0.3

_EPS_DOUBLE = 2.220446049250313e-16


@dataclass(frozen=True, eq=False)
class Inversion:
    """The result of :func:`invert`.

    Attributes
    ----------
    values : array (len(t), ...)
        f(t) on the grid, extra axes those of F(s) after the first. float64 in double precision,
        object array of ``mpmath.mpf`` when ``digits`` was given.
    error_estimate : array like ``values`` (float64, absolute)
        Per-point, per-component estimate of |computed − exact|: the difference between two
        settings of the method (two accelerator orders / two contours) plus a rounding bound and an
        aliasing bound (see each method). Always an array of the shape of ``values``.
    method : str
    settings : dict
        Everything needed to reproduce the result: the method's settings after defaults were
        filled in, ``digits``, the working precision, and per band / per t the derived parameters
        (T, a, number of terms), ``n_samples`` (number of F evaluations) and ``n_calls``.
    """

    values: np.ndarray
    error_estimate: np.ndarray
    method: str
    settings: dict = field(default_factory=dict)


# ---------------------------------------------------------------------------------------------
# public entry points
# ---------------------------------------------------------------------------------------------
def invert(F, t, method="dehoog", digits=None, **settings):
    r"""Inverse Laplace transform of F on the time grid t (paper Eq. 40).

    Parameters
    ----------
    F : callable
        Vectorised transform: ``F(s)`` with s a 1-D array (complex128, or object array of mpc when
        ``digits`` is given) returns an array of shape (len(s), ...).
    t : array_like of float
        Times ≥ 0, any order (an object array of mpf is accepted with ``digits``).
    method : {"dehoog", "fourier", "talbot"}
    digits : None or int ≥ 15
        None: double precision. D: mpmath; the methods aim at ~D correct digits and raise the
        working precision of the samples themselves (reported as ``settings["working_digits"]``).
    **settings
        Common: ``max_frequency`` / ``poles_bound`` (ω_max ≥ 0, highest frequency of the
        response = largest |Im| of the poles; both names mean the same), ``singularities`` (one of
        :data:`SINGULARITIES`), ``delay`` (τ ≥ 0 declared inside F; refused by Talbot).
        Fourier methods: ``sigma`` (abscissa of convergence, default 0), ``t_max`` (default max t),
        ``scale`` (T = scale·t_top), ``band_ratio``, ``tol`` (aliasing target e^{-2aT}),
        ``M`` (QD order, "dehoog"), ``p`` (ε order, "fourier"), ``head_margin``.
        Talbot: ``degree`` (minimum number of contour nodes).

    Returns
    -------
    Inversion

    Raises
    ------
    ValueError
        Unknown method or setting, bad t, Talbot asked for singularities its contour cannot
        enclose, a method asked for a precision it does not support.
    """
    if method not in METHODS:
        raise ValueError(f"method = {method!r} is not known: method must be one of {METHODS}")
    if digits is not None:
        digits = check_digits(digits)
    t_float, t_exact = _parse_times(t, digits)
    common = _common_settings(method, settings)
    if method == "talbot":
        return _talbot(F, t_float, t_exact, digits, common, settings)
    if method == "fourier" and digits is not None:
        raise ValueError(f"digits = {digits!r} is not supported by method 'fourier' (double precision "
                         "only): use method='dehoog' with digits for high precision")
    t_max = settings.get("t_max", float(t_float.max()) if t_float.max() > 0 else 1.0)
    rest = {k: v for k, v in settings.items() if k != "t_max"}
    prep = PreparedInversion(F, method, digits, common, rest, t_max, grid=t_float)
    return prep(t if t_exact is not None else t_float)


def invert_delayed(pieces, t, method="dehoog", digits=None, **settings):
    r"""Σ_k u(t − τ_k) f_k(t − τ_k) for pieces [(τ_k, F_k)], i.e. L⁻¹[Σ_k e^{−τ_k s} F_k(s)].

    Each piece is inverted with :func:`invert` on its own shifted grid t − τ_k (only the points with
    t ≥ τ_k; one sample set per piece), so that no e^{-τs} ever enters a Fourier series or a Talbot
    contour (the sine shock of Eq. 64 is two such pieces, τ = 0 and 2π). ``settings`` are passed to
    every piece; ``t_max`` is set per piece to max(t) − τ_k so that all pieces use one window rule.

    Returns
    -------
    Inversion
        values and error_estimate summed over the pieces (estimates add); ``settings["pieces"]``
        holds each piece's delay and settings.
    """
    t = np.asarray(t)
    tf = check_array("t", np.atleast_1d(np.asarray(t, dtype=float)).ravel(), lo=0, what="times")
    rest = dict(settings)
    piece_t_max = None if method == "talbot" else rest.pop("t_max", None)
    if method not in METHODS:
        raise ValueError(f"method = {method!r} is not known: method must be one of {METHODS}")
    prep = PreparedDelayed(pieces, float(tf.max()), method, digits, t, piece_t_max, None, rest)
    return prep(t)


# ---------------------------------------------------------------------------------------------
# settings
# ---------------------------------------------------------------------------------------------
_FOURIER_KEYS = {"max_frequency", "poles_bound", "singularities", "delay", "sigma", "t_max", "scale",
                 "band_ratio", "tol", "M", "p", "head_margin", "estimate", "check_coverage"}
_TALBOT_KEYS = {"max_frequency", "poles_bound", "singularities", "delay", "degree"}


def _common_settings(method, settings):
    allowed = _TALBOT_KEYS if method == "talbot" else _FOURIER_KEYS
    for key in settings:
        if key not in allowed:
            raise ValueError(f"setting {key!r} is not known for method {method!r}: "
                             f"valid settings are {sorted(allowed)}")
    wmax = 0.0
    for key in ("max_frequency", "poles_bound"):
        if settings.get(key) is not None:
            wmax = max(wmax, float(check_real(key, settings[key], lo=0,
                                              what="highest frequency |Im s| of the singularities")))
    sing = settings.get("singularities", None)
    if sing is not None and sing not in SINGULARITIES:
        raise ValueError(f"singularities = {sing!r} is not known: singularities must be one of {SINGULARITIES}")
    delay = float(check_real("delay", settings.get("delay", 0.0), lo=0, what="delay τ inside F"))
    return {"max_frequency": wmax, "singularities": sing, "delay": delay}


# ---------------------------------------------------------------------------------------------
# array helpers working for complex128 and for object arrays of mpc
# ---------------------------------------------------------------------------------------------
def _call_F(F, s, what):
    out = F(s)
    out = np.asarray(out)
    if out.ndim == 0 or out.shape[0] != len(s):
        raise ValueError(f"F returned shape {out.shape} for {len(s)} values of s: F must return an "
                         f"array whose first axis runs over s ({what})")
    return out


def _qd(a):
    """Continued-fraction coefficients d_0..d_{2M} of Σ a_k z^k (rhombus rules of the QD table).

    a : array (2M+1, P). de Hoog et al. (1982) Eqs. (9)-(10): e_0^(i) = 0, q_1^(i) = a_{i+1}/a_i,
    e_r^(i) = q_r^(i+1) − q_r^(i) + e_{r−1}^(i+1), q_{r+1}^(i) = q_r^(i+1) e_r^(i+1)/e_r^(i);
    d_0 = a_0, d_{2r−1} = −q_r^(0), d_{2r} = −e_r^(0). Works on complex128 and object (mpc) arrays.
    """
    n = a.shape[0]
    M = (n - 1) // 2
    d = np.empty_like(a)
    d[0] = a[0]
    q = a[1:] / a[:-1]
    e = np.zeros_like(a[:-1]) if a.dtype != object else np.full(a[:-1].shape, mpmath.mpc(0), dtype=object)
    for r in range(1, M + 1):
        e = q[1:] - q[:-1] + e[1:len(q)]
        d[2 * r - 1] = -q[0]
        d[2 * r] = -e[0]
        if r < M:
            q = q[1:len(e)] * e[1:] / e[:-1]
    return d


def _cf(d, z, sqrt):
    """Value at z (array (nt,)) of d_0/(1 + d_1 z/(1 + ... d_{2M−1} z/(1 + R_{2M}(z)))), shape (nt, P).

    Evaluated backwards, u ← d_k z/(1 + u) from u = R_{2M}(z), the published improved remainder
    (de Hoog et al. 1982, Eq. 12): three array operations per level instead of the ~ten of the
    forward recurrences A_n = A_{n−1} + d_n z A_{n−2} (the same value; backward evaluation of a
    continued fraction is the numerically stable order).
    """
    n = d.shape[0]
    zz = z[:, None]
    h = (1 + (d[n - 2][None, :] - d[n - 1][None, :]) * zz) / 2
    u = -h * (1 - sqrt(1 + d[n - 1][None, :] * zz / (h * h)))
    for k in range(n - 2, 0, -1):
        u = (d[k][None, :] * zz) / (1 + u)
    return d[0][None, :] / (1 + u)


def _wynn(S):
    """Wynn's ε algorithm on partial sums S (m, ...) with m odd: returns (ε_{m−1}^{(0)}, ε_{m−3}^{(1)}).

    ε_{−1} = 0, ε_0^{(n)} = S_n, ε_{k+1}^{(n)} = ε_{k−1}^{(n+1)} + 1/(ε_k^{(n+1)} − ε_k^{(n)}).
    Breakdown guard: a difference that is exactly 0 gives an infinite odd entry, whose reciprocal
    0 makes the next even entry repeat ε_k^{(n+1)} (IEEE arithmetic does this by itself); where
    inf − inf produced nan, the even entry is replaced by ε_k^{(n+1)} (the sequence had converged
    there). No relative threshold: one was tried (|Δ| ≤ 64 eps |S|) and it spoiled converged
    entries (1e-6 errors where the unguarded table gave 1e-13).
    """
    m = S.shape[0]
    prev = None
    cur = S.copy()
    last_even, before = cur, None  # only two even columns are kept (memory: m·len(t)·P each)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(m - 1):
            inv = 1.0 / (cur[1:] - cur[:-1])
            nxt = inv if prev is None else prev[1:len(inv) + 1] + inv
            prev, cur = cur, nxt
            if k % 2 == 1:
                cur = np.where(np.isfinite(cur), cur, last_even[1:len(cur) + 1])
                before, last_even = last_even, cur
    return last_even[0], before[1]


# ---------------------------------------------------------------------------------------------
# Fourier-series methods ("dehoog", "fourier")
# ---------------------------------------------------------------------------------------------
def _uniform(tb):
    """(t0, dt) if the sorted band tb is a uniform grid (relative tolerance 1e-9), else None."""
    if tb.size < 8:
        return None
    ts = np.sort(tb)
    dt = np.diff(ts)
    if dt.min() <= 0 or (dt.max() - dt.min()) > 1e-9 * dt.mean():
        return None
    return ts[0], (ts[-1] - ts[0]) / (ts.size - 1)


def _phase(k, x):
    """exp(iπ k x) for integer k (array) and real x (array), outer product (len(k), len(x)).

    k·x is formed as k·x_hi + k·x_lo with x_hi the leading 26 bits of x (Veltkamp split), so that
    k·x_hi and its reduction mod 2 are exact: the phase of term k is accurate to ~eps, not to
    ~k·eps (with k ~ 10^4 terms, a k·eps phase error costs 1e-10 of the response).
    """
    x = np.asarray(x, dtype=float)
    c = 134217729.0 * x
    hi = c - (c - x)
    lo = x - hi
    k = np.asarray(k, dtype=float)
    ph = np.mod(np.outer(k, hi), 2.0) + np.outer(k, lo)
    return np.exp(1j * np.pi * ph)


def _head_double(ak, tb, T, uniform):
    """Σ_{k<K} a_k e^{iπ k t/T} for every t of the band: FFT on uniform grids, else chunked sums."""
    K = ak.shape[0]
    if K == 0:
        return np.zeros((tb.size,) + ak.shape[1:], dtype=complex)
    if uniform is not None:
        t0, dt = uniform
        L = int(round(2 * T / dt))
        k = np.arange(K)
        b = ak * _phase(k, np.array([t0 / T]))
        pad = (-K) % L
        B = np.concatenate([b, np.zeros((pad, b.shape[1]), complex)]).reshape(-1, L, b.shape[1]).sum(0)
        full = np.fft.ifft(B, axis=0) * L
        j = np.rint((tb - t0) / dt).astype(int)
        return full[j]
    out = np.zeros((tb.size, ak.shape[1]), dtype=complex)
    chunk = max(1, int(2e6 // max(tb.size, 1)))
    for k0 in range(0, K, chunk):
        k = np.arange(k0, min(K, k0 + chunk))
        out += _phase(k, tb / T).T @ ak[k]
    return out


def _head_mp(ak, z):
    """Horner sum Σ_{k<K} a_k z^k (object arrays), ak (K, P), z (nt,) -> (nt, P)."""
    K = ak.shape[0]
    out = np.full((len(z), ak.shape[1]), mpmath.mpc(0), dtype=object)
    zz = z[:, None]
    for k in range(K - 1, -1, -1):
        out = out * zz + ak[k][None, :]
    return out


def _envelope(est, tb, width):
    """Running maximum of est over ±width neighbours in time order (est: (nt, P))."""
    if est.shape[0] <= 1 or width == 0:
        return est
    from scipy.ndimage import maximum_filter1d

    order = np.argsort(tb, kind="stable")
    env = np.empty_like(est)
    env[order] = maximum_filter1d(est[order], size=2 * width + 1, axis=0, mode="nearest")
    return env


def _fourier_config(method, digits, common, settings, t_max):
    """Settings of the Fourier-series methods after defaults were filled in (validated)."""
    mp = digits is not None
    wmax = common["max_frequency"]
    if common["singularities"] == "imaginary-axis" and wmax == 0:
        raise ValueError(f"max_frequency = None with singularities = 'imaginary-axis': method {method!r} "
                         "needs max_frequency = the highest |Im s| of the poles to derive its number of "
                         "terms (without it the series misses the resonance and its error estimate "
                         "cannot see that)")
    c = {"method": method, "digits": digits, "mp": mp, "wmax": wmax}
    c["sigma"] = float(check_real("sigma", settings.get("sigma", 0.0), what="abscissa of convergence of F"))
    c["t_max"] = float(check_real("t_max", t_max, lo=0, lo_open=True, what="end of the time window"))
    c["scale"] = float(check_real("scale", settings.get("scale", SCALE), lo=1, what="T = scale * t_top"))
    c["ratio"] = float(check_real("band_ratio", settings.get("band_ratio", BAND_RATIO), lo=1, lo_open=True,
                                  what="ratio of the ends of one band of t"))
    estimate = settings.get("estimate", "midpoint")
    if estimate not in ("midpoint", "order"):
        raise ValueError(f"estimate = {estimate!r} is not known: estimate must be 'midpoint' (second "
                         "series on the frequencies (k+1/2)pi/T, twice the samples) or 'order' (same samples)")
    c["estimate"] = estimate
    # target accuracy and working precision -------------------------------------------------
    if mp:
        default_tol = mpmath.mpf(10) ** (-(digits + 2))
        tol = check_real("tol", settings.get("tol", default_tol), lo=0, hi=1, lo_open=True, hi_open=True,
                         what="aliasing target e^{-2aT}")
        # rounding amplification e^{a t_top} = tol^(-1/(2 scale)): carried by extra working digits
        amp_digits = -float(mpmath.log10(tol)) / (2 * c["scale"])
        c["work"] = digits + int(math.ceil(amp_digits)) + 5
        c["qd_digits"] = c["work"] + QD_GUARD_DIGITS
        c["eps_s"] = 10.0 ** (-c["work"])
        M_default = max(M_DOUBLE, int(math.ceil(M_PER_DIGIT * digits)))
    else:
        default_tol = _EPS_DOUBLE ** (2 * c["scale"] / (2 * c["scale"] + 1))
        tol = float(check_real("tol", settings.get("tol", default_tol), lo=0, hi=1, lo_open=True,
                               hi_open=True, what="aliasing target e^{-2aT}"))
        c["work"] = c["qd_digits"] = None
        c["eps_s"] = _EPS_DOUBLE
        M_default = M_DOUBLE
    c["tol"] = tol
    c["margin"] = check_int("head_margin", settings.get("head_margin", HEAD_MARGIN), lo=0,
                            what="terms summed directly beyond the resonance index")
    if method == "dehoog":
        c["M"] = check_int("M", settings.get("M", M_default), lo=3, what="QD order: 2M+1 accelerated terms")
        c["n_acc"], c["n_low"] = 2 * c["M"] + 1, 2 * c["M"] - 3
    else:
        c["p"] = check_int("p", settings.get("p", P_DOUBLE), lo=2, what="Wynn epsilon order: 2p+1 partial sums")
        c["n_acc"], c["n_low"] = 2 * c["p"] + 1, 2 * c["p"] - 1
    c["ln_tol"] = float(mpmath.log(tol))
    c["shifts"] = (0.0, 0.5) if estimate == "midpoint" else (0.0,)
    # infinitely many poles on the axis: the second series also covers twice the frequencies
    # (CHECK_COVERAGE_INFINITE), or it shares the truncation error of the first (see "Error estimate")
    default_check = CHECK_COVERAGE_INFINITE if common["singularities"] == "imaginary-axis-infinite" else 1.0
    c["check_coverage"] = float(check_real("check_coverage", settings.get("check_coverage", default_check), lo=1,
                                           hi=1e3, what="frequency coverage of the second series over max_frequency"))
    if c["check_coverage"] != 1.0 and estimate != "midpoint":
        raise ValueError(f"check_coverage = {c['check_coverage']!r} needs estimate = 'midpoint' (the second series "
                         f"it widens); estimate = {estimate!r} has none: check_coverage must be 1")
    used = {"max_frequency": wmax, "singularities": common["singularities"], "delay": common["delay"],
            "sigma": c["sigma"], "t_max": c["t_max"], "scale": c["scale"], "band_ratio": c["ratio"],
            "tol": float(tol), "head_margin": c["margin"], "estimate": estimate,
            "check_coverage": c["check_coverage"]}
    if method == "dehoog":
        used["M"] = c["M"]
    else:
        used["p"] = c["p"]
    used.update({"method": method, "digits": digits, "working_digits": c["work"], "qd_digits": c["qd_digits"]})
    c["used"] = used
    return c


def _parse_times(t, digits):
    """(float times (n,), exact times or None): t as given to invert / a prepared inversion."""
    if isinstance(t, np.ndarray) and t.dtype == object:
        t_float = check_array("t", np.array([float(x) for x in t.ravel()]), lo=0, what="times")
        t_exact = list(t.ravel())
    else:
        t_float = check_array("t", np.atleast_1d(np.asarray(t, dtype=float)).ravel(), lo=0, what="times")
        t_exact = None
    if t_float.size == 0:
        raise ValueError("t is empty: t must hold at least one time >= 0")
    return t_float, t_exact


class PreparedInversion:
    r"""A Fourier-series inversion ("dehoog", "fourier") prepared for one window [0, t_max].

    Made by :func:`prepare`. The samples F(s_k) of every band of the window are drawn once (one call
    of F; a band of t below the pre-drawn ones is drawn when first asked for), and so are the
    t-independent parts of the method: per band the halved series a_k, the quotient-difference
    coefficients d_0..d_2M of the accelerated tail (for both orders and both series of the error
    estimate) and the tail-resonance check. Calling the object evaluates, for any t in [0, t_max],
    only what depends on t: the head Σ_{k<K₀} a_k z^k (FFT on a uniform band whose step divides
    2T, direct sum otherwise), the continued fraction at z = e^{iπt/T} and the prefactor e^{at}/T
    (paper Eq. 40; the method of :func:`invert`, whose results it reproduces).

    Derivatives: ``derivative=m`` evaluates L⁻¹[s^m F(s)](t) from the *same* samples (the series
    s_k^m a_k; its own QD table, computed once per band). For t > 0 this is f^{(m)}(t) when
    f(0+) = … = f^{(m−1)}(0+) = 0 (a system starting from rest), and in general f^{(m)}(t) for t > 0
    (the Dirac terms f^{(j)}(0+) δ^{(m−1−j)}(t) vanish there; their constant or polynomially
    growing contribution to s^m F is rational in z and the continued fraction represents it).
    At t = 0 the initial-value theorem gives lim s^{m+1} F(s).
    """

    def __init__(self, F, method, digits, common, settings, t_max, grid=None, t_min=None, lazy_estimate=False):
        self.F, self.method, self.digits = F, method, digits
        self._lazy = bool(lazy_estimate)
        self._c = _fourier_config(method, digits, common, settings, t_max)
        self.t_max = self._c["t_max"]
        self._tops = [self.t_max]
        self._bands = {}
        self._ivt = None
        self.n_samples = 0
        self.n_calls = 0
        uni = {}
        if grid is not None:
            g, _ = _parse_times(grid, digits)
            self._check_window(g)
            js = self._band_index(g)
            need = sorted(set(js[g > 0].tolist()))
            if not self._c["mp"]:
                for j in need:
                    uni[j] = _uniform(g[js == j])
            ivt = bool(np.any(g == 0))
        else:
            if t_min is None:
                t_min = self.t_max / self._c["ratio"] ** DEFAULT_BANDS
            t_min = float(check_real("t_min", t_min, lo=0, lo_open=True, hi=self.t_max,
                                     what="smallest t whose band is drawn at once"))
            need = list(range(int(self._band_index(np.array([t_min]))[0]) + 1))
            # the initial-value nodes (real s up to ~1e3·4^5·ω_max) are drawn only when t = 0 is
            # asked for: some kernels cost in proportion to |s| (acoustic q-series: Q ∝ Ω|s|)
            ivt = False
        self._draw(need, uni, ivt, check=not self._lazy)

    # -- bands --------------------------------------------------------------------------------
    def _check_window(self, t):
        if t.max() > self.t_max * (1 + 1e-12):
            raise ValueError(f"t_max = {self.t_max!r} is out of range: t_max must be >= max(t) = {t.max()!r}")

    def _band_index(self, t):
        """Band j of each t: t in (t_top_j / ratio, t_top_j], t_top_j = t_max / ratio^j (−1 for t = 0)."""
        pos = t[t > 0]
        low = pos.min() if pos.size else self.t_max
        while self._tops[-1] >= low:
            self._tops.append(self._tops[-1] / self._c["ratio"])
        lows = np.array(self._tops[1:])
        j = np.sum(lows[None, :] >= t[:, None], axis=1)
        return np.where(t > 0, j, -1)

    def _new_band(self, j, uni):
        c = self._c
        top = self._tops[j]
        T = c["scale"] * top
        if uni is not None:  # FFT grid: 2T = L dt exactly
            T = math.ceil(2 * T / uni[1] - 1e-9) * uni[1] / 2
        b = {"t_top": float(top), "T": float(T)}
        b["a"] = float(c["sigma"] - c["ln_tol"] / (2 * b["T"]))
        # "fourier" always sums the first head_margin terms directly (ε on S_10..S_50 of e^{-t}:
        # 3e-13 instead of 1.4e-11 from S_0..S_40); "dehoog" with max_frequency = 0 is the
        # published algorithm (K0 = 0)
        wmax = c["wmax"]
        head = wmax > 0 or c["method"] == "fourier"
        b["K0"] = int(math.ceil(wmax * b["T"] / math.pi)) + c["margin"] if head else 0
        b["n_terms"] = b["K0"] + c["n_acc"]
        # the second series of the error estimate (midpoint frequencies): its own head, which covers
        # check_coverage·max_frequency (= K0 unless check_coverage > 1)
        b["K0_check"] = (int(math.ceil(c["check_coverage"] * wmax * b["T"] / math.pi)) + c["margin"]
                         if head else 0)
        b["n_terms_check"] = b["K0_check"] + c["n_acc"]
        b["_heads"] = (b["K0"], b["K0_check"])                 # per series (shift 0, shift 1/2)
        b["_lengths"] = (b["n_terms"], b["n_terms_check"])
        b["uniform"] = uni is not None
        return b

    def _draw(self, js, uni, ivt, check=True):
        """Draw in one call of F the samples of the bands js not drawn yet (and of the initial-value
        nodes): their first series and, with ``check``, the second series of the error estimate,
        also for drawn bands of js that lack it (a lazy estimate draws it when first asked for)."""
        c = self._c
        check = check and len(c["shifts"]) > 1
        new = [(j, self._new_band(j, uni.get(j))) for j in js if j not in self._bands]
        ivt = ivt and self._ivt is None
        todo = [(b, 0) for _, b in new]                     # (band, index of its series)
        if check:
            todo += [(b, 1) for _, b in new]
            todo += [(self._bands[j], 1) for j in js if j in self._bands and len(self._bands[j]["_s"]) < 2]
        if not todo and not ivt:
            return
        for _, b in new:
            b["_s"], b["_raw"], b["_series"] = [], [], {}
        if c["mp"]:
            with mpmath.workdps(c["work"]):
                s_all = []
                for b, i in todo:
                    if "_T_mp" not in b:
                        b["_T_mp"] = mpmath.mpf(b["T"])
                        b["_a_mp"] = mpmath.mpf(c["sigma"]) - mpmath.log(c["tol"]) / (2 * b["_T_mp"])
                    T, a, sh = b["_T_mp"], b["_a_mp"], c["shifts"][i]
                    sk = np.array([mpmath.mpc(a, (k + sh) * mpmath.pi / T) for k in range(b["_lengths"][i])],
                                  dtype=object)
                    b["_s"].append(sk)
                    s_all.extend(sk)
                if ivt:
                    s_ivt = _ivt_nodes(c["wmax"], c["sigma"], self.digits)
                    s_all.extend(s_ivt)
                s_all = np.array(s_all, dtype=object)
                Fs = _call_F(self.F, s_all, self.method)
        else:
            parts = []
            for b, i in todo:
                b["_s"].append(b["a"] + 1j * (np.pi / b["T"]) * (np.arange(b["_lengths"][i]) + c["shifts"][i]))
                parts.append(b["_s"][-1])
            if ivt:
                s_ivt = _ivt_nodes(c["wmax"], c["sigma"], None)
                parts.append(s_ivt.astype(complex))
            s_all = np.concatenate(parts)
            Fs = np.asarray(_call_F(self.F, s_all, self.method), dtype=complex)
        self.n_calls += 1
        self.n_samples += int(len(s_all))
        out_shape = Fs.shape[1:]
        if hasattr(self, "out_shape") and out_shape != self.out_shape:
            raise ValueError(f"F returned shape {Fs.shape} for {len(s_all)} values of s: the shape after the "
                             f"first axis must stay {self.out_shape}")
        self.out_shape = out_shape
        self.P = int(np.prod(out_shape)) if out_shape else 1
        Fs = Fs.reshape(len(s_all), self.P)
        pos = 0
        for b, i in todo:
            b["_raw"].append(Fs[pos:pos + b["_lengths"][i]])
            pos += b["_lengths"][i]
        for j, b in new:
            self._bands[j] = b
        if ivt:
            self._ivt = (s_ivt, Fs[pos:pos + len(s_ivt)])

    def _ak(self, b, i, m):
        """Series i of band b times s_k^m (a_0 of the trapezoid series halved)."""
        c = self._c
        raw, sk = b["_raw"][i], b["_s"][i]
        # mpmath rounds to the working precision
        with mpmath.workdps(c["work"]) if c["mp"] else contextlib.nullcontext():
            ak = raw * (sk ** m)[:, None] if m else raw.copy()
            if i == 0:
                ak[0] = ak[0] / 2
        return ak

    def _series(self, b, m):
        """Per band and derivative order m: the series s_k^m a_k (a_0 halved), QD tables, resonance."""
        if m in b["_series"]:
            out = b["_series"][m]
            while len(out["ak"]) < len(b["_raw"]):  # the estimate's series, drawn since
                out["ak"].append(self._ak(b, len(out["ak"]), m))
            return out
        series = [self._ak(b, i, m) for i in range(len(b["_raw"]))]
        out = {"ak": series}
        K0 = b["K0"]
        k_start = max(K0, 2)  # (a_0 is halved)
        tail_abs = np.abs(series[0][k_start:].astype(complex))
        with np.errstate(divide="ignore", invalid="ignore"):
            la = np.log(tail_abs)
            d2 = la[2:] - 2 * la[1:-1] + la[:-2]  # NaN where terms vanish: no resonance there
        peak = (tail_abs[1:-1] > tail_abs[:-2]) & (tail_abs[1:-1] > tail_abs[2:]) & (-d2 > RESONANCE_CURVATURE)
        out["tail_resonance"] = None
        if peak.any():
            kpk = int(np.nonzero(peak.any(axis=1))[0][0]) + 1 + k_start
            out["tail_resonance"] = float(kpk * math.pi / b["T"])  # frequency of the first peak
            out["tail_bound"] = 2 * float(b["a"]) * tail_abs.max(axis=0)
        out["ssq"] = np.sqrt((np.abs(series[0].astype(complex)) ** 2).sum(0))[None, :]
        out["qd"] = {}  # quotient-difference coefficients, per (series, order): see _qd_of
        if m == 0:
            b["tail_resonance"] = out["tail_resonance"]
        b["_series"][m] = out
        return out

    def fft_step(self, h):
        """A step dt ≤ h (within 1/8) with 2T_j/dt whole for the bands j ≤ k of the window
        (:func:`fft_step` for this window and scale)."""
        return fft_step(self.t_max, h, self._c["scale"])

    # -- evaluation ---------------------------------------------------------------------------
    def __call__(self, t, estimate=True, derivative=0, order=None, floor=None):
        """f(t) (or L⁻¹[s^m F](t) with ``derivative=m``) at the times t: an :class:`Inversion`.

        ``estimate=False`` skips the second series and the second order (about a third of the
        work): ``error_estimate`` is then NaN. ``order`` (≤ the prepared M, resp. p) evaluates a
        lower accelerator order on the same samples — cheaper, less accurate: for sampling passes
        that only rank candidates (with ``estimate=False``). ``floor`` (> 0): the times below the band
        holding ``floor`` are evaluated in that band (outside the θ range it is tuned for), so the
        bands of smaller t — whose |s| grow like 1/t, costly for kernels whose cost grows with |s| —
        are not drawn: also only for sampling passes (measured: acoustic tip response α = 2,
        γ = 0.2, Ω = 1, W = 0.3, N = 6, t ≤ 0.19 evaluated in the band of T = 0.38: off by 2e-12
        (displacement, max 2.3) and 5e-9 (acceleration, max 2.6)).
        """
        c = self._c
        mp = c["mp"]
        derivative = check_int("derivative", derivative, lo=0, hi=3, what="order m of s^m F")
        n_main = c["n_acc"]
        if order is not None:
            top = c["M"] if self.method == "dehoog" else c["p"]
            order = check_int("order", order, lo=2, hi=top, what="accelerator order (M or p) of this evaluation")
            n_main = 2 * order + 1
        n_low = n_main - (c["n_acc"] - c["n_low"])
        t, t_exact = _parse_times(t, self.digits)
        self._check_window(t)
        js = self._band_index(t)
        if floor is not None:
            floor = float(check_real("floor", floor, lo=0, lo_open=True, hi=self.t_max,
                                     what="time below which t is evaluated in floor's band"))
            j_floor = int(self._band_index(np.array([floor]))[0])
            js = np.where(js > j_floor, j_floor, js)
        need = sorted(set(js[t > 0].tolist()))
        self._draw(need, {}, bool(np.any(t == 0)), check=not self._lazy)   # bands not drawn yet
        if estimate and self._lazy:
            # the second series of each band, one call of F per band: a caller memoising F per
            # array (a sweep chunk's SharedKernels) then computes each band's series once
            for j in need:
                self._draw([j], {}, False, check=True)
        P = self.P
        values = np.zeros((t.size, P), dtype=object if mp else float)
        if mp:
            values[...] = mpmath.mpf(0)
        err = np.zeros((t.size, P))
        work, qd_digits = c["work"], c["qd_digits"]
        K_used = []
        for j in sorted(set(js[t > 0].tolist())):
            b = self._bands[j]
            ser = self._series(b, derivative)
            sel = np.nonzero(js == j)[0]
            tb = t[sel]
            K0s = b["_heads"]
            results = []
            shifts = c["shifts"] if estimate else (0.0,)
            if mp:
                with mpmath.workdps(work):
                    T, a = b["_T_mp"], b["_a_mp"]
                    tex = [mpmath.mpf(t_exact[i]) if t_exact is not None else mpmath.mpf(float(t[i])) for i in sel]
                    z = np.array([mpmath.expjpi(x / T) for x in tex], dtype=object)
                    pref = np.array([mpmath.exp(a * x) / T for x in tex], dtype=object)[:, None]
                    half = np.array([mpmath.expjpi(x / (2 * T)) for x in tex], dtype=object)[:, None]
                    for i, sh in enumerate(shifts):
                        ak, K0 = ser["ak"][i], K0s[i]
                        zK = np.array([mpmath.expjpi(K0 * x / T) for x in tex], dtype=object)[:, None]
                        head = _head_mp(ak[:K0], z)
                        S = self._tail_mp(ser, i, n_main, z, zK, head, ak, K0)
                        if sh:
                            S = S * half
                        results.append(pref * S)
                        if sh == 0 and estimate:  # second order on the same samples
                            results.append(pref * self._tail_mp(ser, i, n_low, z, zK, head, ak, K0))
                    vals = np.vectorize(mpmath.re, otypes=[object])(results[0])
                    if estimate:
                        dif = np.vectorize(lambda u, v: float(abs(mpmath.re(u - v))), otypes=[float])
                        diff = np.max([dif(results[0], other) for other in results[1:]], axis=0)
                    pref_f = np.array([[float(x)] for x in pref[:, 0]])
            else:
                T = b["T"]
                x = tb / T
                pref_f = (np.exp(b["a"] * tb) / T)[:, None]
                uni = _uniform(tb)
                if uni is not None:
                    L = 2 * T / uni[1]
                    if abs(L - round(L)) > 1e-9 * L:
                        uni = None  # the band's step does not divide 2T: direct sums
                    elif L > 32 * (tb.size + K0s[0]):
                        uni = None  # a short grid of a fine step: an FFT of length L would cost more than the sums
                for i, sh in enumerate(shifts):
                    ak, K0 = ser["ak"][i], K0s[i]
                    head = _head_double(ak[:K0], tb, T, uni)
                    S = self._tail_double(ser, i, n_main, x, head, ak, K0)
                    if sh:
                        S = S * _phase(np.array([sh]), x)[0][:, None]
                    results.append(pref_f * S)
                    if sh == 0 and estimate:
                        results.append(pref_f * self._tail_double(ser, i, n_low, x, head, ak, K0))
                vals = results[0].real
                if estimate:
                    diff = np.max([np.abs(results[0].real - other.real) for other in results[1:]], axis=0)
            if estimate:
                est = ERROR_SAFETY * _envelope(diff, tb, ENVELOPE_WIDTH)
                if ser["tail_resonance"] is not None:
                    # a pole above max_frequency resonates inside the accelerated tail: no accelerator
                    # applies there; its mode R e^{iωt} (|R| = a max|a_k| at the peak) is missed or
                    # garbled, and the bound 2 a max|a_k| is added (per component)
                    est = est + ser["tail_bound"][None, :]
                if c["estimate"] == "order":
                    # bounds for what a second order on the same samples cannot see: rounding of the
                    # sum (eps_s e^{at}/T (Σ|a_k|²)^½ √n) and aliasing (tol max|f|)
                    est = est + c["eps_s"] * pref_f * ser["ssq"] * math.sqrt(b["n_terms"]) \
                        + float(c["tol"]) * np.max(np.abs(vals.astype(float)), axis=0)[None, :]
            else:
                est = np.full(vals.shape, np.nan)
            values[sel] = vals
            err[sel] = est
            K_used.append(j)
        zero_idx = np.nonzero(t == 0)[0]
        ivt = None
        if zero_idx.size:
            s_ivt, Fv = self._ivt
            if derivative:
                if mp:
                    with mpmath.workdps(work):
                        Fv = Fv * (np.array(s_ivt, dtype=object) ** derivative)[:, None]
                else:
                    Fv = Fv * (np.asarray(s_ivt, dtype=float) ** derivative)[:, None]
            v0, e0 = _ivt_value(Fv, s_ivt, self.digits, work)
            values[zero_idx] = v0[None, :]
            err[zero_idx] = e0[None, :] if estimate else np.nan
            ivt = {"nodes": len(s_ivt), "s_first": float(abs(s_ivt[0])), "s_last": float(abs(s_ivt[-1]))}
        values = values.reshape((t.size,) + self.out_shape)
        err = err.reshape((t.size,) + self.out_shape)
        used = dict(c["used"])
        bands = []
        for j in K_used:
            b = self._bands[j]
            info = {k: v for k, v in b.items() if not k.startswith("_")}
            info["n_points"] = int(np.sum(js == j))
            bands.append(info)
        used.update({"n_samples": self.n_samples, "n_calls": self.n_calls, "t0_initial_value": ivt,
                     "bands": bands, "derivative": derivative})
        return Inversion(values, err, self.method, used)

    def _qd_of(self, ser, i, n, K0):
        """QD coefficients of the tail a_{K0} .. a_{K0+n-1} of series i: independent of t, computed once."""
        if (i, n) not in ser["qd"]:
            ak = ser["ak"][i]
            if self._c["mp"]:
                block = ak[K0:K0 + n].copy()
                zero = ~np.any(block != 0, axis=0)
                if np.any(zero):  # placeholder Σ z^k/(k+1) (mpmath raises on 0/0); their tail is set to 0
                    block[:, zero] = np.array([[mpmath.mpc(1) / (k + 1)] for k in range(block.shape[0])], dtype=object)
                with mpmath.workdps(self._c["qd_digits"]):
                    ser["qd"][i, n] = _qd(block)
            else:
                with np.errstate(all="ignore"):
                    ser["qd"][i, n] = _qd(ak[K0:K0 + n])
        return ser["qd"][i, n]

    def _tail_double(self, ser, i, n, x, head, ak, K0):
        """head + z^{K0} · (accelerated tail of n terms) at z = e^{iπx}, double precision."""
        if self.method == "dehoog":
            z = _phase(np.array([1.0]), x)[0]
            zK = _phase(np.array([float(K0)]), x)[0][:, None]
            with np.errstate(all="ignore"):
                tail = _cf(self._qd_of(ser, i, n, K0), z, np.sqrt)
            zero = ~np.any(ak[K0:K0 + n] != 0, axis=0)  # a zero tail: its continued fraction is 0, not 0/0
            if np.any(zero):
                tail[:, zero] = 0
            return head + zK * tail
        kk = np.arange(K0, K0 + n)
        terms = _phase(kk, x)[:, :, None] * ak[K0:K0 + n][:, None, :]
        S = head[None] + np.concatenate([np.zeros((1,) + terms.shape[1:], complex), np.cumsum(terms, axis=0)[:-1]])
        with np.errstate(all="ignore"):
            return _wynn(S)[0]

    def _tail_mp(self, ser, i, n, z, zK, head, ak, K0):
        zero = ~np.any(ak[K0:K0 + n] != 0, axis=0)  # a zero tail: its continued fraction is 0, not 0/0
        with mpmath.workdps(self._c["qd_digits"]):
            if np.all(zero):
                return head
            tail = _cf(self._qd_of(ser, i, n, K0), z, np.vectorize(mpmath.sqrt, otypes=[object]))
            if np.any(zero):
                tail[:, zero] = mpmath.mpc(0)
            return head + zK * tail


class _PreparedTalbot:
    """Talbot has one contour per t (optimal r = 2M/(5t)): nothing to share; each call inverts."""

    def __init__(self, F, digits, common, settings):
        self.F, self.digits, self._common, self._settings = F, digits, common, settings
        self.method = "talbot"
        self.n_samples = 0
        self.n_calls = 0

    def __call__(self, t, estimate=True, derivative=0, order=None, floor=None):
        """Per-t Talbot inversion of s^m F (``estimate``, ``order`` and ``floor`` have no effect)."""
        derivative = check_int("derivative", derivative, lo=0, hi=3, what="order m of s^m F")
        t_float, t_exact = _parse_times(t, self.digits)
        F = self.F
        if derivative:
            def F(s, F=self.F, m=derivative):  # evaluated inside the method's workdps
                out = np.asarray(F(s))
                return out * (s ** m).reshape((-1,) + (1,) * (out.ndim - 1))
        res = _talbot(F, t_float, t_exact, self.digits, self._common, self._settings)
        self.n_samples += res.settings["n_samples"]
        self.n_calls += 1
        return res

    def fft_step(self, h):
        return float(h)


def fft_step(t_max, h, scale=SCALE):
    """A step dt ≤ h (within 1/8) with 2T_j/dt whole for the bands j ≤ k of a prepared window t_max.

    A uniform grid t = t₀ + i dt with this step has the heads of those bands summed by an FFT
    (bands drawn without a ``grid`` hint have T_j = scale·t_max/2^j exactly, ``band_ratio``
    = 2): 2T₀/dt = L = m·2^k with k = min(12, ⌊log₂ L⌋ − 3), so that only bands j > k, which
    hold ≲ 2^{-k} of the grid's points, are summed directly. Depends on the window only: no
    sample is drawn.
    """
    T0 = float(scale) * float(t_max)
    L_min = 2 * T0 / float(h)
    k = max(0, min(12, int(math.floor(math.log2(max(L_min, 1.0)))) - 3))
    L = int(math.ceil(L_min / 2 ** k - 1e-9)) * 2 ** k
    return 2 * T0 / L


def prepare(F, t_max, method="dehoog", digits=None, grid=None, t_min=None, lazy_estimate=False, **settings):
    r"""Prepare the inversion of F on the window 0 ≤ t ≤ t_max: draw the samples once.

    Parameters
    ----------
    F : callable
        Vectorised transform, as for :func:`invert`.
    t_max : float
        End of the window (the bands are t_max/ratio^j; ignored by "talbot").
    method, digits, **settings
        As for :func:`invert` (``t_max`` is this argument).
    grid : array_like, optional
        Times the object will be asked for: only their bands are drawn, and a uniform band of the
        grid gets its T adjusted so that 2T is a whole number of steps (FFT head), exactly as
        :func:`invert` does (``invert(F, t)`` is ``prepare(F, max t, grid=t)(t)``).
    t_min : float, optional
        Without ``grid``: bands down to the one containing t_min are drawn at once (default
        t_max / ratio^DEFAULT_BANDS); smaller t draw their band when first asked for (a further
        call of F), and so does t = 0 (the initial-value nodes, real s ≫ ω_max).
    lazy_estimate : bool
        False (default): the second series of the error estimate ("midpoint") is drawn with the
        first, in the same call of F. True: it is drawn per band when a call first asks for an
        estimate there (one further call of F per band) — for callers that evaluate many t
        without an estimate (sampling passes, max refinement) and want it at a few t only (the
        results are the same).

    Returns
    -------
    PreparedInversion
        Callable ``(t, estimate=True, derivative=0) -> Inversion`` for any t in [0, t_max];
        ``fft_step(h)`` gives a step for FFT-summed uniform grids; ``n_samples`` and ``n_calls``
        count the F evaluations.
    """
    if method not in METHODS:
        raise ValueError(f"method = {method!r} is not known: method must be one of {METHODS}")
    if digits is not None:
        digits = check_digits(digits)
    common = _common_settings(method, settings)
    if method == "talbot":
        return _PreparedTalbot(F, digits, common, settings)
    if method == "fourier" and digits is not None:
        raise ValueError(f"digits = {digits!r} is not supported by method 'fourier' (double precision "
                         "only): use method='dehoog' with digits for high precision")
    settings = {k: v for k, v in settings.items() if k != "t_max"}
    return PreparedInversion(F, method, digits, common, settings, t_max, grid=grid, t_min=t_min,
                             lazy_estimate=lazy_estimate)


class PreparedDelayed:
    r"""Σ_k u(t − τ_k) f_k(t − τ_k) for pieces [(τ_k, F_k)], each piece prepared once (see :func:`prepare_delayed`)."""

    def __init__(self, pieces, t_max, method, digits, grid, piece_t_max, t_min, settings):
        if not pieces:
            raise ValueError("pieces = [] is empty: pieces must be a list of (delay, F) pairs")
        self.method, self.digits = method, digits
        self.t_max = float(check_real("t_max", t_max, lo=0, what="end of the time window"))
        self.pieces = []
        g = None
        if grid is not None:
            g_arr = np.asarray(grid)
            g = check_array("t", np.atleast_1d(np.asarray(g_arr, dtype=float)).ravel(), lo=0, what="times")
        for k, piece in enumerate(pieces):
            try:
                tau, Fk = piece
            except (TypeError, ValueError):
                raise ValueError(f"pieces[{k}] = {piece!r} is not a (delay, F) pair") from None
            tau = check_real(f"pieces[{k}] delay", tau, lo=0, what="delay τ_k ≥ 0")
            if float(tau) > self.t_max or (g is not None and not np.any(g >= float(tau))):
                self.pieces.append((tau, None))
                continue
            window = piece_t_max
            if window is None:
                window = self.t_max - float(tau) if self.t_max > float(tau) else 1.0
            gk = self._shifted(g_arr, tau) if (g is not None and method != "talbot") else None
            prep = prepare(Fk, window, method=method, digits=digits, grid=gk,
                           t_min=None if gk is not None else t_min, **settings)
            self.pieces.append((tau, prep))

    def _shifted(self, t, tau):
        """t − τ for the t ≥ τ (exactly, in mpmath at digits + 10, when digits is given)."""
        tf = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        mask = tf >= float(tau)
        if self.digits is None:
            return tf[mask] - float(tau)
        with mpmath.workdps(self.digits + 10):
            tt = np.asarray(t)
            src = tt.ravel() if tt.dtype == object else tf
            tk = np.array([mpmath.mpf(x) - mpmath.mpf(tau) for x, m in zip(src, mask) if m], dtype=object)
            return np.array([max(x, mpmath.mpf(0)) for x in tk], dtype=object)

    @property
    def n_samples(self):
        return sum(p.n_samples for _, p in self.pieces if p is not None)

    def fft_step(self, h):
        steps = [p.fft_step(h) for _, p in self.pieces if p is not None]
        return min(steps) if steps else float(h)

    def __call__(self, t, estimate=True, derivative=0, order=None, floor=None):
        """Σ_k u(t−τ_k) L⁻¹[s^m F_k](t−τ_k): an :class:`Inversion` (estimates add over the pieces;
        ``floor`` applies to each piece's shifted times, as in :meth:`PreparedInversion.__call__`)."""
        t = np.asarray(t)
        tf = check_array("t", np.atleast_1d(np.asarray(t, dtype=float)).ravel(), lo=0, what="times")
        values = err = None
        info = []
        for tau, prep in self.pieces:
            mask = tf >= float(tau)
            if prep is None or not mask.any():
                info.append({"delay": tau, "points": 0})
                continue
            res = prep(self._shifted(t, tau), estimate=estimate, derivative=derivative, order=order, floor=floor)
            if values is None:
                shape = (tf.size,) + res.values.shape[1:]
                values = np.zeros(shape, dtype=float if self.digits is None else object)
                if self.digits is not None:
                    values[...] = mpmath.mpf(0)
                err = np.zeros(shape)
            if self.digits is None:
                values[mask] = values[mask] + res.values
            else:
                with mpmath.workdps(self.digits + 10):  # object-array sums round to the current precision
                    values[mask] = values[mask] + res.values
            err[mask] += res.error_estimate
            info.append({"delay": tau, "points": int(mask.sum()), "settings": res.settings})
        if values is None:
            raise ValueError("t: no time of the grid lies after any delay of pieces")
        return Inversion(values, err, self.method, {"method": self.method, "digits": self.digits, "pieces": info})


def prepare_delayed(pieces, t_max, method="dehoog", digits=None, grid=None, piece_t_max=None, t_min=None,
                    **settings):
    r"""Prepare Σ_k u(t − τ_k) f_k(t − τ_k), i.e. L⁻¹[Σ_k e^{−τ_k s} F_k(s)], on 0 ≤ t ≤ t_max.

    Each piece is prepared with :func:`prepare` on its own window (the shifted times t − τ_k never
    see e^{−τs}: sine shock of Eq. 64). ``piece_t_max=None`` gives piece k the window t_max − τ_k
    (the rule of :func:`invert_delayed`); a value gives every piece that window, so that pieces
    whose F_k share a factor (the tip transform φ(1)ᵀĤ(s) of the two sine-shock pieces) draw the
    same s and a memoised factor is computed once.

    Returns
    -------
    PreparedDelayed
        Callable ``(t, estimate=True, derivative=0) -> Inversion``.
    """
    if method not in METHODS:
        raise ValueError(f"method = {method!r} is not known: method must be one of {METHODS}")
    return PreparedDelayed(pieces, t_max, method, digits, grid, piece_t_max, t_min, settings)


def _ivt_nodes(wmax, sigma, digits):
    """Real s_j = S_0 4^j for the initial-value theorem f(0+) = lim_{s→∞} s F(s) (used at t = 0).

    S_0 = IVT_S0 · max(1, ω_max, |σ|) lies far beyond every frequency of the response, so that
    s F(s) = f(0+) + f'(0+)/s + f''(0+)/s² + ... converges fast; J = IVT_NODES (double) or
    6 + D/3 nodes (D digits).
    """
    S0 = IVT_S0 * max(1.0, wmax, abs(sigma))
    if digits is None:
        return S0 * 4.0 ** np.arange(IVT_NODES)
    return [mpmath.mpf(S0) * mpmath.mpf(4) ** j for j in range(6 + digits // 3)]


def _ivt_value(Fv, s, digits, work):
    """Neville extrapolation of s F(s) to h = 1/s = 0: value and error estimate (per component)."""
    if digits is None:
        h = 1.0 / np.asarray(s, dtype=float)
        y = (np.asarray(s, dtype=float)[:, None] * Fv).real
        tab = [y]
        for m in range(1, len(h)):
            prev = tab[-1]
            tab.append((h[m:, None] * prev[:-1] - h[:-m, None] * prev[1:]) / (h[m:, None] - h[:-m, None]))
        best, second = tab[-1][0], tab[-2][-1]
        scale = np.abs(y).max(axis=0)
        est = ERROR_SAFETY * np.abs(best - second) + 64 * _EPS_DOUBLE * scale
        # s F(s) still growing along the nodes: f(0+) is infinite (e.g. 1/√s), no limit to report
        est = np.where(np.abs(y[-1]) > 2 * np.abs(y[0]) + 1e-300, np.inf, est)
        return best, est
    with mpmath.workdps(work):
        h = [1 / x for x in s]
        P = Fv.shape[1]
        vals = np.full(P, mpmath.mpf(0), dtype=object)
        err = np.zeros(P)
        for j in range(P):
            y = [mpmath.re(x * Fv[i, j]) for i, x in enumerate(s)]
            tab = [y]
            for m in range(1, len(h)):
                prev = tab[-1]
                tab.append([(h[i + m] * prev[i] - h[i] * prev[i + 1]) / (h[i + m] - h[i]) for i in range(len(prev) - 1)])
            vals[j] = tab[-1][0]
            err[j] = ERROR_SAFETY * float(abs(tab[-1][0] - tab[-2][-1])) + \
                float(mpmath.mpf(10) ** (-work) * max(abs(v) for v in y)) * 64
            if abs(y[-1]) > 2 * abs(y[0]):
                err[j] = np.inf
        return vals, err


# ---------------------------------------------------------------------------------------------
# Talbot
# ---------------------------------------------------------------------------------------------
def _talbot(F, t, t_exact, digits, common, settings):
    sing = common["singularities"]
    wmax = common["max_frequency"]
    if sing == "imaginary-axis-infinite":
        raise ValueError("singularities = 'imaginary-axis-infinite' cannot be handled by method 'talbot' "
                         "(no contour encloses infinitely many poles on the imaginary axis): "
                         "use method='dehoog'")
    if sing == "delay" or common["delay"] > 0:
        raise ValueError(f"singularities = {sing!r}, delay = {common['delay']!r}: a delay e^(-tau s) is "
                         "not allowed with method 'talbot' (it grows on the contour's left half): use "
                         "invert_delayed(...) to shift the time, or method='dehoog'")
    if sing == "imaginary-axis" and wmax == 0:
        raise ValueError("poles_bound = None with singularities = 'imaginary-axis': method 'talbot' needs "
                         "poles_bound = max |Im s| of the poles (> 0), or use method='dehoog'")
    if digits is None:
        raise ValueError("digits = None is not supported by method 'talbot' (its e^{rt} cancellation "
                         "needs extra working precision): give digits >= 15, or use method='dehoog' "
                         "or 'fourier' in double precision")
    if np.any(t == 0):
        raise ValueError("t = 0.0 is out of range for method 'talbot': every t must be > 0")
    degree = settings.get("degree")
    if degree is not None:
        degree = check_int("degree", degree, lo=4, what="minimum number of Talbot nodes")
    # rules (Abate & Valko 2004): error ~ 10^{-0.6 M} for r = 2M/(5t) when every singularity is
    # enclosed; poles at |Im s| <= poles_bound need r >= TALBOT_POLE_FACTOR * poles_bound, i.e.
    # M >= 2.5 TALBOT_POLE_FACTOR poles_bound t; the integrand reaches e^{rt} = e^{0.4 M}, so
    # 0.4 M / ln 10 digits cancel: they are added to the working precision of the samples.
    nodes = []
    for ti in t:
        M = int(math.ceil((digits + 2) / (0.6 if wmax == 0 else TALBOT_RATE_POLES)))
        if wmax > 0:
            M = max(M, int(math.ceil(2.5 * TALBOT_POLE_FACTOR * wmax * ti)) + 1)
        if degree is not None:
            M = max(M, degree)
        nodes.append(M)
    work = digits + int(math.ceil(0.4 * max(nodes) / math.log(10))) + 10
    # two rules on the same contour: trapezoid θ_k = kπ/M (the result) and midpoint
    # θ_k = (k+1/2)π/M (the second setting: same cost, errors of opposite sign and equal size)
    with mpmath.workdps(work):
        s_all, wts, pre, texs = [], [], [], []
        for i, ti in enumerate(t):
            tt = mpmath.mpf(t_exact[i]) if t_exact is not None else mpmath.mpf(float(ti))
            M = nodes[i]
            r = 2 * mpmath.mpf(M) / (5 * tt)
            for shift in (0, mpmath.mpf(1) / 2):
                for k in range(M):
                    if k == 0 and shift == 0:
                        s_all.append(mpmath.mpc(r))
                        wts.append(mpmath.exp(r * tt) / 2)
                        continue
                    th = (k + shift) * mpmath.pi / M
                    cot = mpmath.cot(th)
                    sk = r * th * mpmath.mpc(cot, 1)
                    sig = th + (th * cot - 1) * cot
                    s_all.append(sk)
                    wts.append(mpmath.exp(tt * sk) * mpmath.mpc(1, sig))
            pre.append(r / M)
        s_all = np.array(s_all, dtype=object)
        Fs = _call_F(F, s_all, "talbot")
        out_shape = Fs.shape[1:]
        P = int(np.prod(out_shape)) if out_shape else 1
        Fs = Fs.reshape(len(s_all), P)
        values = np.full((t.size, P), mpmath.mpf(0), dtype=object)
        err = np.zeros((t.size, P))
        pos = 0
        for i in range(t.size):
            M = nodes[i]
            for j in range(P):
                trap = pre[i] * mpmath.fsum(mpmath.re(wts[pos + k] * Fs[pos + k, j]) for k in range(M))
                mid = pre[i] * mpmath.fsum(mpmath.re(wts[pos + M + k] * Fs[pos + M + k, j]) for k in range(M))
                values[i, j] = trap
                # |trap - mid| ~ 2 |error|; plus the cancellation floor 10^-work e^{rt}
                err[i, j] = float(abs(trap - mid)) + float(mpmath.mpf(10) ** (-work) * mpmath.exp(2 * mpmath.mpf(M) / 5))
            pos += 2 * M
    values = values.reshape((t.size,) + out_shape)
    err = err.reshape((t.size,) + out_shape)
    used = {"method": "talbot", "digits": digits, "working_digits": work, "poles_bound": wmax,
            "singularities": sing, "delay": 0.0, "degree": degree, "nodes_per_t": nodes,
            "pole_factor": TALBOT_POLE_FACTOR, "n_samples": int(len(s_all)), "n_calls": 1}
    return Inversion(values, err, "talbot", used)
