"""Exact inputs at high precision: decimal strings through the API (fsilib.precision).

* a 30-digit potential-flow sine-shock maximum from string inputs agrees with an independent
  50-digit solution written here (coupled modes by mpmath.eigsy, closed-form Duhamel integrals,
  the maximum by mpmath.findroot on the derivative) to < 1e-20, and its error estimate covers the
  difference; the same solve from float inputs differs by ~1e-16 (the inputs' binary values);
* with digits=None a string is float(text): the double paths of all four fluid models give
  bit-identical results from "1.37" and 1.37;
* a float with digits warns (PrecisionWarning naming the parameter) unless it is an exact decimal;
  a string that is not a plain decimal raises ValueError naming the parameter.
"""
import math
import warnings

import mpmath
import numpy as np
import pytest

from fsilib import beam, convergence, coupling, modal, precision, responses
from fsilib.fluids import Acoustic, InVacuo, Potential, Viscous
from fsilib.kernels import fluid_kernel
from fsilib.warnings import PrecisionWarning, ValidityWarning

DISPLACEMENT = "max_tip_displacement"
QUANTITIES = (DISPLACEMENT, "time_of_max_displacement", "max_tip_acceleration_ratio", "time_of_max_acceleration")


# -- an independent solution of the potential-flow modal problem --------------------------------
def _clamped_free(N):
    """λ_n (roots of 1 + cos λ cosh λ = 0), φ_n(1) and φ⁰_n = ∫₀¹ φ_n dz = 2σ_n/λ_n of the normalised
    clamped-free modes φ_n = cosh λz − cos λz − σ_n (sinh λz − sin λz), at the current precision."""
    lam, tip, phi0 = [], [], []
    for n in range(1, N + 1):
        ln = mpmath.findroot(lambda x: 1 + mpmath.cos(x) * mpmath.cosh(x), (n - mpmath.mpf(1) / 2) * mpmath.pi)
        sigma = (mpmath.sinh(ln) - mpmath.sin(ln)) / (mpmath.cosh(ln) + mpmath.cos(ln))
        lam.append(ln)
        tip.append(mpmath.cosh(ln) - mpmath.cos(ln) - sigma * (mpmath.sinh(ln) - mpmath.sin(ln)))
        phi0.append(2 * sigma / ln)
    return lam, tip, phi0


