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

import sys

__all__ = ["main", "build_parser"]

# the command line's constants and helpers, importable from here as tests and scripts do; the subcommands are in fsilib.cli
from .cli._common import (A_UNIT, ACOUSTIC_DIGITS_COST, ACOUSTIC_DIGITS_REFUSAL, DEFAULT_TOL, ERROR_UNIT,  # noqa: F401
                          EXACT_DPS, EXIT_NOT_CONVERGED, FLUID_PARAMETERS, FLUIDS, FREQ_UNIT, H_UNIT, KERNEL_UNIT,
                          PARAMETER_TEXT, PARAMETER_UNITS, RATIO_UNIT, RECORD_UNITS, SHOCK_UNITS, T_UNIT,
                          TABLE_LIST_ITEMS, VACUO_IGNORED, X_UNIT, UsageError, _Parser, _prepare)
from .cli.delegated import _add_compare, _add_design, _add_reference, _add_reproduce
from .cli.solve import HISTORY_COLUMNS, HISTORY_POINTS, _add_kernel, _add_response, _add_solve  # noqa: F401
from .cli.sweep import SI_FLUID_INPUTS, _add_sweep  # noqa: F401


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
