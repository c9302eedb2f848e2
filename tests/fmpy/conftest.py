"""Fixtures of the fmpy harness: where the FMUs and the Rust master are, and a report of the
numbers the tests measured, printed at the end of the run."""

import os
import re
import pathlib
import subprocess
import time
from dataclasses import dataclass

import pytest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent

_REPORT = []


def report(line):
    """Adds a line to the harness report printed after the test summary."""
    _REPORT.append(line)


def pytest_terminal_summary(terminalreporter):
    if _REPORT:
        terminalreporter.section("fmpy harness report")
        for line in _REPORT:
            terminalreporter.write_line(line)


@pytest.fixture(scope="session")
def harness_report():
    """`harness_report(line)` adds a line to the report printed at the end of the run."""
    return report


def _required_file(variable, default, hint):
    path = pathlib.Path(os.environ.get(variable) or default)
    if not path.is_file():
        pytest.fail(f"{path} does not exist ({hint}; or set {variable})", pytrace=False)
    return path


# The inputs of the FMU build and their hash, as xtask/src/source_stamp.rs defines them.
_STAMP_SOURCES = ["src", "modelDescription", "build.rs", "Cargo.toml", "Cargo.lock",
                  ".cargo/config.toml"]


def source_stamp(root):
    """64-bit FNV-1a over each source file (sorted '/'-separated relative path, a 0 byte, the
    length as 8 little-endian bytes, the content), as 16 hex digits."""
    files = []
    for source in _STAMP_SOURCES:
        path = root / source
        if path.is_dir():
            files += [p.relative_to(root).as_posix() for p in path.rglob("*") if not p.is_dir()]
        else:
            files.append(source)
    value = 0xCBF29CE484222325
    for relative in sorted(files, key=lambda name: name.encode()):
        path = root / relative
        content = path.read_bytes() if path.is_file() else b""
        for chunk in (relative.encode(), b"\0", len(content).to_bytes(8, "little"), content):
            for byte in chunk:
                value = ((value ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{value:016x}"


@pytest.fixture(scope="session")
def fmu_dir():
    """fmu-build/ (or LUBEJOINT_FMU_DIR), failing the test unless its source stamp is that of
    the current source: the harness never runs against missing or stale FMUs."""
    directory = pathlib.Path(os.environ.get("LUBEJOINT_FMU_DIR") or ROOT / "fmu-build")
    stamp_file = directory / "source-stamp"
    rebuild = "run `cargo xtask fmu` (`cargo xtask test` does it first)"
    if not stamp_file.is_file():
        pytest.fail(f"{stamp_file} does not exist: the FMUs are not known to be built; {rebuild}",
                    pytrace=False)
    written, current = stamp_file.read_text().strip(), source_stamp(ROOT)
    if written != current:
        pytest.fail(f"the FMUs in {directory} are stale (stamp {written}, source {current}); "
                    f"{rebuild}", pytrace=False)
    return directory


@pytest.fixture(scope="session")
def bearing_fmu(fmu_dir):
    return _required_file("LUBEJOINT_BEARING_FMU", fmu_dir / "JournalBearing.fmu",
                          "run `cargo xtask fmu`")


@pytest.fixture(scope="session")
def crank_fmu(fmu_dir):
    return _required_file("LUBEJOINT_CRANK_FMU", fmu_dir / "SliderCrank.fmu",
                          "run `cargo xtask fmu`")


@pytest.fixture(scope="session")
def ssp_file(fmu_dir):
    """The coupled system's SSP that `cargo xtask fmu` writes beside the FMUs."""
    return _required_file("LUBEJOINT_SSP", fmu_dir / "SliderCrankBearing.ssp",
                          "run `cargo xtask fmu`")


@pytest.fixture(scope="session")
def mass_conserving_ssp(fmu_dir):
    """The same system with the mass-conserving film's parameter set, written beside it."""
    return _required_file("LUBEJOINT_MASS_CONSERVING_SSP",
                          fmu_dir / "SliderCrankBearingMassConserving.ssp",
                          "run `cargo xtask fmu`")


@pytest.fixture(scope="session")
def cosim():
    """The Rust master's CLI (`cargo xtask test` sets LUBEJOINT_COSIM)."""
    return _required_file("LUBEJOINT_COSIM", ROOT / "target/release/cosim",
                          "run `cargo build --release -p lubejoint-cosim`")


@dataclass
class CosimRun:
    data: object  # NumPy structured array of the CSV's columns
    steps: int  # communication steps, from the CLI's summary line


@pytest.fixture(scope="session")
def run_cosim(cosim, bearing_fmu, crank_fmu, tmp_path_factory):
    """Runs `cosim run <args>` into a CSV in a temporary directory (CosimRun); each distinct
    argument list runs once per session."""
    import numpy as np

    cache = {}

    def run(*args):
        if args in cache:
            return cache[args]
        out = tmp_path_factory.mktemp("cosim") / "run.csv"
        command = [str(cosim), "run", *args, "--bearing-fmu", str(bearing_fmu),
                   "--crank-fmu", str(crank_fmu), "--out", str(out)]
        started = time.perf_counter()
        done = subprocess.run(command, capture_output=True, text=True)
        wall = time.perf_counter() - started
        assert done.returncode == 0, f"{' '.join(command)} failed:\n{done.stderr}"
        summary = re.search(r"\((\d+) steps", done.stderr)
        assert summary, f"no step count in the output of {' '.join(command)}:\n{done.stderr}"
        report(f"rust master: cosim run {' '.join(args)}: {summary.group(1)} steps, "
               f"{wall:.1f} s wall")
        cache[args] = CosimRun(np.genfromtxt(out, delimiter=",", names=True),
                               int(summary.group(1)))
        return cache[args]

    return run


@pytest.fixture(scope="session")
def bearing(bearing_fmu, tmp_path_factory):
    """JournalBearing.fmu read and extracted once (fmu_tools.Fmu)."""
    from fmu_tools import Fmu

    return Fmu(bearing_fmu, tmp_path_factory.mktemp("JournalBearing"))


@pytest.fixture(scope="session")
def crank(crank_fmu, tmp_path_factory):
    """SliderCrank.fmu read and extracted once (fmu_tools.Fmu)."""
    from fmu_tools import Fmu

    return Fmu(crank_fmu, tmp_path_factory.mktemp("SliderCrank"))
