"""fsilib: a clamped-free elastic cylinder in a rigid coaxial tube of fluid, under transient motion.

A reference implementation of the semi-analytical model of the paper (``shared/paper``): beam
modes, potential / viscous boundary-layer / acoustic fluid models, the coupled Laplace-domain modal
system, numerical Laplace inversion and the responses to a sine-wave shock.
"""
__version__ = "0.1.0"
