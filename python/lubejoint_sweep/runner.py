"""One case: a ``cosim run --case`` process with a timeout, its outcome as a summary row.

This runs on a Dask worker (or in the client for a serial sweep). It needs no file system
shared with the client: the case text travels with the task, the time series comes back as
Parquet bytes.
"""

from __future__ import annotations

import ctypes
import io
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

# The cycle-summary keys of `cosim run`'s RUN.summary.json (one dict per revolution); the
# summary table carries those of the last revolution, in this order, then any others.
SUMMARY_KEYS = (
    "revolution",
    "min_h_min",
    "min_h_min_crank_angle",
    "max_p_max",
    "max_p_max_angle",
    "mean_power_loss",
    "peak_power_loss",
    "mean_side_flow",
    "mean_supply_flow",
    "max_eps",
)

# A failure message is cosim's last line of stderr; longer ones are cut to this.
MESSAGE_CHARS = 500


@dataclass(frozen=True)
class CaseTask:
    case_id: str
    toml_text: str
    # Where the client wrote the case; used when the worker sees the same file there.
    case_path: str
    cosim: str
    timeout_s: float
    # The working directory of cosim: paths in the case are relative to it.
    workdir: str | None = None


@dataclass
class CaseResult:
    row: dict
    timeseries: bytes | None = None


_PR_SET_PDEATHSIG = 1
# Loaded here, not in the child: between fork and exec only async-signal-safe work is safe,
# and dlopen takes locks another thread of the worker may hold.
_LIBC = ctypes.CDLL(None, use_errno=True) if sys.platform.startswith("linux") else None


def _child_setup() -> None:
    """In the child before exec: die with the worker thread that started it.

    A worker killed mid-case must not leave its cosim running: the case runs again elsewhere.
    Linux only (prctl); elsewhere the timeout still ends the process group.
    """
    if _LIBC is not None:
        _LIBC.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)


def _kill_group(process: subprocess.Popen) -> None:
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _last_line(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    if not lines:
        return ""
    line = lines[-1]
    return line if len(line) <= MESSAGE_CHARS else line[: MESSAGE_CHARS - 1] + "…"


def _worker() -> str | None:
    """The Dask worker running this case (kept in its row, for the record)."""
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return None


def _row(task: CaseTask, status: str, message: str, wall_s: float, metrics=None) -> dict:
    row = {"case": task.case_id, "status": status, "message": message, "wall_s": wall_s}
    row["worker"] = _worker()
    row.update(metrics or {})
    return row


def read_timeseries(csv_path: Path):
    """cosim's CSV as a table of float64 columns, each field's unit in its metadata.

    The second line of the CSV, a ``#`` comment, gives the units in the column order; it is
    not data, so it is read apart and the numbers start after it.
    """
    import pyarrow as pa
    import pyarrow.csv as pacsv

    with open(csv_path) as f:
        names = f.readline().strip().split(",")
        second = f.readline()
    units = None
    if second.startswith("#"):
        units = [u.strip() for u in second[1:].strip().split(",")]
        if len(units) != len(names):
            raise ValueError(
                f"{csv_path.name}: {len(units)} units on its second line for {len(names)} columns"
            )
    table = pacsv.read_csv(
        csv_path,
        read_options=pacsv.ReadOptions(skip_rows_after_names=1 if units else 0),
        convert_options=pacsv.ConvertOptions(
            column_types={name: pa.float64() for name in names}
        ),
    )
    if units:
        fields = [
            field.with_metadata({"unit": unit}) for field, unit in zip(table.schema, units)
        ]
        table = table.cast(pa.schema(fields))
    return table


def csv_to_parquet(csv_path: Path) -> bytes:
    import pyarrow.parquet as pq

    sink = io.BytesIO()
    pq.write_table(read_timeseries(csv_path), sink)
    return sink.getvalue()


def run_case(task: CaseTask) -> CaseResult:
    """Runs one case to an ok, failed or timeout row; never raises for a case's own failure."""
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix=f"lubejoint-{task.case_id}-") as tmp:
        tmp = Path(tmp)
        case_file = Path(task.case_path)
        try:
            same = case_file.read_text() == task.toml_text
        except OSError:
            same = False
        if not same:
            case_file = tmp / f"{task.case_id}.toml"
            case_file.write_text(task.toml_text)
        out_csv = tmp / "run.csv"
        command = [task.cosim, "run", "--case", str(case_file), "--out", str(out_csv)]
        try:
            process = subprocess.Popen(
                command,
                cwd=task.workdir,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
                text=True,
                errors="replace",
                start_new_session=True,
                preexec_fn=_child_setup,
            )
        except OSError as e:
            return CaseResult(_row(task, "failed", f"cannot run {task.cosim}: {e}", 0.0))
        try:
            _, stderr = process.communicate(timeout=task.timeout_s)
        except subprocess.TimeoutExpired:
            _kill_group(process)
            try:
                process.communicate(timeout=5)
            except subprocess.TimeoutExpired:
                # A grandchild that left the group still holds the pipe; the case is over.
                process.wait()
            wall_s = time.monotonic() - start
            message = f"no result after the timeout of {task.timeout_s:g} s; process group killed"
            return CaseResult(_row(task, "timeout", message, wall_s))
        finally:
            # Whatever cosim started in its group goes with it.
            _kill_group(process)
        wall_s = time.monotonic() - start

        if process.returncode != 0:
            if process.returncode < 0:
                reason = f"cosim killed by signal {-process.returncode}"
                detail = _last_line(stderr)
                message = f"{reason}: {detail}" if detail else reason
            else:
                message = _last_line(stderr) or f"cosim exited with status {process.returncode}"
            return CaseResult(_row(task, "failed", message, wall_s))

        summary_path = out_csv.with_name(out_csv.stem + ".summary.json")
        try:
            summary = json.loads(summary_path.read_text())
            last = summary["revolutions"][-1]
        except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
            message = f"cosim succeeded but {summary_path.name} is missing or has no revolution: {e}"
            return CaseResult(_row(task, "failed", message, wall_s))
        try:
            timeseries = csv_to_parquet(out_csv)
        except Exception as e:  # pyarrow raises its own error types for a bad CSV
            message = f"cosim succeeded but its time series cannot be read: {e}"
            return CaseResult(_row(task, "failed", message, wall_s))
        return CaseResult(_row(task, "ok", "", wall_s, last), timeseries)
