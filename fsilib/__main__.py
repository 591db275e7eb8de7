"""Command line: ``python -m fsilib {solve,design,response,kernel,sweep,reproduce,reference,compare} ...``.

Every command validates its arguments; a bad argument ends with exit code 2 and one line on stderr
naming the argument and its valid range (never a traceback). ``--json`` prints one JSON object on
stdout; without it the same content is printed as a table of name, value and unit.

Physics parameters have no defaults. ``--alpha`` and ``--gamma`` are required for ``--fluid``
potential, viscous and acoustic, ``--beta`` for viscous, ``--Omega`` for acoustic, ``--M`` for
solve, response and sweep. An option of another model (``--beta`` or ``--Omega`` where the
model has none) is refused. With ``--fluid vacuo`` the geometry and density (``--alpha``,
``--gamma``, ``--M``) are accepted but have no effect; the output lists them under ``not_used``.

Numbers. Every numeric physics option (``--W --M --alpha --gamma --beta --Omega --t-max --t``,
sweep's ``--from --to``) is read as a decimal string. In double precision it is converted with
``float``; with ``--digits D`` it is converted exactly, as ``mpmath.mpf`` of the text at
:data:`EXACT_DPS` digits (more than any working precision fsilib accepts, so the library rounds
it to its own), never through a float. Results are then printed as strings carrying D digits. The
JSON ``parameters`` echo each parameter as the string given (null when not given), so that a run
can be repeated exactly.

Error estimates and units. ``solve`` reports ``error_estimate`` per maximum and, for the Laplace
inversions (viscous, acoustic), their frequency coverage ``max_frequency`` (null for the exact
modal solution); ``response`` and ``kernel`` one ``error_estimate`` per time, ``sweep`` one
``error_estimates`` per value. Every JSON object carries ``units``: each quantity is dimensionless,
and its unit in the paper's normalisation (Table 1a: time 1/omega_i, displacement U_i/omega_i,
acceleration U_i omega_i) is named.

The acoustic model at ``--digits``: its inversion's accuracy is set by the frequency coverage,
not the digits, and a high-precision acoustic solve costs very long; ``response`` refuses it
unless ``--allow-slow`` is given (see :data:`ACOUSTIC_DIGITS_REFUSAL`), and ``solve`` refuses it.
The viscous model at ``--digits`` is solved (seconds at N = 2, 20 digits).

``solve`` chooses the number of beam modes N itself unless ``--modes N`` fixes it: modes are added
(:func:`fsilib.convergence.converged_shock`) until both design quantities change by less than
``--tol`` (relative, default :data:`DEFAULT_TOL`) for two consecutive increments and the solution's
error estimate is below ``--tol``, up to ``--max-modes`` (default 20); the JSON then carries the
chosen N in ``modes`` and the history in ``convergence``. ``response``, ``kernel`` and ``sweep``
keep a fixed N (``--modes``, default 6).

Exit codes: 0 success; 1 ``reference --from-sidecar`` found a data file that differs; 2 a bad
argument (one line on stderr); 3 a requested tolerance was not reached (``ConvergenceError``: one
line on stderr saying what was reached, nothing on stdout).
"""
from __future__ import annotations

import argparse
import json
import re
import sys

__all__ = ["main", "build_parser"]

from . import fluids as _fluids  # noqa: E402  (the registry of fluid models)
from .fluids import NAMES as FLUIDS  # noqa: E402
#: the fluid parameters of each model (Eqs. 16-17; the registry fsilib.fluids.PARAMETERS); the others are refused
from .fluids import PARAMETERS as FLUID_PARAMETERS  # noqa: E402
#: accepted with --fluid vacuo although the beam in vacuo does not depend on them (reported as not_used)
VACUO_IGNORED = _fluids.InVacuo.ignored_parameters
#: what each physics option is and its valid range (help texts and error messages)
PARAMETER_TEXT = {
    "W": "dimensionless frequency (Eq. 3), > 0",
    "M": "density ratio rho_f/rho_s (Eq. 3), >= 0",
    "alpha": "confinement ratio R2/R1 (Eq. 16), > 1",
    "gamma": "aspect ratio R1/L (Eq. 16), > 0",
    "beta": "Stokes number R1^2 omega_i/nu (Eq. 16; viscous model), > 0",
    "Omega": "compressibility number R1 omega_i/c_f (Eq. 17; acoustic model), > 0",
}
#: default relative tolerance of solve's (and design's) automatic N
from .convergence import DEFAULT_TOL  # noqa: E402
#: exit code of a tolerance that was not reached (ConvergenceError)
EXIT_NOT_CONVERGED = 3
#: digits at which a decimal option is converted with --digits: above validation.MAX_DIGITS (1000),
#: so that the text, not a rounding of it, reaches the library's own precision
EXACT_DPS = 1020
#: why an acoustic solve/response at --digits is refused (response: without --allow-slow). Measured
#: (2 shared cores, --W 0.3 --M 0.125 --alpha 2 --gamma 0.2 --Omega 1 --modes 3 --digits 20): solve
#: did not finish in 5 minutes (killed: 277 s CPU, 1.4 GB resident; a 30-digit solve ran > 20
#: minutes, 3.6 GB); response --n 1 --t 1,5 took 18 s with error estimates 3.1e-8 and 2.1e-5; kernel
#: took 3.6 s (c_i, 2 times) and 7.8 s (C, m = n = 2, 1 time). The 2e-8 and the coverage^-5 are
#: README's acoustic coverage study (W = 0.3, N = 3, 20 digits)
ACOUSTIC_DIGITS_REFUSAL = (
    "--digits {digits} with --fluid acoustic is refused: the acoustic inversion's accuracy is limited by its "
    "frequency coverage, not by the digits (about 2e-8 relative at the default coverage, falling like "
    "coverage^-5 for the tip displacement), {cost}; run it in double precision and read error_estimate, or use "
    "kernel --digits (seconds){tail}")
