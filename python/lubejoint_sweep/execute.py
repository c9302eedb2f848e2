"""Running a sweep: the cases on Dask (or serially), rows streamed to disk, resuming.

Layout of the output directory::

    cases/<case>.toml     the full case file of each sample (rerun one with cosim run --case)
    rows/<case>.json      one per finished case, written the moment its result arrives
    runs/<case>.parquet   each ok case's time series
    summary.parquet, summary.csv, figures/*.png

A rerun skips the cases whose row says ok for the same case text; failed and timed-out cases
run again (a failure may be an environment that has since been fixed, a timeout one that was
too short), unless ``rerun_failed=False``.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import sys
import uuid
from dataclasses import dataclass
from pathlib import Path

from . import plots, summary
from .runner import CaseResult, CaseTask, run_case
from .spec import Case, Sweep

# Dask reruns a task that raised this many more times; a worker that dies mid-case is
# handled by the scheduler, which reschedules its tasks (up to distributed's
# scheduler.allowed-failures deaths per task) on the workers left.
RETRIES = 2


class CosimNotFound(RuntimeError):
    pass


def workspace_root() -> Path | None:
    """The Cargo workspace this package sits in (an editable install), if any."""
    here = Path(__file__).resolve()
    for directory in here.parents:
        manifest = directory / "Cargo.toml"
        if manifest.is_file() and "[workspace]" in manifest.read_text():
            return directory
    return None


def find_cosim(explicit: str | None = None) -> str:
    """``--cosim``, else $LUBEJOINT_COSIM, else the workspace's release build, else PATH."""
    candidates = []
    if explicit:
        candidates.append(("--cosim", explicit))
    elif os.environ.get("LUBEJOINT_COSIM"):
        candidates.append(("LUBEJOINT_COSIM", os.environ["LUBEJOINT_COSIM"]))
    else:
        root = workspace_root()
        if root is not None:
            target = Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
            candidates.append(("the workspace's release build", str(target / "release/cosim")))
        on_path = shutil.which("cosim")
        if on_path:
            candidates.append(("PATH", on_path))
    for origin, candidate in candidates:
        path = Path(candidate)
        if path.is_file() and os.access(path, os.X_OK):
            return str(path.resolve())
    tried = ", ".join(f"{c} ({o})" for o, c in candidates) or "nothing"
    raise CosimNotFound(
        f"no cosim executable found (tried {tried}); build it with "
        "`cargo build --release -p lubejoint-cosim` or pass --cosim PATH"
    )


@dataclass
class Outcome:
    ran: int
    skipped: int
    ok: int
    failed: int
    timeout: int
    out_dir: Path


