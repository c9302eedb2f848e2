"""FMPy's side of the FMI Cross-Check: imports every test FMU of a vendor tree written by
`cargo xtask cross-check`, simulates it with its <Model>_in.csv and <Model>_ref.opt, compares
with <Model>_ref.csv using FMPy's own cross-check comparison (the epsilon band of the
cross-check rules), and writes the import result

    results/<FMI version>/<type>/<platform>/FMPy/<fmpy version>/<exporter>/<version>/<Model>/

with `passed` or `failed` and <Model>_out.csv.

    python tests/fmpy/cross_check_import.py fmu-build/cross-check

Exits non-zero when an import did not pass.
"""

import os
import sys

import fmpy
from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.util import read_csv, read_ref_opt_file, write_csv

VERDICTS = ("passed", "failed", "rejected")


def import_model(model_dir, result_dir):
    """Simulates the FMU in `model_dir`, writes its result to `result_dir`; the problem or None."""
    name = os.path.basename(model_dir)
    path = lambda suffix: os.path.join(model_dir, name + suffix)
    options = read_ref_opt_file(path("_ref.opt"))
    reference = read_csv(path("_ref.csv"))
    inputs = read_csv(path("_in.csv")) if os.path.isfile(path("_in.csv")) else None
    try:
        result = simulate_fmu(
            path(".fmu"),
            start_time=options["StartTime"],
            stop_time=options["StopTime"],
            output_interval=options["StepSize"],
            relative_tolerance=options["RelTol"],
            input=inputs,
            output=list(reference.dtype.names[1:]),
        )
        problem = validate_result(
            result=result,
            reference=reference,
            t_start=options["StartTime"],
            t_stop=options["StopTime"],
        )
    except Exception as exception:  # the simulation itself failed: that is the verdict
        result, problem = None, f"the simulation failed: {exception}"
    os.makedirs(result_dir, exist_ok=True)
    for verdict in VERDICTS:
        stale = os.path.join(result_dir, verdict)
        if os.path.exists(stale):
            os.remove(stale)
    if result is not None:
        write_csv(os.path.join(result_dir, name + "_out.csv"), result)
    verdict = "passed" if problem is None else "failed"
    open(os.path.join(result_dir, verdict), "w").close()
    return problem


def main(tree):
    failures = 0
    fmus = os.path.join(tree, "fmus")
    for version in sorted(os.listdir(fmus)):
        for kind in sorted(os.listdir(os.path.join(fmus, version))):
            for platform in sorted(os.listdir(os.path.join(fmus, version, kind))):
                exporters = os.path.join(fmus, version, kind, platform)
                for exporter in sorted(os.listdir(exporters)):
                    for exporter_version in sorted(os.listdir(os.path.join(exporters, exporter))):
                        models = os.path.join(exporters, exporter, exporter_version)
                        for model in sorted(os.listdir(models)):
                            result_dir = os.path.join(
                                tree, "results", version, kind, platform, "FMPy",
                                fmpy.__version__, exporter, exporter_version, model,
                            )
                            problem = import_model(os.path.join(models, model), result_dir)
                            print(f"FMPy {fmpy.__version__} imports {exporter} {exporter_version} "
                                  f"{model}: {'passed' if problem is None else 'failed: ' + problem}")
                            failures += problem is not None
    return failures


if __name__ == "__main__":
    sys.exit(1 if main(sys.argv[1]) else 0)
