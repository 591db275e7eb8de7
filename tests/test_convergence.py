"""fsilib.convergence.converged_shock: N chosen to a tolerance, never a silent unconverged result.

Independent reference for the tip displacement: the *mode-acceleration* (static-correction)
form of the same solution. Quasi-statically diag(ω²) x = b ẍ_i (the mass terms drop out), with
b = (M − 1)φ⁰ for potential flow and −φ⁰ in vacuo (Eqs. 8, 46–47); and the static tip
deflection of the clamped-free beam under a uniform load is Σ_n φ_n^0 φ_n(1)/ω_n² = 1/(8W²)
(cantilever, w_tip = qL⁴/(8EI), with W² ∂⁴x/∂z⁴ = q in Eq. 1). Hence

    x(1, t) = (b-factor) ẍ_i(t)/(8W²) + Σ_{n≤N} [x_n(t) − b_n ẍ_i(t)/ω_n²] φ_n(1),

whose truncation error decays two powers of λ_N faster than that of Σ x_n φ_n(1) (the
quasi-static part of every omitted mode is summed in closed form). With N = 30 it is a reference
that the direct series of converged_shock does not share.
"""
import json
import math

import numpy as np
import pytest
import scipy.optimize

from fsilib import beam, fluids
from fsilib.convergence import DESIGN_QUANTITIES, ConvergedShock, converged_shock
from fsilib.errors import ConvergenceError
from fsilib.excitations import SineShock
from fsilib.modal import ModalSolution
from fsilib.responses import ShockResult

P = fluids.Potential(2.0, 0.2)


