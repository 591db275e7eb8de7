"""The sidecar of a dataset: how it was made (versions, git commit, spec, conversions, numerics, error
estimates, file hashes), written as JSON that keeps every given decimal exactly."""
from __future__ import annotations

import datetime
import json
import re
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np

from .. import __version__
from ..parameters import GivenFloat
from .compute import MODAL_GUARD_DIGITS


def _git_info():
    root = Path(__file__).resolve().parents[2]  # the repository (or the installed site-packages)
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        if commit.returncode != 0:
            return {"commit": "unknown", "dirty": None}
        status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                                capture_output=True, text=True, timeout=10)
        return {"commit": commit.stdout.strip(), "dirty": bool(status.stdout.strip()) if status.returncode == 0 else None}
    except (OSError, subprocess.SubprocessError):
        return {"commit": "unknown", "dirty": None}


def _versions():
    import scipy

    v = {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__, "mpmath": mpmath.__version__}
    try:
        import xarray

        v["xarray"] = xarray.__version__
    except ImportError:  # pragma: no cover
        pass
    return v


def _sidecar(res, info, files, command_line, source):
    given = res.spec.get("dimensional", res.spec.get("parameters", {}))
    return {
        "generated_by": "python -m fsilib reference (fsilib.reference)",
        "note": "generated file: do not edit; re-run with python -m fsilib reference --from-sidecar THIS_FILE --out DIR",
        "fsilib_version": __version__,
        "git": _git_info(),
        "versions": _versions(),
        "date_utc": datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat(),
        "command_line": list(command_line) if command_line else None,
        "source": source or {},
        "spec": res.spec,
        "name": res.name,
        "description": res.spec.get("description", ""),
        "fluid": res.fluid,
        "closure": res.closure,
        "parameters": {
            "given": given, "given_as": "dimensional (SI)" if "dimensional" in res.spec else "dimensionless",
            "dimensionless": res.params, "derived": res.derived,
            "conversions": ("W = sqrt(E I/(rho_s S L^4 omega_i^2)), M = rho_f/rho_s (Eq. 3); alpha = R2/R1, gamma = R1/L, "
                            "beta = R1^2 omega_i/nu (Eq. 16); Omega = R1 omega_i/c_f (Eq. 17); S = pi R1^2")
            if "dimensional" in res.spec else None},
        "excitation": res.excitation or None,
        "time_grid": None if res.t is None else {"points": int(res.t.size), "t_min": float(res.t.min()), "t_max": float(res.t.max())},
        "numerics": {"N": res.N, "Q": info["Q"], "Q_requested": res.Q, "method": res.method,
                     "precision": "double" if res.digits is None else res.digits,
                     "working_precision": ("IEEE double (53 bits)" + (f"; modal decomposition at {MODAL_GUARD_DIGITS} digits"
                                                                       if res.method == "modal" else "")) if res.digits is None
                     else f"mpmath {res.digits} digits (inversions raise it internally; see settings)",
                     "settings": info["settings"]},
        "error_estimates": {
            "covers": "numerical steps: Laplace inversion, q-series tail of the added mass, rounding, record superposition",
            "not_covered": "truncation to N beam modes; modelling (paper section 3); for a record, the difference between "
                           "the interpolant and the true signal between samples",
            "per_column": {f"{fn}:{c}": d["max_error_estimate"] for fn, m in files.items()
                           for c, d in m["columns"].items() if d.get("max_error_estimate") is not None}},
        "files": files,
    }


_JSON_NUMBER = re.compile(r"-?(0|[1-9]\d*)(\.\d+)?([eE][+-]?\d+)?")


def exact_json(obj):
    """JSON text in which every :class:`~fsilib.parameters.GivenFloat` is written as its decimal text.

    A number such as 0.4500000000000000000001 (more digits than a double holds) is thus kept exactly:
    JSON numbers have any number of digits, and :func:`regenerate` reads them back as GivenFloat.
    """
    marks = {}

    def mark(o):
        if isinstance(o, GivenFloat):
            if repr(float(o)) == o.text or not _JSON_NUMBER.fullmatch(o.text):
                return float(o)
            key = f"\x00{len(marks)}\x00"
            marks[key] = o.text
            return key
        if isinstance(o, dict):
            return {k: mark(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [mark(v) for v in o]
        return o

    text = json.dumps(mark(obj), indent=2, sort_keys=False, default=str)
    for key, value in marks.items():
        text = text.replace(json.dumps(key), value)
    return text
