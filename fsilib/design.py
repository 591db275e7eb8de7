r"""``python -m fsilib design``: the engineer's answer in SI units, for the four fluid models.

A design spec (TOML) describes a rod in a tube of fluid and a sine-wave shock in SI units::

    [dimensional]                 # numbers in SI, or strings with a unit
    R1 = "1 cm"                   # beam radius
    R2 = "2 cm"                   # outer tube radius
    L = "10 cm"                   # beam length
    E = "200 GPa"                 # elastic modulus
    rho_s = "7800 kg/m^3"         # beam density
    rho_f = "1000 kg/m^3"         # fluid density
    nu = "1e-6 m^2/s"             # kinematic viscosity
    c_f = "1500 m/s"              # speed of sound
    omega_i = "3000 rad/s"        # angular frequency of the shock ("2 kHz" is read as 2 pi x 2000 rad/s)
    # I = "7.85e-9 m^4"           # area moment (default pi R1^4/4, a solid rod)

    [excitation]
    kind = "sine-shock"           # Eq. (63): one period of base acceleration
    peak_acceleration = "50 g0"   # m/s^2, or "50 g0" (standard gravity); or U_i = ... (m/s)

    [numerics]                    # optional
    # N = 6                       # fixed number of beam modes (default: chosen to tol, as `solve`)
    # tol = 1e-3                  # relative tolerance of the automatic N
    # max_modes = 20

:func:`design` converts it (:mod:`fsilib.parameters`: Eqs. 3, 16, 17), asks the advisor which
model applies (§5.4, :mod:`fsilib.advisor`), solves the sine shock for *in vacuo*, potential,
viscous and acoustic flow (Eqs. 63–64), and converts each answer back by Table 1(a): the peak
absolute tip acceleration max|ẍ_a(1, t)| = ratio × a_peak (m/s² and g = 9.80665 m/s²), the peak
relative tip displacement max|x(1, t)| × U_i/ω_i (m), their times t/ω_i (s) and error estimates.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import fluids
from .parameters import STANDARD_GRAVITY, Dimensional, ParameterError, parse_quantity, scales

__all__ = ["DesignSpecError", "DesignResult", "load_design_spec", "design_case", "design"]

TOP_KEYS = ("name", "description", "dimensional", "excitation", "numerics")
#: every field a design needs: the four models together use all of them (I is optional)
REQUIRED = ("R1", "R2", "L", "E", "rho_s", "rho_f", "nu", "c_f", "omega_i")


class DesignSpecError(ValueError):
    """A bad design spec: the message is one line naming the field."""


@dataclass(frozen=True)
class DesignResult:
    """A design answer: the dimensionless numbers, the advice and one SI answer per fluid model."""

    case: Dimensional
    dimensionless: dict
    U_i: float
    peak_acceleration: float
    advice: object
    models: dict = field(default_factory=dict)

    def as_json(self):
        """The JSON object of ``design --json`` (numbers as floats, SI units in the key names)."""
        return {"dimensionless": {k: float(v) for k, v in self.dimensionless.items()},
                "recommended": self.advice.model,
                "reasons": list(self.advice.reasons), "concerns": list(self.advice.concerns),
                "domains": {k: {"inside": ok, "why": why} for k, (ok, why) in self.advice.domains.items()},
                "inputs": {"given": dict(self.case.given), "si": dict(self.case.si),
                           "U_i_m_s": self.U_i, "peak_acceleration_m_s2": self.peak_acceleration,
                           "peak_acceleration_g": self.peak_acceleration / STANDARD_GRAVITY},
                "models": self.models,
                "units": {"max_tip_acceleration_m_s2": "m/s^2", "max_tip_acceleration_g": "g = 9.80665 m/s^2",
                          "max_tip_displacement_m": "m", "time_of_max_tip_acceleration_s": "s",
                          "time_of_max_tip_displacement_s": "s", "dimensionless": "1"}}


def load_design_spec(path):
    """Read a design spec (TOML); DesignSpecError naming the file or the field."""
    import tomllib

    from .parameters import GivenFloat

    try:
        with open(path, "rb") as fh:
            spec = tomllib.load(fh, parse_float=GivenFloat)
    except OSError as exc:
        raise DesignSpecError(f"--spec {str(path)!r}: cannot read the file ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError, RecursionError) as exc:
        raise DesignSpecError(f"--spec {str(path)!r}: invalid TOML: {str(exc).splitlines()[0]}") from None
    return spec


def _table(where, value, keys):
    if not isinstance(value, dict):
        raise DesignSpecError(f"{where} = {value!r} is not a table")
    for k in value:
        if k not in keys:
            raise DesignSpecError(f"{where}.{k} is an unknown key: {where} takes {', '.join(keys)}")
    return value


def _int(where, value, lo, hi):
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise DesignSpecError(f"{where} = {value!r} is out of range: {where} must be an integer >= {lo} and <= {hi}")
    return value


def design_case(spec):
    """Check a design spec dict: (Dimensional, U_i, peak acceleration, numerics dict)."""
    from .validation import MAX_MODES

    _table("spec", spec, TOP_KEYS)
    if "dimensional" not in spec:
        raise DesignSpecError(f"dimensional is missing: a design spec needs [dimensional] with {', '.join(REQUIRED)} "
                              "(SI numbers or strings with a unit)")
    try:
        case = Dimensional.from_mapping(_table("dimensional", spec["dimensional"], REQUIRED + ("I",)), "dimensional")
        case.require(REQUIRED, "a design (the four fluid models)")
    except ParameterError as exc:
        raise DesignSpecError(str(exc)) from None
    ex = _table("excitation", spec.get("excitation", {}), ("kind", "peak_acceleration", "U_i"))
    kind = ex.get("kind", "sine-shock")
    if kind != "sine-shock":
        raise DesignSpecError(f"excitation.kind = {kind!r} is not supported by design: it must be 'sine-shock' (Eq. 63)")
    amplitude = [k for k in ("peak_acceleration", "U_i") if k in ex]
    if len(amplitude) != 1:
        raise DesignSpecError("excitation.peak_acceleration is missing: give the sine shock's peak acceleration "
                              "(m/s^2, e.g. \"50 g0\") or its velocity scale excitation.U_i (m/s), not both")
    try:
        value = parse_quantity(amplitude[0], ex[amplitude[0]], "excitation")[0]
    except ParameterError as exc:
        raise DesignSpecError(str(exc)) from None
    omega = case.si["omega_i"]
    U_i = value if amplitude[0] == "U_i" else 2 * value / omega   # Eq. (63): peak = U_i omega_i / 2
    num = _table("numerics", spec.get("numerics", {}), ("N", "tol", "max_modes"))
    numerics = {}
    if "N" in num:
        numerics["N"] = _int("numerics.N", num["N"], 1, MAX_MODES)
        for k in ("tol", "max_modes"):
            if k in num:
                raise DesignSpecError(f"numerics.{k} applies to the automatic N only: give numerics.N or numerics.{k}")
    if "tol" in num:
        t = num["tol"]
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not 0 < t < 1:
            raise DesignSpecError(f"numerics.tol = {t!r} is out of range: numerics.tol must be > 0 and < 1")
        numerics["tol"] = float(t)
    if "max_modes" in num:
        numerics["max_modes"] = _int("numerics.max_modes", num["max_modes"], 3, MAX_MODES)
    return case, U_i, U_i * omega / 2, numerics


def design(spec, progress=None):
    """The design answer of a spec dict (:func:`load_design_spec`): a :class:`DesignResult`.

    ``progress`` is called with each model's name before it is solved (None: silent).
    """
    import warnings

    from .advisor import advise
    from .convergence import DEFAULT_TOL, N_MAX_DEFAULT, converged_shock
    from .errors import ConvergenceError
    from .responses import solve_shock

    case, U_i, peak, numerics = design_case(spec)
    try:
        numbers = case.dimensionless()
    except ParameterError as exc:
        raise DesignSpecError(str(exc)) from None
    si = case.si
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the concerns are part of the advice, shown with it
        advice = advise(si["R1"], si["R2"], si["L"], si["nu"], si["c_f"], si["omega_i"], U_i=U_i,
                        E=si["E"], rho_s=si["rho_s"], rho_f=si["rho_f"], I=si.get("I"))
    scale = scales(si["omega_i"], U_i)
    models = {}
    for name in fluids.NAMES:
        if progress is not None:
            progress(name)
        fluid = fluids.from_values(name, numbers)
        status = "converged"
        try:
            if "N" in numerics:
                res, status = solve_shock(fluid, numbers["W"], numbers["M"], N=numerics["N"]), "fixed N"
            else:
                res = converged_shock(fluid, numbers["W"], numbers["M"], tol=numerics.get("tol", DEFAULT_TOL),
                                      N_max=numerics.get("max_modes", N_MAX_DEFAULT)).result
        except ConvergenceError as exc:
            res, status = exc.result, f"not converged: {str(exc).splitlines()[0]}"
        models[name] = _si_answer(res, scale, peak, status, advice.domains.get(name))
    return DesignResult(case=case, dimensionless=numbers, U_i=U_i, peak_acceleration=peak, advice=advice,
                        models=models)


def _si_answer(res, scale, peak, status, domain):
    """One model's answer in SI (Table 1(a)): acceleration ratio × peak, displacement × U_i/ω_i, t/ω_i."""
    err = res.error_estimate
    acc = float(res.max_tip_acceleration_ratio) * peak
    out = {
        "max_tip_acceleration_m_s2": acc,
        "max_tip_acceleration_g": acc / STANDARD_GRAVITY,
        "max_tip_displacement_m": float(res.max_tip_displacement) * scale["displacement_m"],
        "time_of_max_tip_acceleration_s": float(res.time_of_max_acceleration) * scale["time_s"],
        "time_of_max_tip_displacement_s": float(res.time_of_max_displacement) * scale["time_s"],
        "error_estimate": {"max_tip_acceleration_m_s2": float(err["max_tip_acceleration_ratio"]) * peak,
                           "max_tip_displacement_m": float(err["max_tip_displacement"]) * scale["displacement_m"]},
        "dimensionless": {"max_tip_acceleration_ratio": float(res.max_tip_acceleration_ratio),
                          "max_tip_displacement": float(res.max_tip_displacement),
                          "time_of_max_tip_acceleration": float(res.time_of_max_acceleration),
                          "time_of_max_tip_displacement": float(res.time_of_max_displacement),
                          "t_max": float(res.t_max)},
        "modes": res.modes, "method": res.method, "status": status,
    }
    if domain is not None:
        out["inside_domain"], out["domain"] = domain
    return out


