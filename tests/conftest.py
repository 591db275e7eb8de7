import mpmath
import pytest


@pytest.fixture(autouse=True)
def _reset_mpmath():
    """Every test starts and ends at mpmath's default precision (as mpmath's own suite does)."""
    mpmath.mp.dps = 15
    yield
    prec = mpmath.mp.prec
    mpmath.mp.dps = 15
    assert prec == 53, f"a test or fsilib call left mpmath.mp.prec = {prec} (leaked precision)"
