"""Input validation at every public entry point: a ValueError naming the parameter, its value and
the valid range (the ranges are the paper's: α > 1, γ > 0, W > 0, M ≥ 0, β > 0, Ω > 0, N ≥ 1,
digits ≥ 15, t ≥ 0, z ∈ [0, 1], r ∈ [1, α]).

Each case states the call, the parameter name and a piece of the expected range; the test asserts
that the message starts with ``<name> = <value>`` (or says which ``<name>`` entry is bad) and
contains the range. The bad values cover wrong type (bool, None, complex, a string that is not a
plain decimal: decimal strings are valid inputs, tests/test_exact_inputs.py), non-finite (nan, ±inf)
and out-of-range values (also given as decimal strings).
"""
import math
import re
import warnings

import mpmath
import numpy as np
import pytest

from fsilib import beam, coupling, fluids, kernels, laplace, modal, responses, sweeps, validation
from fsilib.convergence import converged_shock

NAN, INF = float("nan"), float("inf")
P = fluids.Potential(2.0, 0.2)
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    V = fluids.Viscous(2.0, 0.2, 1000.0)
A = fluids.Acoustic(2.0, 0.2, 1.0)


def _bad(name, rng, call):
    return pytest.param(name, rng, call, id=f"{name}:{rng}")


REAL_PARAMS = [
    # fluid model parameters
    ("alpha", "> 1", lambda v: fluids.Potential(v, 0.2), [1.0, 0.5, -2.0, NAN, INF, "two", "1", None, True, 1 + 1j]),
    ("gamma", "> 0", lambda v: fluids.Potential(2.0, v), [0.0, -0.1, NAN, INF, "0.2.1", "-0.2", None]),
    ("alpha", "> 1", lambda v: fluids.Viscous(v, 0.2, 1000.0), [1.0, NAN]),
    ("beta", "> 0", lambda v: fluids.Viscous(2.0, 0.2, v), [0.0, -1.0, NAN, INF, None, "1e3e", "inf"]),
    ("Omega", "> 0", lambda v: fluids.Acoustic(2.0, 0.2, v), [0.0, -1.0, NAN, INF, None]),
    ("alpha", "> 1", lambda v: fluids.Acoustic(v, 0.2, 1.0), [0.9]),
    # beam
    ("W", "> 0", lambda v: beam.frequencies(3, v), [0.0, -1.0, NAN, INF, None]),
    # the modal system and the solvers
    ("W", "> 0", lambda v: responses.solve_shock(P, v, 0.125), [0.0, -1.0, NAN, INF, "one", "nan", "0", True, None, 1j]),
    ("M", ">= 0", lambda v: responses.solve_shock(P, 1.0, v), [-0.1, NAN, INF, "0.1x", "-0.1", None]),
    ("t_max", "> 0", lambda v: responses.solve_shock(P, 1.0, 0.125, t_max=v), [0.0, -1.0, NAN, INF]),
    ("max_frequency", "> 0", lambda v: responses.solve_shock(P, 1.0, 0.125, max_frequency=v), [0.0, -1.0, NAN, INF, 1e10]),
    ("W", "> 0", lambda v: responses.response_functions(P, v, 0.125, [1.0]), [0.0, NAN]),
    ("M", ">= 0", lambda v: responses.response_functions(P, 1.0, v, [1.0]), [-1.0, INF]),
    ("W", "> 0", lambda v: coupling.ModalSystem(V, 3, v, 0.125), [0.0, NAN]),
    ("M", ">= 0", lambda v: coupling.ModalSystem(V, 3, 1.0, v), [-1.0]),
    ("W", "> 0", lambda v: modal.ModalSolution(P, 3, v, 0.125), [-1.0]),
    ("M", ">= 0", lambda v: modal.ModalSolution(P, 3, 1.0, v), [NAN]),
    ("M", ">= 0", lambda v: sweeps.sweep("potential", "W", [1.0], M=v, executor="serial"), [-1.0]),
    ("tol", "> 0", lambda v: converged_shock(P, 1.0, 0.125, tol=v), [0.0, 1.0, NAN, -1e-8]),
]

