"""The two closures of the viscous history term (fsilib.fluids.Viscous(closure=...)).

Independent references: the exact 2-D unsteady Stokes solution of a cylinder oscillating in a fixed
coaxial tube (derivations.boundary_layer.stokes_annulus, Bessel functions in mpmath), whose
large-λ form c0 + κ/λ (λ = √(βs)) gives the strip-limit coefficient κ; and the potential-flow limit
β → ∞, approached like β^{-1/2} (the order of the history term 2/√(βs)).
"""
import math

import numpy as np
import pytest

from derivations import boundary_layer as bl
from fsilib import fluids
from fsilib.responses import response_functions

BETA = 1e6


def exact_kappa(a):
    """κ of the exact annulus solution, Richardson over λ = 1e3, 1e4 (κ(λ) = κ + O(1/λ))."""
    c0 = (a * a + 1) / (a * a - 1)
    k = {L: float((bl.stokes_annulus(a, L) - c0) * L) for L in (1e3, 1e4)}
    return (10 * k[1e4] - k[1e3]) / 9


def closure_kappa(a, closure):
    """The fluid model's strip-limit coefficient: (Ĉ_11 − A_11)·√(βs) at γ → 0 (A_11 → c0), λ = 1e4."""
    f = fluids.Viscous(a, 1e-4, BETA, closure=closure)
    s = 1e8 / BETA
    C = f.kernels(np.array([s + 0j]), 1).C[0, 0, 0].real
    return (C - f.added_mass(1)[0, 0]) * math.sqrt(BETA * s)


@pytest.mark.parametrize("a", [1.5, 2.0, 5.0])
def test_two_wall_closure_is_the_exact_annulus(a):
    exact = exact_kappa(a)
    assert closure_kappa(a, "two-wall") == pytest.approx(exact, rel=1e-5)
    # the paper's closure leaves out the outer wall's layer: below the exact coefficient by more than 2 %
    assert closure_kappa(a, "paper") < 0.98 * exact


def test_paper_closure_is_exact_only_for_a_far_wall():
    exact = exact_kappa(100.0)
    assert closure_kappa(100.0, "paper") == pytest.approx(exact, rel=2e-4)
    assert closure_kappa(100.0, "two-wall") == pytest.approx(exact, rel=1e-5)


T = np.array([5.0, 10.0, 20.0])


def _H(fluid):
    """H_1(t) of Eq. (42) at T (W = 0.3, M = 1/8, N = 3)."""
    return response_functions(fluid, 0.3, 0.125, T, N=3)[:, 0]


@pytest.mark.parametrize("closure", ["paper", "two-wall"])
def test_tends_to_potential_flow_like_beta_to_the_minus_half(closure):
    """At fixed times (the sine-shock maximum jumps between two near-equal peaks as β changes)."""
    ref = _H(fluids.Potential(2.0, 0.2))
    betas = np.array([1e5, 1e6, 1e7])
    d = np.array([_H(fluids.Viscous(2.0, 0.2, b, closure=closure)) - ref for b in betas])
    for k in range(T.size):
        slope = np.polyfit(np.log(betas), np.log(np.abs(d[:, k])), 1)[0]
        assert -0.52 < slope < -0.48, (T[k], slope)


def test_two_wall_deviation_is_rho_times_the_papers():
    """To first order in the history term the deviation from potential flow scales with its factor:
    ρ(2) = (8 + 1)/(2·3) = 1.5."""
    ref = _H(fluids.Potential(2.0, 0.2))
    dev = {c: _H(fluids.Viscous(2.0, 0.2, 1e8, closure=c)) - ref for c in ("paper", "two-wall")}
    assert np.allclose(dev["two-wall"] / dev["paper"], 1.5, rtol=0.01)


def test_the_closure_is_recorded_and_checked():
    f = fluids.from_name("viscous", alpha=2.0, gamma=0.2, beta=1000.0, closure="two-wall")
    assert f.closure == "two-wall" and "closure='two-wall'" in repr(f)
    assert f.kernels(np.array([1 + 1j]), 2).settings["closure"] == "two-wall"
    assert fluids.Viscous(2.0, 0.2, 1000.0).options() == {"closure": "paper"}
    with pytest.raises(ValueError, match="closure"):
        fluids.Viscous(2.0, 0.2, 1000.0, closure="three-wall")


def test_history_beta_at_digits_is_exact():
    import mpmath

    f = fluids.Viscous("2", "0.2", "1000", closure="two-wall")
    with mpmath.workdps(40):
        assert abs(f.history_beta(40) - mpmath.mpf(1000) / mpmath.mpf("1.5") ** 2) < mpmath.mpf(10) ** -36


def test_command_line_and_spec_take_the_closure(capsys, tmp_path):
    import json

    from fsilib import reference
    from fsilib.__main__ import main
    from fsilib.responses import solve_shock

    argv = ["solve", "--fluid", "viscous", "--W", "0.3", "--M", "0.125", "--alpha", "2", "--gamma", "0.2",
            "--beta", "1000", "--modes", "3", "--json"]
    assert main(argv + ["--closure", "two-wall"]) == 0
    out = json.loads(capsys.readouterr().out)
    api = solve_shock(fluids.Viscous(2.0, 0.2, 1000.0, closure="two-wall"), 0.3, 0.125, N=3)
    assert out["closure"] == "two-wall" and out["max_tip_displacement"] == api.max_tip_displacement
    assert main(argv) == 0 and json.loads(capsys.readouterr().out)["closure"] == "paper"
    assert main(["solve", "--fluid", "potential", "--W", "0.3", "--M", "0.125", "--alpha", "2", "--gamma", "0.2",
                 "--closure", "two-wall"]) == 2
    assert "--closure" in capsys.readouterr().err
    spec = {"fluid": "viscous", "closure": "two-wall", "parameters": {"M": 0.125, "alpha": 2.0, "gamma": 0.2, "beta": 1000.0},
            "outputs": {"maxima": {"param": "W", "values": [0.3]}}, "numerics": {"N": 3}}
    side = reference.generate(spec, tmp_path)
    assert side["closure"] == "two-wall"
    row = (tmp_path / "reference_maxima.csv").read_text().splitlines()[1].split(",")
    assert float(row[1]) == api.max_tip_displacement
    with pytest.raises(reference.SpecError, match="closure"):
        reference.resolve(dict(spec, fluid="potential", parameters={"M": 0.1, "alpha": 2.0, "gamma": 0.2}))
