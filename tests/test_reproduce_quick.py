"""`python -m fsilib reproduce --quick` end to end (CI checks the quick REPORT).

The run is the CLI's own (a subprocess, as a user runs it). What must hold:

* REPORT.md has no FAIL line (FAIL = a computation broke or did not converge);
* every claim line has a verdict and a value with a number; every DIFFERS and NOT RESOLVED line
  carries its evidence (the numbers in the value column and a one-line reason: what was tested, or
  where the grid stops);
* a feature outside the quick grid is NOT RESOLVED (Fig. 8's mode 2, whose resonance 1/λ_2² ≈ 0.045
  lies below the quick W range [0.1, 1]);
* the figures 2–10 are written as PNG + CSV + columns description, every CSV column named with
  "dimensionless" or a unit, no temporary file left behind; fig9.png (panel a) and fig9b.png
  (panel b) are different figures;
* at least the claims of §2 and §5 are reported.

It costs ~2-4 min on 2 cores (the acoustic sweeps of Figs. 8-10); it is the slowest test of the suite.
"""
import csv
import re
import subprocess
import sys
from pathlib import Path

import pytest

FIGURES = ("fig2a", "fig2b", "fig3", "fig4", "fig5", "fig6", "fig7a", "fig7b", "fig8", "fig9", "fig9b", "fig10")
UNITS = ("dimensionless", "per_second", "_m", "_s")
#: columns of labels (strings) in the long-format data of Figs. 5-6
LABELS = ("kernel", "panel", "reference")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce_quick")
    proc = subprocess.run([sys.executable, "-m", "fsilib", "reproduce", "--quick", "--out", str(out)],
                          capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return out


def _claim_rows(report_text):
    rows = []
    for line in report_text.splitlines():
        if not line.startswith("| ") or line.startswith("| where") or line.startswith("|---"):
            continue
        cells = [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line.strip()[1:-1])]
        assert len(cells) == 5, line
        rows.append(dict(zip(("where", "claim", "value", "verdict", "evidence"), cells)))
    return rows


def test_report_has_no_fail_and_differs_carry_evidence(quick_run):
    rows = _claim_rows((quick_run / "REPORT.md").read_text())
    assert len(rows) >= 20
    verdicts = [r["verdict"] for r in rows]
    assert all(v in ("**PASS**", "**DIFFERS**", "**NOT RESOLVED**", "**FAIL**") for v in verdicts), verdicts
    fails = [r for r in rows if r["verdict"] == "**FAIL**"]
    assert not fails, fails
    for r in rows:
        assert re.search(r"\d", r["value"]), r        # every verdict rests on a number
        if r["verdict"] in ("**DIFFERS**", "**NOT RESOLVED**"):
            assert r["evidence"], r                   # the one-line reason: what was tested, where the grid stops


def test_features_outside_the_quick_grid_are_not_resolved(quick_run):
    rows = {r["claim"]: r for r in _claim_rows((quick_run / "REPORT.md").read_text())}
    other = rows["Ω = 0.4: the other peaks slightly higher than potential"]
    assert other["verdict"] == "**NOT RESOLVED**" and "mode 2" in other["evidence"], other
    assert "mode 2 Ω = 1" in rows["Ω = 1: peaks higher than in vacuo"]["evidence"]


def test_report_covers_the_claims_of_sections_2_and_5(quick_run):
    text = (quick_run / "REPORT.md").read_text()
    for where in ("§2", "Fig. 7(a)", "Fig. 7(b)", "Fig. 8(a)", "Fig. 8(b)", "Fig. 9(a)", "Fig. 9(b)", "Fig. 10"):
        assert f"{where}" in text, where
    # converged in beam modes, fluid modes, sampling (and the window shown): one line per family of claims
    rows = [r for r in _claim_rows(text) if r["where"].startswith("convergence")]
    assert len(rows) == 4 and all("N = 9" in r["value"] and "Q = " in r["value"] and "samples/period" in r["value"]
                                  and "window" in r["value"] for r in rows)
    assert text.count("λ_") >= 5
    assert "max over t" in text and "0 ≤ t ≤ 2π + 3·(2π/ω₁)" in text   # how the maximum is taken


def test_figures_and_data_are_complete(quick_run):
    for name in FIGURES:
        for ext in (".png", ".csv", ".columns.txt"):
            path = quick_run / f"{name}{ext}"
            assert path.is_file() and path.stat().st_size > 0, path
        with open(quick_run / f"{name}.csv", newline="") as fh:
            header = next(csv.reader(fh))
            assert sum(1 for _ in csv.reader(fh)) >= 5
        for col in header:
            assert any(u in col for u in UNITS) or col in LABELS, (name, col)
    assert not list(Path(quick_run).glob("*.tmp"))
    assert (quick_run / "fig9.png").read_bytes() != (quick_run / "fig9b.png").read_bytes()
