"""Empirical constants of the inversion methods (each measured with benchmarks/laplace_accuracy.py and
tests/test_laplace.py)."""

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
#: times max_frequency, unless the caller sets check_coverage (the solvers ask the fluid model:
#: FluidModel.estimate_reach). Both series at one coverage miss the poles above it alike, so the second
#: must reach far enough past it to see them; one doubling is not always enough
#: (benchmarks/acoustic_coverage.py)
CHECK_COVERAGE_INFINITE = 4.0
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
