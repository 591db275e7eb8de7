"""A fifth fluid model is one class and one registry entry: the registry, the solvers, sweeps, the
command line, spec files and the advisor pick it up without a change.

The toy model is strip theory: every cross-section of the beam carries the two-dimensional added
mass of a cylinder in a coaxial rigid tube, C_a = (α² + 1)/(α² − 1) times the displaced fluid mass
(the classical potential-flow coefficient of concentric cylinders), with no coupling between beam
modes and no memory: Ĉ_m^n = C_a δ_mn (the modes are orthonormal) and Ĉ_i^n = φ_n⁰ as in Eq. (47).
Eq. (38) then decouples: x̂_n = (M − 1) φ_n⁰ ẍ̂_i / ((1 + M C_a) s² + ω_n²), which is the in vacuo
response at W' = W/√(1 + M C_a) times (1 − M)/(1 + M C_a) — the independent value the toy's
solutions are checked against.
"""
import json
import math

import mpmath
import numpy as np
import pytest

from fsilib import beam, fluids, reference, sweeps
from fsilib.__main__ import build_parser, main
from fsilib.fluids.base import FluidKernels, FluidModel
from fsilib.responses import solve_shock
from fsilib.validation import check_real

ALPHA = 2.0
W, M, N = 0.3, 0.125, 4


class StripTheory(FluidModel):
    """Strip-theory added mass C_a = (α² + 1)/(α² − 1) on every cross-section, without memory."""

    name = "strip"
    parameter_names = ("alpha",)
    ignored_parameters = ("gamma",)
    instantaneous = True

    def __init__(self, alpha):
        self.alpha = check_real("alpha", alpha, lo=1, lo_open=True, what="confinement ratio R2/R1")
        self._remember(alpha=alpha)

    def parameters(self):
        return {"alpha": self.alpha}

    def coefficient(self, digits=None):
        """C_a = (α² + 1)/(α² − 1): a float, or an mpf at ``digits``."""
        if digits is None:
            a2 = float(self.alpha) ** 2
            return (a2 + 1) / (a2 - 1)
        with mpmath.workdps(digits):
            a2 = mpmath.mpf(self.alpha) ** 2
            return (a2 + 1) / (a2 - 1)

    def kernels(self, s, N, Q=None, digits=None):
        n_s = np.atleast_1d(np.asarray(s)).size
        if digits is None:
            C = np.broadcast_to(self.coefficient() * np.eye(N), (n_s, N, N)).astype(complex)
            C_i = np.broadcast_to(beam.phi0(N), (n_s, N)).astype(complex)
        else:
            with mpmath.workdps(digits):
                ca, phi0 = self.coefficient(digits), beam.phi0(N, digits=digits)
                C = np.array([[[mpmath.mpc(ca if m == n else 0) for m in range(N)] for n in range(N)]] * n_s,
                             dtype=object)
                C_i = np.array([[mpmath.mpc(p) for p in phi0]] * n_s, dtype=object)
        return FluidKernels(C_i=C_i, C=C, Q=0)

    def static_C_i(self, N):
        return beam.phi0(N)


@pytest.fixture
def strip():
    """StripTheory registered for one test, then removed with the fluid instances sweeps cached for it."""
    fluids.register(StripTheory)
    try:
        yield StripTheory
    finally:
        fluids.unregister(StripTheory.name)
        for key in [k for k in sweeps._FLUID_CACHE if k[0] == StripTheory.name]:
            del sweeps._FLUID_CACHE[key]


def scaled_vacuo_displacement(W_values):
    """max |x(1, t)| of the strip model from the in vacuo beam at W' = W/√(1 + M C_a) (module docstring)."""
    ca = (ALPHA**2 + 1) / (ALPHA**2 - 1)
    f = 1 + M * ca
    return np.array([(1 - M) / f * solve_shock(fluids.InVacuo(), w / math.sqrt(f), M, N=N).max_tip_displacement
                     for w in W_values])


def test_registry_views_follow_register(strip):
    assert strip.name in fluids.NAMES and fluids.NAMES[-1] == strip.name
    # the names imported elsewhere are the same live view, not copies
    assert sweeps.FLUIDS is fluids.NAMES and reference.FLUIDS is fluids.NAMES
    assert fluids.PARAMETERS[strip.name] == ("alpha",) and fluids.OPTIONS[strip.name] == ()
    model = fluids.from_name(strip.name, alpha="2")
    assert isinstance(model, StripTheory) and model.parameters() == {"alpha": 2}
    with pytest.raises(ValueError, match="gamma is not a parameter of fluid 'strip'"):
        fluids.from_name(strip.name, alpha=2, gamma=0.2)


def test_registry_after_unregister():
    fluids.register(StripTheory)
    fluids.unregister(StripTheory.name)
    assert tuple(fluids.NAMES) == ("vacuo", "potential", "viscous", "acoustic")
    assert "strip" not in fluids.PARAMETERS
    with pytest.raises(ValueError, match="fluid = 'strip' is unknown"):
        fluids.from_name("strip", alpha=2)


