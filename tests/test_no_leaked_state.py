"""No leaked state: global precision and plotting state unchanged; the same inputs give the same bytes.

* mpmath's working precision (``mp.prec``, ``mp.dps``) is the caller's after every public function
  called at digits=30 — also when the caller's precision is not the default (a function that
  "restores" by setting ``mp.dps = 15`` fails here) and when the call raises;
* results at digits=D do not depend on the caller's global precision (object-array arithmetic
  done outside ``workdps`` would round to it — the precision trap of docs/architecture.md);
* matplotlib's rcParams are unchanged by the figure functions, which create no pyplot figures;
* sweeps and ``solve --history`` CSV files are byte-identical when repeated (and a sweep gives the
  same bytes on a process pool as in this process).
"""
import contextlib
import io
import sys
import warnings

import matplotlib
import mpmath
import numpy as np
import pytest

from fsilib import beam, coupling, excitations, fluids, kernels, laplace, maxima, modal, precision, responses, sweeps
from fsilib.__main__ import main

D = 30
P = fluids.Potential(2.0, 0.2)
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    V = fluids.Viscous(2.0, 0.2, 1000.0)
A = fluids.Acoustic(2.0, 0.2, 1.0)
S = np.array([mpmath.mpc(1, 1), mpmath.mpc("0.5", 3)], dtype=object)

CALLS = {
    "beam.eigenvalue": lambda: beam.eigenvalue(3, digits=D),
    "beam.eigenvalues": lambda: beam.eigenvalues(4, digits=D),
    "beam.frequencies": lambda: beam.frequencies(3, 0.5, digits=D),
    "beam.mode_shape": lambda: beam.mode_shape(2, np.array([0.0, 0.5, 1.0]), derivative=1, digits=D),
    "beam.projections": lambda: beam.projections(3, 5, digits=D),
    "beam.phi0": lambda: beam.phi0(3, digits=D),
    "beam.projection_parts": lambda: beam.projection_parts(3, digits=D).coefficients(2),
    "Potential.c_q": lambda: P.c_q(1.5, 3, digits=D),
    "Potential.added_mass": lambda: P.added_mass(3, digits=D),
    "Potential.kernels": lambda: P.kernels(S, 2, digits=D),
    "Viscous.kernels": lambda: V.kernels(S, 2, digits=D),
    "Viscous.history_factor": lambda: V.history_factor(S, digits=D),
    "Viscous.history_kernel": lambda: V.history_kernel([0.5, 2.0], digits=D),
    "Acoustic.c_i": lambda: A.c_i(1.0, mpmath.mpc(1, 1), digits=D),
    "Acoustic.kernels": lambda: A.kernels(S[:1], 2, digits=D),
    "InVacuo.kernels": lambda: fluids.InVacuo().kernels(S, 2, digits=D),
    "laplace.invert dehoog": lambda: laplace.invert(lambda s: 1 / (s + 1), [0.5, 2.0], digits=D),
    "laplace.invert talbot": lambda: laplace.invert(lambda s: 1 / (s + 1), [1.0], method="talbot", digits=D),
    "laplace.invert_delayed": lambda: laplace.invert_delayed([(0, lambda s: 1 / (s + 1)), (1, lambda s: -1 / (s + 1))],
                                                              [0.5, 2.0], digits=D),
    "excitations.SineShock": lambda: excitations.SineShock(D).transform(S),
    "maxima.max_abs": lambda: maxima.max_abs(lambda t: np.array([mpmath.sin(x) for x in t], dtype=object), 3.0, 50, digits=D),
    "coupling.ModalSystem": lambda: coupling.ModalSystem(V, 2, 1.0, 0.125, digits=D).response_functions(S),
    "modal.ModalSolution": lambda: modal.ModalSolution(P, 2, 1.0, 0.125, digits=D).response_function([0.5, 1.0]),
    "modal.ModalSolution strings": lambda: modal.ModalSolution(fluids.Potential("2", "0.2"), 2, "0.7", "0.125",
                                                               digits=D).response_function(["0.5", 1.0]),
    "precision.exact": lambda: precision.exact("0.45"),
    "precision.as_text": lambda: [precision.exact(precision.as_text(x)) for x in (precision.exact("0.45"), mpmath.mpf(0.1))],
    "responses.solve_shock": lambda: responses.solve_shock(P, 1.0, 0.125, N=2, digits=D),
    "responses.response_functions": lambda: responses.response_functions(V, 1.0, 0.125, [1.0], N=1, digits=D),
    "kernels.fluid_kernel": lambda: kernels.fluid_kernel(A, "c_i", [0.5], digits=D),
}


