"""The ``compare`` subcommand of ``python -m fsilib``; re-exported by :mod:`fsilib.compare`."""
from __future__ import annotations

from pathlib import Path

from ._metrics import compare
from ._plot import _write_png
from ._results import QUANTITIES, ComparisonError

FIGURE_LABELS = {"max_abs_error": "max |u - r|", "max_rel_error": "max |u - r| / max |r|",
                 "l2_rel_error": "||u - r||_2 / ||r||_2", "peak_value_error": "peak |u| - peak |r|",
                 "peak_rel_error": "(peak |u| - peak |r|) / peak |r|", "peak_time_error": "t(peak u) - t(peak r)",
                 "zero_crossing_shift": "zero-crossing shift", "frequency_error": "first-mode frequency error"}


def add_parser(sub):
    """Register ``compare`` on the subcommand parsers of fsilib.__main__."""
    p = sub.add_parser("compare", help="validate a time history against a reference case, with its error bars")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--case", default=None, help="a catalogued case (python -m fsilib reference --list)")
    g.add_argument("--spec", default=None, help="a TOML specification (see fsilib.reference)")
    p.add_argument("--against", required=True, help="CSV results: t_dimensionless|t_s, <quantity>_<unit> (see fsilib.compare)")
    p.add_argument("--quantity", default=None,
                   help="tip_displacement, tip_acceleration (absolute) or H1..HN (default: from the CSV header)")
    p.add_argument("--out", default=None, help="folder for the figure (PNG)")
    p.add_argument("--json", action="store_true", help="print one JSON object (keys: see fsilib.compare)")
    p.set_defaults(run=run)
    return p


def run(args):
    """The ``compare`` subcommand."""
    import json

    from .. import reference

    q = args.quantity
    if q is not None and q not in QUANTITIES and not (q[:1] == "H" and q[1:].isdigit() and not q[1:].startswith("0")):
        raise ComparisonError(f"--quantity {q!r} is unknown: it must be tip_displacement, tip_acceleration or H1..HN")
    if args.case is not None:
        if args.case not in reference.CASES:
            raise ComparisonError(f"--case {args.case!r} is unknown: python -m fsilib reference --list shows the catalogue")
        spec, source = reference.CASES[args.case], {"case": args.case}
    else:
        spec = reference.load_spec(args.spec)
        source = {"spec_file": str(Path(args.spec).resolve())}
    comp = compare(spec, args.against, q, source)
    if args.out is not None:
        comp.report["figure"] = _write_png(comp, args.out)
    rep = comp.report
    if args.json:
        print(json.dumps(rep, allow_nan=False))
        return
    print(f"compare {rep['case']} ({rep['fluid']}, N = {rep['N']}, {rep['method']}): {rep['quantity']} [{rep['units']['value']}] "
          f"against {rep['against']} ({rep['points']} points, t = {rep['t_first']:.6g} .. {rep['t_last']:.6g} {rep['units']['time']})")
    print(f"{'figure':40s} {'value':>14s} {'reference error':>16s} {'unit':>14s}  above the reference's accuracy")
    for k, f in rep["figures"].items():
        if f["value"] is None:
            print(f"{FIGURE_LABELS[k]:40s} {'-':>14s} {'-':>16s} {f['unit']:>14s}  ({f['why']})")
        else:
            print(f"{FIGURE_LABELS[k]:40s} {f['value']:14.6g} {f['reference_error_estimate']:16.3g} {f['unit']:>14s}  "
                  f"{'yes' if f['above_reference_accuracy'] else 'no'}")
    fm = rep["first_mode"]
    if fm["reference_frequency"] is not None:
        print(f"first coupled mode from {fm['crossings']} {fm['events']} after t = {fm['t_from']:.6g}: "
              f"reference {fm['reference_frequency']:.6g}, results {fm['user_frequency']:.6g} {rep['units']['frequency']}")
    print(f"points outside the reference's error bar |u - r| > e: {rep['points_above_error_estimate']} of {rep['points']}")
    print(f"verdict: {rep['verdict']}" + (f" ({', '.join(rep['above'])})" if rep["above"] else ""))
    if rep["figure"]:
        print(rep["figure"])
