#!/usr/bin/env python3
"""Campaign throughput: the paper's 30 s experiment flown N times (no parameters drawn) on the
embedded thread pool with 1 and 2 threads, and on a Dask LocalCluster with 1 and 2 worker
processes; the median of R runs of each, in flights per second and simulated seconds per wall
second (per core). A developer tool (README, "Robustness campaigns").

Usage: PYTHONPATH=build/python python3 scripts/campaign_bench.py [N=2000] [R=3]
"""
import os
import statistics
import sys
import tempfile
import time

import flatflight.campaign as fc


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    with tempfile.TemporaryDirectory() as tmp:
        spec = os.path.join(tmp, "bench.yaml")
        with open(spec, "w") as f:
            f.write(f"flights: {n}\nseed: 1\n")
        rows = []

        def measure(name, cores, run):
            times = []
            for _ in range(reps):
                t = time.perf_counter()
                run()
                times.append(time.perf_counter() - t)
            med = statistics.median(times)
            rows.append((name, med, n / med, 30.0 * n / med / cores))
            print(f"{name:<28} median {med:7.2f} s  {n / med:7.1f} flights/s  "
                  f"{30.0 * n / med / cores:7.0f} simulated s per wall s per core", flush=True)

        for threads in (1, 2):
            measure(f"threads={threads}", threads, lambda: fc.campaign(spec, threads=threads))
        from distributed import Client, LocalCluster

        for workers in (1, 2):
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                              dashboard_address=None, silence_logs=40) as cluster, \
                    Client(cluster) as client:
                measure(f"LocalCluster workers={workers}", workers,
                        lambda: fc.campaign(spec, client=client))


if __name__ == "__main__":
    main()
