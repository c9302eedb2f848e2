"""The shipped SSP (fmu-build/SliderCrankBearing.ssp) taken apart and varied, for the tests that
run it in fmpy (test_ssp.py) and in OMSimulator (test_omsimulator.py)."""

import pathlib
import zipfile
from xml.etree import ElementTree

import master

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent
SOURCE_SSD = ROOT / "modelDescription" / "SliderCrankBearing.ssd"
SOURCE_SSV = ROOT / "modelDescription" / "SliderCrankBearing.ssv"
SSD_ENTRY = "SystemStructure.ssd"
SSV_ENTRY = "resources/SliderCrankBearing.ssv"
OMS = "{https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd}"

# One crank revolution of the paper's case: the free crank slows down, q = 2 pi near
# t = 0.02746 s.
ONE_REVOLUTION_S = 0.0275

# The run every SSP result is compared with: the Rust master's linearised coupling of the
# paper's case (`cosim run`, the conftest's run_cosim).
RUST_LINEARIZED = ("--model", "dynamic", "--ld", "0.5", "--revolutions", "5",
                   "--coupling", "linearized")


def oms_step_size(ssp):
    """The communication step of the SSD's OMSimulator annotation (oms:FixedStepMaster)."""
    with zipfile.ZipFile(ssp) as archive:
        root = ElementTree.fromstring(archive.read(SSD_ENTRY))
    [fixed_step] = root.iter(f"{OMS}FixedStepMaster")
    assert fixed_step.get("description") == "oms-ma"
    return float(fixed_step.get("stepSize"))


def with_ssv(ssp, path, ssv_text):
    """A copy of the archive `ssp` at `path` with another parameter set."""
    with zipfile.ZipFile(ssp) as source, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as out:
        for entry in source.infolist():
            data = ssv_text.encode() if entry.filename == SSV_ENTRY else source.read(entry)
            out.writestr(entry, data)
    return path


def constant_speed_ssv(speed, crank):
    """The shipped SSV with the crank driven at `speed` instead of free from 250 rad/s (an
    enumeration and a real changed); `crank` is the SliderCrank fmu_tools.Fmu."""
    text = SOURCE_SSV.read_text()
    free, constant = (crank.enum_value("drive", item) for item in ("free", "constant_speed"))
    for old, new in ((f'name="crank.drive"><ssv:Integer value="{free}"/>',
                      f'name="crank.drive"><ssv:Integer value="{constant}"/>'),
                     ('<ssv:Real value="250" unit="rad/s"/>',
                      f'<ssv:Real value="{speed}" unit="rad/s"/>')):
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text


def rms_against(rust, t, e_x, e_y):
    """Relative RMS of e = (e_x, e_y) at times t against the Rust run's samples up to t[-1]
    (master.relative_rms, interpolated in time); returns it with the mask of those samples."""
    inside = rust["time"] <= t[-1]
    e_ref = (rust["e_x"][inside], rust["e_y"][inside])
    return master.relative_rms(rust["time"][inside], e_ref, t, (e_x, e_y)), inside
