"""``python -m lubejoint_sweep sweep SWEEP.toml --out DIR`` and ``… bench``."""

from __future__ import annotations

import argparse
import sys

from .execute import CosimNotFound, run_sweep
from .spec import SweepError, load


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: accepted: an integer >= 1")
    return value


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(
        prog="python -m lubejoint_sweep",
        description="Parameter sweeps of lubejoint co-simulation cases on a Dask cluster.",
    )
    commands = top.add_subparsers(dest="command", required=True)

    sweep = commands.add_parser("sweep", help="run a sweep file's cases (resumes a run in DIR)")
    sweep.add_argument("sweep_file", help="the sweep TOML (base case + [vary])")
    sweep.add_argument("--out", required=True, help="output directory")
    where = sweep.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    where.add_argument("--workers", type=_positive_int,
                       help="local worker processes (default: one per core)")
    where.add_argument("--serial", action="store_true",
                       help="run the cases one after another in this process, without Dask")
    sweep.add_argument("--cosim", help="the cosim executable (default: the workspace's release build)")
    sweep.add_argument("--workdir", help="cosim's working directory, to which paths in the case "
                       "are relative (default: the workspace root)")
    sweep.add_argument("--keep-failed", action="store_true",
                       help="on a rerun, do not run failed and timed-out cases again")
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")

    bench = commands.add_parser("bench", help="measure the speed-up on 2 workers and the "
                                "scheduling overhead per case")
    from .bench import add_arguments

    add_arguments(bench)
    return top


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    if args.command == "bench":
        from .bench import main as bench_main

        return bench_main(args)
    try:
        sweep = load(args.sweep_file)
        outcome = run_sweep(
            sweep,
            args.out,
            scheduler=args.scheduler,
            workers=args.workers,
            cosim=args.cosim,
            workdir=args.workdir,
            serial=args.serial,
            rerun_failed=not args.keep_failed,
            progress=not args.no_progress,
        )
    except (SweepError, CosimNotFound, OSError) as e:
        print(f"lubejoint_sweep: {e}", file=sys.stderr)
        return 2
    print(
        f"{outcome.ran} case(s) run ({outcome.ok} ok, {outcome.failed} failed, "
        f"{outcome.timeout} timeout), {outcome.skipped} already done; "
        f"summary in {outcome.out_dir / 'summary.csv'}"
    )
    return 0 if outcome.failed == 0 and outcome.timeout == 0 else 1
