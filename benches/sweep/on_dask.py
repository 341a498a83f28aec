"""The Dask leg of benches/sweep.sh: a study on a 2-worker LocalCluster (one thread a worker
process); prints the seconds the sweep took, the cluster's start not included.
Usage: python benches/sweep/on_dask.py STUDY.toml OUT"""

import sys
import time

from distributed import Client, LocalCluster

import lampyr

if __name__ == "__main__":
    study, out = sys.argv[1], sys.argv[2]
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0"
    ) as cluster, Client(cluster) as client:
        start = time.perf_counter()
        lampyr.sweep(study, out=out, client=client, progress=False)
        print(time.perf_counter() - start)
