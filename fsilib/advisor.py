"""Which fluid model? Dimensionless numbers from dimensional inputs and the paper's domains (§3, §5.4, §6).

From the geometry (R₁, R₂, L), the fluid (ν, c_f) and the imposed motion (frequency ω_i and
amplitude: velocity U_i, or displacement U_i/ω_i as normalised in Table 1) :func:`advise` computes

    α = R₂/R₁,  γ = R₁/L,  K = U_i/(R₁ω_i),  β = R₁²ω_i/ν,  M_a = U_i/c_f      (Eq. 16)
    Ω = M_a/K = R₁ω_i/c_f                                                     (Eq. 17)
    ε = M_a²/K = K Ω²                                                         (Eq. 18)

and recommends a model with the reasoning of the paper:

* every model is linear and small-amplitude: K ≪ 1 (advection and the moving boundaries of
  Eqs. 14–15 dropped, §3.2.1) and, for the incompressible models, M_a² ≪ K (ε ≪ 1);
* **potential** flow (§3.2.2) for β → ∞ and Ω ≪ 1;
* **viscous** boundary layer (§3.2.3) when viscous effects are not negligible, valid only for a
  layer thin compared with the gap, β^{1/2}(α − 1) ≫ 1 (the conclusions' "β²(α−1)" is a typo for
  it), with Ω ≪ 1;
* **acoustic** flow (§3.3) for β → ∞, K = O(M_a), i.e. Ω = O(1).

"Not negligible" is quantified as in §5.4 (Fig. 10: R₁ = 0.2 m, water, α = 2, γ = 0.2,
M = 1/8, W = 0.3): where the maximum tip displacement departs from the potential value by more
than 2 %. fsilib measures these bounds itself (``benchmarks/advisor_bounds.py``: a scan and Brent's
method on the deviation, N = 6): viscous effects exceed 2 % below β₂ = :data:`BETA_2PERCENT` and
compressible effects above Ω₂ = :data:`OMEGA_2PERCENT` (α = 2; α = 1.5 gives 1552 and 0.177). The
paper reads them off its figure as ω_i ≲ 10⁻¹ s⁻¹ and ω_i ≳ 10³ s⁻¹, i.e. β ≲ 4000 and Ω ≳ 0.133
(:data:`PAPER_BETA_2PERCENT`, :data:`PAPER_OMEGA_2PERCENT`); the report gives both. For other
geometries and W they are indications: the deviation scales like β^{−1/2}, the order of the history
term 2/√(βs) of Eq. 55, and like Ω², the first compressible correction of the wave equation 35.
"≪" and "≫" mean a factor ``margin`` (default 10).

Each model is recommended only inside its domain; when none contains the case (a large amplitude,
viscous and compressible effects together, a viscous layer as thick as the gap) the advice says so
and names no model.

With the beam's E, ρ_s (and ρ_f) the advice also gives W and M (Eq. 3); the values may carry units
(``"20 cm"``, ``"210 GPa"``, see :mod:`fsilib.parameters`).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

from .parameters import Dimensional
from .validation import check_real
from .warnings import ValidityWarning

__all__ = ["Advice", "advise", "BETA_2PERCENT", "OMEGA_2PERCENT", "PAPER_BETA_2PERCENT", "PAPER_OMEGA_2PERCENT"]


def _pct(x):
    """A rough effect size as a percentage; beyond 100 % the scaling law means only 'order one'."""
    return f"~{x:.2%}" if x < 1 else "O(1) or more"


#: Stokes number below which viscous effects exceed 2 % (α = 2, γ = 0.2, M = 1/8, W = 0.3, N = 6),
#: measured by ``benchmarks/advisor_bounds.py``
BETA_2PERCENT = 985.1
#: compressibility number above which compressible effects exceed 2 % (same case and benchmark)
OMEGA_2PERCENT = 0.1664
#: the paper's reading of Fig. 10 (§5.4): ω_i = 0.1 s⁻¹ with R₁ = 0.2 m, ν = 1e-6 m²/s
PAPER_BETA_2PERCENT = 0.2**2 * 1e-1 / 1e-6
#: the paper's reading of Fig. 10 (§5.4): ω_i = 1e3 s⁻¹ with R₁ = 0.2 m, c_f = 1500 m/s
PAPER_OMEGA_2PERCENT = 0.2 * 1e3 / 1500.0


@dataclass(frozen=True)
class Advice:
    """The dimensionless numbers of a dimensional case and the recommended fluid model.

    Attributes
    ----------
    alpha, gamma, K, beta, Ma, Omega, epsilon : float
        Eqs. (16)–(18).
    W, M : float or None
        Eq. (3), when E, ρ_s and ρ_f were given (None otherwise).
    U_i : float
        The velocity scale (m/s) the numbers use.
    viscous_validity : float
        β^{1/2}(α − 1), the gap in boundary-layer thicknesses (§3.2.3).
    viscous_effect, compressible_effect : float
        Rough size of the departure from potential flow of the maximum displacement,
        0.02·(β₂/β)^{1/2} and 0.02·(Ω/Ω₂)² (scaled from the measured 2 % bounds).
    omega_viscous_bound, omega_acoustic_bound : float
        The frequencies ω_i (s⁻¹) where those effects reach 2 % for this R₁, ν, c_f:
        β₂ν/R₁² and Ω₂c_f/R₁ (fsilib's bounds).
    paper_omega_bounds : tuple of float
        The same with the paper's bounds β = 4000, Ω = 0.133.
    model : str or None
        "potential", "viscous" or "acoustic"; None when no model's domain contains the case.
    domains : dict
        For each fluid model with a domain (potential, viscous, acoustic): (inside its domain?, the reason).
    reasons : tuple of str
        The reasoning, one sentence each.
    concerns : tuple of str
        Assumptions that do not hold (also issued as :class:`~fsilib.warnings.ValidityWarning`).
    inputs : dict
        The dimensional inputs (SI units, doubles).
    """

    alpha: float
    gamma: float
    K: float
    beta: float
    Ma: float
    Omega: float
    epsilon: float
    viscous_validity: float
    viscous_effect: float
    compressible_effect: float
    omega_viscous_bound: float
    omega_acoustic_bound: float
    model: str | None
    reasons: tuple
    concerns: tuple
    inputs: dict
    W: float | None = None
    M: float | None = None
    U_i: float | None = None
    paper_omega_bounds: tuple = ()
    domains: dict | None = None

    def fluid_model(self, name=None):
        """The :class:`~fsilib.fluids.base.FluidModel` ``name`` (default: the recommended one) with these α, γ, β, Ω."""
        from . import fluids

        name = self.model if name is None else name
        if name is None:
            raise ValueError("model = None: no fluid model of the paper applies to this case "
                             f"({'; '.join(self.concerns)})")
        return fluids.from_values(name, vars(self))

    def __str__(self):
        g = lambda x: f"{x:.4g}"
        lines = ["fsilib advisor — dimensionless numbers (Eqs. 3, 16–18)"]
        if self.W is not None:
            lines.append(f"  W = sqrt(E I/(rho_s S L^4 omega_i^2)) = {g(self.W)}    M = rho_f/rho_s = {g(self.M)}")
        lines += [
            f"  alpha = R2/R1 = {g(self.alpha)}    gamma = R1/L = {g(self.gamma)}",
            f"  K = U_i/(R1 omega_i) = {g(self.K)}    beta = R1^2 omega_i/nu = {g(self.beta)}",
            f"  M_a = U_i/c_f = {g(self.Ma)}    Omega = R1 omega_i/c_f = {g(self.Omega)}    "
            f"epsilon = M_a^2/K = {g(self.epsilon)}",
            f"  beta^(1/2)(alpha-1) = {g(self.viscous_validity)} (boundary-layer thicknesses across the gap)",
            f"  estimated departure from potential flow: viscous {_pct(self.viscous_effect)}, "
            f"compressible {_pct(self.compressible_effect)}",
            f"  2 % bounds for this R1, nu, c_f: viscous below omega_i = {g(self.omega_viscous_bound)} 1/s, "
            f"acoustic above omega_i = {g(self.omega_acoustic_bound)} 1/s (fsilib, measured); the paper's: "
            f"{g(self.paper_omega_bounds[0])} and {g(self.paper_omega_bounds[1])} 1/s",
            f"recommended model: {self.model if self.model else 'none of the paper (no model contains this case)'}",
        ]
        lines += [f"  - {r}" for r in self.reasons]
        if self.concerns:
            lines.append("concerns:")
            lines += [f"  ! {c}" for c in self.concerns]
        lines.append(f"  (2 % bounds beta = {BETA_2PERCENT:g}, Omega = {OMEGA_2PERCENT:g}, measured on §5.4's case: "
                     "alpha = 2, gamma = 0.2, M = 1/8, W = 0.3; indicative for other cases)")
        return "\n".join(lines)


def advise(R1, R2, L, nu, c_f, omega_i, U_i=None, displacement=None, margin=10.0, warn=True, *,
           E=None, rho_s=None, rho_f=None, I=None, peak_acceleration=None):
    """Dimensionless numbers and a recommended fluid model for a dimensional case (SI units).

    Parameters
    ----------
    R1, R2 : float or str
        Radii of the beam and of the outer cylinder (m), 0 < R1 < R2.
    L : float or str
        Beam length (m), > 0.
    nu : float or str
        Kinematic viscosity of the fluid (m²/s), > 0.
    c_f : float or str
        Speed of sound in the fluid (m/s), > 0.
    omega_i : float or str
        Angular frequency of the imposed motion (rad/s), > 0.
    U_i : float or str, optional
        Velocity scale of the imposed motion (m/s), > 0.
    displacement : float or str, optional
        Displacement amplitude (m), > 0, read as U_i/ω_i (the displacement scale of Table 1).
    peak_acceleration : float or str, optional
        Peak acceleration of the sine-wave shock (m/s²), > 0: U_i = 2 a_peak/ω_i (Eq. 63).
        Give exactly one of ``U_i``, ``displacement`` and ``peak_acceleration``.
    E, rho_s, rho_f, I : float or str, optional
        Elastic modulus (Pa), beam and fluid densities (kg/m³), area moment (m⁴, default π R₁⁴/4):
        with E, ρ_s and ρ_f the advice carries W and M (Eq. 3).
    margin : float
        The factor meant by "≪" (default 10), > 1.
    warn : bool
        Issue a :class:`~fsilib.warnings.ValidityWarning` for each concern (default True).

    Every dimensional value may be a string with a unit (:mod:`fsilib.parameters`).

    Returns
    -------
    Advice

    Examples
    --------
    Fig. 10's rod in water, shaken at 10 rad/s with 0.1 mm amplitude, is a potential-flow case:

    >>> a = advise(R1="20 cm", R2="40 cm", L="1 m", nu=1e-6, c_f=1500, omega_i=10, displacement="0.1 mm")
    >>> a.model, round(a.beta), round(a.Omega, 6)
    ('potential', 400000, 0.001333)
    """
    margin = check_real("margin", margin, lo=1, lo_open=True, what="the factor meant by << and >>")
    amplitudes = {"U_i": U_i, "displacement": displacement, "peak_acceleration": peak_acceleration}
    given = [k for k, v in amplitudes.items() if v is not None]
    if len(given) != 1:
        raise ValueError(f"U_i = {U_i!r}, displacement = {displacement!r}, peak_acceleration = {peak_acceleration!r}: "
                         "give exactly one of U_i (velocity scale, m/s, > 0), displacement (amplitude U_i/omega_i, m, "
                         "> 0) and peak_acceleration (sine shock's peak U_i omega_i/2, m/s^2, > 0)")
    fields = dict(R1=R1, R2=R2, L=L, nu=nu, c_f=c_f, omega_i=omega_i, E=E, rho_s=rho_s, rho_f=rho_f, I=I,
                  **{given[0]: amplitudes[given[0]]})
    case = Dimensional.from_mapping({k: v for k, v in fields.items() if v is not None}, where=None)
    U = case.velocity_scale()
    v = case.si
    R1, R2, L, nu, c_f, omega_i = (v[k] for k in ("R1", "R2", "L", "nu", "c_f", "omega_i"))
    W = M = None
    if all(k in v for k in ("E", "rho_s", "rho_f")):
        numbers = case.dimensionless()
        W, M = numbers["W"], numbers["M"]
    return _advice(case, R1, R2, L, nu, c_f, omega_i, U, W, M, margin, warn)


def conditions(K, epsilon, beta, Omega, V, margin):
    """The assumptions the paper's models rest on, by name: (does it hold?, why not) (§3, §5.4, §6).

    ``small``: K ≪ 1 (§3.2.1); ``incompressible``: ε ≪ 1 (Eq. 18); ``inviscid``: viscous effects below
    2 % (β > :data:`BETA_2PERCENT`); ``compressibility_small``: compressible effects below 2 %
    (Ω < :data:`OMEGA_2PERCENT`); ``thin_layer``: β^{1/2}(α − 1) ≫ 1 (§3.2.3). A fluid model names
    those it needs in its ``assumptions`` (:class:`fsilib.fluids.base.FluidModel`).
    """
    return {
        "small": (K * margin <= 1, f"K = {K:.3g} is not << 1"),
        "incompressible": (epsilon * margin <= 1, f"epsilon = {epsilon:.3g} is not << 1"),
        "inviscid": (beta > BETA_2PERCENT, f"beta = {beta:.3g} <= {BETA_2PERCENT:g}: viscous effects > 2 %"),
        "compressibility_small": (Omega < OMEGA_2PERCENT,
                                  f"Omega = {Omega:.3g} >= {OMEGA_2PERCENT:g}: compressible effects > 2 %"),
        "thin_layer": (V >= margin, f"beta^(1/2)(alpha-1) = {V:.3g} is not >> 1: the layer fills the gap"),
    }


def domains(K, epsilon, beta, Omega, V, margin):
    """For each fluid model with a domain (its ``assumptions``, in registry order): (is the case inside
    its domain?, why), with fsilib's 2 % bounds (§3, §5.4, §6)."""
    from . import fluids

    held = conditions(K, epsilon, beta, Omega, V, margin)
    out = {}
    for name, model in fluids.REGISTRY.items():
        if model.assumptions is None:
            continue
        why = [held[a][1] + (f", {model.assumption_notes[a]}" if a in model.assumption_notes else "")
               for a in model.assumptions if not held[a][0]]
        out[name] = (not why, "; ".join(why) or model.domain)
    return out


def _advice(case, R1, R2, L, nu, c_f, omega_i, U_i, W, M, margin, warn):
    alpha, gamma = R2 / R1, R1 / L
    K = U_i / (R1 * omega_i)
    beta = R1**2 * omega_i / nu
    Ma = U_i / c_f
    Omega = R1 * omega_i / c_f
    epsilon = Ma**2 / K
    V = math.sqrt(beta) * (alpha - 1)
    visc = 0.02 * math.sqrt(BETA_2PERCENT / beta)
    comp = 0.02 * (Omega / OMEGA_2PERCENT) ** 2
    w_visc, w_ac = BETA_2PERCENT * nu / R1**2, OMEGA_2PERCENT * c_f / R1
    paper = (PAPER_BETA_2PERCENT * nu / R1**2, PAPER_OMEGA_2PERCENT * c_f / R1)
    inside = domains(K, epsilon, beta, Omega, V, margin)

    reasons, concerns = [], []
    if K * margin <= 1:
        reasons.append(f"K = {K:.3g} << 1: small displacements, advection and boundary motion negligible (§3.2.1)")
    else:
        concerns.append(f"K = {K:.3g} is not << 1 (margin {margin:g}): the imposed displacement is not small "
                        "compared with R1 — advection, moving boundaries and separation are outside every "
                        "model of the paper (§3.2.1, §6)")
    viscous_matters = beta <= BETA_2PERCENT
    compressible_matters = Omega >= OMEGA_2PERCENT
    if compressible_matters:
        reasons.append(f"Omega = {Omega:.3g} >= {OMEGA_2PERCENT:.3g} (omega_i >= {w_ac:.3g} 1/s): compressibility "
                       f"changes the response by {_pct(comp)} > 2 % (§5.4), Omega = O(1) is the acoustic model's "
                       "domain (§3.3, Eq. 33: K = O(M_a))")
        if viscous_matters:
            concerns.append(f"beta = {beta:.3g} <= {BETA_2PERCENT:.3g}: viscous effects ({_pct(visc)}) matter too, "
                            "and the acoustic model assumes beta -> oo; no model of the paper has both")
    elif viscous_matters:
        reasons.append(f"beta = {beta:.3g} <= {BETA_2PERCENT:.3g} (omega_i <= {w_visc:.3g} 1/s): viscous damping "
                       f"changes the response by {_pct(visc)} > 2 % (§5.4); Omega = {Omega:.3g} << 1")
        if V >= margin:
            reasons.append(f"beta^(1/2)(alpha-1) = {V:.3g} >> 1: the boundary layer is thin compared with the "
                           "gap, the viscous model's domain (§3.2.3)")
        else:
            concerns.append(f"beta^(1/2)(alpha-1) = {V:.3g} is not >> 1 (margin {margin:g}): the boundary layer "
                            "fills the gap; the viscous boundary-layer model (§3.2.3) is outside its domain, and "
                            "potential flow misses the viscous effects")
    else:
        reasons.append(f"beta = {beta:.3g} > {BETA_2PERCENT:.3g} and Omega = {Omega:.3g} < {OMEGA_2PERCENT:.3g}: "
                       f"viscous ({_pct(visc)}) and compressible ({_pct(comp)}) effects below 2 % (§5.4); "
                       "beta -> oo, Omega << 1 is the potential model's domain (§3.2.2, §6)")
    if not compressible_matters:
        if epsilon * margin <= 1:
            reasons.append(f"epsilon = M_a^2/K = {epsilon:.3g} << 1: incompressible limit (Eq. 18, §3.2.1)")
        else:
            concerns.append(f"epsilon = M_a^2/K = {epsilon:.3g} is not << 1: the incompressible expansion "
                            "(Eq. 19) does not hold")
    # the simplest model whose domain contains the case (registry order)
    model = next((m for m in inside if inside[m][0]), None)
    if warn:
        for c in concerns:
            warnings.warn(f"advisor: {c}", ValidityWarning, stacklevel=3)
    return Advice(alpha=alpha, gamma=gamma, K=K, beta=beta, Ma=Ma, Omega=Omega, epsilon=epsilon,
                  viscous_validity=V, viscous_effect=visc, compressible_effect=comp,
                  omega_viscous_bound=w_visc, omega_acoustic_bound=w_ac, model=model,
                  reasons=tuple(reasons), concerns=tuple(concerns), inputs=dict(case.si, U_i=U_i),
                  W=W, M=M, U_i=U_i, paper_omega_bounds=paper, domains=inside)