INT_PARAMS = [
    ("N", ">= 1", lambda v: responses.solve_shock(P, 1.0, 0.125, N=v), [0, -3, 2.0, "6", None, True, 201]),
    ("N", ">= 1", lambda v: responses.response_functions(P, 1.0, 0.125, [1.0], N=v), [0, 1.5]),
    ("N", ">= 1", lambda v: coupling.ModalSystem(P, v, 1.0, 0.125), [0]),
    ("N", ">= 1", lambda v: modal.ModalSolution(P, v, 1.0, 0.125), [0]),
    ("N", ">= 1", lambda v: P.added_mass(v), [0, 2.5]),
    ("N", ">= 1", lambda v: beam.eigenvalues(v), [0, -1]),
    ("N", ">= 1", lambda v: sweeps.sweep("potential", "W", [1.0], M=0.1, N=v, executor="serial"), [0]),
    ("n", ">= 1", lambda v: beam.eigenvalue(v), [0, -1, 1.0, "1", None]),
    ("Q", ">= 1", lambda v: responses.solve_shock(P, 1.0, 0.125, Q=v), [0, -1, 2.5, 10**7]),
    ("m", ">= 1", lambda v: kernels.fluid_kernel(P, "C", [1.0], m=v, n=1), [0, 1.5, 201]),
    ("Q", ">= 0", lambda v: beam.projections(2, v), [-1, 2.5, 10**9]),   # 1e9 columns: was an 8 GB allocation
    ("n", ">= 1", lambda v: kernels.fluid_kernel(P, "C_i", [1.0], n=v), [0, -2]),
    ("digits", ">= 15", lambda v: responses.solve_shock(P, 1.0, 0.125, digits=v), [14, 5, 0, -1, 15.0, "30", 10**6]),
    ("digits", ">= 15", lambda v: beam.eigenvalue(1, digits=v), [10]),
    ("digits", ">= 15", lambda v: P.added_mass(3, digits=v), [14]),
    ("digits", ">= 15", lambda v: kernels.fluid_kernel(P, "C_i", [1.0], n=1, digits=v), [3]),
    ("digits", ">= 15", lambda v: laplace.invert(lambda s: 1 / (s + 1), [1.0], digits=v), [5]),
    ("N_max", ">=", lambda v: converged_shock(P, 1.0, 0.125, N_max=v), [1, 0, 2.0]),
]

ARRAY_PARAMS = [  # (name, range, call, values): message "<name> ... every <name> must be <range>"
    ("t", ">= 0", lambda v: responses.response_functions(P, 1.0, 0.125, v), [[-1.0], [NAN], [INF], [1.0, -0.5]]),
    ("t", ">= 0", lambda v: responses.response_functions(V, 1.0, 0.125, v, N=2), [[-1.0], [NAN]]),
    ("t", ">= 0", lambda v: modal.ModalSolution(P, 2, 1.0, 0.125).response_function(v), [[-1.0], [NAN], [INF]]),
    ("t", ">= 0", lambda v: kernels.fluid_kernel(P, "C", v, m=1, n=1), [[-1.0], [NAN]]),
    ("t", ">= 0", lambda v: laplace.invert(lambda s: 1 / (s + 1), v), [[-1.0], [NAN], [INF]]),
    ("z", ">= 0 and <= 1", lambda v: beam.mode_shape(1, v), [1.5, -0.1, [0.5, 1.01], NAN]),
    ("z", ">= 0 and <= 1", lambda v: V.velocity_kernel(1, 1.5, v, 1.0), [1.5, -0.1]),
    ("r", ">= 1 and <= 2", lambda v: P.c_q(v, 1), [0.5, 2.5, NAN]),
    ("r", ">= 1 and <= 2", lambda v: V.velocity_kernel(1, v, 0.5, 1.0), [0.99, 2.01]),
    ("r", ">= 1 and <= 2", lambda v: A.c_i(v, 1 + 1j), [3.0, 0.0]),
    ("W", "> 0", lambda v: sweeps.sweep("potential", "W", v, M=0.1, executor="serial"), [[0.0], [1.0, NAN], [-1.0]]),
    ("beta", "> 0", lambda v: sweeps.sweep("viscous", "beta", v, W=1.0, M=0.1, executor="serial"), [[0.0]]),
]


def _expand(table):
    return [pytest.param(name, rng, call, v, id=f"{name}={v!r}:{i}") for i, (name, rng, call, values) in
            enumerate(table) for v in values]


@pytest.mark.parametrize("name, rng, call, value", _expand(REAL_PARAMS) + _expand(INT_PARAMS))
def test_bad_scalar_is_named_with_value_and_range(name, rng, call, value):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(ValueError) as info:
            call(value)
    msg = str(info.value)
    assert msg.startswith(f"{name} = {value!r}"), msg
    assert f"{name} must be" in msg and rng in msg, msg


