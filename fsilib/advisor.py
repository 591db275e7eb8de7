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
  layer thin compared with the gap, β^{1/2}(α − 1) ≫ 1 (the conclusions' "β²(α−1)" is a typo, see
  DESIGN.md), with Ω ≪ 1;
* **acoustic** flow (§3.3) for β → ∞, K = O(M_a), i.e. Ω = O(1).

"Not negligible" is quantified as in §5.4 (Fig. 10: R₁ = 0.2 m, water, α = 2, γ = 0.2,
M = 1/8, W = 0.3): the maximum tip displacement departs from the potential value by more than 2 %
for ω_i ≲ 10⁻¹ s⁻¹ (viscous) and ω_i ≳ 10³ s⁻¹ (acoustic), i.e. for

    β ≲ β₂ = 0.2² · 10⁻¹ / 10⁻⁶ = 4000    and    Ω ≳ Ω₂ = 0.2 · 10³ / 1500 = 0.133.

These two numbers are the paper's bounds restated dimensionlessly; for other geometries and W
they are indications (the deviation scales like β^{−1/2}, the order of the history term 2/√(βs)
of Eq. 55, and like Ω², the first compressible correction of the wave equation 35), and the
report says so. "≪" and "≫" mean a factor ``margin`` (default 10).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

from .validation import check_real
from .warnings import ValidityWarning

__all__ = ["Advice", "advise", "BETA_2PERCENT", "OMEGA_2PERCENT"]


def _pct(x):
    """A rough effect size as a percentage; beyond 100 % the scaling law means only 'order one'."""
    return f"~{x:.2%}" if x < 1 else "O(1) or more"

#: Stokes number below which viscous effects exceed ~2 % (§5.4, Fig. 10: ω_i = 0.1 s⁻¹, R₁ = 0.2 m, ν = 1e-6 m²/s)
BETA_2PERCENT = 0.2**2 * 1e-1 / 1e-6
#: compressibility number above which compressible effects exceed ~2 % (§5.4, Fig. 10: ω_i = 1e3 s⁻¹, c_f = 1500 m/s)
OMEGA_2PERCENT = 0.2 * 1e3 / 1500.0