def independent_max_displacement(alpha, gamma, W, M, N, digits=50):
    """max_t |x(1, t)| of the sine shock (Eq. 63) for potential flow, computed here at ``digits``.

    (I + M A) ẍ + diag(ω_n²) x = (M − 1) φ⁰ ẍ_i, ω_n = W λ_n², ẍ_i = ½ sin t on [0, 2π] (Eqs. 37–42,
    47). With D = diag(ω_n), the symmetric S = D⁻¹ (I + M A) D⁻¹ has eigenpairs (1/Ω_k², y_k); the
    coupled modes ψ_k = Ω_k D⁻¹ y_k have ψ_kᵀ(I + M A)ψ_k = 1, so η̈_k + Ω_k² η_k = p_k ẍ_i with
    p_k = ψ_kᵀ (M − 1) φ⁰, and the Duhamel integral of ½ sin t is, with g(t) = (Ω sin t − sin Ωt)/(Ω(Ω²−1)),
    η_k = p_k g(t)/2 for t ≤ 2π and p_k [g(t) − g(t − 2π)]/2 = p_k [sin Ω(t−2π) − sin Ωt]/(2Ω(Ω²−1)) after.
    The maximum over the default window is refined as a root of the velocity by mpmath.findroot.
    Only the added-mass matrix A comes from fsilib (Potential.added_mass, tested on its own).
    Returns (maximum, time, coupled frequencies).
    """
    A = Potential(alpha, gamma).added_mass(N, digits=digits)
    with mpmath.workdps(digits + 10):
        W, M = mpmath.mpf(W), mpmath.mpf(M)
        lam, tip, phi0 = _clamped_free(N)
        omega = [W * ln**2 for ln in lam]
        S = mpmath.matrix(N, N)
        for i in range(N):
            for j in range(N):
                S[i, j] = ((1 if i == j else 0) + M * A[i, j]) / (omega[i] * omega[j])
        mu, Y = mpmath.eigsy(S)
        Om = [1 / mpmath.sqrt(m) for m in mu]
        psi = [[Om[k] * Y[n, k] / omega[n] for n in range(N)] for k in range(N)]
        # the tip weight of coupled mode k: Σ_n φ_n(1) ψ_nk · p_k / 2
        c = [mpmath.fsum(tip[n] * psi[k][n] for n in range(N)) *
             mpmath.fsum(psi[k][n] * (M - 1) * phi0[n] for n in range(N)) / 2 for k in range(N)]
        two_pi = 2 * mpmath.pi

        def x(t, d=0):  # tip displacement (d = 0) or velocity (d = 1)
            out = 0
            for ck, w in zip(c, Om):
                den = w * (w * w - 1)
                if t <= two_pi:
                    f = (w * mpmath.sin(t) - mpmath.sin(w * t)) if d == 0 else w * (mpmath.cos(t) - mpmath.cos(w * t))
                else:
                    f = (mpmath.sin(w * (t - two_pi)) - mpmath.sin(w * t)) if d == 0 else \
                        w * (mpmath.cos(w * (t - two_pi)) - mpmath.cos(w * t))
                out += ck * f / den
            return out

        t_max = two_pi + 3 * two_pi / (W * lam[0] ** 2)
        grid = [t_max * i / 4000 for i in range(4001)]
        values = [abs(x(t)) for t in grid]
        best = max(range(len(grid)), key=values.__getitem__)
        if best == len(grid) - 1:
            t_star = t_max  # the maximum on the boundary of the window
        else:
            t_star = mpmath.findroot(lambda t: x(t, 1), grid[best])
            assert 0 < t_star < t_max and abs(t_star - grid[best]) < 2 * t_max / 4000
        return abs(x(t_star)), t_star, Om


CASES = [  # (alpha, gamma, W, M, N): the first outside the paper's cases, the second a narrow gap
    ("1.4", "0.15", "0.45", "0.3", 6),
    ("1.1", "0.3", "2.25", "1.3", 4),
]


@pytest.mark.parametrize("alpha, gamma, W, M, N", CASES)
def test_string_inputs_match_an_independent_50_digit_solution(alpha, gamma, W, M, N):
    x50, t50, Om = independent_max_displacement(alpha, gamma, W, M, N, digits=50)
    assert min(abs(w - 1) for w in Om) > 1e-3  # the closed form above divides by Ω² − 1
    res = responses.solve_shock(Potential(alpha, gamma), W, M, N=N, digits=30)
    x30 = res.max_tip_displacement
    with mpmath.workdps(50):
        diff = abs(x30 - x50)
        assert diff / x50 < 1e-20, (x30, x50)
        assert diff <= res.error_estimate[DISPLACEMENT], (diff, res.error_estimate[DISPLACEMENT])
        assert abs(res.time_of_max_displacement - t50) < 1e-20
    # the float inputs' binary values move the result far beyond the 30-digit error estimate
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PrecisionWarning)
        xf = responses.solve_shock(Potential(float(alpha), float(gamma)), float(W), float(M), N=N,
                                   digits=30).max_tip_displacement
    with mpmath.workdps(50):
        assert abs(xf - x50) / x50 > 1e-20


def test_strings_equal_mpf_inputs_made_at_30_digits():
    fluid_s = Potential("1.4", "0.15")
    with mpmath.workdps(30):
        a, g, W, M = (mpmath.mpf(v) for v in ("1.4", "0.15", "0.45", "0.3"))
    rs = responses.solve_shock(fluid_s, "0.45", "0.3", N=6, digits=30)
    rm = responses.solve_shock(Potential(a, g), W, M, N=6, digits=30)
    with mpmath.workdps(30):
        assert abs(rs.max_tip_displacement - rm.max_tip_displacement) / rm.max_tip_displacement < 1e-28
        assert abs(rs.max_tip_acceleration_ratio - rm.max_tip_acceleration_ratio) / rm.max_tip_acceleration_ratio < 1e-28
    # W alone as a float (the others exact): its binary value 0.45 + 1.1e-17 moves the maximum by ~1e-16
    with pytest.warns(PrecisionWarning, match="W = 0.45"):
        rf = responses.solve_shock(fluid_s, 0.45, "0.3", N=6, digits=30)
    with mpmath.workdps(30):
        assert 1e-20 < abs(rf.max_tip_displacement - rs.max_tip_displacement) < 1e-15


