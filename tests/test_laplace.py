"""fsilib.laplace on analytic transform pairs only (no physics).

Every expected value is a closed-form time function: e^{-t}, sin(ωt)/ω, 1/√(πt), erfc(1/(2√t)), box
and square waves, evaluated by numpy/scipy or by mpmath at raised precision.
"""
import mpmath
import numpy as np
import pytest
import scipy.special as sc

from fsilib.laplace import CHECK_COVERAGE_INFINITE, Inversion, invert, invert_delayed


def vec(f):
    """An mpmath scalar transform made vectorised (object arrays in, object arrays out)."""
    return lambda s: np.array([f(x) for x in s], dtype=object)


def check_estimate(err, est):
    """The error estimate is not below the true error and at most one order of magnitude above it.

    Pointwise the true error of a series crosses zero, so "within 10x" is judged on the maxima over
    the grid; "not below" is judged at the worst point and on 99 % of the points.
    """
    err = np.asarray(err, dtype=float)
    est = np.asarray(est, dtype=float)
    assert est.shape == err.shape
    assert np.all(np.isfinite(est))
    assert est.max() >= err.max()
    assert est.max() <= 10 * err.max()
    assert est.ravel()[np.argmax(err)] >= err.max()
    assert np.mean(est >= err) >= 0.99


def mp_errors(res, exact, t, dps=60):
    with mpmath.workdps(dps):
        return np.array([float(abs(v - exact(mpmath.mpf(x)))) for v, x in zip(res.values, t)])


# --------------------------------------------------------------------------------------------
# double precision: dehoog and fourier
# --------------------------------------------------------------------------------------------
T10 = np.linspace(0, 10, 1001)
T100 = np.linspace(0, 100, 20001)


@pytest.mark.parametrize("method", ["dehoog", "fourier"])
def test_exponential(method):
    res = invert(lambda s: 1 / (s + 1), T10, method=method)
    assert isinstance(res, Inversion) and res.values.shape == T10.shape and res.method == method
    err = np.abs(res.values - np.exp(-T10))
    assert err.max() <= 1e-11
    check_estimate(err, res.error_estimate)
    assert res.settings["n_calls"] == 1 and res.settings["n_samples"] > 0


@pytest.mark.parametrize("method", ["dehoog", "fourier"])
@pytest.mark.parametrize("omega", [1, 50, 200])
def test_undamped_poles_whole_window_to_100(method, omega):
    """Poles ±iω on the imaginary axis: ≤ 1e-10 of the peak over all of [0, 100] (t = 0 included)."""
    res = invert(lambda s: 1 / (s * s + omega**2), T100, method=method, max_frequency=omega)
    exact = np.sin(omega * T100) / omega
    err = np.abs(res.values - exact)
    assert err.max() <= 1e-10 / omega
    check_estimate(err, res.error_estimate)


def test_missing_max_frequency_is_wrong_and_refused_when_declared():
    """Without max_frequency the series does not cover ω (the validity rule exists for a reason)."""
    t = np.linspace(0.1, 20, 200)
    res = invert(lambda s: 1 / (s * s + 2500), t)
    assert np.abs(res.values - np.sin(50 * t) / 50).max() > 1e-3 / 50
    with pytest.raises(ValueError, match="max_frequency"):
        invert(lambda s: 1 / (s * s + 2500), t, singularities="imaginary-axis")


@pytest.mark.parametrize("method", ["dehoog", "fourier"])
def test_branch_cut_inverse_sqrt(method):
    t = T10[1:]
    res = invert(lambda s: 1 / np.sqrt(s), t, method=method)
    exact = 1 / np.sqrt(np.pi * t)
    err = np.abs(res.values - exact)
    assert np.max(err / exact) <= 1e-10
    check_estimate(err, res.error_estimate)
    # f(0+) = ∞: the initial-value theorem finds no limit and says so
    r0 = invert(lambda s: 1 / np.sqrt(s), np.array([0.0, 1.0]), method=method)
    assert np.isinf(r0.error_estimate[0])


@pytest.mark.parametrize("method", ["dehoog", "fourier"])
def test_branch_cut_erfc(method):
    res = invert(lambda s: np.exp(-np.sqrt(s)) / s, T10, method=method)
    exact = np.concatenate([[0.0], sc.erfc(1 / (2 * np.sqrt(T10[1:])))])
    err = np.abs(res.values - exact)
    assert err.max() <= 1e-11
    check_estimate(err, res.error_estimate)