@dataclass(frozen=True)
class Advice:
    """The dimensionless numbers of a dimensional case and the recommended fluid model.

    Attributes
    ----------
    alpha, gamma, K, beta, Ma, Omega, epsilon : float
        Eqs. (16)–(18).
    viscous_validity : float
        β^{1/2}(α − 1), the gap in boundary-layer thicknesses (§3.2.3).
    viscous_effect, compressible_effect : float
        Rough size of the departure from potential flow of the maximum displacement,
        0.02·(β₂/β)^{1/2} and 0.02·(Ω/Ω₂)² (scaled from the 2 % bounds of §5.4).
    omega_viscous_bound, omega_acoustic_bound : float
        The frequencies ω_i (s⁻¹) where those effects reach 2 % for this R₁, ν, c_f:
        β₂ν/R₁² and Ω₂c_f/R₁.
    model : str or None
        "potential", "viscous" or "acoustic"; None when no model of the paper applies.
    reasons : tuple of str
        The reasoning, one sentence each.
    concerns : tuple of str
        Assumptions that do not hold (also issued as :class:`~fsilib.warnings.ValidityWarning`).
    inputs : dict
        The dimensional inputs (SI units).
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

    def fluid_model(self):
        """The recommended :class:`~fsilib.fluids.base.FluidModel` with these α, γ (β or Ω)."""
        from . import fluids

        if self.model is None:
            raise ValueError("model = None: no fluid model of the paper applies to this case "
                             f"({'; '.join(self.concerns)})")
        if self.model == "potential":
            return fluids.Potential(self.alpha, self.gamma)
        if self.model == "viscous":
            return fluids.Viscous(self.alpha, self.gamma, self.beta)
        return fluids.Acoustic(self.alpha, self.gamma, self.Omega)

    def __str__(self):
        g = lambda x: f"{x:.4g}"
        lines = [
            "fsilib advisor — dimensionless numbers (Eqs. 16–18)",
            f"  alpha = R2/R1 = {g(self.alpha)}    gamma = R1/L = {g(self.gamma)}",
            f"  K = U_i/(R1 omega_i) = {g(self.K)}    beta = R1^2 omega_i/nu = {g(self.beta)}",
            f"  M_a = U_i/c_f = {g(self.Ma)}    Omega = R1 omega_i/c_f = {g(self.Omega)}    "
            f"epsilon = M_a^2/K = {g(self.epsilon)}",
            f"  beta^(1/2)(alpha-1) = {g(self.viscous_validity)} (boundary-layer thicknesses across the gap)",
            f"  estimated departure from potential flow: viscous {_pct(self.viscous_effect)}, "
            f"compressible {_pct(self.compressible_effect)}",
            f"  2 % bounds for this R1, nu, c_f: viscous below omega_i = {g(self.omega_viscous_bound)} 1/s, "
            f"acoustic above omega_i = {g(self.omega_acoustic_bound)} 1/s",
            f"recommended model: {self.model if self.model else 'none of the paper'}",
        ]
        lines += [f"  - {r}" for r in self.reasons]
        if self.concerns:
            lines.append("concerns:")
            lines += [f"  ! {c}" for c in self.concerns]
        lines.append("  (2 % bounds from §5.4 / Fig. 10: alpha = 2, gamma = 0.2, M = 1/8, W = 0.3; "
                     "indicative for other cases)")
        return "\n".join(lines)


def advise(R1, R2, L, nu, c_f, omega_i, U_i=None, displacement=None, margin=10.0, warn=True):
    """Dimensionless numbers and a recommended fluid model for a dimensional case (SI units).

    Parameters
    ----------
    R1, R2 : float
        Radii of the beam and of the outer cylinder (m), 0 < R1 < R2.
    L : float
        Beam length (m), > 0.
    nu : float
        Kinematic viscosity of the fluid (m²/s), > 0.
    c_f : float
        Speed of sound in the fluid (m/s), > 0.
    omega_i : float
        Frequency of the imposed motion (rad/s), > 0.
    U_i : float, optional
        Velocity amplitude of the imposed motion (m/s), > 0.
    displacement : float, optional
        Displacement amplitude (m), > 0, read as U_i/ω_i (the displacement scale of Table 1).
        Give exactly one of ``U_i`` and ``displacement``.
    margin : float
        The factor meant by "≪" (default 10), > 1.
    warn : bool
        Issue a :class:`~fsilib.warnings.ValidityWarning` for each concern (default True).

    Returns
    -------
    Advice
    """
    R1 = check_real("R1", R1, lo=0, lo_open=True, what="beam radius, m")
    R2 = check_real("R2", R2, lo=R1, lo_open=True, what=f"outer radius, m, > R1 = {R1}")
    L = check_real("L", L, lo=0, lo_open=True, what="beam length, m")
    nu = check_real("nu", nu, lo=0, lo_open=True, what="kinematic viscosity, m^2/s")
    c_f = check_real("c_f", c_f, lo=0, lo_open=True, what="speed of sound, m/s")
    omega_i = check_real("omega_i", omega_i, lo=0, lo_open=True, what="imposed frequency, rad/s")
    margin = check_real("margin", margin, lo=1, lo_open=True, what="the factor meant by << and >>")
    if (U_i is None) == (displacement is None):
        raise ValueError(f"U_i = {U_i!r}, displacement = {displacement!r}: give exactly one of U_i "
                         "(velocity amplitude, m/s, > 0) and displacement (amplitude U_i/omega_i, m, > 0)")
    if U_i is None:
        displacement = check_real("displacement", displacement, lo=0, lo_open=True, what="amplitude, m")
        U_i = displacement * omega_i
    else:
        U_i = check_real("U_i", U_i, lo=0, lo_open=True, what="velocity amplitude, m/s")
    R1, R2, L, nu, c_f, omega_i, U_i = (float(v) for v in (R1, R2, L, nu, c_f, omega_i, U_i))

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

    reasons, concerns = [], []
    small = K * margin <= 1
    if small:
        reasons.append(f"K = {K:.3g} << 1: small displacements, advection and boundary motion negligible (§3.2.1)")
    else:
        concerns.append(f"K = {K:.3g} is not << 1 (margin {margin:g}): the imposed displacement is not small "
                        "compared with R1 — advection, moving boundaries and separation are outside every "
                        "model of the paper (§3.2.1, §6)")
    viscous_matters = beta <= BETA_2PERCENT
    compressible_matters = Omega >= OMEGA_2PERCENT
    model = None
    if compressible_matters:
        model = "acoustic"
        reasons.append(f"Omega = {Omega:.3g} >= {OMEGA_2PERCENT:.3g} (omega_i >= {w_ac:.3g} 1/s): compressibility "
                       f"changes the response by {_pct(comp)} > 2 % (§5.4), Omega = O(1) is the acoustic model's "
                       "domain (§3.3, Eq. 33: K = O(M_a))")
        if viscous_matters:
            concerns.append(f"beta = {beta:.3g} <= {BETA_2PERCENT:.3g}: viscous effects ({_pct(visc)}) matter too, "
                            "and the acoustic model assumes beta -> oo; no model of the paper has both")
    elif viscous_matters:
        model = "viscous"
        reasons.append(f"beta = {beta:.3g} <= {BETA_2PERCENT:.3g} (omega_i <= {w_visc:.3g} 1/s): viscous damping "
                       f"changes the response by {_pct(visc)} > 2 % (§5.4); Omega = {Omega:.3g} << 1")
        if V >= margin:
            reasons.append(f"beta^(1/2)(alpha-1) = {V:.3g} >> 1: the boundary layer is thin compared with the "
                           "gap, the viscous model's domain (§3.2.3)")
        else:
            concerns.append(f"beta^(1/2)(alpha-1) = {V:.3g} is not >> 1 (margin {margin:g}): the boundary layer "
                            "fills the gap; the viscous boundary-layer model (§3.2.3) is outside its domain")
    else:
        model = "potential"
        reasons.append(f"beta = {beta:.3g} > {BETA_2PERCENT:.3g} and Omega = {Omega:.3g} < {OMEGA_2PERCENT:.3g}: "
                       f"viscous ({_pct(visc)}) and compressible ({_pct(comp)}) effects below 2 % (§5.4); "
                       "beta -> oo, Omega << 1 is the potential model's domain (§3.2.2, §6)")
    if model in ("potential", "viscous"):
        if epsilon * margin <= 1:
            reasons.append(f"epsilon = M_a^2/K = {epsilon:.3g} << 1: incompressible limit (Eq. 18, §3.2.1)")
        else:
            concerns.append(f"epsilon = M_a^2/K = {epsilon:.3g} is not << 1: the incompressible expansion "
                            "(Eq. 19) does not hold")
    if not small:
        model = None
    if warn:
        for c in concerns:
            warnings.warn(f"advisor: {c}", ValidityWarning, stacklevel=2)
    return Advice(alpha=alpha, gamma=gamma, K=K, beta=beta, Ma=Ma, Omega=Omega, epsilon=epsilon,
                  viscous_validity=V, viscous_effect=visc, compressible_effect=comp,
                  omega_viscous_bound=w_visc, omega_acoustic_bound=w_ac, model=model,
                  reasons=tuple(reasons), concerns=tuple(concerns),
                  inputs=dict(R1=R1, R2=R2, L=L, nu=nu, c_f=c_f, omega_i=omega_i, U_i=U_i))
