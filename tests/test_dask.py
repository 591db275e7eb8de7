"""Sweeps on a dask.distributed cluster: a real LocalCluster of worker processes (loopback only)
computes the same design curve as the serial sweep, bit for bit (the same functions on the same
inputs; only where they run differs)."""
import numpy as np
from distributed import Client, LocalCluster

from fsilib.sweeps import sweep


def test_local_cluster_sweep_is_the_serial_sweep():
    W = np.geomspace(0.1, 2.0, 7)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1") as cluster, Client(cluster) as client:
        for fluid, kw in (("potential", {}), ("viscous", {"beta": 1000.0})):
            remote = sweep(fluid, "W", W, M=0.125, alpha=2.0, gamma=0.2, N=3, executor=client, **kw)
            serial = sweep(fluid, "W", W, M=0.125, alpha=2.0, gamma=0.2, N=3, executor="serial", **kw)
            assert np.array_equal(remote.values, serial.values), fluid
            assert np.array_equal(remote.coords["error_estimate"].values, serial.coords["error_estimate"].values)
        assert len(client.scheduler_info()["workers"]) == 2
