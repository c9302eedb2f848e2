"""Fixtures of the sweep tests: the release cosim, the FMUs it loads, tiny base cases and
test-only stand-ins for cosim that log, hang or wait to be killed."""

import os
import pathlib
import stat

import pytest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent

# A tiny real case: the Dynamic model over a fifth of a revolution with the linearized
# coupling, a fraction of a second of cosim.
TINY_CASE = """
[bearing]
model = "dynamic"
D = 0.02
L = 0.004
c = 2e-05
mu = 0.0117

[mechanism]
crank_speed_0 = 250.0

[run]
revolutions = 0.2
coupling = "linearized"
"""


@pytest.fixture(scope="session")
def cosim():
    """The release cosim (`cargo xtask test` sets LUBEJOINT_COSIM) and the FMUs it runs."""
    path = pathlib.Path(os.environ.get("LUBEJOINT_COSIM") or ROOT / "target/release/cosim")
    if not path.is_file():
        pytest.fail(f"{path} does not exist (run `cargo build --release -p lubejoint-cosim`; "
                    "or set LUBEJOINT_COSIM)", pytrace=False)
    fmus = pathlib.Path(os.environ.get("LUBEJOINT_FMU_DIR") or ROOT / "fmu-build")
    for name in ("JournalBearing.fmu", "SliderCrank.fmu"):
        if not (fmus / name).is_file():
            pytest.fail(f"{fmus / name} does not exist (run `cargo xtask fmu`)", pytrace=False)
    return str(path)


def write_sweep(directory, vary, base=TINY_CASE, **fields):
    """A sweep file over `base` in `directory`; `vary` maps keys to lists."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "base.toml").write_text(base)
    lines = ['base = "base.toml"']
    for name, value in fields.items():
        lines.append(f"{name} = {value!r}" if not isinstance(value, str) else f'{name} = "{value}"')
    lines.append("[vary]")
    for key, values in vary.items():
        lines.append(f'"{key}" = {values!r}')
    path = directory / "sweep.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def write_script(path, text):
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)