@pytest.mark.parametrize("method", ["dehoog", "fourier"])
def test_jump_in_time_away_from_the_jump(method):
    """(1 − e^{−s})/s = box u(t) − u(t−1): one jump inside the window, left inside F."""
    t = np.linspace(0, 3, 3001)[1:]
    res = invert(lambda s: (1 - np.exp(-s)) / s, t, method=method, max_frequency=100)
    exact = (t < 1).astype(float)
    away = np.abs(t - 1) >= 0.2
    err = np.abs(res.values - exact)[away]
    assert err.max() <= 1e-9
    est = res.error_estimate[away]
    assert est.max() >= err.max() and np.mean(est >= err) >= 0.99


def test_square_wave_infinitely_many_poles_is_flagged():
    """1/(s(1+e^{-s})): poles at iπ(2n+1), all of them: beyond max_frequency they resonate in the
    accelerated tail; the result is then only Gibbs-accurate and the estimate must say so."""
    t = np.linspace(0, 20, 2001)[1:]
    res = invert(lambda s: 1 / (s * (1 + np.exp(-s))), t, max_frequency=100,
                 singularities="imaginary-axis-infinite")
    exact = (np.floor(t) % 2 == 0).astype(float)
    away = np.abs(t - np.round(t)) >= 0.2
    err = np.abs(res.values - exact)[away]
    assert err.max() > 1e-3  # genuinely inaccurate
    assert res.error_estimate[away].max() >= err.max()
    assert any(b["tail_resonance"] for b in res.settings["bands"])


def test_square_wave_by_delayed_pieces():
    """The same square wave as Σ (−1)^n e^{−ns}/s, each delay taken out: exact away from nothing."""
    t = np.linspace(0, 6, 601)
    pieces = [(n, (lambda s, n=n: (-1) ** n / s)) for n in range(7)]
    res = invert_delayed(pieces, t, max_frequency=1)
    exact = (np.floor(t + 1e-12) % 2 == 0).astype(float)
    err = np.abs(res.values - exact)
    # seven pieces, each at the ~2e-13 double-precision floor of inverting 1/s (test_exponential)
    assert err.max() <= 7 * 3e-13
    assert res.error_estimate.max() >= err.max()
    assert len(res.settings["pieces"]) == 7


def test_delayed_sine_pieces():
    """L⁻¹[(1 − e^{−τs}) ω/(s²+ω²)] = sin(ωt) − u(t−τ) sin(ω(t−τ)) with τ = 2π/3 (not a period)."""
    w, tau = 3.0, 2 * np.pi / 3
    t = np.linspace(0, 20, 2001)
    F = lambda s: w / (s * s + w * w)
    res = invert_delayed([(0.0, F), (tau, lambda s: -F(s))], t, max_frequency=w)
    exact = np.sin(w * t) - (t >= tau) * np.sin(w * (t - tau))
    err = np.abs(res.values - exact)
    assert err.max() <= 1e-11
    assert np.all(res.error_estimate >= 0) and res.error_estimate.max() >= err.max()


@pytest.mark.parametrize("method", ["dehoog", "fourier"])
def test_vector_valued_two_modes(method):
    """F of shape (len(s), 2): two modes inverted from one sample set."""
    calls = []

    def F(s):
        calls.append(len(s))
        return np.stack([1 / (s * s + 1), 1 / (s * s + 30.0**2)], axis=1)

    t = np.linspace(0, 20, 2001)
    res = invert(F, t, method=method, max_frequency=30)
    exact = np.stack([np.sin(t), np.sin(30 * t) / 30], axis=1)
    assert res.values.shape == (t.size, 2) == res.error_estimate.shape
    err = np.abs(res.values - exact)
    assert err[:, 0].max() <= 1e-11 and err[:, 1].max() <= 1e-11 / 30
    for j in range(2):
        check_estimate(err[:, j], res.error_estimate[:, j])
    assert len(calls) == 1 and calls[0] == res.settings["n_samples"]