def test_inverted_path_takes_strings_exactly():
    # viscous (Laplace inversion at digits): strings agree with mpf inputs made at 40 digits to the
    # 20-digit solve's error estimate; a path that rounded beta (or W, M, alpha, gamma) to a double
    # anywhere would leave ~1e-17
    rs = responses.solve_shock(Viscous("2", "0.2", "1e3"), "0.7", "0.125", N=2, digits=20)
    with mpmath.workdps(40):
        a, g, b, W, M = (mpmath.mpf(v) for v in ("2", "0.2", "1e3", "0.7", "0.125"))
    rm = responses.solve_shock(Viscous(a, g, b), W, M, N=2, digits=20)
    with mpmath.workdps(30):
        assert abs(rs.max_tip_displacement - rm.max_tip_displacement) <= 10 * rs.error_estimate[DISPLACEMENT] < 1e-20


# -- double precision: a string is float(text) -----------------------------------------------------
FLUIDS = {  # each built from strings (c = str) or from the floats of the same strings (c = float)
    "vacuo": lambda c: InVacuo(),
    "potential": lambda c: Potential(c("1.37"), c("0.113")),
    "viscous": lambda c: Viscous(c("1.37"), c("0.113"), c("2.5e3")),
    "acoustic": lambda c: Acoustic(c("1.37"), c("0.113"), c("0.73")),
}


@pytest.mark.parametrize("kind", sorted(FLUIDS))
def test_double_path_bit_identical_for_strings_and_floats(kind):
    rs = responses.solve_shock(FLUIDS[kind](str), "0.45", "0.3", N=4)
    rf = responses.solve_shock(FLUIDS[kind](float), 0.45, 0.3, N=4)
    for q in QUANTITIES:
        assert getattr(rs, q) == getattr(rf, q), q
    assert rs.error_estimate == rf.error_estimate


def test_double_kernels_bit_identical_for_strings_and_floats():
    for kind in ("viscous", "acoustic"):
        fs, ff = FLUIDS[kind](str), FLUIDS[kind](float)
        t = [0.3, 1.1, 2.5]
        ks = fluid_kernel(fs, "C", t, m=1, n=2, N=2)
        kf = fluid_kernel(ff, "C", t, m=1, n=2, N=2)
        assert np.array_equal(ks.regular, kf.regular) and ks.delta == kf.delta
        assert np.array_equal(ks.error_estimate, kf.error_estimate)
    A_s, A_f = Potential("1.05", "0.51").added_mass(6), Potential(1.05, 0.51).added_mass(6)
    assert np.array_equal(A_s, A_f)


def test_string_times_and_window():
    fluid = Potential("2", "0.2")
    H_s = responses.response_functions(fluid, "0.7", "1.2", ["0.5", "1.25", "3"], N=3)
    H_f = responses.response_functions(fluid, 0.7, 1.2, [0.5, 1.25, 3.0], N=3)
    assert np.array_equal(H_s, H_f)
    r_s = responses.solve_shock(fluid, "0.7", "1.2", N=3, t_max="9.5")
    r_f = responses.solve_shock(fluid, 0.7, 1.2, N=3, t_max=9.5)
    assert r_s.max_tip_displacement == r_f.max_tip_displacement and r_s.t_max == 9.5
    # at digits the times are exact decimals: H_n(0.1) from "0.1" and from mpf("0.1") made at 30 digits
    with mpmath.workdps(30):
        t30 = np.array([mpmath.mpf("0.1")], dtype=object)
    H1 = responses.response_functions(fluid, "0.7", "1.2", ["0.1"], N=3, digits=30)
    H2 = responses.response_functions(fluid, "0.7", "1.2", t30, N=3, digits=30)
    with mpmath.workdps(30):
        assert max(abs(a - b) for a, b in zip(H1.ravel(), H2.ravel())) < 1e-29


