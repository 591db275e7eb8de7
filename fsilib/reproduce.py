"""``python -m fsilib reproduce``: regenerate the paper's figures and data, and check its claims.

Writes into ``out/`` (or ``--out DIR``): one PNG and one CSV per figure (columns named with
"dimensionless" or units, described in ``<figure>.columns.txt``), and ``REPORT.md`` with one line per
quantitative claim of the paper: the claim, fsilib's value, and a verdict — PASS (the claim holds),
DIFFERS (fsilib's converged value does not bear the text out; the numbers are given) or FAIL (a
computation broke). Files are written to temporary names and renamed when complete.
"""
from __future__ import annotations

import csv
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import beam, cases, figures

__all__ = ["reproduce"]


def _atomic_write(path: Path, writer):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    os.close(fd)
    try:
        writer(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _save(out: Path, name: str, fig, data: dict, description: str):
    _atomic_write(out / f"{name}.png", lambda p: fig.savefig(p, dpi=120, format="png"))

    def write_csv(p):
        cols = list(data)
        with open(p, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for row in zip(*(np.asarray(data[c]) for c in cols)):
                w.writerow([repr(float(v)) for v in row])

    _atomic_write(out / f"{name}.csv", write_csv)
    _atomic_write(out / f"{name}.columns.txt",
                  lambda p: Path(p).write_text(description.strip() + "\n\ncolumns: " + ", ".join(data) + "\n"))


class _Report:
    def __init__(self):
        self.lines = []

    def claim(self, where, claim, value, verdict, reason=""):
        self.lines.append(f"| {where} | {claim} | {value} | **{verdict}** | {reason} |")

    def text(self, header):
        table = ["| where | claim of the paper | fsilib | verdict | evidence |", "|---|---|---|---|---|"]
        return header + "\n".join(table + self.lines) + "\n"


def _progress(total, desc):
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, disable=not sys.stderr.isatty(), leave=False)


def reproduce(out="out", quick=False):
    """Regenerate figures and REPORT.md into ``out``. Returns the report's path."""
    out = Path(out)
    start = time.perf_counter()
    report = _Report()

    # §2: the eigenvalues
    lam = beam.eigenvalues(5)
    for n, (printed, ours) in enumerate(zip(cases.PAPER_LAMBDAS, lam), start=1):
        ok = round(float(ours), 4) == printed
        report.claim("§2", f"λ_{n} = {printed}", f"{float(ours):.10f}", "PASS" if ok else "DIFFERS",
                     "" if ok else "rounded to 4 decimals it differs from the printed value")

    # Fig. 2(a)
    fig, data = figures.fig2a()
    _save(out, "fig2a", fig, data, "Fig. 2(a): first response function H_1(t) (Eq. 42), potential flow and in vacuo, "
          "W = 1, M = 1/8, alpha = 2, gamma = 0.2; exact modal solution with N = 6 beam modes.")
    vac_amp = np.max(np.abs(data["H1_vacuo_dimensionless"]))
    pot_amp = np.max(np.abs(data["H1_potential_dimensionless"]))
    report.claim("§4.2, Fig. 2(a)", "the fluid reduces the amplitude of H_1", f"max|H_1|: potential {pot_amp:.4f}, in vacuo {vac_amp:.4f}",
                 "PASS" if pot_amp < vac_amp else "DIFFERS")

    # Fig. 7(a)
    points = 40 if quick else 200
    bar = _progress(2 * points, "Fig. 7(a)")
    fig, data = figures.fig7a(points=points, progress=bar)
    bar.close()
    _save(out, "fig7a", fig, data, "Fig. 7(a): max over 0 <= t <= 2pi + 3(2pi/omega_1) of |absolute tip acceleration| "
          "divided by the peak imposed acceleration 1/2; sine shock (Eqs. 63-64); alpha = 2, gamma = 0.2, M = 1/8; "
          f"N = 6 beam modes; {points} log-spaced W in [0.02, 10]; exact modal solution.")
    vac, pot, W = data["max_acc_ratio_vacuo_dimensionless"], data["max_acc_ratio_potential_dimensionless"], data["W_dimensionless"]
    report.claim("§5.2, Fig. 7(a)", "first-mode pseudo-resonance peak in vacuo is above 5", f"{vac.max():.4f} at W = {W[vac.argmax()]:.3f}",
                 "PASS" if vac.max() > 5 else "DIFFERS")
    report.claim("§5.2, Fig. 7(a)", "with potential flow it is 'barely 4'", f"{pot.max():.4f} at W = {W[pot.argmax()]:.3f}",
                 "PASS" if 3.5 <= pot.max() <= 4.1 else "DIFFERS",
                 "read as: between 3.5 and 4.1")
    report.claim("§5.2, Fig. 7(a)", "the curves tend to 1 for large W", f"at W = {W[-1]:.1f}: vacuo {vac[-1]:.4f}, potential {pot[-1]:.4f}",
                 "PASS" if abs(vac[-1] - 1) < 0.1 and abs(pot[-1] - 1) < 0.1 else "DIFFERS", "within 0.1 of 1 at the largest W")

    header = (
        "# fsilib reproduction report\n\n"
        f"Run: `python -m fsilib reproduce{' --quick' if quick else ''}`; {time.perf_counter() - start:.1f} s.\n\n"
        "\"max over t\" is taken over 0 ≤ t ≤ 2π + 3·(2π/ω₁), ω₁ = W λ₁² (the shock plus three periods of the first "
        "in vacuo mode), as the maximum of the continuous history (sampled at ≥ 24 points per period of the highest "
        "coupled mode, then refined by Brent's method around the six largest sampled maxima).\n\n"
    )
    path = out / "REPORT.md"
    _atomic_write(path, lambda p: Path(p).write_text(report.text(header)))
    print(f"wrote {path} and figures into {out}/ in {time.perf_counter() - start:.1f} s")
    return path
