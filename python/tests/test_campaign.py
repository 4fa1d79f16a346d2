"""Campaigns from Python: threads against a real Dask LocalCluster of 2 worker processes (the
same rows), a worker killed mid-campaign (every flight exactly once), an address with no
scheduler (a clear error in bounded time)."""

import csv
import io
import os
import signal
import threading
import time

import pytest

import flatflight
import flatflight.campaign as fc

distributed = pytest.importorskip("distributed", reason="Debian python3-distributed")

SPEC = """
set: [simulation.duration_s={duration}, simulation.metrics_start_s=1]
flights: {flights}
seed: 5
controllers: [flatness, pid_ff]
parameters:
  vehicle.mass_kg: {{dist: uniform, low: 0.7, high: 1.3, scale_base: true}}
  environment.wind.mean_ned_mps: {{dist: uniform, low: [-3, -3, 0], high: [3, 3, 0]}}
  environment.motion_capture.latency_s: {{dist: uniform, low: 0, high: 0.04}}
"""


def spec(tmp_path, flights, duration):
    p = tmp_path / "c.yaml"
    p.write_text(SPEC.format(flights=flights, duration=duration))
    return p


@pytest.fixture(scope="module")
def cluster():
    c = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                 dashboard_address=None, silence_logs=40)
    yield c
    c.close()


def test_threads_and_a_dask_cluster_give_the_same_bytes(tmp_path, cluster):
    s = spec(tmp_path, 30, 6)
    here = fc.campaign(s)
    with distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        there = fc.campaign(s, client=client, out_dir=tmp_path / "out")
    assert there["csv"] == here["csv"]
    assert (tmp_path / "out" / "flights.csv").read_text() == here["csv"]
    assert there["summary"] == here["summary"]
    assert "nan" not in here["csv"]


def test_a_worker_killed_mid_campaign_loses_and_doubles_nothing(tmp_path, cluster):
    s = spec(tmp_path, 500, 30)  # 1000 flights of 30 s, about 6-12 s of work on 2 workers
    with distributed.Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
        result, errors = {}, []

        def run():
            try:
                result.update(fc.campaign(s, client=client, chunk_jobs=10))
            except Exception as e:  # noqa: BLE001 - reported below
                errors.append(e)

        t = threading.Thread(target=run)
        t.start()
        time.sleep(1.5)
        assert t.is_alive() and not errors, f"the campaign ended too soon: {errors}"
        os.kill(pids[0], signal.SIGKILL)
        t.join(timeout=300)
        assert not t.is_alive() and not errors, errors
        restarted = list(client.run(os.getpid).values())
    assert pids[0] not in restarted  # the nanny started a new worker process
    rows = list(csv.DictReader(io.StringIO(result["csv"])))
    keys = [(r["flight"], r["controller"]) for r in rows]
    assert len(keys) == 1000 and len(set(keys)) == 1000
    assert [int(r["flight"]) for r in rows] == sorted(int(r["flight"]) for r in rows)
    # The rows of the killed worker's tasks were flown again: the same as on threads.
    assert result["csv"] == fc.campaign(s)["csv"]


def test_an_address_without_a_scheduler_is_a_clear_error_in_bounded_time():
    start = time.time()
    with pytest.raises(ConnectionError, match=r"--dask tcp://127.0.0.1:9: no Dask scheduler"):
        fc.connect("tcp://127.0.0.1:9", timeout_s=2)
    assert time.time() - start < 10


def test_text_that_is_no_address_is_refused_by_name_without_a_traceback(tmp_path, capsys):
    with pytest.raises(ConnectionError, match=r"--dask 'not an address' is not allowed"):
        fc.connect("not an address", timeout_s=2)
    spec = tmp_path / "spec.yaml"
    spec.write_text("flights: 1\n")
    assert fc.main([str(spec), "--dask", "not an address", "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert "is not allowed: not a scheduler address" in err and "Traceback" not in err


def test_the_command_line_flies_on_a_scheduler_and_workers_started_as_programs(tmp_path):
    # `flatflight campaign SPEC --dask ADDRESS` against Debian's dask-scheduler and dask-worker.
    import socket
    import subprocess

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    s = spec(tmp_path, 20, 5)
    procs = [subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--dashboard-address", ":0"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        procs.append(subprocess.Popen(["dask-worker", address, "--nworkers", "2", "--nthreads",
                                       "1", "--no-dashboard"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        with distributed.Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        binary = os.environ.get("FLATFLIGHT_BIN", "build/flatflight")
        res = subprocess.run([binary, "campaign", str(s), "--dask", address, "--out",
                              str(tmp_path / "cli")], capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        assert "40 flights on the cluster" in res.stdout
        assert (tmp_path / "cli" / "flights.csv").read_text() == fc.campaign(s)["csv"]
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            p.wait(timeout=30)


def test_campaign_plot_writes_the_three_figures(tmp_path):
    import subprocess

    from flatflight.plot import CAMPAIGN_FIGURES

    s = spec(tmp_path, 10, 4)
    binary = os.environ.get("FLATFLIGHT_BIN", "build/flatflight")
    res = subprocess.run([binary, "campaign", str(s), "--plot", "--map",
                          "vehicle.mass_kg,environment.motion_capture.latency_s", "--out",
                          str(tmp_path / "out")], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    for name in CAMPAIGN_FIGURES:
        p = tmp_path / "out" / name
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000, name
    bad = subprocess.run([binary, "campaign", str(s), "--plot", "--map", "vehicle.nothing,x",
                          "--out", str(tmp_path / "bad")], capture_output=True, text=True)
    assert bad.returncode != 0 and "failure map needs two drawn values" in bad.stderr
    assert not (tmp_path / "bad").exists()


def test_out_dir_is_the_transactional_writers(tmp_path):
    # A symlink planted at the old temporary name was followed and its target overwritten; a
    # folder with foreign files was written into, an old base.yaml left beside new results.
    s = spec(tmp_path, 2, 2)
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    (out / "flights.csv.tmp").symlink_to(victim)
    with pytest.raises(flatflight.Error, match="which flatflight did not write"):
        fc.campaign(s, out_dir=out)
    assert victim.read_text() == "keep"
    fresh = tmp_path / "fresh"
    r = fc.campaign(s, out_dir=fresh)
    assert sorted(p.name for p in fresh.iterdir()) == [
        ".flatflight-run", "base.yaml", "flights.csv", "summary.json"]
    assert (fresh / "flights.csv").read_text() == r["csv"]
    assert oct(fresh.stat().st_mode & 0o777) == oct(0o777 & ~_umask())
    fc.campaign(s, out_dir=fresh)  # an earlier run: replaced whole
    assert (fresh / "flights.csv").read_text() == r["csv"]


def _umask():
    mask = os.umask(0o22)
    os.umask(mask)
    return mask