# -- floats at digits ------------------------------------------------------------------------------
def test_float_with_digits_warns_naming_the_parameter():
    with pytest.warns(PrecisionWarning) as record:
        responses.solve_shock(Potential(2.0, 0.15), 0.125, 2.0, N=3, digits=20)
    messages = [str(w.message) for w in record if w.category is PrecisionWarning]
    assert len(messages) == 1 and messages[0].startswith("gamma = 0.15 is a float: at digits = 20")
    assert "0.1499999999999999944488848768742172978818416595458984375" in messages[0]
    assert "pass the string '0.15'" in messages[0]
    with warnings.catch_warnings():  # exact decimals (0.125, 2.0, ints) and strings do not warn
        warnings.simplefilter("error", PrecisionWarning)
        responses.solve_shock(Potential(2, "0.15"), 0.125, 2.0, N=3, digits=20)
        modal.ModalSolution(Potential(2, "0.15"), 3, 0.5, 1, digits=20)
        responses.solve_shock(Potential(2.0, 0.15), 0.45, 0.3, N=3)  # double precision: floats are meant


def test_each_float_warns_once_per_solve():
    with pytest.warns(PrecisionWarning) as record:
        convergence.converged_shock(Potential(1.4, "0.15"), 0.45, "0.3", tol=1e-4, N_max=8, digits=20,
                                    quantities=(DISPLACEMENT,))
    names = sorted(str(w.message).split(" =")[0] for w in record if w.category is PrecisionWarning)
    assert names == ["W", "alpha"]
    assert all(w.filename == __file__ for w in record)  # pointing at the caller's line
    # the building blocks take a float as its binary value silently (fsilib builds them at guard
    # digits from doubles), and a string exactly
    with warnings.catch_warnings():
        warnings.simplefilter("error", PrecisionWarning)
        system = coupling.ModalSystem(InVacuo(), 3, "0.45", 0.3, digits=20)
        sol = modal.ModalSolution(Potential("2", 0.15), 3, 0.45, "0.3", digits=20)
        inv = responses.InvertedSolution(InVacuo(), 3, 0.45, "0.3", 10.0, digits=20)
    assert system.W == precision.exact("0.45") and system.M == mpmath.mpf(0.3)
    assert sol.W == mpmath.mpf(0.45) and inv.system.M == precision.exact("0.3")


def test_float_at_digits_is_its_binary_value():
    # M = 0.1 (binary) against the exact decimal of that binary value as a string: the same solve
    text = precision.as_text(mpmath.mpf(0.1))
    assert text == "0.1000000000000000055511151231257827021181583404541015625"
    with pytest.warns(PrecisionWarning):
        rf = responses.solve_shock(Potential("2", "0.2"), "0.5", 0.1, N=3, digits=30)
    rs = responses.solve_shock(Potential("2", "0.2"), "0.5", text, N=3, digits=30)
    assert rf.max_tip_displacement == rs.max_tip_displacement


# -- bad strings -----------------------------------------------------------------------------------
@pytest.mark.parametrize("bad", ["abc", "nan", "inf", "-inf", "", "  ", "1/3", "pi", "0x10", "1e", "1_0"])
def test_bad_strings_name_the_parameter(bad):
    with pytest.raises(ValueError, match=r"^W = .* is not a decimal number"):
        responses.solve_shock(Potential("2", "0.2"), bad, "0.3", N=3)
    with pytest.raises(ValueError, match=r"^gamma = .* is not a decimal number"):
        Potential("2", bad)
    with pytest.raises(ValueError, match=r"^t = .* is not a decimal number"):
        responses.response_functions(Potential("2", "0.2"), "0.5", "0.3", ["1", bad], N=2)


