"""fsilib.parallel: BLAS thread limits are scoped (restored on exit) and pool workers have one thread."""
import numpy  # noqa: F401  (loads the BLAS library the limits act on)
import pytest
from threadpoolctl import threadpool_info

from fsilib.parallel import blas_threads, cores, process_pool


def _blas_threads():
    return sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})


def test_blas_threads_is_scoped():
    before = _blas_threads()
    assert before, "no BLAS library found by threadpoolctl: the limit would do nothing"
    with blas_threads(1):
        assert _blas_threads() == [1]
    assert _blas_threads() == before


def test_pool_workers_have_one_blas_thread():
    with process_pool(max_workers=1) as pool:
        assert pool.submit(_blas_threads).result() == [1]


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="n = 0"):
        with blas_threads(0):
            pass
    with pytest.raises(ValueError, match="max_workers"):
        process_pool(max_workers=0)
    assert cores() >= 1