def test_register_refuses():
    with pytest.raises(ValueError, match="is taken by Potential"):
        fluids.register(type("Other", (FluidModel,), {"name": "potential"}))
    with pytest.raises(ValueError, match="is not a fluid model"):
        fluids.register(dict)
    with pytest.raises(ValueError, match="one of the paper's models"):
        fluids.unregister("viscous")


def test_solve_matches_scaled_vacuo(strip):
    res = solve_shock(StripTheory(ALPHA), W, M, N=N)
    assert res.method == "modal"
    assert res.max_tip_displacement == pytest.approx(scaled_vacuo_displacement([W])[0], rel=1e-9)


def test_sweep_picks_up_the_model(strip):
    Ws = np.array([0.2, 0.3, 0.7])
    curve = sweeps.sweep(strip.name, "W", Ws, M=M, alpha=ALPHA, N=N, quantity="max_tip_displacement",
                         executor="serial", progress=False)
    assert curve.attrs["fluid"] == strip.name and curve.attrs["alpha"] == ALPHA
    np.testing.assert_allclose(curve.values, scaled_vacuo_displacement(Ws), rtol=1e-9)
    with pytest.raises(ValueError, match="not a parameter of the strip model"):
        sweeps.sweep(strip.name, "beta", [1.0, 2.0], W=W, M=M, alpha=ALPHA, executor="serial")


def test_cli_picks_up_the_model(strip, capsys):
    parser = build_parser()
    args = parser.parse_args(["solve", "--fluid", strip.name, "--W", "0.3", "--M", "0.125", "--alpha", "2",
                              "--modes", str(N)])
    assert args.fluid == strip.name
    assert main(["solve", "--fluid", strip.name, "--W", "0.3", "--M", "0.125", "--alpha", "2", "--gamma", "0.2",
                 "--modes", str(N), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fluid"] == strip.name and out["not_used"] == ["gamma"]
    assert out["max_tip_displacement"] == pytest.approx(scaled_vacuo_displacement([W])[0], rel=1e-9)
    # its parameter is required, the other models' are refused
    assert main(["solve", "--fluid", strip.name, "--W", "0.3", "--M", "0.125", "--modes", "2"]) == 2
    assert "--alpha is required for --fluid strip" in capsys.readouterr().err
    assert main(["solve", "--fluid", strip.name, "--W", "0.3", "--M", "0.125", "--alpha", "2", "--beta", "10"]) == 2
    assert "--beta = 10 is not a parameter of --fluid strip" in capsys.readouterr().err


def test_spec_picks_up_the_model(strip):
    spec = {"fluid": strip.name, "parameters": {"W": W, "M": M, "alpha": ALPHA},
            "time": {"t_max": 5.0, "points": 11}, "outputs": {"tip_displacement": True}}
    res = reference.resolve(spec)
    assert res.fluid == strip.name and res.method == "modal"
    with pytest.raises(reference.SpecError, match="parameters.gamma is not a parameter of fluid 'strip'"):
        reference.resolve(dict(spec, parameters={"W": W, "M": M, "alpha": ALPHA, "gamma": 0.2}))
    with pytest.raises(reference.SpecError, match="fluid 'strip' has no fluid kernels"):
        reference.resolve(dict(spec, outputs={"kernels": ["C"]}))


def test_advisor_builds_the_model(strip):
    from fsilib.advisor import advise

    a = advise(R1="20 cm", R2="40 cm", L="1 m", nu=1e-6, c_f=1500, omega_i=10, displacement="0.1 mm")
    model = a.fluid_model(strip.name)
    assert isinstance(model, StripTheory) and float(model.alpha) == pytest.approx(2.0, rel=1e-15)
    assert strip.name not in a.domains  # no domain of its own: never recommended


def test_no_fluid_name_dispatch_outside_fluids():
    """Outside fsilib/fluids/ no line compares a fluid name with a string literal, guesses with
    hasattr/getattr on a fluid, or reads the private _potential: the model is asked instead."""
    import re
    from pathlib import Path

    root = Path(fluids.__file__).resolve().parents[1]
    name = r'"(?:vacuo|potential|viscous|acoustic)"'
    pattern = re.compile(rf'(?:==|!=)\s*{name}|{name}\s*(?:==|!=|\bin\b|\bnot in\b)|\bin \(\s*{name}'
                         r'|hasattr\((?:self\.|inv\.)?fluid\b|getattr\((?:self\.|inv\.)?fluid, "name"|\._potential\b')
    found = [f"{path.relative_to(root)}:{i}: {line.strip()}"
             for path in sorted(root.rglob("*.py")) if not {"fluids", "_generated"} & set(path.relative_to(root).parts)
             for i, line in enumerate(path.read_text().splitlines(), 1) if pattern.search(line.split("#")[0])]
    assert found == []