ACOUSTIC_DIGITS_COST = {
    "solve": "and a {digits}-digit acoustic solve takes very long (N = 3 at 20 digits did not finish in 5 minutes)",
    "response": "so a {digits}-digit acoustic response does not carry {digits} correct digits, and costs very long "
                "for more than a few times (N = 3, 20 digits, t = 1, 5: error estimates 3e-8 and 2e-5, 18 s)",
}
# units of the outputs (dimensionless; the unit in the paper's normalisation, Table 1a)
T_UNIT = "dimensionless (unit 1/omega_i, Table 1a)"
X_UNIT = "dimensionless (unit U_i/omega_i, Table 1a)"
A_UNIT = "dimensionless (unit U_i*omega_i, Table 1a)"
RATIO_UNIT = "dimensionless (ratio to the imposed peak 1/2 of Eq. 63; accelerations in unit U_i*omega_i, Table 1a)"
FREQ_UNIT = "dimensionless (unit omega_i, Table 1a)"
H_UNIT = "dimensionless (unit 1/omega_i, Table 1a: x_n per unit imposed acceleration and time, Eq. 42)"
KERNEL_UNIT = "dimensionless (fluid response function, Eqs. 47, 54-56, 62, in the normalisation of Table 1a)"
ERROR_UNIT = "absolute, in the unit of the quantity it estimates"
PARAMETER_UNITS = {"W": "dimensionless (Eq. 3)", "M": "dimensionless (Eq. 3)", "alpha": "dimensionless (Eq. 16)",
                   "gamma": "dimensionless (Eq. 16)", "beta": "dimensionless (Eq. 16)",
                   "Omega": "dimensionless (Eq. 17)", "t_max": T_UNIT}
SHOCK_UNITS = {"max_tip_displacement": X_UNIT, "time_of_max_tip_displacement": T_UNIT,
               "max_tip_acceleration_ratio": RATIO_UNIT, "time_of_max_tip_acceleration": T_UNIT}
#: units of a record's design quantities (sweep --excitation)
RECORD_UNITS = {"max_tip_displacement": X_UNIT,
                "max_tip_acceleration_ratio": "dimensionless (ratio to the record's peak max|x_i''|, over "
                                              "0 <= t <= t_K + 3 (2 pi/omega_1))"}
#: columns of solve --history (the reference data's naming: <quantity>_dimensionless)
HISTORY_COLUMNS = {"t_dimensionless": T_UNIT, "tip_displacement_dimensionless": X_UNIT,
                   "tip_absolute_acceleration_dimensionless": A_UNIT,
                   "tip_displacement_error_estimate_dimensionless": X_UNIT,
                   "tip_absolute_acceleration_error_estimate_dimensionless": A_UNIT}
#: points of the solve --history grid over [0, t_max]
HISTORY_POINTS = 2001


