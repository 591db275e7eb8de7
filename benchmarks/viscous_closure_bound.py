"""Where the 0.5 % bound of Fig. 9(a) lies for each viscous closure (the paper's, both walls').

    python benchmarks/viscous_closure_bound.py

Fig. 9(a)'s case (W = 0.3, M = 1/8, γ = 0.2, N = 6), 41 Stokes numbers over [3e3, 1e6]; the bound is
the last crossing of |1 − viscous/potential| = 0.5 %, interpolated in log-log
(:func:`fsilib.claims.half_percent_bound`). The two-wall kernels are the paper's at β/ρ(α)², so its
bound is the paper's times ρ(α)²: printed beside as the check.
"""
import time
import warnings

import numpy as np

from fsilib import claims
from fsilib._generated.boundary_layer import two_wall_ratio_np as two_wall_ratio
from fsilib.figures.fig9 import normalised_maxima
from fsilib.warnings import ValidityWarning


def main():
    warnings.simplefilter("ignore", ValidityWarning)
    beta = np.geomspace(3e3, 1e6, 41)
    print(f"{'alpha':>5} {'closure':>9} {'bound beta':>11} {'paper x rho^2':>13} {'|1-r| at 4e4':>12} {'max estimate':>12} {'s':>5}")
    for alpha in (2.0, 1.5):
        paper_bound = None
        for closure in ("paper", "two-wall"):
            start = time.perf_counter()
            r, _, err = normalised_maxima("viscous", "beta", beta, alpha, N=6, executor="serial", progress=False,
                                          closure=None if closure == "paper" else closure)
            bound = claims.half_percent_bound(beta, r)
            cross = bound[2] if bound else float("nan")
            paper_bound = cross if closure == "paper" else paper_bound
            check = paper_bound * float(two_wall_ratio(alpha)) ** 2 if closure == "two-wall" else cross
            at = float(np.exp(np.interp(np.log(4e4), np.log(beta), np.log(np.abs(1 - r)))))
            print(f"{alpha:5g} {closure:>9} {cross:11.4g} {check:13.4g} {100 * at:11.3f}% {err.max():12.2e} "
                  f"{time.perf_counter() - start:5.0f}")


if __name__ == "__main__":
    main()