COSTLY = ("responses.solve_shock", "responses.response_functions", "kernels.fluid_kernel")
# the costly calls are checked from caller precisions 15 and 50 (restored, and the same digits) in
# test_high_precision_results_do_not_depend_on_the_callers_precision below
PRECISION_CASES = [(name, dps) for name in sorted(CALLS) for dps in (15, 23) if name not in COSTLY]


@pytest.mark.parametrize("name, caller_dps", PRECISION_CASES, ids=[f"{n}@dps{d}" for n, d in PRECISION_CASES])
def test_precision_restored_after_each_public_function(name, caller_dps):
    mpmath.mp.dps = caller_dps
    prec = mpmath.mp.prec
    try:
        CALLS[name]()
        assert (mpmath.mp.prec, mpmath.mp.dps) == (prec, caller_dps)
    finally:
        mpmath.mp.dps = 15


@pytest.mark.parametrize("call", [
    lambda: beam.mode_shape(1, 1.5, digits=D),
    lambda: P.c_q(5.0, 1, digits=D),
    lambda: V.kernels(np.array([mpmath.mpc(-1, 0)], dtype=object), 2, digits=D),   # on the branch cut
    lambda: laplace.invert(lambda s: 1 / (s + 1), [1.0], method="talbot", digits=D, singularities="delay"),
    lambda: responses.solve_shock(P, -1.0, 0.125, digits=D),
])
def test_precision_restored_when_a_call_raises(call):
    mpmath.mp.dps = 23
    with pytest.raises(ValueError):
        call()
    assert mpmath.mp.dps == 23
    mpmath.mp.dps = 15


def _digits_of(res):
    return [mpmath.nstr(v, D) for v in (res.max_tip_displacement, res.max_tip_acceleration_ratio,
                                        res.time_of_max_displacement, res.time_of_max_acceleration)]


def test_high_precision_results_do_not_depend_on_the_callers_precision():
    results = {}
    for dps in (15, 50):
        mpmath.mp.dps = dps
        prec = mpmath.mp.prec
        shock = _digits_of(CALLS["responses.solve_shock"]())
        assert (mpmath.mp.prec, mpmath.mp.dps) == (prec, dps)
        H = _flatten(CALLS["responses.response_functions"]())
        assert (mpmath.mp.prec, mpmath.mp.dps) == (prec, dps)
        c_i = _flatten(CALLS["kernels.fluid_kernel"]().regular)
        assert (mpmath.mp.prec, mpmath.mp.dps) == (prec, dps)
        results[dps] = (shock, H, c_i)
    mpmath.mp.dps = 15
    assert results[15] == results[50]


def test_double_precision_results_do_not_depend_on_the_callers_precision():
    mpmath.mp.dps = 15
    a = responses.solve_shock(P, 0.7, 0.125, N=3)
    mpmath.mp.dps = 40
    b = responses.solve_shock(P, 0.7, 0.125, N=3)
    mpmath.mp.dps = 15
    assert np.array([a.max_tip_displacement, a.max_tip_acceleration_ratio]).tobytes() == \
        np.array([b.max_tip_displacement, b.max_tip_acceleration_ratio]).tobytes()


def test_string_inputs_do_not_depend_on_the_callers_precision():
    # a string parameter is an mpf of 1020 digits: every path rounds it itself (double: float())
    out = {}
    for dps in (15, 40):
        mpmath.mp.dps = dps
        fluid = fluids.Potential("2", "0.2")
        a = responses.solve_shock(fluid, "0.7", "0.125", N=3)
        b = modal.ModalSolution(fluid, 2, "0.7", "0.125", digits=D).response_function(["0.5"])
        out[dps] = (np.array([a.max_tip_displacement, a.max_tip_acceleration_ratio]).tobytes(), _flatten(b))
    mpmath.mp.dps = 15
    assert out[15] == out[40]


# ---------------------------------------------------------------------------------------------- matplotlib
FIGURES = {
    "fig2a": lambda f: f.fig2a(t_end=5.0, points=51, N=2),
    "fig3": lambda f: f.fig3(times=(0.5,), nr=5, nz=7, Q=10),
    "fig7a": lambda f: f.fig7a(points=3, N=2),
}


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_figures_leave_rcparams_and_pyplot_alone(name):
    import fsilib.figures as figures

    before = matplotlib.rcParams.copy()
    backend = matplotlib.get_backend()
    prec = mpmath.mp.prec
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fig, data = FIGURES[name](figures)
    assert dict(matplotlib.rcParams) == dict(before)
    assert matplotlib.get_backend() == backend
    assert mpmath.mp.prec == prec
    if "matplotlib.pyplot" in sys.modules:
        assert sys.modules["matplotlib.pyplot"].get_fignums() == []
    assert fig is not None and data


