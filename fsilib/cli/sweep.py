"""The subcommand sweep: a design curve over a swept parameter, for the sine shock or a sampled record."""
from __future__ import annotations

from ._common import (ERROR_UNIT, PARAMETER_TEXT, PARAMETER_UNITS, RECORD_UNITS, SHOCK_UNITS, UsageError, _decimal,
                      _emit, _model_arguments, _parameters, _prepare, _value, _write_netcdf)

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
    from ..records import read_record
    from ..spectra import dimensional_spectrum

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

    from ..sweeps import sweep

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
        from ..records import read_record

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
