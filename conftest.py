"""Project-wide pytest set-up (applies to tests/ and to the notebooks run by nbval)."""
import os

# Notebooks read FSILIB_QUICK to shrink their grids under the test suite; the same code runs the
# full-size figures when executed by hand. Set before nbval starts any kernel (kernels inherit it).
os.environ.setdefault("FSILIB_QUICK", "1")
os.environ.setdefault("MPLBACKEND", "Agg")
