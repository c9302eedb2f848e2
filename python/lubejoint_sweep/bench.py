"""``python -m lubejoint_sweep bench``: what Dask buys and what it costs.

1. Speed-up: the same sweep (a grid of real cases from a base case) on a LocalCluster of one
   worker and of two, timed from the first submit to the last row on disk; the clusters are
   started before the clock runs, as a long sweep amortises that.
2. Scheduling overhead per case: many cases whose command does nothing but write a valid
   result (a shell script standing in for cosim), once through one Dask worker and once
   serially in this process; the difference per case is what the scheduler, the
   serialisation and the result transfer add.
"""

from __future__ import annotations

import stat
import statistics
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from .execute import dask_client, find_cosim, run_sweep, usable_cores, workspace_root
from .runner import CaseTask, run_case
from .spec import load

NOOP_COSIM = """#!/bin/sh
# Stands in for cosim: writes a one-row time series and a one-revolution summary, nothing else.
while [ $# -gt 0 ]; do
  if [ "$1" = --out ]; then out="$2"; shift; fi
  shift
done
printf 'time,x\\n0,0\\n' > "$out"
printf '{"revolutions": [{"revolution": 1, "min_h_min": 1e-6}]}' > "${out%.csv}.summary.json"
"""


def add_arguments(parser) -> None:
    root = workspace_root() or Path.cwd()
    parser.add_argument("--sweep", default=str(root / "examples/sweeps/bench.toml"),
                        help="the sweep to time (default: examples/sweeps/bench.toml, 16 cases)")
    parser.add_argument("--rounds", type=int, default=3,
                        help="timed runs of each configuration (the median is reported)")
    parser.add_argument("--noop-cases", type=int, default=200,
                        help="cases of the no-op command for the overhead")
    parser.add_argument("--cosim", help="the cosim executable (default: the workspace's release build)")


@dataclass
class Timing:
    elapsed_s: float
    # The sum of the cases' own wall times (cosim start to exit, on their workers).
    case_s: float


def _timed_sweep(sweep, client, out: Path, cosim: str) -> Timing:
    import pyarrow.parquet as pq

    start = time.perf_counter()
    outcome = run_sweep(sweep, out, client=client, cosim=cosim, progress=False)
    elapsed = time.perf_counter() - start
    if outcome.ok != len(sweep.cases()):
        raise RuntimeError(f"bench sweep had failures: {outcome}; see {out}/summary.csv")
    case_s = sum(pq.read_table(out / "summary.parquet", columns=["wall_s"])["wall_s"].to_pylist())
    return Timing(elapsed, case_s)


def _load_average() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "unknown"


def main(args) -> int:
    cosim = find_cosim(args.cosim)
    sweep = load(args.sweep)
    sweep.metrics = []  # the figures are not what is timed
    n_cases = len(sweep.cases())
    load_before = _load_average()
    with tempfile.TemporaryDirectory(prefix="lubejoint-sweep-bench-") as tmp:
        tmp = Path(tmp)
        times = {}
        for workers in (1, 2):
            with dask_client(None, workers) as client:
                times[workers] = [
                    _timed_sweep(sweep, client, tmp / f"w{workers}-r{r}", cosim)
                    for r in range(args.rounds)
                ]
        load_after_speedup = _load_average()
        median = {w: statistics.median(t.elapsed_s for t in ts) for w, ts in times.items()}
        case_median = {w: statistics.median(t.case_s for t in ts) for w, ts in times.items()}
        speedup = median[1] / median[2]
        # The speed-up splits into how busy the two workers were (1: a cosim always running on
        # each; less: time lost to scheduling, transfers and the last case alone) and how much
        # slower each case ran beside another (1: the cores were free; more: they were shared,
        # with each other's memory traffic or with other load on the machine).
        busy = case_median[2] / (2 * median[2])
        slowdown = case_median[2] / case_median[1]

        noop = tmp / "noop-cosim"
        noop.write_text(NOOP_COSIM)
        noop.chmod(noop.stat().st_mode | stat.S_IXUSR)
        case_path = tmp / "unused.toml"
        tasks = [
            CaseTask(f"noop{i:05d}", "", str(case_path), str(noop), 60.0, str(tmp))
            for i in range(args.noop_cases)
        ]
        start = time.perf_counter()
        for task in tasks:
            assert run_case(task).row["status"] == "ok"
        serial_s = time.perf_counter() - start
        from distributed import wait

        with dask_client(None, 1) as client:
            client.submit(run_case, tasks[0], pure=False).result()  # warm the worker
            start = time.perf_counter()
            futures = [client.submit(run_case, t, pure=False) for t in tasks]
            wait(futures)
            dask_s = time.perf_counter() - start
            bad = [f for f in futures if f.result().row["status"] != "ok"]
            if bad:
                raise RuntimeError(f"{len(bad)} no-op cases failed")

    per_case_serial_ms = 1e3 * serial_s / len(tasks)
    per_case_dask_ms = 1e3 * dask_s / len(tasks)
    overhead_ms = per_case_dask_ms - per_case_serial_ms
    print(f"sweep {args.sweep}: {n_cases} cases, cosim {cosim}, {usable_cores()} cores, "
          f"load average before {load_before}, after {load_after_speedup}")
    for workers, ts in times.items():
        print(f"  {workers} worker(s): " + ", ".join(f"{t.elapsed_s:.2f} s" for t in ts)
              + f" (median {median[workers]:.2f} s; cases' own wall times summed: median "
              f"{case_median[workers]:.2f} s)")
    print(f"  speed-up 2 vs 1 worker: {speedup:.2f}x = 2 x busy {busy:.2f} / "
          f"per-case slowdown {slowdown:.2f}")
    print(f"no-op cases: {len(tasks)}; serial {per_case_serial_ms:.1f} ms/case, "
          f"1 Dask worker {per_case_dask_ms:.1f} ms/case; "
          f"scheduling overhead {overhead_ms:.1f} ms/case")
    return 0