def test_settings_reproduce_the_result():
    t = np.linspace(0.5, 5, 50)
    F = lambda s: 1 / (s * s + 4)
    res = invert(F, t, max_frequency=2)
    keep = {k: res.settings[k] for k in ("max_frequency", "t_max", "scale", "band_ratio", "tol", "M", "head_margin")}
    again = invert(F, t, **keep)
    assert np.array_equal(again.values, res.values)


def test_infinite_poles_widen_the_second_series():
    """singularities="imaginary-axis-infinite": the midpoint series of the estimate gets its own head
    covering check_coverage·max_frequency (default CHECK_COVERAGE_INFINITE), the value (trapezoid series) is unchanged.
    Test pair with poles at every s = ik, residues ~k^-3 (closed form on [0, 2π]):
    F = π²/(6s²) − (πs coth πs − 1)/(2s⁴), f = Σ sin(kt)/k³ = π²t/6 − πt²/4 + t³/12."""
    F = lambda s: np.pi ** 2 / (6 * s ** 2) - (np.pi * s / np.tanh(np.pi * s) - 1) / (2 * s ** 4)
    t = np.linspace(0.5, 6.0, 56)
    exact = np.pi ** 2 * t / 6 - np.pi * t ** 2 / 4 + t ** 3 / 12
    same = invert(F, t, max_frequency=10, singularities="imaginary-axis-infinite", check_coverage=1)
    wide = invert(F, t, max_frequency=10, singularities="imaginary-axis-infinite")
    assert wide.settings["check_coverage"] == CHECK_COVERAGE_INFINITE > 1 and same.settings["check_coverage"] == 1.0
    assert wide.settings["n_samples"] > same.settings["n_samples"]
    assert np.array_equal(wide.values, same.values)              # the value is the trapezoid series'
    assert np.all(np.abs(wide.values - exact) <= wide.error_estimate)
    plain = invert(F, t, max_frequency=10, singularities="imaginary-axis")
    assert plain.settings["check_coverage"] == 1.0               # finitely many poles: no widening
    with pytest.raises(ValueError, match="check_coverage"):
        invert(F, t, max_frequency=10, check_coverage=2, estimate="order")
    with pytest.raises(ValueError, match="check_coverage"):
        invert(F, t, max_frequency=10, check_coverage=0.5)


@pytest.mark.parametrize("digits", [None, 20])
def test_lazy_estimate_draws_the_second_series_when_asked_and_gives_the_same_result(digits):
    from fsilib.laplace import prepare

    F = lambda s: 1 / (s * s + 4)
    t = np.linspace(0.5, 10, 20)
    eager = prepare(F, 10.0, digits=digits, max_frequency=2, t_min=0.4)
    lazy = prepare(F, 10.0, digits=digits, max_frequency=2, t_min=0.4, lazy_estimate=True)
    assert lazy.n_samples < eager.n_samples and lazy.n_calls == eager.n_calls == 1
    first = lazy(t, estimate=False)
    assert lazy.n_calls == 1 and np.all(np.isnan(first.error_estimate))   # nothing new drawn
    got, ref = lazy(t), eager(t)
    bands = len(set(lazy._band_index(t).tolist()))
    assert lazy.n_calls == 1 + bands and lazy.n_samples == eager.n_samples  # now the second series, per band
    assert np.array_equal(got.values, ref.values) and np.array_equal(got.error_estimate, ref.error_estimate)
    assert np.array_equal(first.values, ref.values)
    late = prepare(F, 10.0, digits=digits, max_frequency=2, t_min=0.4, lazy_estimate=True)
    late(np.array([9.0]))                                                  # band 0 only
    assert late.n_samples < eager.n_samples


def test_bad_input():
    F = lambda s: 1 / (s + 1)
    with pytest.raises(ValueError, match="method"):
        invert(F, [1.0], method="stehfest")
    with pytest.raises(ValueError, match="t"):
        invert(F, [-1.0, 1.0])
    with pytest.raises(ValueError, match="bogus"):
        invert(F, [1.0], bogus=3)
    with pytest.raises(ValueError, match="digits"):
        invert(F, [1.0], method="fourier", digits=30)
    with pytest.raises(ValueError, match="t_max"):
        invert(F, [1.0, 3.0], t_max=2.0)
    with pytest.raises(ValueError, match="first axis"):
        invert(lambda s: np.ones(3), [1.0])


