"""The claim checkers of `python -m fsilib reproduce` on curves whose answer is known by construction."""
import numpy as np

from fsilib import beam
from fsilib.reproduce import _Report, _claims_fig7b, mode_peaks


def _curve(W, heights):
    """Bumps of the given heights at W_n = 1/λ_n² on a flat base of 1."""
    centres = 1 / beam.eigenvalues(len(heights)) ** 2
    v = np.ones_like(W)
    for c, h in zip(centres, heights):
        v += (h - 1) * np.exp(-(np.log(W / c) / 0.08) ** 2)
    return v


def test_mode_peaks_finds_each_mode_resonance():
    W = np.geomspace(0.003, 10, 2000)  # log step 0.004: sampling lowers a bump of width 0.08 by < 0.3 %
    heights = [4.0, 2.6, 2.2, 1.9, 1.8]
    found = mode_peaks(W, _curve(W, heights))
    centres = 1 / beam.eigenvalues(5) ** 2
    assert len(found) == 5
    for (Wk, vk), c, h in zip(found, centres, heights):
        assert abs(np.log(Wk / c)) < 0.03 and abs(vk - h) < 0.01


def test_fig7b_claims_follow_the_data():
    W = np.geomspace(0.003, 10, 400)
    pot = _curve(W, [4.0, 2.6, 2.2, 1.9, 1.8])
    lowered = _curve(W, [3.9, 2.5, 2.1, 1.7, 1.79])  # 4th reduced more than the 5th: both claims hold
    rep = _Report()
    _claims_fig7b(rep, {"W_dimensionless": W, "max_acc_ratio_potential_dimensionless": pot,
                        "max_acc_ratio_viscous_beta1000_dimensionless": lowered})
    assert [line.count("**PASS**") for line in rep.lines] == [1, 1]
    raised = _curve(W, [4.1, 2.6, 2.2, 1.9, 1.8])  # first peak higher: the first claim must fail
    rep = _Report()
    _claims_fig7b(rep, {"W_dimensionless": W, "max_acc_ratio_potential_dimensionless": pot,
                        "max_acc_ratio_viscous_beta1000_dimensionless": raised})
    assert "**DIFFERS**" in rep.lines[0]


def test_fig8_claims_use_mode_peaks_not_wiggles():
    """The full-run Fig. 8 data carry wiggles at large W (local maxima ~1.05): the claims must compare
    the mode peaks (found in the first full run: the local-maximum checker reported 1.0614 vs 1.0885)."""
    from fsilib.reproduce import _claims_fig8

    W = np.geomspace(0.003, 10, 400)
    wiggle = 1 + 0.05 * np.sin(40 * np.log(W)) * (W > 2)
    vac = _curve(W, [5.2, 3.5, 3.0, 2.6, 2.3]) * wiggle
    pot = _curve(W, [3.9, 2.6, 2.3, 2.0, 1.8]) * wiggle
    a1 = _curve(W, [5.4, 4.3, 5.1, 4.9, 4.8]) * (1 + 0.02 * np.sin(40 * np.log(W)) * (W > 2))
    a04 = _curve(W, [3.7, 2.6, 2.7, 2.7, 2.6]) * wiggle
    data = {"W_dimensionless": W, "max_acc_ratio_vacuo_dimensionless": vac, "max_acc_ratio_potential_dimensionless": pot,
            "max_acc_ratio_acoustic_Omega1_dimensionless": a1, "max_acc_ratio_acoustic_Omega0.4_dimensionless": a04}
    rep = _Report()
    _claims_fig8(rep, data)
    # the third claim ("the other peaks slightly higher"): mode 2 equal, modes 3-5 17-44 % higher
    assert [line.count("**PASS**") for line in rep.lines] == [1, 1, 0]
    assert "mode 2: +0.0 %" in rep.lines[2] and "**DIFFERS**" in rep.lines[2]
    data["max_acc_ratio_acoustic_Omega0.4_dimensionless"] = _curve(W, [3.7, 2.65, 2.4, 2.1, 1.9]) * wiggle  # 2-6 % higher
    rep = _Report()
    _claims_fig8(rep, data)
    assert [line.count("**PASS**") for line in rep.lines] == [1, 1, 1]
    data["max_acc_ratio_acoustic_Omega0.4_dimensionless"] = _curve(W, [4.0, 2.6, 2.7, 2.7, 2.6])  # first peak above
    rep = _Report()
    _claims_fig8(rep, data)
    assert "**DIFFERS**" in rep.lines[1]
    short = {k: v[W > 0.12] for k, v in data.items()}  # mode 1 only: the third claim says so
    rep = _Report()
    _claims_fig8(rep, short)
    assert "1 mode peak(s) in the W range" in rep.lines[-1] and "**DIFFERS**" in rep.lines[-1]


def test_estimates_line_counts_the_points_above_the_tolerance():
    from fsilib.reproduce import CONVERGENCE_TOL, _claim_estimates

    W = np.array([0.1, 0.2, 0.3])
    value = np.array([2.0, 4.0, 5.0])
    ok = {"W_dimensionless": W, "q_dimensionless": value, "q_error_dimensionless": 1e-6 * value}
    rep = _Report()
    _claim_estimates(rep, "here", ok)
    assert "**PASS**" in rep.lines[0] and "0 of 3 points" in rep.lines[0]
    bad = dict(ok, q_error_dimensionless=np.array([1e-6, 2 * CONVERGENCE_TOL * 4.0, np.nan]))
    rep = _Report()
    _claim_estimates(rep, "here", bad)
    # the NaN estimate counts as above (an estimate that is not a number bounds nothing)
    assert "**DIFFERS**" in rep.lines[0] and "2 of 3 points" in rep.lines[0] and "W = 0.3" in rep.lines[0]