def _write_atomic(path: Path, data: bytes | str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.{uuid.uuid4().hex}.partial")
    if isinstance(data, str):
        partial.write_text(data)
    else:
        partial.write_bytes(data)
    os.replace(partial, path)


def read_row(out_dir: Path, case: Case) -> dict | None:
    """The stored row of a case, if it belongs to this case text."""
    try:
        row = json.loads((out_dir / "rows" / f"{case.case_id}.json").read_text())
    except (OSError, ValueError):
        return None
    return row if row.get("sha256") == case.sha256 else None


def _is_done(out_dir: Path, case: Case, rerun_failed: bool) -> bool:
    row = read_row(out_dir, case)
    if row is None:
        return False
    if row["status"] == "ok":
        return (out_dir / "runs" / f"{case.case_id}.parquet").is_file()
    return not rerun_failed


def _store(out_dir: Path, case: Case, result: CaseResult) -> dict:
    if result.timeseries is not None:
        _write_atomic(out_dir / "runs" / f"{case.case_id}.parquet", result.timeseries)
    row = dict(result.row, values=case.values, sha256=case.sha256)
    # The row last: its presence says the case is done.
    _write_atomic(out_dir / "rows" / f"{case.case_id}.json", json.dumps(row, indent=1))
    return row


def usable_cores() -> int:
    """The cores this process may run on (its affinity mask, e.g. a batch job's share)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int | None):
    """A client of the cluster at ``scheduler``, or of a new local one."""
    from distributed import Client, LocalCluster

    if scheduler:
        with Client(scheduler) as client:
            yield client
        return
    n = workers or usable_cores()
    # Loopback only, and the scheduler's HTTP server on a free port: the default, 8787, is
    # taken by any other cluster on the machine.
    with LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",
    ) as cluster, Client(cluster) as client:
        yield client


def _progress(total: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, unit="case", desc="sweep", disable=not enabled or total == 0,
                file=sys.stderr)


def run_sweep(
    sweep: Sweep,
    out_dir: str | Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    cosim: str | None = None,
    workdir: str | None = None,
    serial: bool = False,
    rerun_failed: bool = True,
    progress: bool = True,
    client=None,
) -> Outcome:
    """Runs the cases not done yet, then writes the summary and the figures.

    ``client``: an existing dask.distributed Client to use instead of making one.
    """
    out_dir = Path(out_dir).resolve()
    cosim = find_cosim(cosim)
    if workdir is None:
        root = workspace_root()
        workdir = str(root) if root is not None else str(sweep.path.parent)
    cases = sweep.cases()
    for case in cases:
        path = out_dir / "cases" / f"{case.case_id}.toml"
        if not (path.is_file() and path.read_text() == case.toml_text):
            _write_atomic(path, case.toml_text)
    todo = [case for case in cases if not _is_done(out_dir, case, rerun_failed)]
    by_id = {case.case_id: case for case in todo}
    tasks = [
        CaseTask(
            case_id=case.case_id,
            toml_text=case.toml_text,
            case_path=str(out_dir / "cases" / f"{case.case_id}.toml"),
            cosim=cosim,
            timeout_s=sweep.timeout_s,
            workdir=workdir,
        )
        for case in todo
    ]

    counts = {"ok": 0, "failed": 0, "timeout": 0}
    with contextlib.ExitStack() as stack:
        # The cluster first: the bar's rate is that of the cases, not of starting workers.
        if tasks and not serial and client is None:
            client = stack.enter_context(dask_client(scheduler, workers))
        bar = stack.enter_context(_progress(len(tasks), progress))

        def finished(case: Case, result: CaseResult) -> None:
            row = _store(out_dir, case, result)
            counts[row["status"]] += 1
            bar.update()
            bar.set_postfix(failed=counts["failed"], timeout=counts["timeout"], refresh=False)

        if serial:
            for task in tasks:
                finished(by_id[task.case_id], run_case(task))
        elif tasks:
            _run_on_dask(client, tasks, by_id, finished)

    rows = [row for row in (read_row(out_dir, case) for case in cases) if row is not None]
    summary.write(out_dir, rows, sweep.keys)
    plots.write(out_dir / "figures", rows, sweep)
    return Outcome(
        ran=len(tasks),
        skipped=len(cases) - len(tasks),
        ok=counts["ok"],
        failed=counts["failed"],
        timeout=counts["timeout"],
        out_dir=out_dir,
    )


def _run_on_dask(client, tasks, by_id, finished) -> None:
    from distributed import as_completed

    task_of = {}
    futures = []
    for task in tasks:
        future = client.submit(
            run_case,
            task,
            key=f"lubejoint-{task.case_id}-{uuid.uuid4().hex[:8]}",
            retries=RETRIES,
            pure=False,
        )
        task_of[future.key] = task
        futures.append(future)
    for future in as_completed(futures):
        task = task_of[future.key]
        try:
            result = future.result()
        except Exception as e:  # a task that kept failing (e.g. its workers kept dying)
            message = f"{type(e).__name__}: {e}"[:500]
            row = {"case": task.case_id, "status": "failed", "message": message, "wall_s": None}
            result = CaseResult(row)
        finished(by_id[task.case_id], result)
        future.release()
