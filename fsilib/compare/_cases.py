"""The solver-validation catalogue (SI) of ``python -m fsilib compare``, merged into
:data:`fsilib.reference.CASES`; re-exported by :mod:`fsilib.compare`."""
from __future__ import annotations

_ROD = {"R1": 0.01, "R2": 0.02, "L": 0.05, "E": 2.0e11, "rho_s": 8000.0, "rho_f": 1000.0, "omega_i": 1.0e4}
_SHOCK = {"kind": "sine-shock", "peak_acceleration": 1000.0}
_UNITS = {"R1": "m", "R2": "m", "L": "m", "E": "Pa", "rho_s": "kg/m^3", "rho_f": "kg/m^3", "nu": "m^2/s", "c_f": "m/s",
          "omega_i": "rad/s"}


def _si_text(dim):
    """The SI definition written out: every field with its unit, and the shock's peak acceleration."""
    return ", ".join(f"{k} = {dim[k]:g} {u}" for k, u in _UNITS.items() if k in dim) + \
        f", peak base acceleration {_SHOCK['peak_acceleration']:g} m/s^2"


def _validation_case(name, fluid, extra, fluid_text, difficulty, t_max=20.0, points=2001, N=6):
    from ..parameters import NEEDS

    dim = dict(_ROD, **extra)
    if "R2" not in NEEDS[fluid]:  # no fluid, no tube
        dim.pop("R2")
    return name, {"name": name, "fluid": fluid, "dimensional": dim, "excitation": dict(_SHOCK),
                  "description": f"Solver validation, {fluid}. SI: {_si_text(dim)}. A steel rod clamped at the base, "
                                 f"sine shock of Eq. 63 (U_i = 2 a_peak/omega_i); {fluid_text}; window 0 <= t <= {t_max:g} "
                                 f"({t_max / _ROD['omega_i']:g} s), N = {N}. Difficulty: {difficulty}",
                  "time": {"t_max": t_max, "points": points},
                  "outputs": {"tip_displacement": True, "tip_acceleration": True},
                  "numerics": {"N": N, "precision": "double", "method": "auto"}}


#: solver-validation cases in SI (TOML schema of fsilib.reference), one per fluid model
VALIDATION_CASES = dict([
    _validation_case("validation-vacuo", "vacuo", {},
                     "no fluid (rho_f enters only M, which multiplies zero kernels)",
                     "none from the fluid: the jerk of the shock jumps at t = 0 and 2 pi, and the absolute tip "
                     "acceleration converges slowly with the number of beam modes"),
    _validation_case("validation-potential", "potential", {},
                     "inviscid incompressible fluid filling the annulus between the rod and a rigid tube of radius R2, "
                     "closed by rigid planes at z = 0 and z = L (no flux); tube and planes move with the base",
                     "added-mass coupling: the 3D added mass (below the 2D strip value rho_f pi R1^2 (alpha^2+1)/(alpha^2-1) "
                     "near the free end) couples the modes and lowers the first frequency"),
    _validation_case("validation-viscous-beta1000", "viscous", {"nu": 1.0e-3},
                     "viscous incompressible fluid (beta = 1000), annulus as for potential "
                     "flow, a laminar boundary layer on the rod (Eqs. 55-56)",
                     "boundary-layer memory: the viscous force is a convolution with a 1/sqrt(t) kernel (Eqs. 54-56), "
                     "so damping and added mass depend on the whole past (a time stepper needs the history term); the "
                     "paper's kernels have no layer on the outer wall (a no-slip tube adds damping: 1.5x at alpha = 2 "
                     "for the exact 2-D annulus, fsilib.fluids.viscous), a modelling difference, not reference error"),
    _validation_case("validation-acoustic-Omega1", "acoustic", {"c_f": 100.0},
                     "compressible inviscid fluid (c_f of a bubbly liquid; Omega = 1), "
                     "annulus as for potential flow; round trip rod-tube-rod 2 Omega (alpha - 1) = 2 (2e-4 s), six times inside the window",
                     "wave fronts: pressure waves radiate from the rod and reflect from the outer wall every 2e-4 s, "
                     "so the tip acceleration has fronts (kinks): mesh and time step must resolve them (c_f dt within a fluid cell)",
                     t_max=12.0, points=1201, N=4),
])