# --------------------------------------------------------------------------------------------
# mpmath precision: dehoog at 30 digits
# --------------------------------------------------------------------------------------------
T_FEW = np.array([0.0, 0.5, 3.3, 17.0, 60.25, 99.9])


@pytest.mark.parametrize("omega", [1, 50, 200])
def test_dehoog_30_digits_undamped(omega):
    res = invert(vec(lambda s: 1 / (s * s + omega**2)), T_FEW, digits=30, max_frequency=omega)
    assert res.values.dtype == object and isinstance(res.values[1], mpmath.mpf)
    err = mp_errors(res, lambda t: mpmath.sin(omega * t) / omega, T_FEW)
    assert err.max() <= 1e-20 / omega
    assert np.all(res.error_estimate >= err) and res.error_estimate.max() <= 1e-18 / omega
    assert mpmath.mp.prec == 53


def test_dehoog_30_digits_branch_cut():
    t = np.array([0.05, 1.0, 7.5])
    res = invert(vec(lambda s: mpmath.exp(-mpmath.sqrt(s)) / s), t, digits=30)
    err = mp_errors(res, lambda x: mpmath.erfc(1 / (2 * mpmath.sqrt(x))), t)
    assert err.max() <= 1e-20
    assert np.all(res.error_estimate >= err)


# --------------------------------------------------------------------------------------------
# Talbot (mpmath)
# --------------------------------------------------------------------------------------------
def test_talbot_30_digits_inside_its_validity():
    t = np.array([0.1, 1.0, 2.0, 10.0])
    for F, f in [(lambda s: 1 / (s + 1), mpmath.exp), (lambda s: 1 / mpmath.sqrt(s), None)]:
        res = invert(vec(F), t, method="talbot", digits=30)
        exact = (lambda x: mpmath.exp(-x)) if f else (lambda x: 1 / mpmath.sqrt(mpmath.pi * x))
        err = mp_errors(res, exact, t)
        assert err.max() <= 1e-20
        assert np.all(res.error_estimate >= err)
    # poles on the imaginary axis, enclosed because poles_bound is declared
    res = invert(vec(lambda s: 1 / (s * s + 25)), t, method="talbot", digits=30, poles_bound=5,
                 singularities="imaginary-axis")
    err = mp_errors(res, lambda x: mpmath.sin(5 * x) / 5, t)
    assert err.max() <= 1e-20
    nodes = res.settings["nodes_per_t"]
    assert nodes[-1] > nodes[0]  # the degree grows like ω_max t


def test_talbot_not_the_mpmath_tmax_bug():
    """mpmath 1.3 invertlaplace(1/(p+1), 1, method='talbot', tmax=2) is wrong; ours is not."""
    res = invert(vec(lambda s: 1 / (s + 1)), np.array([1.0, 2.0]), method="talbot", digits=30)
    with mpmath.workdps(30):
        assert abs(res.values[0] - mpmath.exp(-1)) < 1e-25
        theirs = mpmath.invertlaplace(lambda p: 1 / (p + 1), 1, method="talbot", tmax=2)
        ours_vs_theirs = abs(theirs - mpmath.exp(-1))
    assert ours_vs_theirs > 1e-10  # the bug is still there in the installed mpmath


def test_talbot_refusals_name_dehoog():
    F = vec(lambda s: 1 / (s + 1))
    for kw in [dict(singularities="imaginary-axis-infinite"), dict(singularities="delay"),
               dict(delay=1.0), dict(singularities="imaginary-axis")]:
        with pytest.raises(ValueError, match="dehoog"):
            invert(F, [1.0], method="talbot", digits=30, **kw)
    with pytest.raises(ValueError, match="digits"):
        invert(F, [1.0], method="talbot")


def test_talbot_without_poles_bound_misses_the_poles():
    """Why the rule is enforced: poles at ±5i outside the contour are silently lost."""
    t = np.array([10.0])
    res = invert(vec(lambda s: 1 / (s * s + 25)), t, method="talbot", digits=30)
    assert mp_errors(res, lambda x: mpmath.sin(5 * x) / 5, t)[0] > 1e-3


