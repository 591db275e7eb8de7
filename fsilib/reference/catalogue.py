"""The catalogue of cases: the paper's figures (from :mod:`fsilib.cases`) and the solver-validation
cases in SI (:data:`fsilib.compare.VALIDATION_CASES`), each a spec in the TOML schema."""
from __future__ import annotations

from .. import cases
from ..compare import VALIDATION_CASES


def _case(fluid, params, description, outputs, time=None, N=6, excitation=None):
    spec = {"description": description, "fluid": fluid, "parameters": dict(params), "outputs": outputs,
            "numerics": {"N": N, "precision": "double", "method": "auto"}}
    if time is not None:
        spec["time"] = time
    if excitation is not None:
        spec["excitation"] = excitation
    return spec


def _catalogue():
    f2, f7, f9 = cases.FIG2, cases.FIG7, cases.FIG9
    H = {"response_functions": True}
    t30 = {"t_max": 30.0, "points": 1201}  # Fig. 2 and 6 show 0 <= t <= 30
    geo = lambda a, b, n: {"from": a, "to": b, "points": n, "log": True}
    out = {
        "fig2-potential": _case("potential", f2, "Fig. 2(a): H_n(t), potential flow", H, t30),
        "fig2-vacuo": _case("vacuo", {k: f2[k] for k in ("W", "M")}, "Fig. 2(a): H_n(t), in vacuo", H, t30),
    }
    for beta in (1000.0, 250.0):
        out[f"fig2b-viscous-beta{beta:g}"] = _case("viscous", dict(f2, beta=beta),
                                                   f"Fig. 2(b): H_n(t), viscous boundary layer, beta = {beta:g}", H, t30)
    for alpha in cases.FIG5A_ALPHAS:
        out[f"fig5a-alpha{alpha:g}"] = _case("acoustic", dict(cases.FIG4, alpha=alpha),
                                             f"Fig. 5(a): acoustic kernel c_i(t), Omega = 1, alpha = {alpha:g}",
                                             {"kernels": ["c_i"]}, {"t_max": 10.0, "points": 501}, N=1)
    out["fig5b-C2m"] = _case("acoustic", cases.FIG4, "Fig. 5(b): acoustic kernels C_m^n(t), n, m <= 3, Omega = 1",
                             {"kernels": ["C"]}, {"t_max": 10.0, "points": 501}, N=3)
    for Om in (0.05, 1.0):
        out[f"fig6{'a' if Om < 1 else 'b'}-Omega{Om:g}"] = _case(
            "acoustic", dict(f2, Omega=Om), f"Fig. 6: H_n(t), acoustic model, Omega = {Om:g}", H, t30)
    W7a = geo(0.02, 10.0, 200)
    out["fig7a-vacuo"] = _case("vacuo", {"M": f7["M"]}, "Fig. 7(a): sine-shock maxima over W, in vacuo",
                               {"maxima": dict(param="W", **W7a)})
    out["fig7a-potential"] = _case("potential", {k: f7[k] for k in ("M", "alpha", "gamma")},
                                   "Fig. 7(a): sine-shock maxima over W, potential flow", {"maxima": dict(param="W", **W7a)})
    out["fig7b-viscous-beta1000"] = _case("viscous", dict({k: f7[k] for k in ("M", "alpha", "gamma")}, beta=1000.0),
                                          "Fig. 7(b): sine-shock maxima over W, viscous, beta = 1000",
                                          {"maxima": dict(param="W", **geo(0.003, 10.0, 200))})
    for Om, tag in ((1.0, "a"), (0.4, "b")):
        out[f"fig8{tag}-Omega{Om:g}"] = _case("acoustic", dict({k: f7[k] for k in ("M", "alpha", "gamma")}, Omega=Om),
                                              f"Fig. 8({tag}): sine-shock maxima over W, acoustic, Omega = {Om:g}",
                                              {"maxima": dict(param="W", **W7a)})
    for alpha in cases.FIG9_ALPHAS:
        base = {"W": f9["W"], "M": f9["M"], "gamma": f9["gamma"], "alpha": alpha}
        out[f"fig9a-alpha{alpha:g}"] = _case("viscous", base, f"Fig. 9(a): sine-shock maxima over beta, alpha = {alpha:g}",
                                             {"maxima": dict(param="beta", **geo(1e2, 1e7, 200))})
        out[f"fig9b-alpha{alpha:g}"] = _case("acoustic", base, f"Fig. 9(b): sine-shock maxima over Omega, alpha = {alpha:g}",
                                             {"maxima": dict(param="Omega", **geo(1e-2, 1e2, 200))})
    shock = {"tip_displacement": True, "tip_acceleration": True, "field": {"z_points": 11}}
    tw = {"t_max": 40.0, "points": 2001}
    out["shock-potential-W0.3"] = _case("potential", {k: f9[k] for k in ("W", "M", "gamma")} | {"alpha": 2.0},
                                        "Sine shock (Eq. 63) at W = 0.3 (Figs. 7-9): tip histories and x(z, t), potential flow",
                                        shock, tw, excitation={"kind": "sine-shock"})
    out["shock-viscous-W0.3-beta1000"] = _case("viscous", {k: f9[k] for k in ("W", "M", "gamma")} | {"alpha": 2.0, "beta": 1000.0},
                                               "Sine shock at W = 0.3: tip histories and x(z, t), viscous, beta = 1000",
                                               shock, tw, excitation={"kind": "sine-shock"})
    for name, spec in out.items():
        spec["name"] = name
    return out


#: the paper's cases, then the solver-validation cases, by name (each a spec dict in the TOML schema);
#: acoustic cases need fsilib.fluids.Acoustic
CASES = _catalogue()
CASES.update(VALIDATION_CASES)
