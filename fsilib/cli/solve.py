"""The subcommands solve (tip maxima of the sine shock), response (H_n(t)) and kernel (fluid kernels)."""
from __future__ import annotations

from ._common import (DEFAULT_TOL, ERROR_UNIT, FREQ_UNIT, H_UNIT, KERNEL_UNIT, PARAMETER_UNITS, SHOCK_UNITS, A_UNIT,
                      T_UNIT, X_UNIT, UsageError, _allow_slow_argument, _common_output, _decimal, _decimal_list, _emit,
                      _fluid, _model_arguments, _number, _parameters, _prepare, _refuse_slow_acoustic, _value, _values)

#: columns of solve --history (the reference data's naming: <quantity>_dimensionless)
HISTORY_COLUMNS = {"t_dimensionless": T_UNIT, "tip_displacement_dimensionless": X_UNIT,
                   "tip_absolute_acceleration_dimensionless": A_UNIT,
                   "tip_displacement_error_estimate_dimensionless": X_UNIT,
                   "tip_absolute_acceleration_error_estimate_dimensionless": A_UNIT}
#: points of the solve --history grid over [0, t_max]
HISTORY_POINTS = 2001


def _cmd_solve(args):
    from ..convergence import N_MAX_DEFAULT, converged_shock
    from ..responses import solve_shock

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
        from ..validation import MAX_MODES, check_int, check_real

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

    from .._io import atomic_write

    from ..responses import tip_history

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
    from ..responses import response_functions_estimated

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
    from ..kernels import fluid_kernel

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
