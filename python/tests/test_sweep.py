"""Sweeps through the real cosim on Dask: serial equivalence, failures, timeouts, resume, a
killed worker, and a scheduler with workers started as separate processes.

The reference for every result is a second path to the same numbers: the cases run one
after another in the client (no Dask), or `cosim run --case` on the written case file.
"""

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from conftest import ROOT, TINY_CASE, write_script, write_sweep
from lubejoint_sweep import load, run_sweep
from lubejoint_sweep.execute import dask_client

# Not results: they differ between runs of the same case.
RUN_DEPENDENT = ("wall_s",)


@pytest.fixture(scope="module")
def client():
    """A LocalCluster of 2 single-threaded worker processes, as the default sweep makes."""
    with dask_client(None, 2) as client:
        yield client


def summary(directory):
    table = pq.read_table(directory / "summary.parquet")
    return table.drop_columns(list(RUN_DEPENDENT)).to_pylist()


def timeseries(directory, case_id):
    return pq.read_table(directory / "runs" / f"{case_id}.parquet")


def live_members(pgid):
    """The processes of a process group that still run (zombies, waiting to be reaped by
    whoever inherited them, are done)."""
    members = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        state, group = fields[0], int(fields[2])
        if group == pgid and state != "Z":
            members.append(int(entry))
    return members


def direct_run(cosim, case_file, out_csv):
    """`cosim run --case` by hand, in the workspace root like the sweep."""
    return subprocess.run([cosim, "run", "--case", str(case_file), "--out", str(out_csv)],
                          cwd=ROOT, capture_output=True, text=True)


def assert_same_numbers(table, csv_path):
    """The Parquet time series holds the CSV's numbers as float64, each with its unit; the
    CSV is read here with numpy, a reader independent of the package's pyarrow one."""
    with open(csv_path) as f:
        names = f.readline().strip().split(",")
        units = f.readline().lstrip("#").strip().split(",")
    numbers = np.loadtxt(csv_path, delimiter=",", skiprows=2, ndmin=2)
    assert table.column_names == names
    assert numbers.shape == (table.num_rows, len(names))
    for j, (name, unit) in enumerate(zip(names, units)):
        field = table.schema.field(name)
        assert field.type == pa.float64() and field.metadata == {b"unit": unit.encode()}, name
        np.testing.assert_array_equal(table.column(name).to_numpy(), numbers[:, j], err_msg=name)


def test_two_workers_give_exactly_the_serial_results(tmp_path, cosim, client):
    # A key held at one value is a column of the summary but no axis of a figure.
    path = write_sweep(tmp_path, {"bearing.c": [1.5e-05, 2.5e-05],
                                  "mechanism.crank_speed_0": [200.0, 250.0],
                                  "bearing.model": ["dynamic"]})
    sweep = load(path)
    serial = run_sweep(sweep, tmp_path / "serial", serial=True, cosim=cosim, progress=False)
    dask = run_sweep(sweep, tmp_path / "dask", client=client, cosim=cosim, progress=False)
    assert (serial.ok, dask.ok) == (4, 4)

    rows = summary(tmp_path / "dask")
    assert rows == summary(tmp_path / "serial")
    assert [(r["bearing.c"], r["mechanism.crank_speed_0"]) for r in rows] == [
        (1.5e-05, 200.0), (1.5e-05, 250.0), (2.5e-05, 200.0), (2.5e-05, 250.0)]
    for row in rows:
        case = row["case"]
        assert timeseries(tmp_path / "dask", case).equals(timeseries(tmp_path / "serial", case))
        # cosim run by hand on the written case gives the same time series and summary.
        out = tmp_path / "by-hand" / f"{case}.csv"
        out.parent.mkdir(exist_ok=True)
        done = direct_run(cosim, tmp_path / "dask" / "cases" / f"{case}.toml", out)
        assert done.returncode == 0, done.stderr
        assert_same_numbers(timeseries(tmp_path / "dask", case), out)
        last = json.loads(out.with_name(f"{case}.summary.json").read_text())["revolutions"][-1]
        assert {k: row[k] for k in last} == last
        assert row["min_h_min"] > 0
    figures = sorted(p.name for p in (tmp_path / "dask" / "figures").iterdir())
    assert figures == ["min_h_min__bearing_c__mechanism_crank_speed_0.png"]
    header = (tmp_path / "dask" / "summary.csv").read_text().splitlines()[0].split(",")
    assert header[:7] == ["case", "bearing.c", "mechanism.crank_speed_0", "bearing.model",
                          "status", "message", "wall_s"]
    assert "min_h_min" in header and "max_p_max" in header


