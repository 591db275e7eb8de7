"""Command line: ``python -m fsilib {solve,response,kernel,sweep,reproduce,reference} ...``.

Every command validates its arguments; a bad argument ends with exit code 2 and one line on stderr
naming the argument (never a traceback). ``--json`` prints one JSON object on stdout. With
``--digits D`` numbers are computed with mpmath at D digits and printed as strings carrying them.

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
import sys

__all__ = ["main"]

FLUIDS = ("vacuo", "potential", "viscous", "acoustic")
#: default relative tolerance of solve's automatic N. Measured (fsilib.convergence, W = 0.3, M = 1/8,
#: alpha = 2, gamma = 0.2): the tip acceleration changes by 1e-4..1e-3 per added mode up to N ~ 7 and
#: by 1e-5..1e-4 up to N = 20, so 1e-3 is met at N = 5-7 for every fluid (in vacuo 6, potential 7,
#: viscous beta = 1000 7, acoustic Omega = 1 5; their N = 7 differs from N = 20 by 9e-5 for potential
#: flow), while 1e-4 needs N = 10-13 (2-4x the cost) and 1e-5 is not reached by N = 20
DEFAULT_TOL = 1e-3
#: exit code of a tolerance that was not reached (ConvergenceError)
EXIT_NOT_CONVERGED = 3


class UsageError(Exception):
    """A bad command-line argument (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no usage dump
        raise UsageError(f"{self.prog}: {message}")


def _floats(text, name):
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise UsageError(f"--{name} = {text!r} is not a comma-separated list of numbers") from None


def _number(x, digits):
    """JSON value: a float in double precision, a string with all digits at high precision."""
    import mpmath

    if digits is None:
        return float(x)
    return mpmath.nstr(mpmath.mpf(x), digits, min_fixed=-3, max_fixed=3)


def _fluid(args):
    from . import fluids

    if args.fluid == "vacuo":
        return fluids.InVacuo()
    if args.fluid == "potential":
        return fluids.Potential(args.alpha, args.gamma)
    if args.fluid == "viscous":
        if args.beta is None:
            raise UsageError("--beta is required for --fluid viscous (Stokes number, > 0)")
        return fluids.Viscous(args.alpha, args.gamma, args.beta)
    if args.Omega is None:
        raise UsageError("--Omega is required for --fluid acoustic (compressibility number, > 0)")
    return fluids.Acoustic(args.alpha, args.gamma, args.Omega)


def _model_arguments(p, with_W=True, auto_modes=False):
    p.add_argument("--fluid", required=True, choices=FLUIDS, help="fluid model")
    if with_W:
        p.add_argument("--W", type=float, required=True, help="dimensionless frequency (Eq. 3), > 0")
        p.add_argument("--M", type=float, required=True, help="density ratio rho_f/rho_s (Eq. 3), >= 0")
    p.add_argument("--alpha", type=float, default=2.0, help="confinement ratio R2/R1 (> 1)")
    p.add_argument("--gamma", type=float, default=0.2, help="aspect ratio R1/L (> 0)")
    p.add_argument("--beta", type=float, help="Stokes number (viscous model), > 0")
    p.add_argument("--Omega", type=float, help="compressibility number (acoustic model), > 0")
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
    p.add_argument("--digits", type=int, default=None, help="mpmath precision in digits (default: double)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def _cmd_solve(args):
    from .convergence import N_MAX_DEFAULT, converged_shock
    from .responses import solve_shock

    if args.modes is not None:
        for opt, value in (("--tol", args.tol), ("--max-modes", args.max_modes)):
            if value is not None:
                raise UsageError(f"{opt} = {value} applies to the automatic N only: give --modes or {opt}, not both")
    fluid = _fluid(args)
    if args.history and not fluid.instantaneous:
        raise UsageError(f"--history is available for --fluid vacuo and potential only (exact modal solution), "
                         f"not {args.fluid}")
    convergence = None
    if args.modes is not None:
        res = solve_shock(fluid, args.W, args.M, N=args.modes, t_max=args.t_max, digits=args.digits, Q=args.fluid_modes)
    else:
        from .validation import MAX_MODES, check_int, check_real

        tol = check_real("--tol", DEFAULT_TOL if args.tol is None else args.tol, lo=0, hi=1, lo_open=True, hi_open=True,
                         what="relative tolerance of the automatic N")
        N_max = check_int("--max-modes", N_MAX_DEFAULT if args.max_modes is None else args.max_modes, lo=3, hi=MAX_MODES,
                          what="largest N of the automatic N")
        conv = converged_shock(fluid, args.W, args.M, tol=tol, N_max=N_max, digits=args.digits, Q=args.fluid_modes,
                               t_max=args.t_max)
        res = conv.result
        convergence = {"tol": conv.tol, "max_modes": N_max, "quantities": list(conv.quantities),
                       "criterion": "relative change below tol for 2 consecutive added modes, and relative error "
                                    "estimate below tol (fsilib.convergence.converged_shock)",
                       "last_change": {k: float(v) for k, v in conv.last_change.items()},
                       "history": conv.history}
    d = args.digits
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
        "digits": d,
        "error_estimate": {k: float(v) for k, v in res.error_estimate.items()},
        "convergence": convergence,
        "parameters": {k: getattr(args, k) for k in ("W", "M", "alpha", "gamma", "beta", "Omega")},
    }
    if args.history:
        _write_history(args, fluid, res)
    _emit(out, args.json)


def _write_history(args, fluid, res):
    import os
    import tempfile

    import numpy as np

    from .excitations import SineShock
    from .modal import ModalSolution

    t = np.linspace(0.0, float(res.t_max), 2001)
    sol = ModalSolution(fluid, res.modes, args.W, args.M, Q=args.fluid_modes)  # the N of the result
    exc = SineShock()
    x = sol.tip(sol.modal_response(exc, t, 0))
    a = sol.tip(sol.modal_response(exc, t, 2)) + exc.acceleration(t)
    directory = os.path.dirname(os.path.abspath(args.history))
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".history.", suffix=".tmp")
    try:  # written under a temporary name, renamed when complete; removed on any failure
        with os.fdopen(fd, "w") as fh:
            fh.write("t_dimensionless,tip_displacement_dimensionless,tip_absolute_acceleration_dimensionless\n")
            for row in zip(t, x, a):
                fh.write(",".join(repr(float(v)) for v in row) + "\n")
        os.replace(tmp, args.history)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _cmd_response(args):
    import numpy as np

    from .responses import response_functions

    t = _floats(args.t, "t")
    n = args.n
    if not 1 <= n <= args.modes:
        raise UsageError(f"--n = {n} is out of range: --n must be between 1 and --modes = {args.modes}")
    H = response_functions(_fluid(args), args.W, args.M, np.array(t), N=args.modes, digits=args.digits, Q=args.fluid_modes)
    out = {"n": n, "t": t, "H": [_number(v, args.digits) for v in H[:, n - 1]], "modes": args.modes}
    _emit(out, args.json)