# --------------------------------------------------------------------------------------------
# the published de Hoog remainder (not mpmath's)
# --------------------------------------------------------------------------------------------
def test_published_remainder_is_the_exact_two_periodic_tail():
    """R_2M = -h[1 - sqrt(1 + d_2M z/h²)] is the exact value of a tail whose coefficients repeat
    d_{2M-1}, d_2M, d_{2M-1}, ... (de Hoog et al. 1982): compare with that continued fraction
    evaluated backwards to convergence. mpmath 1.3's variant (d_2M z/h under the root) is not."""
    from fsilib.laplace import _cf

    rng = np.random.default_rng(7)
    M = 6
    d = (0.3 * (rng.standard_normal(2 * M + 1) + 1j * rng.standard_normal(2 * M + 1)))[:, None]
    z = np.exp(1j * np.array([0.3, 1.1, 2.0]))
    long = list(d[:, 0]) + [d[2 * M - 1, 0], d[2 * M, 0]] * 400
    v = np.ones_like(z)
    for dn in reversed(long[1:]):
        v = 1 + dn * z / v
    reference = long[0] / v
    ours = _cf(d, z, np.sqrt)[:, 0]
    assert np.max(np.abs(ours - reference)) <= 1e-14 * np.max(np.abs(reference))
    # mpmath's remainder, the same recurrence otherwise
    h = (1 + (d[2 * M - 1, 0] - d[2 * M, 0]) * z) / 2
    R_mpmath = h * (np.sqrt(1 + d[2 * M, 0] * z / h) - 1)
    R_published = -h * (1 - np.sqrt(1 + d[2 * M, 0] * z / h**2))
    assert np.min(np.abs(R_mpmath - R_published)) > 1e-3


def test_unsorted_nonuniform_grid_direct_sums():
    """Off the FFT path (non-uniform, unsorted t): the direct sums give the same accuracy."""
    rng = np.random.default_rng(3)
    t = rng.uniform(0, 20, 500)
    for method in ("dehoog", "fourier"):
        res = invert(lambda s: 1 / (s * s + 2500), t, method=method, max_frequency=50)
        assert not any(b["uniform"] for b in res.settings["bands"])
        err = np.abs(res.values - np.sin(50 * t) / 50)
        assert err.max() <= 1e-10 / 50
        check_estimate(err, res.error_estimate)


def test_mpf_times_are_used_exactly():
    """t as an object array of mpf (not representable in double): inverted at those times."""
    with mpmath.workdps(40):
        t = np.array([mpmath.mpf(1) / 3, mpmath.mpf(7) / 3], dtype=object)
    res = invert(vec(lambda s: 1 / (s + 1)), t, digits=30)
    with mpmath.workdps(40):
        err = max(abs(v - mpmath.exp(-x)) for v, x in zip(res.values, t))
    assert err <= 1e-25


def test_delayed_pieces_keep_high_precision():
    # regression: the sum over pieces was once done at mpmath's default 15 digits
    F = lambda s: np.array([1 / (x * x + 1) for x in s], dtype=object)
    r = invert_delayed([(0, F), (1.0, F)], np.array([1.5]), method="dehoog", digits=30, max_frequency=1.0, t_max=3.0)
    with mpmath.workdps(30):
        assert abs(r.values[0] - (mpmath.sin(1.5) + mpmath.sin(0.5))) < mpmath.mpf(10) ** -28


@pytest.mark.parametrize("digits", [None, 20])
def test_identically_zero_transform_inverts_to_zero(digits):
    # a zero series has the continued fraction 0 (not the 0/0 of the QD rhombus rules)
    if digits is None:
        F = lambda s: np.stack([0 * s, 1 / (s + 1)], axis=1)
    else:
        F = lambda s: np.array([[0 * x, 1 / (x + 1)] for x in s], dtype=object)
    r = invert(F, [0.5, 1.0], digits=digits)
    assert all(v == 0 for v in r.values[:, 0]) and np.all(r.error_estimate[:, 0] == 0)
    assert np.max(np.abs(r.values[:, 1].astype(float) - np.exp(-np.array([0.5, 1.0])))) < 1e-12


