"""Accuracy and cost of the acoustic inversion against its frequency coverage.

    python benchmarks/acoustic_coverage.py [--quick] [--cases I,J,...]

The acoustic model has undamped poles at every frequency, so the error of a sine-shock maximum
depends on how far beyond max(ω_N, 1) the inversion sums (``solve_shock(max_frequency=)``). For
α = 2, γ = 0.2, Ω = 1, M = 1/8 and (W, N) = (0.1, 3), (0.3, 3), (0.3, 6), (1, 3), and for fluids whose
first resonances lie just above the default coverage (α = 1.6, γ = 0.25, Ω = 0.35, 0.7, 2 with W = 0.6,
M = 0.15, N = 1 and 2; α = 3, γ = 0.25, Ω = 0.5 with W = 1, M = 0.3; α = 2, γ = 0.2, Ω = 0.1 and 0.01;
and Ω = 1e-3 and 1e-5, whose first band lies beyond 8 × the coverage save for W = 1, N = 6 at 1e-3;
and two cases of dense bands at high coverage, α = 2, γ = 0.2, Ω = 1, W = 3, N = 6 and α = 1.5,
γ = 0.25, Ω = 2, W = 1, N = 3, M = 0.15, where the second series reaches twice the coverage),
this prints, per
coverage factor 1, 2, 4, 8 of max(ω_N, 1): the error of max|x(1,t)| and of max|ẍ_a(1,t)|/(1/2)
against a reference at 32 × (on the same window), the error estimate of each (it must bound the
error: "ok" / "UNDER"), the samples drawn and the CPU time. ``--quick``: the first case only.
The README's statement on the acoustic error estimate is this table.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from fsilib.fluids import Acoustic  # noqa: E402
from fsilib.inverted import MAX_INVERSION_PERIODS  # noqa: E402
from fsilib.responses import SharedKernels, solve_shock  # noqa: E402

#: (α, γ, Ω), W, M, N
CASES = [((2.0, 0.2, 1.0), 0.1, 0.125, 3), ((2.0, 0.2, 1.0), 0.3, 0.125, 3), ((2.0, 0.2, 1.0), 0.3, 0.125, 6),
         ((2.0, 0.2, 1.0), 1.0, 0.125, 3), ((1.6, 0.25, 0.35), 0.6, 0.15, 1), ((1.6, 0.25, 0.7), 0.6, 0.15, 1),
         ((1.6, 0.25, 0.7), 0.6, 0.15, 2), ((1.6, 0.25, 2.0), 0.6, 0.15, 1), ((3.0, 0.25, 0.5), 1.0, 0.3, 1),
         ((2.0, 0.2, 0.1), 0.1, 0.125, 3), ((2.0, 0.2, 0.01), 0.3, 0.125, 3),
         ((2.0, 0.2, 1e-3), 0.1, 0.125, 3), ((2.0, 0.2, 1e-3), 1.0, 0.125, 6), ((2.0, 0.2, 1e-5), 1.0, 0.125, 6),
         ((2.0, 0.2, 1.0), 3.0, 0.125, 6), ((1.5, 0.25, 2.0), 1.0, 0.15, 3)]
FACTORS = (1, 2, 4, 8)
REFERENCE_FACTOR = 32
QUANTITIES = (("max_tip_displacement", "max|x|"), ("max_tip_acceleration_ratio", "acc. ratio"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the first case only")
    ap.add_argument("--cases", help="comma-separated indices into CASES (default: all)")
    args = ap.parse_args(argv)
    cases = CASES[:1] if args.quick else CASES
    if args.cases:
        cases = [CASES[int(i)] for i in args.cases.split(",")]
    print(f"load average {os.getloadavg()[0]:.1f}; reference: coverage {REFERENCE_FACTOR} x max(omega_N, 1) "
          "(or less where the row says so)")
    print("alpha, gamma, Omega | W | M | N | coverage | " + " | ".join(f"{label} error | estimate" for _, label in QUANTITIES)
          + " | samples | CPU s")
    held = total = 0
    for params, W, M, N in cases:
        fluid = Acoustic(*params)
        t0 = time.process_time()
        default = solve_shock(fluid, W, M, N=N)
        cpu_default = time.process_time() - t0
        wN, window = default.settings["max_frequency"], default.settings["inversion_window"]
        # the reference's coverage: 32 x, or the largest power of two the inversion accepts (W = 3: 16 x)
        ref_factor = REFERENCE_FACTOR
        while ref_factor * wN * window > MAX_INVERSION_PERIODS:
            ref_factor //= 2
        ref = solve_shock(fluid, W, M, N=N, kernels=SharedKernels(fluid, N, window, ref_factor * wN))
        for factor in FACTORS:
            t0 = time.process_time()
            got = default if factor == 1 else solve_shock(fluid, W, M, N=N, max_frequency=factor * wN)
            cpu = cpu_default if factor == 1 else time.process_time() - t0
            cells = []
            for q, _ in QUANTITIES:
                err = abs(float(getattr(got, q)) - float(getattr(ref, q)))
                bound = got.error_estimate[q] + ref.error_estimate[q]
                held += err <= bound
                total += 1
                cells.append(f"{err:.2e} | {got.error_estimate[q]:.2e} {'ok' if err <= bound else 'UNDER'}")
            print(f"{', '.join(f'{p:g}' for p in params)} | {W:g} | {M:g} | {N} | {factor} x {wN:.4g} | " + " | ".join(cells)
                  + f" | {got.settings['samples']} | {cpu:.2f}" + (f" | reference {ref_factor} x" if ref_factor != REFERENCE_FACTOR
                                                                  else ""), flush=True)
    print(f"estimate (plus the reference's) bounds the error in {held} of {total} comparisons")
    return 0 if held == total else 1


if __name__ == "__main__":
    sys.exit(main())