def _cmd_kernel(args):
    from .kernels import fluid_kernel

    t = _floats(args.t, "t")
    if not t:
        raise UsageError("--t is empty: give comma-separated times >= 0")
    if args.name == "C" and (args.m is None or args.n is None):
        raise UsageError("--name C needs --m and --n (beam mode numbers >= 1)")
    if args.name == "C_i" and args.n is None:
        raise UsageError("--name C_i needs --n (beam mode number >= 1)")
    k = fluid_kernel(_fluid(args), args.name, t, m=args.m, n=args.n, Q=args.fluid_modes, digits=args.digits)
    out = {"t": t, args.name: [_number(v, args.digits) for v in k.regular], "delta_coefficient": float(k.delta),
           "error_estimate": [float(e) for e in k.error_estimate], "method": k.method}
    _emit(out, args.json)


def _cmd_sweep(args):
    import numpy as np

    from .sweeps import sweep

    if not 1 <= args.points <= 10**5:
        raise UsageError(f"--points = {args.points} is out of range: --points must be between 1 and 100000")
    for opt, value in (("--digits", args.digits), ("--fluid-modes", args.fluid_modes)):
        if value is not None:
            raise UsageError(f"{opt} = {value} is not supported by sweep (double precision, automatic Q): omit it")
    if args.param == "W" and args.W is not None:
        raise UsageError("--W is the swept parameter: give --from/--to instead of --W")
    if args.param != "W" and args.W is None:
        raise UsageError(f"--W is required when sweeping --param {args.param}")
    if args.log:
        if args.start <= 0 or args.stop <= 0:
            raise UsageError("--log needs --from > 0 and --to > 0")
        values = np.geomspace(args.start, args.stop, args.points)
    else:
        values = np.linspace(args.start, args.stop, args.points)
    curve = sweep(args.fluid, args.param, values, W=args.W, M=args.M, alpha=args.alpha, gamma=args.gamma,
                  beta=args.beta, Omega=args.Omega, N=args.modes, quantity=args.quantity)
    if args.out:
        import os
        import tempfile

        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(args.out)), suffix=".tmp")
        os.close(fd)
        try:  # renamed when complete; removed on any failure
            curve.to_netcdf(tmp)
            os.replace(tmp, args.out)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
    _emit({"param": args.param, "values": [float(v) for v in values], "quantity": args.quantity,
           "results": [float(v) for v in curve.values], "attrs": {k: str(v) for k, v in curve.attrs.items()}}, args.json)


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
        for k, v in out.items():
            print(f"{k}: {v}")