# --------------------------------------------------------------------------------------------
# the package: its import graph, its public names, one method registry, the sample count
# --------------------------------------------------------------------------------------------
def test_laplace_imports_none_of_the_models():
    """Importing fsilib.laplace in a fresh interpreter loads no fluid, beam, response or validation module."""
    import subprocess
    import sys

    code = ("import sys, fsilib.laplace; "
            "fsilib.laplace.invert(lambda s: 1 / (s * s + 1), [1.0], t_max='2'); "   # a decimal-string setting too
            "print(' '.join(m for m in sys.modules if m.startswith('fsilib')))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert "fsilib.laplace" in loaded
    forbidden = ("fsilib.fluids", "fsilib.beam", "fsilib.responses", "fsilib.validation")
    assert not [m for m in loaded if m.startswith(forbidden)], loaded


def test_laplace_modules_import_only_the_package_and_the_neutral_checks():
    """Statically: every module of fsilib/laplace imports from fsilib only itself and the neutral modules
    fsilib._checks and fsilib._vector_math (the latter imports nothing of fsilib)."""
    import ast
    import pathlib

    import fsilib.laplace

    root = pathlib.Path(fsilib.laplace.__file__).parent
    NEUTRAL = ("_checks", "_vector_math")
    tree = ast.parse((root.parent / "_vector_math.py").read_text())
    assert not [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level]
    for path in sorted(root.glob("*.py")):
        assert len(path.read_text().splitlines()) <= 600, path.name
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                assert node.level == 1 or node.module in NEUTRAL, (path.name, node.module)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module]
                assert not any(n.startswith("fsilib") for n in names), (path.name, names)


def test_public_names_stay_importable():
    import fsilib.laplace as L

    used = ["Inversion", "invert", "invert_delayed", "prepare", "prepare_delayed", "PreparedInversion",
            "PreparedDelayed", "METHODS", "SINGULARITIES", "fft_step", "sample_count", "DEFAULT_BANDS", "SCALE",
            "BAND_RATIO", "HEAD_MARGIN", "M_DOUBLE", "CHECK_COVERAGE_INFINITE", "QD_DOUBLE_MAX_COVERAGE",
            "_qd", "_cf", "_wynn", "_EPS_DOUBLE"]
    assert [n for n in used if not hasattr(L, n)] == []
    assert all(hasattr(L, n) for n in L.__all__)
    assert L.METHODS == ("dehoog", "fourier", "talbot")


@pytest.mark.parametrize("call", [
    lambda m: invert(lambda s: 1 / (s + 1), [1.0], method=m),
    lambda m: invert_delayed([(0, lambda s: 1 / (s + 1))], [1.0], method=m),
    lambda m: __import__("fsilib.laplace", fromlist=["prepare"]).prepare(lambda s: 1 / (s + 1), 1.0, method=m),
    lambda m: __import__("fsilib.laplace", fromlist=["prepare_delayed"]).prepare_delayed(
        [(0, lambda s: 1 / (s + 1))], 1.0, method=m),
    lambda m: __import__("fsilib.laplace", fromlist=["sample_count"]).sample_count(1.0, method=m),
])
def test_every_entry_point_refuses_an_unknown_method_alike(call):
    with pytest.raises(ValueError, match=r"^method = 'qd' is not known: method must be one of \('dehoog', 'fourier', 'talbot'\)$"):
        call("qd")


@pytest.mark.parametrize("kw", [
    {"max_frequency": 2.0}, {"max_frequency": 2.0, "lazy_estimate": True}, {}, {"estimate": "order", "M": 12},
    {"method": "fourier", "max_frequency": 3.0, "t_min": 0.1}, {"digits": 20, "max_frequency": 2.0, "t_min": 1.0},
    {"max_frequency": 40.0, "singularities": "imaginary-axis-infinite"}, {"scale": 3, "band_ratio": 3.0},
])
def test_sample_count_is_what_prepare_draws(kw):
    from fsilib.laplace import prepare, sample_count

    digits = kw.get("digits")
    F = (lambda s: 1 / (s * s + 4)) if digits is None else vec(lambda s: 1 / (s * s + 4))
    prep = prepare(F, 7.3, **kw)
    assert prep.n_calls == 1 and sample_count(7.3, **kw) == prep.n_samples


def test_sample_count_refuses_talbot():
    from fsilib.laplace import sample_count

    with pytest.raises(ValueError, match="method = 'talbot' has no window sample count"):
        sample_count(1.0, method="talbot", digits=20)
