"""The advisor's 2 % bounds, measured: where the viscous and acoustic tip-displacement maxima leave
potential flow by 2 % (the paper's §5.4 criterion on Fig. 10: R1 = 0.2 m, water, gamma = 0.2,
M = 1/8, W = 0.3, alpha = 2 and 1.5).

    python benchmarks/advisor_bounds.py            # ~1-2 min on 2 cores

For each alpha: a log scan of beta (viscous) and Omega (acoustic), then Brent's method on
|x_model / x_potential - 1| - 0.02 between the last scan point inside 2 % and the first outside.
Prints beta_2, Omega_2 and the omega_i they mean for Fig. 10's R1, nu, c_f;
fsilib.advisor.BETA_2PERCENT and OMEGA_2PERCENT are the alpha = 2 values.
"""
import time

import numpy as np
from scipy.optimize import brentq

import warnings

from fsilib import cases, fluids
from fsilib.responses import solve_shock

P = cases.FIG9
SI = cases.FIG10_SI
N = 6


def deviation(model, alpha, value, reference):
    fluid = fluids.Viscous(alpha, P["gamma"], value) if model == "viscous" else fluids.Acoustic(alpha, P["gamma"], value)
    return abs(solve_shock(fluid, P["W"], P["M"], N=N).max_tip_displacement / reference - 1) - 0.02


def crossing(model, alpha, scan, reference):
    """The parameter where the deviation crosses 2 %, entering from the potential side of the scan."""
    d = [deviation(model, alpha, v, reference) for v in scan]
    inside = [i for i, x in enumerate(d) if x < 0]
    i = inside[0]  # scans run from the potential side
    j = next(k for k in range(i, len(scan)) if d[k] > 0)
    return brentq(lambda v: deviation(model, alpha, v, reference), scan[j - 1], scan[j], rtol=1e-6)


def main():
    warnings.simplefilter("ignore")  # the viscous scan of alpha = 1.5 passes beta^(1/2)(alpha-1) < 10 on its way
    t0 = time.perf_counter()
    print(f"{'alpha':>6} {'beta_2':>12} {'omega_i (1/s)':>14} {'Omega_2':>12} {'omega_i (1/s)':>14}")
    for alpha in cases.FIG9_ALPHAS:
        reference = solve_shock(fluids.Potential(alpha, P["gamma"]), P["W"], P["M"], N=N).max_tip_displacement
        beta2 = crossing("viscous", alpha, np.geomspace(1e6, 1e2, 17), reference)
        Omega2 = crossing("acoustic", alpha, np.geomspace(1e-3, 1.0, 13), reference)
        print(f"{alpha:6g} {beta2:12.6g} {beta2 * SI['nu'] / SI['R1'] ** 2:14.6g} "
              f"{Omega2:12.6g} {Omega2 * SI['c_f'] / SI['R1']:14.6g}")
    print(f"({time.perf_counter() - t0:.0f} s; N = {N}; fsilib.advisor uses the alpha = 2 row)")


if __name__ == "__main__":
    main()