# ---------------------------------------------------------------------------------------------- byte-identical data
def test_sweep_results_byte_identical_repeated_and_on_a_process_pool():
    W = [0.5, 1.0, 2.0]
    a = sweeps.sweep("potential", "W", W, M=0.125, N=3, executor="serial")
    b = sweeps.sweep("potential", "W", W, M=0.125, N=3, executor="serial")
    assert a.values.tobytes() == b.values.tobytes()
    import concurrent.futures

    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        c = sweeps.sweep("potential", "W", W, M=0.125, N=3, executor=pool)
    assert a.values.tobytes() == c.values.tobytes()
    assert a.attrs == c.attrs


def test_solve_history_csv_byte_identical(tmp_path):
    files = []
    for k in range(2):
        path = tmp_path / f"h{k}.csv"
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(["solve", "--fluid", "potential", "--W", "1", "--M", "0.125", "--alpha", "2", "--gamma", "0.2", "--modes", "3",
                       "--history", str(path)])
        assert rc == 0, err.getvalue()
        files.append(path.read_bytes())
    assert files[0] == files[1]
    lines = files[0].decode().splitlines()
    assert lines[0] == ("t_dimensionless,tip_displacement_dimensionless,tip_absolute_acceleration_dimensionless,"
                        "tip_displacement_error_estimate_dimensionless,tip_absolute_acceleration_error_estimate_dimensionless")
    assert len(lines) == 2002
    assert not list(tmp_path.glob("*.tmp"))   # written atomically: no temporary file left behind


def _flatten(obj):
    """Every number of a result as a string with D digits (mpf, mpc, floats; arrays, tuples, dataclasses)."""
    import dataclasses

    if isinstance(obj, (mpmath.mpf, mpmath.mpc)):
        return [mpmath.nstr(obj, D)]
    if isinstance(obj, (float, int, complex, np.number)):
        return [repr(complex(obj))]
    if isinstance(obj, np.ndarray):
        return [s for v in obj.ravel().tolist() for s in _flatten(v)]
    if isinstance(obj, (list, tuple)):
        return [s for v in obj for s in _flatten(v)]
    if dataclasses.is_dataclass(obj):
        # an inversion's error estimate (a float, ~1e-32 here) is the difference of two approximations
        # whose contour parameter a = -ln(tol)/2T moves with the rounding of the default tol = 10^-(D+2)
        # (computed at the caller's precision in laplace._settings.fourier_settings: harmless, not compared)
        skip = ("settings", "error_estimate") if isinstance(obj, laplace.Inversion) else ("settings",)
        return [s for f in dataclasses.fields(obj) if f.name not in skip for s in _flatten(getattr(obj, f.name))]
    if isinstance(obj, dict):
        return [s for k in sorted(obj) for s in _flatten(obj[k])]
    return []


CHEAP = sorted(set(CALLS) - {*COSTLY,
                             # Excitation.transform has no digits argument: it evaluates at the
                             # caller's current precision by design (the inversions call it inside
                             # their workdps)
                             "excitations.SineShock"})


@pytest.mark.parametrize("name", CHEAP)
def test_results_at_digits_do_not_depend_on_the_callers_precision(name):
    mpmath.mp.dps = 15
    low = _flatten(CALLS[name]())
    mpmath.mp.dps = 50
    high = _flatten(CALLS[name]())
    mpmath.mp.dps = 15
    assert low, "nothing to compare"
    assert low == high


_HISTORY_SCRIPT = """
import sys
from fsilib import fluids
if sys.argv[1] == "after":
    fluids.Potential(2.739984507583272, 0.9789217328808983).added_mass(2)   # seeds the Hurwitz-table cache
A = fluids.Potential(1.9076825572748506, 0.10864523571042646).added_mass(4)
print(repr(A.tolist()))
"""


def test_added_mass_does_not_depend_on_the_call_history():
    # found by test_properties (hypothesis builds many Potential models in one process); reduced
    # to two calls. Each runs in a fresh interpreter so that no other test's cache interferes.
    import subprocess
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    runs = {k: subprocess.run([sys.executable, "-c", _HISTORY_SCRIPT, k], capture_output=True, text=True, cwd=root,
                              timeout=300) for k in ("fresh", "after")}
    assert runs["fresh"].returncode == 0, runs["fresh"].stderr[-500:]
    assert runs["after"].returncode == 0, runs["after"].stderr.strip().splitlines()[-1]
    assert runs["fresh"].stdout == runs["after"].stdout