class UsageError(Exception):
    """A bad command-line argument (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no usage dump
        raise UsageError(f"{self.prog}: {message}")


# a decimal number as typed (nan and inf pass here so that validation names them with the range)
_DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|[+-]?(nan|inf|infinity)", re.IGNORECASE)


def _decimal(option, text):
    """An argparse type: the decimal string itself, validated (converted later, see _value)."""

    def parse(value):
        if not _DECIMAL.fullmatch(value.strip()):
            raise UsageError(f"{option} = {value!r} is not a decimal number: {option} must be {text}")
        return value.strip()

    parse.__name__ = "decimal"
    return parse


def _decimal_list(option, text):
    """An argparse type: comma-separated decimal strings (empty items skipped), validated."""

    def parse(value):
        items = [x.strip() for x in value.split(",") if x.strip()]
        if not all(_DECIMAL.fullmatch(x) for x in items):
            raise UsageError(f"{option} = {value!r} is not a comma-separated list of decimal numbers: "
                             f"{option} must be {text}")
        return items

    parse.__name__ = "decimal list"
    return parse


def _value(text, digits):
    """The number of a decimal option: float(text) in double precision, exact at --digits (EXACT_DPS)."""
    if text is None:
        return None
    if digits is None:
        return float(text)
    import mpmath

    with mpmath.workdps(EXACT_DPS):
        return mpmath.mpf(text)


def _values(texts, digits, option):
    """A decimal list as numbers, validated as times (finite, >= 0) on its float values first."""
    import numpy as np

    from .validation import check_times

    check_times(option.lstrip("-"), np.array([float(x) for x in texts]))
    if digits is None:
        return [float(x) for x in texts]
    return np.array([_value(x, digits) for x in texts], dtype=object)


def _number(x, digits):
    """JSON value: a float in double precision, a string carrying all the digits at high precision."""
    import mpmath

    if digits is None:
        return float(x)
    with mpmath.workdps(digits):  # mpf() rounds to the current precision: outside, to 53 bits
        return mpmath.nstr(mpmath.mpf(x), digits, min_fixed=-3, max_fixed=3)


def _prepare(args, swept=None):
    """Checks the model's parameters (required, refused, not used) before any computation.

    ``swept``: a parameter swept by sweep (not required, and refused as a fixed option).
    Returns the names given but not used (in vacuo: alpha, gamma, M).
    """
    from .validation import check_digits

    if getattr(args, "digits", None) is not None:
        check_digits(args.digits)
    name = args.fluid
    own = FLUID_PARAMETERS[name]
    for p in ("beta", "Omega"):
        if getattr(args, p) is not None and p not in own:
            model = " or ".join(n for n in FLUIDS if p in FLUID_PARAMETERS[n])
            raise UsageError(f"--{p} = {getattr(args, p)} is not a parameter of --fluid {name}: --{p} is the "
                             f"{PARAMETER_TEXT[p]}, for --fluid {model} only; omit it")
        if p == swept and getattr(args, p) is not None:
            raise UsageError(f"--{p} is the swept parameter: give --from/--to instead of --{p}")
    if getattr(args, "closure", None) is not None and "closure" not in _fluids.OPTIONS[name]:
        model = " or ".join(n for n in FLUIDS if "closure" in _fluids.OPTIONS[n])
        raise UsageError(f"--closure = {args.closure} is an option of --fluid {model} only (the closure of its history "
                         f"term), not of --fluid {name}; omit it")
    missing = [p for p in own if getattr(args, p) is None and p != swept]
    if missing:
        opts = (", ".join(f"--{p}" for p in missing[:-1]) + " and " if len(missing) > 1 else "") + f"--{missing[-1]}"
        what = "; ".join(f"--{p}: {PARAMETER_TEXT[p]}" for p in missing)
        raise UsageError(f"{opts} {'is' if len(missing) == 1 else 'are'} required for --fluid {name} ({what})")
    return [p for p in _fluids.REGISTRY[name].ignored_parameters if getattr(args, p, None) is not None]


def _refuse_slow_acoustic(args, command):
    """response: refused unless --allow-slow; solve: always (its maxima search draws many inversions)."""
    if _fluids.REGISTRY[args.fluid].slow_at_digits and args.digits is not None and not getattr(args, "allow_slow", False):
        tail = ", or give --allow-slow to run it anyway" if command == "response" else \
            "; --allow-slow is for response (a few times), not for solve's maxima search"
        cost = ACOUSTIC_DIGITS_COST[command].format(digits=args.digits)
        raise UsageError(ACOUSTIC_DIGITS_REFUSAL.format(digits=args.digits, cost=cost, tail=tail))


def _fluid(args, N=None):
    """The fluid model of the options, its parameters exact at --digits.

    At --digits the model is first checked with double-precision parameters for ``N`` beam modes (the
    largest N the command uses; an N out of range is left to the library's own message):
    validation.check_fluid formats alpha - 1 with a float format when it refuses a geometry, which
    fails (TypeError) on mpf parameters.
    """
    from .validation import MAX_MODES, check_fluid

    if args.digits is not None and N is not None and 1 <= N <= MAX_MODES and FLUID_PARAMETERS[args.fluid]:
        check_fluid(_fluid_model(args, None), N, args.digits)
    return _fluid_model(args, args.digits)


def _fluid_model(args, digits):
    name = args.fluid
    return _fluids.from_values(name, {k: _value(getattr(args, k), digits) for k in FLUID_PARAMETERS[name]}
                               | {k: getattr(args, k, None) for k in _fluids.OPTIONS[name]})


def _parameters(args, names=("W", "M", "alpha", "gamma", "beta", "Omega")):
    """The physics parameters as the strings given (null when not given): the exact inputs."""
    return {k: getattr(args, k, None) for k in names}


def _common_output(args, not_used):
    out = {"not_used": not_used, "parameters": _parameters(args)}
    for k, default in _fluids.REGISTRY[args.fluid].option_defaults().items():  # e.g. the viscous closure
        out[k] = getattr(args, k, None) or default
    return out


def _fluid_help():
    """The --fluid help from the registry: each model with the parameters it needs."""
    def one(name):
        need = FLUID_PARAMETERS[name]
        return name + (f" (needs {', '.join('--' + k for k in need)})" if need else "")
    names = [one(n) for n in FLUIDS]
    return "fluid model: " + ", ".join(names[:-1]) + " or " + names[-1]


def _model_arguments(p, with_W=True, auto_modes=False):
    p.add_argument("--fluid", required=True, choices=FLUIDS, help=_fluid_help())
    if with_W:
        p.add_argument("--W", type=_decimal("--W", "> 0"), required=True, help=PARAMETER_TEXT["W"])
        p.add_argument("--M", type=_decimal("--M", ">= 0"), required=True,
                       help=PARAMETER_TEXT["M"] + " (no effect with --fluid vacuo)")
    _fluid_arguments(p)
    if auto_modes:
        p.add_argument("--modes", type=int, default=None,
                       help="fixed number of beam modes N (default: N chosen to --tol by adding modes)")
        p.add_argument("--tol", type=float, default=None,
                       help=f"relative tolerance of the automatic N (default {DEFAULT_TOL:g}): both maxima change by "
                            "less for two added modes, and their error estimates are below it")
        p.add_argument("--max-modes", dest="max_modes", type=int, default=None,
                       help="largest N tried by the automatic N (default 20); not reached: exit 3")
    else:
        p.add_argument("--modes", type=int, default=6, help="number of beam modes N (default 6)")
    p.add_argument("--fluid-modes", type=int, default=None, help="vertical fluid modes Q (default: automatic)")
    _digits_arguments(p)


def _fluid_arguments(p):
    for name in ("alpha", "gamma"):
        p.add_argument(f"--{name}", type=_decimal(f"--{name}", PARAMETER_TEXT[name].rsplit(", ", 1)[1]), default=None,
                       help=PARAMETER_TEXT[name] + "; required for " + ", ".join(n for n in FLUIDS if name in FLUID_PARAMETERS[n])
                       + " (no effect in vacuo)")
    for name in ("beta", "Omega"):
        p.add_argument(f"--{name}", type=_decimal(f"--{name}", "> 0"), default=None, help=PARAMETER_TEXT[name])
    p.add_argument("--closure", choices=("paper", "two-wall"), default=None,
                   help="viscous model only: the history term of Eqs. (55)-(56) as published (paper, the default) or "
                        "with both walls' boundary layers (two-wall: 1.5x the paper's at alpha = 2)")


def _digits_arguments(p):
    from .validation import MAX_DIGITS, MIN_DIGITS

    p.add_argument("--digits", type=int, default=None,
                   help=f"compute with mpmath at this many digits ({MIN_DIGITS}..{MAX_DIGITS}; default: double precision); "
                        "numeric options are then taken exactly from their decimal text")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")


def _allow_slow_argument(p):
    p.add_argument("--allow-slow", dest="allow_slow", action="store_true",
                   help="run an acoustic computation at --digits although it takes very long (refused otherwise)")


def _cmd_solve(args):
    from .convergence import N_MAX_DEFAULT, converged_shock
    from .responses import solve_shock

    not_used = _prepare(args)
    _refuse_slow_acoustic(args, "solve")
    if args.modes is not None:
        for opt, value in (("--tol", args.tol), ("--max-modes", args.max_modes)):
            if value is not None:
                raise UsageError(f"{opt} = {value} applies to the automatic N only: give --modes or {opt}, not both")
    d = args.digits
    fluid = _fluid(args, args.modes or args.max_modes or N_MAX_DEFAULT)
    W, M, t_max = _value(args.W, d), _value(args.M, d), _value(args.t_max, d)
    convergence = None
    if args.modes is not None:
        res = solve_shock(fluid, W, M, N=args.modes, t_max=t_max, digits=d, Q=args.fluid_modes)
    else:
        from .validation import MAX_MODES, check_int, check_real

        tol = check_real("--tol", DEFAULT_TOL if args.tol is None else args.tol, lo=0, hi=1, lo_open=True, hi_open=True,
                         what="relative tolerance of the automatic N")
        N_max = check_int("--max-modes", N_MAX_DEFAULT if args.max_modes is None else args.max_modes, lo=3, hi=MAX_MODES,
                          what="largest N of the automatic N")
        conv = converged_shock(fluid, W, M, tol=tol, N_max=N_max, digits=d, Q=args.fluid_modes, t_max=t_max)
        res = conv.result
        convergence = {"tol": conv.tol, "max_modes": N_max, "quantities": list(conv.quantities),
                       "criterion": "relative change below tol for 2 consecutive added modes, and relative error "
                                    "estimate below tol (fsilib.convergence.converged_shock)",
                       "last_change": {k: float(v) for k, v in conv.last_change.items()},
                       "history": conv.history}
    max_frequency = res.settings.get("max_frequency") if res.method != "modal" else None
    out = {
        "fluid": args.fluid,
        "max_tip_displacement": _number(res.max_tip_displacement, d),
        "time_of_max_tip_displacement": _number(res.time_of_max_displacement, d),
        "max_tip_acceleration_ratio": _number(res.max_tip_acceleration_ratio, d),
        "time_of_max_tip_acceleration": _number(res.time_of_max_acceleration, d),
        "t_max": _number(res.t_max, d),
        "modes": res.modes,
        "fluid_modes": res.fluid_modes,
        "method": res.method,
        "max_frequency": None if max_frequency is None else float(max_frequency),
        "digits": d,
        "error_estimate": {k: float(v) for k, v in res.error_estimate.items()},
        "convergence": convergence,
        **_common_output(args, not_used),
    }
    units = {**SHOCK_UNITS, **PARAMETER_UNITS, "max_frequency": FREQ_UNIT, "error_estimate": ERROR_UNIT,
             "convergence.tol": "relative", "convergence.last_change": "relative change (dimensionless)"}
    if args.history:
        out["history"] = {"file": args.history, "points": HISTORY_POINTS, "columns": dict(HISTORY_COLUMNS),
                          "precision": "double"}
        _write_history(args, fluid, res)
    out["units"] = units
    _emit(out, args.json)


def _write_history(args, fluid, res):
    """The tip history of the result (its N, window and inversion coverage) on HISTORY_POINTS times,
    in double precision, with the error estimate of each value; written atomically."""
    import os

    import numpy as np

    from ._io import atomic_write

    from .responses import tip_history

    t = np.linspace(0.0, float(res.t_max), HISTORY_POINTS)
    h = tip_history(fluid, res.modes, float(args.W), float(args.M), t, float(res.t_max), Q=args.fluid_modes,
                    method=res.method, max_frequency=res.settings.get("max_frequency") if res.method != "modal" else None)
    columns = [t, h["tip_displacement"], h["tip_absolute_acceleration"], h["tip_displacement_error_estimate"],
               h["tip_absolute_acceleration_error_estimate"]]

    def write(tmp):
        with open(tmp, "w") as fh:
            fh.write(",".join(HISTORY_COLUMNS) + "\n")
            for row in zip(*columns):
                fh.write(",".join(repr(float(v)) for v in row) + "\n")

    atomic_write(os.path.abspath(args.history), write)


def _cmd_response(args):
    from .responses import response_functions_estimated

    not_used = _prepare(args)
    _refuse_slow_acoustic(args, "response")
    d = args.digits
    t = _values(args.t, d, "--t")
    n = args.n
    if not 1 <= n <= args.modes:
        raise UsageError(f"--n = {n} is out of range: --n must be between 1 and --modes = {args.modes}")
    import numpy as np

    H, err = response_functions_estimated(_fluid(args, args.modes), _value(args.W, d), _value(args.M, d),
                                          t if d is not None else np.array(t), N=args.modes, digits=d,
                                          Q=args.fluid_modes)
    out = {"fluid": args.fluid, "n": n, "t": t if d is None else list(args.t),
           "H": [_number(v, d) for v in H[:, n - 1]],
           "error_estimate": [float(e) for e in np.asarray(err)[:, n - 1]], "modes": args.modes, "digits": d,
           **_common_output(args, not_used),
           "units": dict(t=T_UNIT, H=H_UNIT, error_estimate=ERROR_UNIT, **PARAMETER_UNITS)}
    _emit(out, args.json)


def _cmd_kernel(args):
    from .kernels import fluid_kernel

    not_used = _prepare(args)
    d = args.digits
    if not args.t:
        raise UsageError("--t is empty: give comma-separated times >= 0")
    t = _values(args.t, d, "--t")
    if args.name == "C" and (args.m is None or args.n is None):
        raise UsageError("--name C needs --m and --n (beam mode numbers >= 1)")
    if args.name == "C_i" and args.n is None:
        raise UsageError("--name C_i needs --n (beam mode number >= 1)")
    k = fluid_kernel(_fluid(args, max(args.m or 1, args.n or 1)), args.name, list(t), m=args.m, n=args.n, Q=args.fluid_modes, digits=d)
    out = {"fluid": args.fluid, "t": t if d is None else list(args.t),
           args.name: [_number(v, d) for v in k.regular], "delta_coefficient": float(k.delta),
           "error_estimate": [float(e) for e in k.error_estimate], "method": k.method, "digits": d,
           "not_used": not_used, "parameters": _parameters(args, ("alpha", "gamma", "beta", "Omega")),
           "units": dict({"t": T_UNIT, args.name: KERNEL_UNIT, "delta_coefficient": KERNEL_UNIT,
                          "error_estimate": ERROR_UNIT}, **PARAMETER_UNITS)}
    _emit(out, args.json)


#: the SI inputs of each model's sweep of an SI record (the fluid numbers follow from them and the record)
SI_FLUID_INPUTS = {"vacuo": (), "potential": (), "viscous": ("R1", "nu"), "acoustic": ("R1", "c_f")}


def _si_record_checks(args):
    """sweep --excitation-units SI: --param natural_frequency, --R1 with --nu / --c-f as the model needs,
    and no --beta / --Omega (they follow from the record's time scale)."""
    if args.excitation is None:
        raise UsageError("--excitation-units SI needs --excitation FILE.csv (t in s, x_i'' in m/s^2)")
    if args.param != "natural_frequency":
        raise UsageError(f"--param {args.param} with --excitation-units SI: sweep --param natural_frequency (the "
                         "beam's first natural frequency, in --frequency-unit)")
    for p in ("beta", "Omega"):
        if getattr(args, p) is not None:
            raise UsageError(f"--{p} = {getattr(args, p)} with --excitation-units SI: the fluid number follows from "
                             "--R1, --nu or --c-f and the record's time scale; omit it")
    need = SI_FLUID_INPUTS[args.fluid]
    for p in ("R1", "nu", "c_f"):
        opt = "--" + p.replace("_", "-")
        if p in need and getattr(args, p) is None:
            raise UsageError(f"{opt} is required for --fluid {args.fluid} with --excitation-units SI "
                             f"({', '.join('--' + q.replace('_', '-') for q in need)})")
        if p not in need and getattr(args, p) is not None:
            raise UsageError(f"{opt} = {getattr(args, p)} is not an input of --fluid {args.fluid}; omit it")


def _cmd_sweep_si(args, values, not_used):
    from .records import read_record
    from .spectra import dimensional_spectrum

    record = read_record(args.excitation, name=f"--excitation {args.excitation}")
    curve = dimensional_spectrum(args.fluid, record, values, unit=args.frequency_unit, M=float(args.M),
                                 alpha=_value(args.alpha, None), gamma=_value(args.gamma, None),
                                 R1=_value(args.R1, None), nu=_value(args.nu, None), c_f=_value(args.c_f, None),
                                 N=args.modes, quantity=args.quantity, closure=args.closure)
    unit = "m" if args.quantity == "max_tip_displacement" else "m/s^2"
    params = _parameters(args)
    params.update({"from": args.start, "to": args.stop, "R1": args.R1, "nu": args.nu, "c_f": args.c_f})
    si = {"values": args.frequency_unit, "results": unit, "error_estimates": unit, "interpolation_estimates": unit,
          "from": args.frequency_unit, "to": args.frequency_unit, "R1": "m", "nu": "m^2/s", "c_f": "m/s",
          "W_values": PARAMETER_UNITS["W"], "excitation": "CSV of t (s), x_i''(t) (m/s^2), piecewise linear "
          "between samples, zero after the last"}
    return {"fluid": args.fluid, "param": args.param, "values": [float(v) for v in values], "quantity": args.quantity,
            "results_name": curve.name,
            "results": [float(v) for v in curve.values],
            "error_estimates": [float(e) for e in curve.coords["error_estimate"].values],
            "modes": args.modes, "attrs": {k: str(v) for k, v in curve.attrs.items()}, "not_used": not_used,
            "parameters": params, "excitation": args.excitation,
            "interpolation_estimates": [float(e) for e in curve.coords["interpolation_estimate"].values],
            "W_values": [float(w) for w in curve.coords["W"].values], "units": dict(PARAMETER_UNITS, **si)}, curve


def _cmd_sweep(args):
    import numpy as np

    from .sweeps import sweep

    si = args.excitation_units == "SI"
    if si:
        _si_record_checks(args)
    elif args.param == "natural_frequency" or any(getattr(args, p) is not None for p in ("R1", "nu", "c_f")):
        raise UsageError("--param natural_frequency, --R1, --nu and --c-f are for an SI record: give "
                         "--excitation FILE.csv --excitation-units SI")

    if not 1 <= args.points <= 10**5:
        raise UsageError(f"--points = {args.points} is out of range: --points must be between 1 and 100000")
    for opt, value in (("--digits", args.digits), ("--fluid-modes", args.fluid_modes)):
        if value is not None:
            raise UsageError(f"{opt} = {value} is not supported by sweep (double precision, automatic Q): omit it")
    if args.param == "W" and args.W is not None:
        raise UsageError("--W is the swept parameter: give --from/--to instead of --W")
    if args.param == "natural_frequency" and args.W is not None:
        raise UsageError("--W with --param natural_frequency: the natural frequency sets W; omit --W")
    if args.param not in ("W", "natural_frequency") and args.W is None:
        raise UsageError(f"--W is required when sweeping --param {args.param}")
    not_used = _prepare(args, swept={"viscous": "beta", "acoustic": "Omega"}.get(args.fluid) if si else args.param)
    start, stop = float(args.start), float(args.stop)
    if args.log:
        if start <= 0 or stop <= 0:
            raise UsageError("--log needs --from > 0 and --to > 0")
        values = np.geomspace(start, stop, args.points)
    else:
        values = np.linspace(start, stop, args.points)
    if si:
        out, curve = _cmd_sweep_si(args, values, not_used)
        _write_netcdf(curve, args.out)
        _emit(out, args.json)
        return
    record = None
    if args.excitation is not None:  # a bad file: ValueError naming the file and line (exit 2)
        from .records import read_record

        record = read_record(args.excitation, name=f"--excitation {args.excitation}")
    curve = sweep(args.fluid, args.param, values, W=_value(args.W, None), M=float(args.M), alpha=_value(args.alpha, None),
                  gamma=_value(args.gamma, None), beta=_value(args.beta, None), Omega=_value(args.Omega, None),
                  N=args.modes, quantity=args.quantity, closure=args.closure, excitation=record)
    _write_netcdf(curve, args.out)
    params = _parameters(args)
    params.update({"from": args.start, "to": args.stop})
    out = {"fluid": args.fluid, "param": args.param, "values": [float(v) for v in values], "quantity": args.quantity,
           "results": [float(v) for v in curve.values],
           "error_estimates": [float(e) for e in curve.coords["error_estimate"].values],
           "modes": args.modes, "attrs": {k: str(v) for k, v in curve.attrs.items()}, "not_used": not_used,
           "parameters": params,
           "units": dict({"values": PARAMETER_UNITS[args.param], "results": SHOCK_UNITS[args.quantity],
                          "error_estimates": ERROR_UNIT, "from": PARAMETER_UNITS[args.param],
                          "to": PARAMETER_UNITS[args.param]}, **PARAMETER_UNITS)}
    if record is not None:
        out["excitation"] = args.excitation
        out["interpolation_estimates"] = [float(e) for e in curve.coords["interpolation_estimate"].values]
        out["units"].update(results=RECORD_UNITS[args.quantity], excitation="CSV of t, x_i''(t), dimensionless "
                            "(Table 1a), piecewise linear between samples, zero after the last",
                            interpolation_estimates=ERROR_UNIT)
    _emit(out, args.json)


def _write_netcdf(curve, path):
    """The curve as NetCDF at ``path`` (None: nothing), written atomically (:func:`fsilib._io.atomic_write`)."""
    if not path:
        return
    import os

    from ._io import atomic_write

    atomic_write(os.path.abspath(path), curve.to_netcdf)


def _cmd_reproduce(args):
    from .reproduce import reproduce

    reproduce(out=args.out, quick=args.quick)


def _cmd_reference(args):
    from .reference import main as reference_main

    status = reference_main(args)
    if status:
        raise SystemExit(status)


def _emit(out, as_json):
    if as_json:
        print(json.dumps(out))
    else:
        print(_table(out))


#: list entries shown in full in the table; longer lists show their ends and their length
TABLE_LIST_ITEMS = 6


def _cell(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list):
        if any(isinstance(x, (dict, list)) for x in v):
            return f"{len(v)} entries (--json shows them)"
        items = [_cell(x) for x in v]
        if len(items) > TABLE_LIST_ITEMS:
            items = items[:3] + ["..."] + items[-2:] + [f"({len(v)} values)"]
        return ", ".join(items) if items else "(none)"
    return str(v)


def _table(out):
    """The output as aligned rows name | value | unit; nested dicts flattened as parent.child."""
    units = out.get("units", {})
    rows = []

    def walk(name, value, root):
        if isinstance(value, dict) and value:
            for k, v in value.items():
                walk(f"{name}.{k}", v, root)
            return
        parts = name.split(".")
        prefixes = [".".join(parts[:i]) for i in range(len(parts), 0, -1)]
        if root in ("error_estimate", "parameters"):  # an estimate has the unit of its quantity
            prefixes.insert(1, parts[-1])
        unit = next((units[k] for k in prefixes if k in units), "")
        rows.append((name, _cell(value) if value != {} else "-", unit))

    for k, v in out.items():
        if k != "units":
            walk(k, v, k)
    w0 = max(len(r[0]) for r in rows)
    w1 = min(max(len(r[1]) for r in rows), 60)
    return "\n".join(f"{a:<{w0}}  {b:<{w1}}  {c}".rstrip() for a, b, c in rows)


def _add_solve(sub):
    p = sub.add_parser("solve", help="sine-wave shock (Eqs. 63-64): tip maxima")
    _model_arguments(p, auto_modes=True)
    p.add_argument("--t-max", type=_decimal("--t-max", "> 0"), default=None,
                   help="end of the window, > 0 (default 2pi + 3 periods of mode 1)")
    p.add_argument("--history", default=None,
                   help=f"write the tip history ({HISTORY_POINTS} times over the window, double precision, with "
                        "error estimates) to this CSV file")
    p.set_defaults(run=_cmd_solve)


def _add_response(sub):
    p = sub.add_parser("response", help="response functions H_n(t) (Eq. 42)")
    _model_arguments(p)
    _allow_slow_argument(p)
    p.add_argument("--n", type=int, required=True, help="mode number n (1..modes)")
    p.add_argument("--t", type=_decimal_list("--t", "times >= 0"), required=True, help="comma-separated times >= 0")
    p.set_defaults(run=_cmd_response)


def _add_kernel(sub):
    p = sub.add_parser("kernel", help="fluid kernels c_i(t), C_m^n(t) (Eqs. 47, 54-56, 62)")
    _model_arguments(p, with_W=False)
    p.add_argument("--name", required=True, choices=("c_i", "C_i", "C"),
                   help="which kernel: c_i (acoustic, Eq. 61), C_i (C_i^n, needs --n) or C (C_m^n, needs --m, --n)")
    p.add_argument("--m", type=int, default=None, help="beam mode m of C_m^n (>= 1)")
    p.add_argument("--n", type=int, default=None, help="beam mode n of C_i^n and C_m^n (>= 1)")
    p.add_argument("--t", type=_decimal_list("--t", "times >= 0"), required=True, help="comma-separated times >= 0")
    p.set_defaults(run=_cmd_kernel)


def _add_sweep(sub):
    p = sub.add_parser("sweep", help="design curve: a quantity over a swept parameter")
    _model_arguments(p, with_W=False)
    p.add_argument("--W", type=_decimal("--W", "> 0"), default=None,
                   help=PARAMETER_TEXT["W"] + "; required unless --param W")
    p.add_argument("--M", type=_decimal("--M", ">= 0"), required=True,
                   help=PARAMETER_TEXT["M"] + " (no effect with --fluid vacuo)")
    p.add_argument("--param", required=True, choices=("W", "beta", "Omega", "natural_frequency"),
                   help="the swept parameter (natural_frequency: the beam's first in vacuo natural frequency, with "
                        "--excitation-units SI, in --frequency-unit)")
    p.add_argument("--from", dest="start", type=_decimal("--from", "> 0"), required=True,
                   help="first value of the swept parameter, > 0")
    p.add_argument("--to", dest="stop", type=_decimal("--to", "> 0"), required=True,
                   help="last value of the swept parameter, > 0")
    p.add_argument("--points", type=int, required=True, help="number of values, 1..100000")
    p.add_argument("--log", action="store_true", help="geometric spacing of the values (default: linear)")
    p.add_argument("--quantity", default="max_tip_acceleration_ratio",
                   choices=("max_tip_acceleration_ratio", "max_tip_displacement"),
                   help="the design quantity (default max_tip_acceleration_ratio)")
    p.add_argument("--out", default=None, help="NetCDF output file (with the error_estimate coordinate)")
    p.add_argument("--excitation", default=None, metavar="FILE.csv",
                   help="a sampled base acceleration instead of the sine shock: CSV of dimensionless t, x_i''(t) "
                        "(as examples/measured_shock.csv), piecewise linear between samples, zero after the last; "
                        "the curve is its fluid-coupled shock response spectrum")
    p.add_argument("--excitation-units", default="dimensionless", choices=("dimensionless", "SI"),
                   help="units of the --excitation file: dimensionless (Table 1a) or SI (t in s, x_i'' in m/s^2; "
                        "then --param natural_frequency, SI results, and --R1 with --nu or --c-f for the viscous "
                        "and acoustic models)")
    p.add_argument("--frequency-unit", default="Hz", choices=("Hz", "rad/s"),
                   help="unit of --from/--to for --param natural_frequency (Hz: cyclic; default Hz)")
    for opt, text in (("--R1", "beam radius in m (SI record, viscous and acoustic models)"),
                      ("--nu", "kinematic viscosity in m^2/s (SI record, viscous model: beta = R1^2 omega_i/nu)"),
                      ("--c-f", "speed of sound in m/s (SI record, acoustic model: Omega = R1 omega_i/c_f)")):
        p.add_argument(opt, type=_decimal(opt, "> 0"), default=None, help=text)
    p.set_defaults(run=_cmd_sweep)


def _add_reproduce(sub):
    p = sub.add_parser("reproduce", help="regenerate the paper's figures, data and REPORT.md")
    p.add_argument("--out", default="out", help="output folder (default out/)")
    p.add_argument("--quick", action="store_true", help="coarser grids (CI)")
    p.set_defaults(run=_cmd_reproduce)


def _add_reference(sub):
    p = sub.add_parser("reference", help="validation data with provenance (CSV/NetCDF + JSON sidecar)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--case", default=None, help="a catalogued paper case (see --list)")
    g.add_argument("--spec", default=None, help="a TOML specification (see fsilib.reference)")
    g.add_argument("--from-sidecar", dest="from_sidecar", default=None,
                   help="re-run the spec of a sidecar JSON and check the data files are byte-identical")
    g.add_argument("--list", action="store_true", help="list the catalogue of cases")
    p.add_argument("--out", default="reference", help="output folder (default reference/)")
    p.set_defaults(run=_cmd_reference)


def _add_design(sub):
    from .design import add_parser

    add_parser(sub)


def _add_compare(sub):
    from .compare import add_parser

    add_parser(sub)


#: the subcommands, in the order of the help: each function adds its parser to the subparsers
SUBCOMMANDS = [_add_solve, _add_design, _add_response, _add_kernel, _add_sweep, _add_reproduce, _add_reference,
               _add_compare]


def build_parser():
    from . import __version__

    parser = _Parser(prog="python -m fsilib", description="fsilib: the transient response of a clamped-free elastic "
                     "cylinder in a coaxial tube of fluid (the semi-analytical model of the paper)")
    parser.add_argument("--version", action="version", version=f"fsilib {__version__}",
                        help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="command",
                                help="the subcommand (each has its own --help)")
    for add in SUBCOMMANDS:
        add(sub)
    return parser


def main(argv=None) -> int:
    import warnings

    from .errors import ConvergenceError

    # warnings (ValidityWarning, ...) are printed as one line each (once per distinct message: the
    # automatic N repeats the solve) after a successful run; on a bad argument only the error line
    # is printed (exit 2, one line, no traceback)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            args = build_parser().parse_args(argv)
            from .parallel import blas_threads

            with blas_threads(1):  # fsilib's matrix products are small: BLAS threads only spin (fsilib.parallel)
                args.run(args)
        except UsageError as exc:
            line = str(exc).splitlines()[0]
            print(line if line.startswith("python -m fsilib") else f"python -m fsilib: {line}", file=sys.stderr)
            return 2
        except ValueError as exc:  # validation errors name the parameter and its range
            print(f"python -m fsilib: {str(exc).splitlines()[0]}", file=sys.stderr)
            return 2
        except OSError as exc:  # an output path that cannot be written
            print(f"python -m fsilib: cannot write {exc.filename!r}: {exc.strerror or exc}", file=sys.stderr)
            return 2
        except ConvergenceError as exc:  # a tolerance not reached: what was reached, never a silent result
            print(f"python -m fsilib: ConvergenceError: {str(exc).splitlines()[0]} "
                  "(command line: --max-modes, --tol, or a fixed --modes)", file=sys.stderr)
            return EXIT_NOT_CONVERGED
    seen = set()
    for w in caught:
        line = f"python -m fsilib: {w.category.__name__}: {str(w.message).splitlines()[0]}"
        if line not in seen:
            seen.add(line)
            print(line, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
