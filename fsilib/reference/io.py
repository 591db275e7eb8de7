"""Writing a dataset (CSV, NetCDF, the column list and the sidecar, all renamed together when complete)
and re-running a sidecar's spec to check the files are byte-identical."""
from __future__ import annotations

import json
import os
from pathlib import Path

import mpmath
import numpy as np

from .. import __version__
from .._io import AtomicFiles, sha256_file
from ..parameters import GivenFloat
from .compute import _check_finite, _compute
from .provenance import _sidecar, exact_json
from .schema import SpecError
from .spec import resolve


def _fmt(v, digits):
    if digits is None or not isinstance(v, (mpmath.mpf, mpmath.mpc)):
        return repr(float(v))
    return mpmath.nstr(v, digits)


def _write_csv(path, cols, digits):
    names = []
    series = []
    for c in cols:
        names.append(c.name)
        series.append((c.values, digits))
        if c.error is not None:
            names.append(c.error_name)
            series.append((c.error, None))
    n = len(cols[0].values)
    with open(path, "w", newline="\n") as fh:
        fh.write(",".join(names) + "\n")
        for i in range(n):
            fh.write(",".join(_fmt(vals[i], d) for vals, d in series) + "\n")
    return names


def _write_netcdf(path, payload, res):
    import xarray as xr

    t, z, x, e, _ = payload
    attrs = {"title": f"fsilib reference data {res.name}: displacement field x(z, t)",
             "source": f"fsilib {__version__}, python -m fsilib reference", "Conventions": "CF-1.8",
             "fluid": res.fluid, "N": res.N, "method": res.method,
             "precision": "double" if res.digits is None else f"{res.digits} digits (stored as float64)"}
    ds = xr.Dataset(
        {"x": (("t", "z"), x, {"long_name": "relative beam displacement x(z, t) (Eq. 41)", "units": "1",
                               "comment": "dimensionless, unit U_i/omega_i (Table 1a)"}),
         "x_error_estimate": (("t", "z"), e, {"long_name": "error estimate of x (absolute)", "units": "1"})},
        coords={"t": ("t", np.asarray(t, float), {"long_name": "dimensionless time omega_i t~", "units": "1"}),
                "z": ("z", np.asarray(z, float), {"long_name": "dimensionless height along the beam (0 clamped, 1 free)", "units": "1"})},
        attrs=attrs)
    ds.to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
    return ["x", "x_error_estimate"]


def generate(spec, out, command_line=None, source=None):
    """Compute a spec and write its dataset into the folder ``out``; returns the sidecar dict.

    Parameters
    ----------
    spec : dict in the TOML schema (a :data:`CASES` entry or :func:`load_spec`'s result)
    out : output folder (created)
    command_line : list of str recorded in the sidecar
    source : dict recorded in the sidecar (e.g. {"case": name} or {"spec_file": path})
    """
    res = resolve(spec)
    files, info = _compute(res)
    _check_finite(res, files)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with AtomicFiles(out) as temps:
        meta_files = {}
        col_lines = []
        for kind, suffix, payload in files:
            fname = res.name + suffix
            tmp = temps.temporary(fname)
            if kind == "csv":
                names = _write_csv(tmp, payload, res.digits)
                described = {}
                for c in payload:
                    entry = {"description": c.description, "unit": c.unit}
                    if c.error is not None:
                        finite = np.asarray(c.error, float)
                        entry["max_error_estimate"] = float(np.max(finite)) if finite.size else 0.0
                        entry["error_column"] = c.error_name
                    else:
                        entry["max_error_estimate"] = None
                    described[c.name] = entry
                    col_lines.append(f"{fname}: {c.name} [{c.unit}] {c.description}")
                    if c.error is not None:
                        col_lines.append(f"{fname}: {entry['error_column']} [{c.unit}] per-point error estimate (absolute) of {c.name}")
            else:
                names = _write_netcdf(tmp, payload, res)
                e = payload[3]
                described = {"x": {"description": "relative displacement x(z, t) (Eq. 41), dims (t, z)", "unit": "dimensionless",
                                   "max_error_estimate": float(np.max(e)), "error_variable": "x_error_estimate"},
                             "x_error_estimate": {"description": "per-point error estimate of x", "unit": "dimensionless"}}
                col_lines.append(f"{fname}: x(t, z) [dimensionless] relative displacement (Eq. 41); x_error_estimate(t, z); coordinates t, z")
            meta_files[fname] = {"format": "CSV" if kind == "csv" else "NetCDF3 (xarray, scipy backend)",
                                 "columns": described}
        fname = res.name + ".columns.txt"
        tmp = temps.temporary(fname)
        Path(tmp).write_text("\n".join(col_lines) + "\n")
        meta_files[fname] = {"format": "text", "columns": {}}
        for tmp, final in temps.pending:
            meta_files[final.name]["sha256"] = sha256_file(tmp)
            meta_files[final.name]["bytes"] = os.path.getsize(tmp)
        sidecar = _portable(_sidecar(res, info, meta_files, command_line, source), out)
        fname = res.name + ".json"
        tmp = temps.temporary(fname)
        Path(tmp).write_text(exact_json(sidecar) + "\n")
        # the sidecar's presence marks a complete dataset: an older sidecar of this name goes first (a
        # failure among the renames then leaves data files without any sidecar, never a sidecar whose
        # files are a mixture of two runs), the new one last
        temps.commit(remove_first=[out / (res.name + ".json")])
    return sidecar


