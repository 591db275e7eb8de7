"""The paper's parameter sets, defined once and reused by tests, notebooks, figures and reference data.

Every entry is dimensionless (W, M, alpha, gamma, and beta or Omega where the fluid model needs it).
"""

#: Figures 2, 6: the response function H_1(t)
FIG2 = dict(W=1.0, M=0.125, alpha=2.0, gamma=0.2)
#: Figures 3 (viscous velocity kernel Q_3), 4 (acoustic pressure kernel K_2), 5 (acoustic C_i, C_m^n)
FIG3 = dict(alpha=2.0, gamma=0.2, beta=500.0)
FIG4 = dict(alpha=2.0, gamma=0.2, Omega=1.0)
FIG5A_ALPHAS = (2.0, 1.5)
#: Figures 7, 8: design curves over W for the sine shock
FIG7 = dict(M=0.125, alpha=2.0, gamma=0.2)
#: Figures 9, 10: maxima of the relative tip displacement at W = 0.3
FIG9 = dict(W=0.3, M=0.125, gamma=0.2)
FIG9_ALPHAS = (2.0, 1.5)
#: Figure 10's dimensional data (SI units)
FIG10_SI = dict(R1=0.2, nu=1e-6, c_f=1500.0)
#: the paper's printed eigenvalues (section 2)
PAPER_LAMBDAS = (1.8751, 4.6941, 7.8548, 10.9955, 14.1372)