def format_table(result):
    """The human output of ``design``: the numbers, the advice and an aligned table with units."""
    g = lambda x: f"{x:.6g}"
    lines = ["dimensionless numbers (Eqs. 3, 16, 17):",
             "  " + "   ".join(f"{k} = {g(v)}" for k, v in result.dimensionless.items()),
             f"shock: peak acceleration {g(result.peak_acceleration)} m/s^2 "
             f"({g(result.peak_acceleration / STANDARD_GRAVITY)} g), omega_i = {g(result.case.si['omega_i'])} rad/s, "
             f"U_i = {g(result.U_i)} m/s",
             f"recommended model: {result.advice.model or 'none (no model of the paper contains this case)'}"]
    lines += [f"  - {r}" for r in result.advice.reasons]
    lines += [f"  ! {c}" for c in result.advice.concerns]
    head = ("model", "peak tip acc. (m/s^2)", "(g)", "at (s)", "peak tip disp. (mm)", "at (s)", "rel. error est.",
            "N", "in domain")
    rows = []
    for name, m in result.models.items():
        e = m["error_estimate"]
        rel = max(e["max_tip_acceleration_m_s2"] / m["max_tip_acceleration_m_s2"],
                  e["max_tip_displacement_m"] / m["max_tip_displacement_m"])
        rows.append((name, g(m["max_tip_acceleration_m_s2"]), g(m["max_tip_acceleration_g"]),
                     g(m["time_of_max_tip_acceleration_s"]), g(m["max_tip_displacement_m"] * 1e3),
                     g(m["time_of_max_tip_displacement_s"]), f"{rel:.1e}", str(m["modes"]),
                     {True: "yes", False: "no", None: "-"}[m.get("inside_domain")]
                     + ("" if m["status"] in ("converged", "fixed N") else " (N not converged)")))
    widths = [max(len(r[i]) for r in rows + [head]) for i in range(len(head))]
    fmt = lambda r: "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths)))
    lines += ["", fmt(head), fmt(tuple("-" * w for w in widths))] + [fmt(r) for r in rows]
    return "\n".join(lines)


def add_parser(sub):
    """Register the ``design`` subcommand on an argparse subparsers object."""
    p = sub.add_parser("design", help="the engineer's answer: SI inputs, the recommended model, SI peaks of all four")
    p.add_argument("--spec", required=True, help="TOML design spec: [dimensional], [excitation], optional [numerics]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)
    return p


def run(args):
    """The ``design`` subcommand: prints the table (or JSON); a bad spec raises DesignSpecError (exit 2)."""
    import json
    import sys

    spec = load_design_spec(args.spec)
    progress = None if args.json else (lambda name: print(f"solving: {name}", file=sys.stderr, flush=True))
    result = design(spec, progress=progress)
    if args.json:
        print(json.dumps(result.as_json()))
    else:
        print(format_table(result))
    if not all(math.isfinite(m["max_tip_displacement_m"]) for m in result.models.values()):
        raise DesignSpecError("design: a model returned a non-finite value")