def mode_acceleration_tip(fluid, W, M, N=30):
    """x(1, t) by the static-correction series above (callable on arrays of t)."""
    sol = ModalSolution(fluid, N, W, M)
    exc = SineShock()
    phi0 = beam.phi0(N)
    omega2 = beam.frequencies(N, W) ** 2
    tip = np.array([beam.mode_shape(n, 1.0) for n in range(1, N + 1)])
    factor = -1.0 if fluid.name == "vacuo" else M - 1.0
    b = factor * phi0

    def x_tip(t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        acc = exc.acceleration(t)
        xn = sol.modal_response(exc, t, 0)
        return factor * acc / (8 * W**2) + (xn - np.outer(acc, b / omega2)) @ tip

    return x_tip


def reference_max(x_tip, t_near, half_width=0.2):
    """max |x(1, t)| near t_near (the maximum is a smooth interior peak of the first mode)."""
    res = scipy.optimize.minimize_scalar(lambda t: -abs(float(x_tip(t)[0])), bounds=(t_near - half_width, t_near + half_width),
                                         method="bounded", options={"xatol": 1e-10})
    return -res.fun


def test_static_correction_identity():
    # the closed form that makes the reference independent: sum_n phi_n^0 phi_n(1) / lambda_n^4 = 1/8
    N = 200
    lam = beam.eigenvalues(N)
    tip = np.array([beam.mode_shape(n, 1.0) for n in range(1, N + 1)])
    partial = np.cumsum(beam.phi0(N) * tip / lam**4)
    assert partial[-1] == pytest.approx(1 / 8, rel=1e-9)
    # not trivially satisfied by a few modes: the terms ~ φ_n^0 φ_n(1)/λ_n⁴ ~ ±(1/λ)·2/λ⁴ alternate in
    # sign, so the error after N terms is about half the first omitted one and falls like N⁻⁵
    err6, err12, err24 = (abs(partial[k - 1] - 1 / 8) for k in (6, 12, 24))
    assert err6 > 1e-7 and 25 < err12 / err24 < 40


@pytest.mark.parametrize("fluid, W, M, tol", [(fluids.InVacuo(), 0.3, 0.125, 1e-7), (P, 1.0, 0.125, 1e-5)],
                         ids=["vacuo W=0.3", "potential W=1"])
def test_converged_displacement_matches_the_static_correction_reference(fluid, W, M, tol):
    res = converged_shock(fluid, W, M, tol=tol, quantities="max_tip_displacement")
    assert isinstance(res, ConvergedShock) and isinstance(res.result, ShockResult)
    assert res.result.modes == res.N
    # the contract: the last `confirm` = 2 relative changes are below tol
    values = [h["max_tip_displacement"] for h in res.history]
    changes = [abs(b - a) / abs(b) for a, b in zip(values[:-1], values[1:])]
    assert max(changes[-2:]) < tol and res.last_change["max_tip_displacement"] == pytest.approx(changes[-1])
    ref = reference_max(mode_acceleration_tip(fluid, W, M), float(res.time_of_max_displacement))
    # the change is not the error: with changes falling like N^-5, the remaining error is ~ the last
    # change times N/4 (~2 at N ~ 8); 3 tol leaves room for that and nothing more
    assert abs(res.max_tip_displacement - ref) / ref < 3 * tol
    # and a fixed N = 2 (which the criterion rejects) is measurably worse than tol
    assert abs(values[1] - ref) / ref > 10 * tol


def test_slow_acceleration_raises_with_what_was_reached():
    with pytest.raises(ConvergenceError) as info:
        converged_shock(P, 1.0, 0.125, tol=1e-8, N_max=6)
    exc = info.value
    assert isinstance(exc, RuntimeError)
    assert exc.N == 6 and set(exc.last_change) == set(DESIGN_QUANTITIES)
    assert exc.last_change["max_tip_acceleration_ratio"] > 1e-8
    assert [h["N"] for h in exc.reached["history"]] == [1, 2, 3, 4, 5, 6]
    assert exc.result.modes == 6
    msg = str(exc)
    assert "N_max = 6" in msg and "max_tip_acceleration_ratio" in msg and "tol = 1e-08" in msg
    assert "\n" not in msg


def test_loose_tolerance_converges_for_the_acceleration():
    res = converged_shock(P, 1.0, 0.125, tol=1e-3)
    assert all(res.last_change[q] < 1e-3 for q in DESIGN_QUANTITIES)
    # the acceleration history: N = 1 differs from the final value by more than the tolerance
    a = [h["max_tip_acceleration_ratio"] for h in res.history]
    assert abs(a[0] - a[-1]) / a[-1] > 1e-3


def test_error_estimate_above_tol_is_refused():
    # Q = 3 vertical fluid modes (truncated q-series, Eq. 46): the result's own error estimate
    # (the omitted tail of the added mass) is ~1e-3 relative: converged in N at tol = 1e-3 but
    # not certifiable
    with pytest.raises(ConvergenceError, match=r"converged in N .* relative error estimate .* is not below tol") as info:
        converged_shock(P, 1.0, 0.125, tol=1e-3, quantities="max_tip_displacement", Q=3)
    assert info.value.error_estimate["max_tip_displacement"] >= 1e-3
    # with the q-series summed to double precision (Q=None) the same request succeeds
    assert converged_shock(P, 1.0, 0.125, tol=1e-3, quantities="max_tip_displacement").N <= 6


def _inflated_estimates(monkeypatch, inflate):
    """solve_shock whose error estimates are multiplied by inflate(max_frequency) (a logic test of the
    coverage doubling: the real case, the acoustic model at small W, is measured in test_sweeps)."""
    import dataclasses

    from fsilib import responses

    real = responses.solve_shock

    def fake(*args, max_frequency=None, **kw):
        res = real(*args, max_frequency=max_frequency, **kw)
        k = inflate(max_frequency)
        return dataclasses.replace(res, error_estimate={q: v * k for q, v in res.error_estimate.items()})

    monkeypatch.setattr(responses, "solve_shock", fake)


def test_inversion_error_above_tol_doubles_the_frequency_coverage(monkeypatch):
    _inflated_estimates(monkeypatch, lambda wmax: 1e13 if wmax is None else 1.0)
    res = converged_shock(fluids.InVacuo(), 1.0, 0.125, tol=1e-3, method="dehoog")
    last = res.history[-1]
    default = max(float(beam.frequencies(res.N, 1.0)[-1]), 1.0)
    assert last["N"] == res.N and last["max_frequency"] == pytest.approx(2 * default)
    assert res.result.settings["max_frequency"] == pytest.approx(2 * default)
    assert all(v < 1e-3 * abs(getattr(res.result, q)) for q, v in res.error_estimate.items())


def test_inversion_error_above_tol_at_every_coverage_is_refused(monkeypatch):
    from fsilib.convergence import COVERAGE_DOUBLINGS

    _inflated_estimates(monkeypatch, lambda wmax: 1e13)
    with pytest.raises(ConvergenceError, match=r"is not below tol .* frequency coverage") as info:
        converged_shock(fluids.InVacuo(), 1.0, 0.125, tol=1e-3, method="dehoog")
    widened = [h for h in info.value.reached["history"] if "max_frequency" in h]
    assert len(widened) == COVERAGE_DOUBLINGS


def test_window_is_the_same_for_every_N():
    res = converged_shock(fluids.InVacuo(), 1.0, 0.125, tol=1e-3, quantities="max_tip_displacement")
    t_max = 2 * math.pi + 3 * 2 * math.pi / (1.0 * beam.eigenvalue(1) ** 2)
    assert float(res.result.t_max) == pytest.approx(t_max)


# ----------------------------------------------------------------------------------------------
# the command line: solve chooses N to --tol unless --modes fixes it
# ----------------------------------------------------------------------------------------------
def _cli(argv):
    """(exit code, stdout, stderr lines) of ``python -m fsilib`` run in this process."""
    import contextlib
    import io

    from fsilib.__main__ import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([str(a) for a in argv])
    return rc, out.getvalue(), err.getvalue().splitlines()


SOLVE_W1 = ["solve", "--fluid", "potential", "--W", "1", "--M", "0.125", "--alpha", "2", "--gamma", "0.2", "--json"]


def test_cli_solve_chooses_N_to_the_default_tolerance():

    from fsilib.__main__ import DEFAULT_TOL

    rc, out, err = _cli(SOLVE_W1)
    assert rc == 0 and err == [], err
    d = json.loads(out)
    conv, N = d["convergence"], d["modes"]
    assert conv["tol"] == DEFAULT_TOL == 1e-3 and conv["max_modes"] == 20
    assert [h["N"] for h in conv["history"]] == list(range(1, N + 1))
    # the criterion recomputed from the reported history: both maxima changed by less than tol at the
    # last two increments, and N is the first N where that holds
    def changes(q):
        v = [h[q] for h in conv["history"]]
        return [abs(b - a) / abs(b) for a, b in zip(v[:-1], v[1:])]
    worst = [max(c) for c in zip(*(changes(q) for q in DESIGN_QUANTITIES))]  # per increment N-1 -> N
    assert max(worst[-2:]) < 1e-3 and not any(max(pair) < 1e-3 for pair in zip(worst[:-2], worst[1:-1]))
    assert conv["last_change"]["max_tip_acceleration_ratio"] == pytest.approx(changes("max_tip_acceleration_ratio")[-1])
    # the numbers are those of a fixed-N solve at the chosen N (same window), which reports no convergence
    rc, out2, _ = _cli(SOLVE_W1 + ["--modes", N])
    fixed = json.loads(out2)
    assert fixed["convergence"] is None
    for q in DESIGN_QUANTITIES + ("t_max",):
        assert fixed[q] == d[q], q
    # and tol is an accuracy, not only a change: against N = 12 (which differs from N = 20 by 6e-5
    # relative in the acceleration ratio, 3e-8 in the displacement; measured) the error is below tol
    rc, out12, _ = _cli(SOLVE_W1 + ["--modes", 12])
    ref = json.loads(out12)
    for q in DESIGN_QUANTITIES:
        assert abs(d[q] - ref[q]) / ref[q] < 1e-3, q


def test_cli_solve_not_converged_exits_3_saying_what_was_reached():
    rc, out, err = _cli(SOLVE_W1 + ["--tol", "1e-8", "--max-modes", "4"])
    assert rc == 3 and out == ""  # never a silent, unconverged number on stdout
    assert len(err) == 1 and err[0].startswith("python -m fsilib: ConvergenceError: not converged in N: N_max = 4")
    assert "max_tip_acceleration_ratio" in err[0] and "tol = 1e-08" in err[0] and "--max-modes" in err[0]


def test_cli_auto_N_history_file_uses_the_chosen_N(tmp_path):

    path = tmp_path / "h.csv"
    rc, out, err = _cli(SOLVE_W1 + ["--history", path])
    assert rc == 0 and err == []
    d = json.loads(out)
    data = np.genfromtxt(path, delimiter=",", names=True)
    assert data.size == 2001 and not [p for p in tmp_path.iterdir() if p.name != "h.csv"]  # no temporary left
    # the sampled history peaks just below the refined maximum: a smooth peak sampled with step
    # dt = t_max/2000 is missed by at most ~(omega dt)^2/8 relative (omega ~ 3.5 here: 3e-5)
    sampled = np.max(np.abs(data["tip_displacement_dimensionless"]))
    assert 0 <= d["max_tip_displacement"] - sampled <= 1e-4 * d["max_tip_displacement"]


def test_cli_repeated_warnings_are_printed_once(monkeypatch):
    # the automatic N solves once per N: a warning of the model (here injected into every solve)
    # is printed once, not N times
    import warnings

    import fsilib.responses
    from fsilib.warnings import ValidityWarning

    real = fsilib.responses.solve_shock

    def warning_solve(*args, **kwargs):
        warnings.warn("outside the domain", ValidityWarning)
        return real(*args, **kwargs)

    monkeypatch.setattr(fsilib.responses, "solve_shock", warning_solve)
    rc, out, err = _cli(SOLVE_W1)
    assert rc == 0 and len(json.loads(out)["convergence"]["history"]) > 2
    assert err == ["python -m fsilib: ValidityWarning: outside the domain"]


def test_N_max_beyond_the_mode_limit_is_refused():
    # validation.MAX_MODES = 200: refused before any solve, not after 200 of them
    with pytest.raises(ValueError, match=r"N_max = 201 is out of range: N_max must be an integer >= 3 and <= 200"):
        converged_shock(P, 1.0, 0.125, N_max=201)