def _relative(path, base):
    """``path`` relative to the folder ``base`` (forward slashes), or as it is where no relative path
    exists (another drive)."""
    try:
        return Path(os.path.relpath(path, base)).as_posix()
    except ValueError:  # pragma: no cover - Windows, another drive
        return str(path)


def _portable(sidecar, out):
    """The sidecar with its file paths (the record of a record excitation, the spec file) relative to
    the sidecar's own folder: a dataset folder moved together with its inputs regenerates anywhere."""
    side = dict(sidecar)
    ex = side["spec"].get("excitation") if isinstance(side.get("spec"), dict) else None
    if isinstance(ex, dict) and isinstance(ex.get("file"), str) and os.path.isabs(ex["file"]):
        side["spec"] = {**side["spec"], "excitation": {**ex, "file": _relative(ex["file"], out)}}
    ex = side.get("excitation")
    if isinstance(ex, dict) and isinstance(ex.get("file"), str) and os.path.isabs(ex["file"]):
        side["excitation"] = {**ex, "file": _relative(ex["file"], out)}
    src = side.get("source")
    if isinstance(src, dict) and isinstance(src.get("spec_file"), str) and os.path.isabs(src["spec_file"]):
        side["source"] = {**src, "spec_file": _relative(src["spec_file"], out)}
    return side


def regenerate(sidecar_path, out):
    """Re-run the spec stored in a sidecar into ``out``; returns (new sidecar, {file: matches})."""
    where = f"--from-sidecar {str(sidecar_path)!r}"
    try:
        with open(sidecar_path, encoding="utf-8") as fh:
            old = json.load(fh, parse_float=GivenFloat)  # the spec's numbers with their exact decimal text
    except OSError as exc:
        raise SpecError(f"{where}: cannot read the file ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise SpecError(f"{where}: invalid JSON: {exc.msg} (line {exc.lineno})") from None
    except UnicodeDecodeError as exc:
        raise SpecError(f"{where}: invalid JSON: not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    except RecursionError:
        raise SpecError(f"{where}: invalid JSON: nested too deeply") from None
    if not isinstance(old, dict) or not isinstance(old.get("spec"), dict) or not isinstance(old.get("files"), dict) \
            or not all(isinstance(m, dict) for m in old["files"].values()):
        raise SpecError(f"{where}: not an fsilib reference sidecar (it needs a table 'spec' and a table 'files' of tables)")
    ex = old["spec"].get("excitation") or {}
    if isinstance(ex, dict) and ex.get("kind") == "record":
        want = old.get("excitation").get("sha256") if isinstance(old.get("excitation"), dict) else None
        given = ex.get("file")
        # a relative path is relative to the sidecar's folder (as generate writes it)
        file = str(Path(sidecar_path).parent / given) if isinstance(given, str) and not os.path.isabs(given) else given
        if not isinstance(file, str) or not os.path.isfile(file):
            raise SpecError(f"excitation.file {given!r} (from the sidecar, relative to its folder) does not exist")
        old["spec"] = {**old["spec"], "excitation": {**ex, "file": file}}
        if want and sha256_file(file) != want:
            raise SpecError(f"excitation.file {file!r} has changed since the sidecar was written (sha256 differs)")
    cmd = ["python", "-m", "fsilib", "reference", "--from-sidecar", str(sidecar_path), "--out", str(out)]
    new = generate(old["spec"], out, command_line=cmd, source={"from_sidecar": str(sidecar_path), "original": old.get("source")})
    same = {f: new["files"].get(f, {}).get("sha256") == m.get("sha256") for f, m in old["files"].items()}
    return new, same