def test_a_case_with_a_bad_parameter_is_recorded_as_failed_and_the_others_finish(
        tmp_path, cosim, client):
    path = write_sweep(tmp_path, {"bearing.c": [2e-05, -1e-05, 3e-05]})
    outcome = run_sweep(load(path), tmp_path / "out", client=client, cosim=cosim,
                        progress=False)
    assert (outcome.ok, outcome.failed) == (2, 1)
    rows = summary(tmp_path / "out")
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    bad = rows[1]
    assert bad["min_h_min"] is None and bad["max_p_max"] is None
    # The message is cosim's own one-line error for that case file.
    by_hand = direct_run(cosim, tmp_path / "out" / "cases" / "case0001.toml",
                         tmp_path / "by-hand.csv")
    assert by_hand.returncode != 0
    assert bad["message"] == by_hand.stderr.strip().splitlines()[-1]
    named = re.search(r"bearing\.c = (\S+):", bad["message"])
    assert named and float(named.group(1)) == -1e-05, bad["message"]


def test_a_hanging_case_is_ended_by_the_timeout_with_its_whole_process_group(
        tmp_path, cosim, client):
    # The hang is real: 10 000 revolutions of the Finite model on the paper's mesh is hours of
    # cosim. The wrapper notes its process group and runs cosim as its child (not exec), so the
    # timeout must end a grandchild of the worker to finish the case.
    groups = tmp_path / "groups"
    wrapper = write_script(tmp_path / "cosim-wrapper", f"""#!/bin/sh
echo "$(ps -o pgid= $$)" >> {groups}
{cosim} "$@"
""")
    base = TINY_CASE.replace('model = "dynamic"', 'model = "finite"\nmesh = "paper"')
    path = write_sweep(tmp_path, {"run.revolutions": [0.05, 10000.0]}, base=base, timeout_s=8.0)
    rows = tmp_path / "out" / "rows"
    seen = {}

    def watch():
        # Results go to disk as they arrive: the quick case's row is there while the other
        # case still runs.
        deadline = time.monotonic() + 60
        while not (rows / "case0000.json").exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        seen.update(quick=(rows / "case0000.json").exists(),
                    hung=(rows / "case0001.json").exists())

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    start = time.monotonic()
    outcome = run_sweep(load(path), tmp_path / "out", client=client, cosim=wrapper,
                        progress=False)
    elapsed = time.monotonic() - start
    watcher.join(timeout=5)
    assert seen == {"quick": True, "hung": False}
    assert (outcome.ok, outcome.timeout) == (1, 1)
    table = pq.read_table(tmp_path / "out" / "summary.parquet").to_pylist()
    hung = table[1]
    assert hung["status"] == "timeout" and "timeout of 8 s" in hung["message"]
    # Not before the timeout, and well before the hours the case would take: the kill waits
    # up to 5 s for the pipes to close, the rest is slack for a loaded machine.
    assert 8.0 <= hung["wall_s"] < 20.0
    assert elapsed < 60.0
    for pgid in {int(line) for line in groups.read_text().split()}:
        _wait_for(lambda: not live_members(pgid), f"process group {pgid} to end", 10.0)


def test_a_rerun_skips_the_done_cases_and_runs_the_failed_and_new_ones(tmp_path, cosim, client):
    log = tmp_path / "invocations"
    wrapper = write_script(tmp_path / "cosim-wrapper", f"""#!/bin/sh
echo "$3" >> {log}
exec {cosim} "$@"
""")
    values = [1.5e-05, 2.5e-05, -1e-05]
    out = tmp_path / "out"

    def sweep(vary_c, **options):
        path = write_sweep(tmp_path, {"bearing.c": vary_c})
        return run_sweep(load(path), out, client=client, cosim=wrapper, progress=False,
                         **options)

    def invoked():
        return sorted(os.path.basename(line) for line in log.read_text().split())

    first = sweep(values)
    assert (first.ran, first.ok, first.failed) == (3, 2, 1)
    rows = {r["case"]: r for r in pq.read_table(out / "summary.parquet").to_pylist()}
    log.write_text("")

    again = sweep(values)
    assert (again.ran, again.skipped) == (1, 2)
    assert invoked() == ["case0002.toml"]  # failed cases run again
    log.write_text("")
    kept = sweep(values, rerun_failed=False)
    assert (kept.ran, kept.skipped) == (0, 3) and invoked() == []

    grown = sweep(values + [3.5e-05], rerun_failed=False)
    assert (grown.ran, grown.ok) == (1, 1) and invoked() == ["case0003.toml"]
    after = {r["case"]: r for r in pq.read_table(out / "summary.parquet").to_pylist()}
    assert list(after) == ["case0000", "case0001", "case0002", "case0003"]
    for case in ("case0000", "case0001"):
        assert after[case] == rows[case]  # the very rows of the first run, wall_s included


