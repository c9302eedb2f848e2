"""The command line's refusals, and the summary table's two files saying the same thing."""

import csv
import math
import subprocess
import sys

import pyarrow.parquet as pq

from conftest import write_sweep
from lubejoint_sweep import summary


def sweep_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "lubejoint_sweep", "sweep", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=60)


def test_a_bad_sweep_file_exits_2_naming_the_field_and_writes_nothing(tmp_path):
    path = write_sweep(tmp_path, {"bearing.c": [1e-5]}, sample="lhs", samples=0)
    done = sweep_cli(path, "--out", tmp_path / "out", "--cosim", sys.executable)
    assert done.returncode == 2
    assert 'sample = "lhs" needs samples = an integer >= 1, got 0' in done.stderr
    assert not (tmp_path / "out").exists()


def test_a_missing_cosim_exits_2_saying_what_was_tried_and_how_to_build_it(tmp_path):
    path = write_sweep(tmp_path, {"bearing.c": [1e-5]})
    done = sweep_cli(path, "--out", tmp_path / "out", "--cosim", tmp_path / "no-such-cosim")
    assert done.returncode == 2
    assert f"{tmp_path / 'no-such-cosim'} (--cosim)" in done.stderr
    assert "cargo build --release -p lubejoint-cosim" in done.stderr


def test_workers_must_be_a_positive_integer(tmp_path):
    path = write_sweep(tmp_path, {"bearing.c": [1e-5]})
    done = sweep_cli(path, "--out", tmp_path / "out", "--workers", "0")
    assert done.returncode == 2
    assert "'0': accepted: an integer >= 1" in done.stderr


def test_summary_parquet_and_csv_hold_the_same_rows_in_the_documented_columns(tmp_path):
    rows = [
        {"case": "case0000", "status": "ok", "message": "", "wall_s": 1.25,
         "values": {"bearing.c": 1e-05, "bearing.model": "finite"},
         "revolution": 5, "min_h_min": 1.0000000000000002e-06, "max_p_max": 3.5e7,
         "extra_key": 7.0},
        {"case": "case0001", "status": "failed", "message": "bearing.c = -1e-05: must be > 0",
         "wall_s": 0.01, "values": {"bearing.c": -1e-05, "bearing.model": "finite"}},
    ]
    keys = ["bearing.c", "bearing.model"]
    summary.write(tmp_path, rows, keys)
    table = pq.read_table(tmp_path / "summary.parquet")
    # Bookkeeping first, then the varied keys as named in [vary], then the cycle summary.
    assert table.column_names[:6] == ["case", "bearing.c", "bearing.model", "status", "message",
                                      "wall_s"]
    assert table.column_names[6:8] == ["revolution", "min_h_min"]
    assert table.column_names[-1] == "extra_key"
    from_parquet = table.to_pylist()
    with open(tmp_path / "summary.csv", newline="") as f:
        from_csv = list(csv.DictReader(f))
    assert list(from_csv[0]) == table.column_names
    for p_row, c_row in zip(from_parquet, from_csv, strict=True):
        for name, value in p_row.items():
            text = c_row[name]
            if value is None:
                assert text == "", name
            elif isinstance(value, float):
                # Every digit survives: the CSV is not a rounded copy.
                assert float(text) == value and not math.isnan(value), name
            else:
                assert text == str(value), name
    assert from_parquet[1]["min_h_min"] is None and from_parquet[1]["status"] == "failed"
