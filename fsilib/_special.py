"""Exponentially scaled modified Bessel functions for the generated kernels.

The generated code (``fsilib/_generated``) calls exactly these four functions:

=============  =====================  =========================================================
name           value                  notes
=============  =====================  =========================================================
``ive_np``     e^{-z} I_nu(z)         scipy's ``ive`` scales by e^{-|Re z|}; the phase factor
                                      e^{|Re z| - z} turns it into the e^{-z} scaling for complex z
``kve_np``     e^{+z} K_nu(z)         scipy's ``kve`` already scales by e^{+z} for complex z
``ive_mp``     e^{-z} I_nu(z)         mpmath, at the caller's working precision
``kve_mp``     e^{+z} K_nu(z)         mpmath, at the caller's working precision
=============  =====================  =========================================================

With these, products such as I_1(kappa r) K_1(kappa alpha) are evaluated as
e^{-kappa (alpha - r)} * (scaled factors): no overflow for large |kappa| in double precision.
"""
import mpmath
import numpy as np
import scipy.special as _sc

__all__ = ["ive_np", "kve_np", "ive_mp", "kve_mp"]


def ive_np(nu, z):
    """e^{-z} I_nu(z) for real or complex z (numpy arrays broadcast)."""
    z = np.asarray(z)
    scaled = _sc.ive(nu, z)
    if np.iscomplexobj(z):
        return scaled * np.exp(np.abs(z.real) - z)
    return scaled * np.exp(np.abs(z) - z)


def kve_np(nu, z):
    """e^{z} K_nu(z) for real or complex z with Re z > 0 (numpy arrays broadcast)."""
    return _sc.kve(nu, np.asarray(z))


def ive_mp(nu, z):
    """e^{-z} I_nu(z) at mpmath's current working precision."""
    return mpmath.besseli(nu, z) * mpmath.exp(-z)


def kve_mp(nu, z):
    """e^{z} K_nu(z) at mpmath's current working precision."""
    return mpmath.besselk(nu, z) * mpmath.exp(z)