def test_a_worker_killed_mid_case_has_its_case_run_again(tmp_path, cosim):
    # On its first start for case0001 the wrapper records its worker (its parent) and waits;
    # the test kills that worker process with SIGKILL. Every later start runs cosim.
    log = tmp_path / "invocations"
    mark = tmp_path / "worker-pid"
    wrapper = write_script(tmp_path / "cosim-wrapper", f"""#!/bin/sh
echo "$3" >> {log}
case "$3" in
  *case0001.toml)
    if [ ! -e {mark} ]; then
      echo "$PPID $$" > {mark}.partial && mv {mark}.partial {mark}
      exec sleep 120
    fi;;
esac
exec {cosim} "$@"
""")
    path = write_sweep(tmp_path, {"bearing.c": [1.5e-05, 2e-05, 2.5e-05, 3e-05]})
    killed = {}

    def kill_the_worker():
        deadline = time.monotonic() + 120
        while not mark.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        worker, waiting = map(int, mark.read_text().split())
        os.kill(worker, signal.SIGKILL)
        killed.update(worker=worker, waiting=waiting)

    killer = threading.Thread(target=kill_the_worker, daemon=True)
    killer.start()
    outcome = run_sweep(load(path), tmp_path / "out", workers=2, cosim=wrapper, progress=False)
    killer.join(timeout=5)
    assert killed, "the wrapper never started case0001"
    assert outcome.ok == 4
    starts = [os.path.basename(line) for line in log.read_text().split()]
    assert starts.count("case0001.toml") == 2
    # The waiting command died with its worker (it would sleep for 120 s otherwise).
    _wait_for(lambda: not live_members(killed["waiting"]), "the waiting command to end", 10.0)
    row = json.loads((tmp_path / "out" / "rows" / "case0001.json").read_text())
    assert row["status"] == "ok"
    serial = run_sweep(load(path), tmp_path / "serial", serial=True, cosim=cosim,
                       progress=False)
    assert serial.ok == 4
    assert summary(tmp_path / "out") == summary(tmp_path / "serial")


def _wait_for(predicate, what, timeout_s=60.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def test_a_sweep_through_a_scheduler_and_two_workers_started_by_hand(tmp_path, cosim):
    # `python -m dask`, not the `dask` script: the script's #! line names the interpreter of the
    # venv it was installed into, which is not this one in a copied venv.
    dask = [sys.executable, "-m", "dask"]
    scheduler_file = tmp_path / "scheduler.json"
    quiet = dict(stdout=subprocess.DEVNULL, stderr=open(tmp_path / "dask.log", "w"))
    processes = [subprocess.Popen(
        [*dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--scheduler-file", str(scheduler_file)], **quiet)]
    try:
        _wait_for(scheduler_file.exists, "the scheduler file")
        _wait_for(lambda: "address" in scheduler_file.read_text(), "the scheduler address")
        address = json.loads(scheduler_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for name in ("w1", "w2"):
            processes.append(subprocess.Popen(
                [*dask, "worker", address, "--name", name, "--nworkers", "1", "--nthreads", "1",
                 "--host", "127.0.0.1", "--no-dashboard"], **quiet))
        from distributed import Client

        with Client(address) as client:
            client.wait_for_workers(2, timeout=60)
            workers = set(client.scheduler_info()["workers"])
        assert all(w.startswith("tcp://127.0.0.1:") for w in workers), workers

        path = write_sweep(tmp_path, {"bearing.c": [1.5e-05, 2e-05, 2.5e-05, 3e-05]})
        done = subprocess.run(
            [sys.executable, "-m", "lubejoint_sweep", "sweep", str(path), "--out",
             str(tmp_path / "out"), "--scheduler", address, "--cosim", cosim, "--no-progress"],
            capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert "4 case(s) run (4 ok, 0 failed, 0 timeout)" in done.stdout
        used = {json.loads(p.read_text())["worker"] for p in (tmp_path / "out/rows").iterdir()}
        assert used == workers  # both workers ran cases

        serial = run_sweep(load(path), tmp_path / "serial", serial=True, cosim=cosim,
                           progress=False)
        assert serial.ok == 4
        assert summary(tmp_path / "out") == summary(tmp_path / "serial")
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
