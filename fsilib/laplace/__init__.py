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
sign change, unlike aliasing): the second series then covers ``check_coverage`` ×
``max_frequency`` with its own head (default ``CHECK_COVERAGE_INFINITE`` = 4; the solvers make the
product the fluid model's ``FluidModel.estimate_reach``), so that |f_trap − f_mid| also measures
the coverage error of f_trap (the value returned); the extra cost is the longer head of the second
series.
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

Layout
------
The package follows mpmath's ``inverselaplace``: ``_registry`` (the methods by name, the settings
each accepts: one method check), ``_fourier`` (the Fourier-series core shared by "dehoog" and
"fourier": bands, samples, heads, error estimate) with ``_bands``, ``_heads`` and ``_settings``,
``_accelerators`` (one class per accelerator: :class:`~fsilib.laplace._accelerators.DeHoogQD`,
:class:`~fsilib.laplace._accelerators.WynnEpsilon`), ``_talbot``, ``_ivt`` (the initial-value
theorem), ``_constants`` and ``_api`` (the entry points below). The numerics import nothing
from the models (:mod:`fsilib.fluids`, :mod:`fsilib.beam`, :mod:`fsilib.responses`).

References
----------
de Hoog, Knight & Stokes (1982), SIAM J. Sci. Stat. Comput. 3, 357–366.
Brancik (2001, 2003), the paper's references. Wynn (1956), Math. Tables Aids Comput. 10, 91–96.
Abate & Valkó (2004), Int. J. Numer. Meth. Engng 60, 979–993.
"""
from __future__ import annotations

# the constants and _cf, _qd, _wynn, _EPS_DOUBLE stay importable from here (benchmarks, tests)
from ._accelerators import _cf, _qd, _wynn  # noqa: F401
from ._api import PreparedDelayed, invert, invert_delayed, prepare, prepare_delayed, sample_count
from ._common import Inversion
from ._constants import (  # noqa: F401
    _EPS_DOUBLE, BAND_RATIO, CHECK_COVERAGE_INFINITE, DEFAULT_BANDS, ENVELOPE_WIDTH, ERROR_SAFETY, HEAD_MARGIN,
    IVT_NODES, IVT_S0, M_DOUBLE, M_PER_DIGIT, P_DOUBLE, QD_DOUBLE_MAX_COVERAGE, QD_GUARD_DIGITS,
    RESONANCE_CURVATURE, SCALE, TALBOT_POLE_FACTOR, TALBOT_RATE_POLES)
from ._fourier import PreparedInversion
from ._heads import fft_step
from ._registry import METHODS, SINGULARITIES

__all__ = ["Inversion", "invert", "invert_delayed", "prepare", "prepare_delayed", "PreparedInversion",
           "PreparedDelayed", "METHODS", "SINGULARITIES", "fft_step", "sample_count"]