def test_string_ranges_and_echo():
    with pytest.raises(ValueError, match=r"^alpha = '1' is out of range: alpha must be > 1"):
        Potential("1", "0.2")
    with pytest.raises(ValueError, match=r"^beta = '-2e3' is out of range"):
        Viscous("2", "0.2", "-2e3")
    with pytest.raises(ValueError, match=r"^W = '-0.5' is out of range"):
        responses.solve_shock(Potential("2", "0.2"), "-0.5", "0.3", N=3)
    with pytest.raises(ValueError, match=r"need Q0 = .* alpha - 1 = 1e-07"):  # the message formats an mpf
        responses.solve_shock(Potential("1.0000001", "0.001"), "0.5", "0.3", N=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ValidityWarning)
        v = Viscous(" 1.5 ", "0.2", "1e2")
    assert v.given == {"alpha": "1.5", "gamma": "0.2", "beta": "1e2"}
    assert repr(v) == "Viscous(alpha='1.5', gamma='0.2', beta='1e2')"
    assert repr(Potential(2.0, "0.15")) == "Potential(alpha=2.0, gamma='0.15')"
    assert float(v.beta) == 100.0 and math.isclose(v.validity, 5.0)
    # the text echoed for a string is the string; exact() reads it back to the stored mpf
    assert precision.exact(precision.as_text(v.gamma)) == v.gamma and precision.as_text(v.gamma) == "0.2"


def test_no_global_precision_change():
    before = mpmath.mp.prec
    precision.exact("0.123456789")
    precision.as_text(precision.exact("1") / 3)
    assert mpmath.mp.prec == before


def test_mpf_at_input_digits_rounds_to_the_working_precision():
    # an mpf of INPUT_DIGITS digits gives the 30-digit result of an mpf of 30 digits (each solve
    # rounds its inputs), and is what a string becomes
    with mpmath.workdps(precision.INPUT_DIGITS):
        W_long = mpmath.mpf(9) / 20
    with mpmath.workdps(30):
        W_short = mpmath.mpf(9) / 20
    assert W_long == precision.exact("0.45") and W_long != W_short
    r_long = responses.solve_shock(Potential("2", "0.2"), W_long, "0.3", N=3, digits=30)
    r_short = responses.solve_shock(Potential("2", "0.2"), W_short, "0.3", N=3, digits=30)
    with mpmath.workdps(30):
        assert abs(r_long.max_tip_displacement - r_short.max_tip_displacement) < 1e-29
    assert beam.frequencies(3, "0.45", digits=30)[2] == beam.frequencies(3, W_long, digits=30)[2]


def test_as_text_reads_back_to_the_value():
    rng = np.random.default_rng(7)
    values = [0.45, -2.5e-300, 1.7976931348623157e308, 5e-324, 2.0, -0.1]
    for x in values + list(rng.standard_normal(20) * 10.0 ** rng.integers(-40, 40, 20)):
        assert float(precision.as_text(x)) == x  # floats: repr
        assert precision.exact(precision.as_text(mpmath.mpf(x))) == mpmath.mpf(x)  # their exact binary values
    for dps in (30, 100, precision.INPUT_DIGITS):
        with mpmath.workdps(dps):
            for x in (mpmath.mpf(1) / 3, -mpmath.pi * mpmath.mpf(10) ** 25, mpmath.e / mpmath.mpf(10) ** 30):
                assert precision.exact(precision.as_text(x)) == x, dps
    for text in ("0.45", "-2.5E+2", "1e-3", "123456789.987654321"):  # a string's mpf echoes as short text
        assert precision.exact(precision.as_text(precision.exact(text))) == precision.exact(text)
        assert len(precision.as_text(precision.exact(text))) <= len(text) + 4
    with mpmath.workdps(2 * precision.INPUT_DIGITS):  # more bits than exact() keeps: the leading digits
        x = mpmath.mpf(2) / 7
        assert abs(mpmath.mpf(precision.as_text(x)) - x) < mpmath.mpf(10) ** (-precision.INPUT_DIGITS - 4)