def build_parser():
    parser = _Parser(prog="python -m fsilib", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("solve", help="sine-wave shock (Eqs. 63-64): tip maxima")
    _model_arguments(p, auto_modes=True)
    p.add_argument("--t-max", type=float, default=None, help="end of the window (default 2pi + 3 periods of mode 1)")
    p.add_argument("--history", default=None, help="write the tip history to this CSV file")
    p.set_defaults(run=_cmd_solve)

    p = sub.add_parser("response", help="response functions H_n(t) (Eq. 42)")
    _model_arguments(p)
    p.add_argument("--n", type=int, required=True, help="mode number n (1..modes)")
    p.add_argument("--t", required=True, help="comma-separated times")
    p.set_defaults(run=_cmd_response)

    p = sub.add_parser("kernel", help="fluid kernels c_i(t), C_m^n(t) (Eqs. 47, 54-56, 62)")
    _model_arguments(p, with_W=False)
    p.add_argument("--name", required=True, choices=("c_i", "C_i", "C"), help="which kernel")
    p.add_argument("--m", type=int, default=None)
    p.add_argument("--n", type=int, default=None)
    p.add_argument("--t", required=True, help="comma-separated times")
    p.set_defaults(run=_cmd_kernel)

    p = sub.add_parser("sweep", help="design curve: a quantity over a swept parameter")
    _model_arguments(p, with_W=False)
    p.add_argument("--W", type=float, default=None)
    p.add_argument("--M", type=float, required=True)
    p.add_argument("--param", required=True, choices=("W", "beta", "Omega"))
    p.add_argument("--from", dest="start", type=float, required=True)
    p.add_argument("--to", dest="stop", type=float, required=True)
    p.add_argument("--points", type=int, required=True)
    p.add_argument("--log", action="store_true")
    p.add_argument("--quantity", default="max_tip_acceleration_ratio",
                   choices=("max_tip_acceleration_ratio", "max_tip_displacement"))
    p.add_argument("--out", default=None, help="NetCDF output file")
    p.set_defaults(run=_cmd_sweep)

    from .design import add_parser as add_design

    add_design(sub)
    from .compare import add_parser as add_compare
    add_compare(sub)

    p = sub.add_parser("reproduce", help="regenerate the paper's figures, data and REPORT.md")
    p.add_argument("--out", default="out", help="output folder (default out/)")
    p.add_argument("--quick", action="store_true", help="coarser grids (CI)")
    p.set_defaults(run=_cmd_reproduce)

    p = sub.add_parser("reference", help="validation data with provenance (CSV/NetCDF + JSON sidecar)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--case", default=None, help="a catalogued paper case (see --list)")
    g.add_argument("--spec", default=None, help="a TOML specification (see fsilib.reference)")
    g.add_argument("--from-sidecar", dest="from_sidecar", default=None,
                   help="re-run the spec of a sidecar JSON and check the data files are byte-identical")
    g.add_argument("--list", action="store_true", help="list the catalogue of cases")
    p.add_argument("--out", default="reference", help="output folder (default reference/)")
    p.set_defaults(run=_cmd_reference)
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
            print(str(exc).splitlines()[0], file=sys.stderr)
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
