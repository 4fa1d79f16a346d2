"""Robustness campaigns from Python, on this machine's threads or on a Dask cluster.

    import flatflight.campaign as fc
    r = fc.campaign("config/robustness.yaml")                        # threads, here
    r = fc.campaign("config/robustness.yaml", client=dask_client)    # a Dask cluster
    r["csv"], r["summary"], r["table"]

The spec is resolved once into one text (its base configuration inline), so the workers read
no file. The flights are cut into chunks of consecutive jobs; each chunk is one Dask task that
runs the C++ batch runner with the GIL released and returns its rows of flights.csv. The rows
are gathered in job order, so the table is the same bytes as the threads' one; a task whose
worker dies is run again by the scheduler (its result replaces nothing: a task's result is
taken once). Command line: python3 -m flatflight.campaign SPEC --dask tcp://HOST:8786 --out DIR
(what `flatflight campaign SPEC --dask ADDRESS` runs).
"""

import argparse
import json
import os
import sys

from . import _flatflight


def run_chunk(resolved, first, last, threads=1):
    """One task: the rows of jobs [first, last)."""
    return _flatflight._campaign_run(resolved, first, last, threads)


def campaign(spec_path, client=None, out_dir=None, chunk_jobs=None, threads=0):
    """Flies the campaign; returns a dict with csv (flights.csv text), summary (a dict, as
    summary.json) and table (the text `flatflight campaign` prints). With out_dir, writes
    flights.csv, summary.json and base.yaml there as `flatflight campaign --out` does: a new,
    empty or earlier-run directory only, replaced whole (flatflight.Error otherwise)."""
    resolved, jobs, name = _flatflight._campaign_resolve(os.fspath(spec_path))
    header = _flatflight._campaign_header(resolved)
    if client is None:
        rows = run_chunk(resolved, 0, jobs, threads)
    else:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        chunk = chunk_jobs or max(1, -(-jobs // (8 * workers)))
        futures = [client.submit(run_chunk, resolved, i, min(i + chunk, jobs), 1, pure=False)
                   for i in range(0, jobs, chunk)]
        rows = "".join(client.gather(futures))
    csv = header + rows
    summary, table = _flatflight._campaign_report(resolved, csv, os.fspath(spec_path), name)
    result = {"csv": csv, "summary": json.loads(summary), "table": table, "jobs": jobs}
    if out_dir:
        _flatflight._campaign_write(resolved, csv, summary, os.fspath(out_dir))
    return result


def connect(address, timeout_s=10.0):
    """A Dask client of the scheduler at address, or ConnectionError naming it."""
    from distributed import Client
    from distributed.comm.addressing import parse_address, parse_host_port

    # Parsed before any Client exists: a Client that fails on its address can hang the next
    # one of the process in its destructor (seen with Debian's distributed 2022.12).
    try:
        scheme, location = parse_address(address)
        if scheme in ("tcp", "tls"):
            parse_host_port(location)
    except (ValueError, TypeError) as e:
        raise ConnectionError(f"--dask '{address}' is not allowed: not a scheduler address "
                              f"such as tcp://127.0.0.1:8786 ({e})") from None
    try:
        return Client(address, timeout=timeout_s)
    except (OSError, TimeoutError) as e:
        raise ConnectionError(f"--dask {address}: no Dask scheduler answered within "
                              f"{timeout_s:g} s ({type(e).__name__}: {e})") from None


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m flatflight.campaign",
                                description="fly a campaign on a Dask cluster")
    p.add_argument("spec")
    p.add_argument("--dask", required=True, help="the scheduler, e.g. tcp://127.0.0.1:8786")
    p.add_argument("--out", default="out/campaign")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to reach the scheduler")
    a = p.parse_args(argv)
    try:
        client = connect(a.dask, a.timeout)
    except ConnectionError as e:
        print(f"flatflight campaign: error: {e}", file=sys.stderr)
        return 1
    with client:
        r = campaign(a.spec, client=client, out_dir=a.out)
    print(r["table"], end="")
    print(f"wrote {a.out}/flights.csv, summary.json ({r['jobs']} flights on the cluster)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