@pytest.mark.parametrize("name, rng, call, value", _expand(ARRAY_PARAMS))
def test_bad_array_entry_is_named_with_range(name, rng, call, value):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(ValueError) as info:
            call(value)
    msg = str(info.value)
    assert msg.startswith(f"{name} "), msg
    assert f"{name} must be" in msg and rng in msg, msg
    bad = [x for x in np.ravel(value) if not (math.isfinite(x))]
    if not bad:  # a finite out-of-range entry is quoted
        assert any(f"{name} = {float(x)!r}" in msg for x in np.ravel(value)), msg


@pytest.mark.parametrize("call, pattern", [
    (lambda: responses.response_functions(P, 1.0, 0.125, []), r"^t is empty"),
    (lambda: kernels.fluid_kernel(P, "C", [], m=1, n=1), r"^t is empty"),
    (lambda: kernels.fluid_kernel(P, "X", [1.0]), r"^name = 'X' is not a fluid kernel"),
    (lambda: kernels.fluid_kernel(P, "c_i", [1.0]), r"^name = 'c_i' is the acoustic kernel"),
    (lambda: kernels.fluid_kernel(V, "C", [0.0], m=1, n=1), r"singular at t = 0"),
    (lambda: laplace.invert(lambda s: 1 / (s + 1), [1.0], method="x"), r"^method = 'x' is not known"),
    (lambda: sweeps.sweep("water", "W", [1.0], M=0.1), r"^fluid = 'water' is not valid"),
    (lambda: sweeps.sweep("potential", "beta", [1.0], W=1.0, M=0.1), r"^param = 'beta' is not a parameter of the potential"),
    (lambda: sweeps.sweep("potential", "W", [], M=0.1), r"^W has 0 values"),
    (lambda: responses.solve_shock("potential", 1.0, 0.1), r"^fluid = 'potential' is not a fluid model"),
    (lambda: modal.ModalSolution(V, 2, 1.0, 0.1), r"^fluid = Viscous.*has memory"),
    (lambda: converged_shock(P, 1.0, 0.1, quantities=("x",)), r"^quantities = \('x',\) is not valid"),
])
def test_bad_choices_and_combinations(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()


# ----------------------------------------------------------------------------------------------
# limits that used to end in MemoryError, OverflowError, NaN or an endless computation
# ----------------------------------------------------------------------------------------------
def test_alpha_near_one_is_refused_before_the_q_series_explodes():
    # Q0 ~ 17 ln10 / (2 pi gamma (alpha - 1)) = 3e11 for alpha - 1 = 1e-10 (was a 2 TiB allocation)
    with pytest.raises(ValueError, match=r"^alpha = 1.0000000001, gamma = 0.2 need Q0 = 3.11e\+11"):
        responses.solve_shock(fluids.Potential(1.0000000001, 0.2), 1.0, 0.125)
    with pytest.raises(ValueError, match=r"gamma = 5e-324 need Q0 = inf"):
        responses.solve_shock(fluids.Potential(2.0, 5e-324), 1.0, 0.125)


def test_huge_alpha_is_refused():
    # alpha = 1e8 gave NaN in the added mass (eigh: "array must not contain infs or NaNs"), 1e300 OverflowError
    for a in (1e8, 1e300):
        with pytest.raises(ValueError, match=rf"^alpha = {re.escape(repr(a))} is out of range: alpha must be > 1 and <= 1e\+06"):
            responses.solve_shock(fluids.Potential(a, 0.2), 1.0, 0.125)


def test_unconfined_limit_inside_the_range():
    # alpha = 1e6 is accepted and is the unconfined limit: the added mass of the lowest q = 0 term
    # c_0(1) = (alpha^2 + 1)/(alpha^2 - 1) -> 1 (Eq. 44)
    res = responses.solve_shock(fluids.Potential(validation.MAX_ALPHA, 0.2), 1.0, 0.125, N=2)
    assert math.isfinite(res.max_tip_displacement)
    assert float(fluids.Potential(validation.MAX_ALPHA, 0.2).c_q(1.0, 0)) == pytest.approx(1.0, abs=1e-11)


def test_too_many_samples_is_refused_not_a_memory_error():
    # W = 1e4 with 6 modes: omega_6 = 3e6, 24 samples per period over t_max = 2 pi: 7e7 samples
    with pytest.raises(ValueError, match=r"^W = 10000.0, N = 6, t_max = .*samples \(limit 2e\+07\)"):
        responses.solve_shock(P, 1e4, 0.125)
    with pytest.raises(ValueError, match=r"^W = 1e\+306"):  # was an OverflowError (int(inf))
        responses.solve_shock(P, 1e306, 0.125)


def test_check_real_accepts_mpf_and_numpy_scalars():
    assert validation.check_real("W", mpmath.mpf("0.5"), lo=0, lo_open=True) == mpmath.mpf("0.5")
    assert validation.check_real("W", np.float64(0.5), lo=0) == 0.5
    assert validation.check_real("W", np.array(0.5), lo=0) == 0.5
    with pytest.raises(ValueError, match=r"^W = mpf\('\+inf'\) is not finite"):
        validation.check_real("W", mpmath.inf, lo=0)
    with pytest.raises(ValueError, match=r"^W = array\(\[0.5\]\) is not a real number"):
        validation.check_real("W", np.array([0.5]), lo=0)


def test_viscous_layer_outgrowing_the_gap_warns_with_the_numbers():
    from fsilib.warnings import ValidityWarning, warn_viscous_layer_growth

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        thick = fluids.Viscous(2.0, 0.2, 100.0)          # beta^(1/2)(alpha-1) = 10: not warned at construction
    # layer 2 sqrt(t/beta) = 2 sqrt(30/100) = 1.10 > alpha - 1 = 1 at t_max = 30
    with pytest.warns(ValidityWarning, match=r"2\(t_max/beta\)\^\(1/2\) = 1.1 exceeds the gap alpha - 1 = 1"):
        ratio = warn_viscous_layer_growth(thick, 30.0)
    assert ratio == pytest.approx(10 / (2 * math.sqrt(30)))
    with warnings.catch_warnings():
        warnings.simplefilter("error", ValidityWarning)     # the paper's beta = 1000 over Fig. 9's window: no warning
        assert warn_viscous_layer_growth(V, responses.default_window(0.3)) > 1
        assert warn_viscous_layer_growth(P, 1e9) is None


def test_viscous_construction_warns_below_threshold():
    from fsilib.warnings import ValidityWarning

    with pytest.warns(ValidityWarning, match=r"β\^\{1/2\}\(α−1\) = 3.16"):
        fluids.Viscous(2.0, 0.2, 10.0)


def test_large_alpha_gamma_potential_kernels_are_right_in_double():
    # found by the API fuzz of test_properties: Potential(6911, 7065).added_mass was NaN in double
    # precision (q pi gamma (alpha - 1) ~ 1e8 beyond scipy's AMOS range); since the Hankel branch of
    # _special.ive_np/kve_np (|z| >= 22) it is finite and equals the 30-digit value
    model = fluids.Potential(6911.0, 7065.0)
    A = model.added_mass(1)
    A30 = model.added_mass(1, digits=30)
    assert abs(A[0, 0] - float(A30[0, 0])) <= 1e-13 * abs(float(A30[0, 0]))


def test_non_finite_kernels_are_refused_naming_the_parameters(monkeypatch):
    # a model whose kernels come out non-finite: the solvers refuse instead of propagating NaN
    model = fluids.Potential(2.0, 0.2)
    real = type(model).kernels

    def broken(self, s, N, Q=None, digits=None):
        k = real(self, s, N, Q=Q, digits=digits)
        return type(k)(C_i=k.C_i, C=k.C * np.nan, Q=k.Q, tail_estimate=k.tail_estimate, settings=k.settings)
    monkeypatch.setattr(type(model), "kernels", broken)
    with pytest.raises(ValueError, match=r"^alpha = 2.0, gamma = 0.2: the fluid kernels of Potential are not finite"):
        coupling.ModalSystem(model, 1, 1.0, 0.125).kernels(np.array([1j]))


def test_default_window_overflow_names_W():
    with pytest.raises(ValueError, match=r"^W = 5e-324 is out of range: the default window"):
        responses.solve_shock(P, 5e-324, 0.125)


def test_max_frequency_beyond_the_inversion_limit_is_refused_at_once():
    # 1e8 x the default window of W = 1 would be ~1e9 samples: refused before any is drawn
    with pytest.raises(ValueError, match=r"max_frequency = 1e\+08 is out of range .* max_frequency \* t_max must be <= 2e\+05"):
        responses.solve_shock(V, 1.0, 0.125, N=2, max_frequency=1e8)


def test_max_frequency_is_refused_for_the_exact_modal_solution():
    with pytest.raises(ValueError, match="max_frequency = 30.0 applies to a Laplace inversion"):
        responses.solve_shock(P, 1.0, 0.125, max_frequency=30.0)
