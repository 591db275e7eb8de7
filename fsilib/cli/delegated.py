"""The subcommands implemented in other modules: reproduce, reference, design and compare."""
from __future__ import annotations


def _cmd_reproduce(args):
    from ..reproduce import reproduce

    reproduce(out=args.out, quick=args.quick)


def _cmd_reference(args):
    from ..reference import main as reference_main

    status = reference_main(args)
    if status:
        raise SystemExit(status)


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
    from ..design import add_parser

    add_parser(sub)


def _add_compare(sub):
    from ..compare import add_parser

    add_parser(sub)
