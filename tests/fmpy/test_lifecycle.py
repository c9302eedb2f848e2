"""The FMU life cycle from Python the way importing tools drive it (fmpy's FMU2Slave with a
logger callback): instantiate -> setup -> init -> steps -> terminate -> reset -> init again ->
free; FMU state get/set/serialize; several instances per process; and the error paths with
their documented statuses and log messages (the FMUs' documentation/index.html, docs/theory.md
section 4)."""

import math

import fmpy
import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Terminated

import master
from fmu_tools import DISCARD, ERROR, OK, WARNING, LogCapture

STEP = 1e-6
CRANK_OUTPUTS = ("q", "q_dot", "A", "X", "e_x", "e_y", "v_x", "v_y", "omega")
HELD_FORCE = dict(F_x=150.0, F_y=-40.0)  # a constant film force on the pin [N]


def crank_run(slave, steps, t=0.0):
    """`steps` steps of STEP from t with HELD_FORCE; returns the outputs after each."""
    slave.set(**HELD_FORCE)
    rows = []
    for n in range(steps):
        slave.fmu.doStep(t + n * STEP, STEP)
        rows.append(slave.get(*CRANK_OUTPUTS))
    return np.array(rows)


def assert_categories_declared(capture, fmu):
    assert capture.records
    for record in capture.records:
        assert record.category in fmu.categories, record


@pytest.fixture
def capture():
    return LogCapture()


def test_crank_life_cycle_with_reset(crank, capture):
    slave = crank.instance("life", capture, logging_on=True)
    slave.initialize(stop=1.0, crank_speed_0=200.0)
    first = crank_run(slave, 50)
    slave.fmu.terminate()
    slave.fmu.reset()
    # Reset returns to the instantiated state with the start values.
    slave.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
    slave.fmu.enterInitializationMode()
    assert slave.get("crank_speed_0") == 250.0
    slave.set(crank_speed_0=200.0)
    slave.fmu.exitInitializationMode()
    # The crank starts at top dead centre with the set speed.
    assert slave.get("q", "q_dot") == [0.0, 200.0]
    again = crank_run(slave, 50)
    np.testing.assert_array_equal(again, first)
    assert first[-1, 0] == pytest.approx(200.0 * 50 * STEP, rel=1e-3)
    slave.fmu.terminate()
    slave.fmu.freeInstance()
    assert_categories_declared(capture, crank)
    events = [r.message for r in capture.records if r.status == OK]
    assert any("instantiated SliderCrank" in m for m in events)
    assert any("reset" in m for m in events)
    assert not capture.find(ERROR)


def test_bearing_life_cycle_with_reset(bearing, capture):
    slave = bearing.instance("life", capture, logging_on=True)
    inputs = dict(e_x=8e-6, e_y=-5e-6, v_x=1e-3, v_y=2e-3, omega=-60.0)
    forces = []
    for model in ("sommerfeld", "sommerfeld"):
        slave.initialize(stop=1.0, model=model)
        slave.set(**inputs)
        for n in range(3):
            slave.fmu.doStep(n * STEP, STEP)
        forces.append(slave.get("F_x", "F_y"))
        slave.fmu.terminate()
        slave.fmu.reset()
    slave.fmu.freeInstance()
    assert forces[0] == forces[1]
    assert math.hypot(*forces[0]) > 1.0
    assert_categories_declared(capture, bearing)
    assert not capture.find(ERROR)


def test_crank_state_get_set_and_serialize(crank, capture):
    slave = crank.instance("state", capture)
    slave.initialize(stop=1.0)
    crank_run(slave, 40)
    state = slave.fmu.getFMUstate()
    saved = slave.get(*CRANK_OUTPUTS)
    ahead = crank_run(slave, 40, t=40 * STEP)
    # Set back: the outputs and the clock are those of the saved point.
    slave.fmu.setFMUstate(state)
    assert slave.get(*CRANK_OUTPUTS) == saved
    np.testing.assert_array_equal(crank_run(slave, 40, t=40 * STEP), ahead)
    # Serialize, free, de-serialize into another instance of the same FMU.
    serialized = slave.fmu.serializeFMUstate(state)
    assert isinstance(serialized, bytes) and len(serialized) > 0
    slave.fmu.freeFMUstate(state)
    other = crank.instance("state-2", capture)
    other.initialize(stop=1.0)
    restored = other.fmu.deSerializeFMUstate(serialized)
    other.fmu.setFMUstate(restored)
    assert other.get(*CRANK_OUTPUTS) == saved
    np.testing.assert_array_equal(crank_run(other, 40, t=40 * STEP), ahead)
    # The round trip is lossless.
    assert other.fmu.serializeFMUstate(restored) == serialized
    other.fmu.freeFMUstate(restored)
    for s in (slave, other):
        s.fmu.terminate()
        s.fmu.freeInstance()
    assert not capture.find(ERROR)


def test_bearing_state_round_trip_with_the_finite_model(bearing, capture):
    """The finite model keeps its last pressure field as a warm start; a state carries it."""
    slave = bearing.instance("state", capture)
    slave.initialize(model="finite")
    first = dict(e_x=1.2e-5, e_y=4e-6, v_x=-2e-3, v_y=1e-3, omega=80.0)
    slave.set(**first)
    slave.fmu.doStep(0.0, STEP)
    force = slave.get("F_x", "F_y")
    state = slave.fmu.getFMUstate()
    serialized = slave.fmu.serializeFMUstate(state)
    slave.set(e_x=-3e-6, e_y=-1.5e-5)
    slave.fmu.doStep(STEP, STEP)
    assert slave.get("F_x", "F_y") != force
    slave.fmu.setFMUstate(state)
    assert slave.get(*first) == list(first.values())
    assert slave.get("F_x", "F_y") == force
    slave.fmu.doStep(STEP, STEP)  # the clock came back too
    other = bearing.instance("state-2", capture)
    other.initialize(model="sommerfeld")
    copy = other.fmu.deSerializeFMUstate(serialized)
    other.fmu.setFMUstate(copy)
    assert other.get("model") == bearing.enum_value("model", "finite")
    assert other.get("F_x", "F_y") == pytest.approx(force, rel=1e-9)
    for s, st in ((slave, state), (other, copy)):
        s.fmu.freeFMUstate(st)
        s.fmu.terminate()
        s.fmu.freeInstance()
    assert not capture.find(ERROR)


def test_a_state_of_another_instance_is_rejected(crank, capture):
    one, two = crank.instance("one", capture), crank.instance("two", capture)
    for s in (one, two):
        s.initialize()
    state = one.fmu.getFMUstate()
    with pytest.raises(FMICallException) as error:
        two.fmu.setFMUstate(state)
    assert error.value.status == ERROR
    assert capture.find(ERROR, "was not created by this instance")
    one.fmu.freeFMUstate(state)
    for s in (one, two):
        s.fmu.freeInstance()


def test_two_instances_of_each_fmu_in_one_process(bearing, crank):
    """Two coupled systems stepped in lockstep in one process give exactly what each gives
    alone: no state is shared between instances."""
    setups = [dict(crank_parameters=master.PAPER_CRANK, bearing_parameters=None),
              dict(crank_parameters={**master.PAPER_CRANK, "crank_speed_0": 150.0},
                   bearing_parameters={**master.PAPER_BEARING, "model": "sommerfeld"})]
    steps, h = 400, 1e-6

    def run(pairs):
        rows = [[] for _ in pairs]
        for n in range(steps):
            for pair, out in zip(pairs, rows):
                pair.step(n * h, h)
                out.append(pair.row((n + 1) * h))
        for pair in pairs:
            pair.close()
        return [np.array(r) for r in rows]

    together = run([master.CoupledPair(bearing, crank, 1.0, name=str(i), **setup)
                    for i, setup in enumerate(setups)])
    for i, setup in enumerate(setups):
        alone = run([master.CoupledPair(bearing, crank, 1.0, **setup)])[0]
        np.testing.assert_array_equal(together[i], alone)
    # The two systems differ (different speed and film model).
    assert not np.array_equal(together[0], together[1])
    force = master.COLUMNS.index("F_x")
    assert np.abs(together[0][:, force]).max() > 1.0


def test_wrong_guid_is_refused_with_a_logged_reason(bearing, capture):
    wrong = "{00000000-0000-0000-0000-000000000000}"
    with pytest.raises(Exception, match="Failed to instantiate"):
        bearing.instance("impostor", capture, guid=wrong)
    [record] = capture.find(ERROR, "GUID")
    assert record.category == "logStatusError" and record.instance == "impostor"
    assert wrong in record.message and "fmi2Instantiate" in record.message
    assert record.category in bearing.categories


@pytest.mark.parametrize("fmu_name, parameter, value, reason", [
    ("bearing", "D", -0.02, "parameter D = -0.02 is invalid"),
    ("bearing", "model", 7, "parameter model = 7 is invalid"),
    ("bearing", "c", 0.011, "parameter c = 0.011 is invalid"),  # c >= R = D/2
    ("crank", "crank_mass", -1.0, "parameter crank_mass = -1 is invalid"),
    ("crank", "rod_length", 0.04, "parameter rod_length = 0.04 is invalid"),  # < crank
    ("crank", "drive", 3, "parameter drive = 3 is invalid"),
    ("crank", "tolerance", 0.0, "parameter tolerance = 0 is invalid"),
])
def test_bad_parameter_fails_initialization(request, capture, fmu_name, parameter, value,
                                            reason):
    fmu = request.getfixturevalue(fmu_name)
    slave = fmu.instance("bad", capture)
    slave.fmu.setupExperiment(startTime=0.0)
    slave.fmu.enterInitializationMode()
    slave.set(**{parameter: value})
    with pytest.raises(FMICallException) as error:
        slave.fmu.exitInitializationMode()
    assert error.value.status == ERROR
    assert "fmi2ExitInitializationMode" in error.value.function
    [record] = capture.find(ERROR, "fmi2ExitInitializationMode")
    assert reason in record.message and record.category == "logStatusError"
    # fmi2Error leaves the instance in the Error state; fmi2Reset recovers it.
    with pytest.raises(FMICallException):
        slave.fmu.doStep(0.0, STEP)
    slave.fmu.reset()
    slave.initialize()
    slave.fmu.doStep(0.0, STEP)
    slave.fmu.freeInstance()


def test_step_before_initialization_is_an_error(crank, capture):
    slave = crank.instance("early", capture)
    with pytest.raises(FMICallException) as error:
        slave.fmu.doStep(0.0, STEP)
    assert error.value.status == ERROR
    assert capture.find(ERROR, "not allowed in state Instantiated")
    slave.fmu.freeInstance()


def test_film_collapse_discards_the_step(bearing, capture):
    """eps >= 1: fmi2DoStep returns fmi2Discard with a logged message; the step is not done
    (fmi2LastSuccessfulTime stays), another step is refused, the outputs read are those of the
    last accepted point (with a warning), an earlier FMU state recovers."""
    slave = bearing.instance("collapse", capture)
    slave.initialize()
    c = float(bearing.variables["c"].start)
    slave.set(e_x=0.5 * c, e_y=0.0, v_x=1e-3, omega=100.0)
    slave.fmu.doStep(0.0, STEP)
    accepted_force = slave.get("F_x")
    state = slave.fmu.getFMUstate()
    slave.set(e_x=0.6 * c, e_y=0.8 * c * 1.01)  # eps = 1.00651
    with pytest.raises(FMICallException) as error:
        slave.fmu.doStep(STEP, STEP)
    assert error.value.status == DISCARD
    [record] = capture.find(DISCARD)
    assert record.category == "logStatusDiscard"
    assert "film collapse" in record.message and "eps = 1.006" in record.message
    assert slave.fmu.getRealStatus(fmi2LastSuccessfulTime) == STEP
    assert slave.fmu.getBooleanStatus(fmi2Terminated) is False
    # The outputs can still be read: those of the last accepted point, with a warning saying
    # so (fmpy logs a warning rather than raising) ...
    capture.clear()
    assert slave.get("F_x") == accepted_force
    assert capture.find(WARNING, "last accepted point")
    # ... but the next step after the collapse is refused (state StepFailed).
    with pytest.raises(FMICallException) as error:
        slave.fmu.doStep(STEP, STEP)
    assert error.value.status == ERROR
    assert capture.find(ERROR, "not allowed in state StepFailed")
    # Restoring the state before the collapse continues the simulation.
    slave.fmu.setFMUstate(state)
    slave.fmu.doStep(STEP, STEP)
    assert math.isfinite(slave.get("F_x"))
    slave.fmu.freeFMUstate(state)
    slave.fmu.terminate()
    slave.fmu.freeInstance()
    assert_categories_declared(capture, bearing)


def test_simulate_fmu_reports_a_collapse_through_its_logger(bearing):
    """fmpy.simulate_fmu driving the journal into the wall: fmi2DoStep returns fmi2Discard
    with the FMU's reason in fmpy's logger. fmpy then (the FMU did not ask to terminate: a
    master may retry with a smaller step) samples the outputs again at the last successful
    time: the FMU answers with the outputs of its last accepted point and fmi2Warning saying so.
    fmpy then sets the inputs again without restoring a state, which FMI 2.0 does not allow
    after a discard (stepFailed), so the FMU answers fmi2Error and fmpy raises there."""
    messages = []

    def logger(_component, _instance, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    c = float(bearing.variables["c"].start)
    signals = np.array([(0.0, 0.0, 0.0), (1e-3, 0.9 * c, 0.0), (2e-3, 1.1 * c, 0.0)],
                       dtype=[("time", float), ("e_x", float), ("omega", float)])
    with pytest.raises(FMICallException) as error:
        fmpy.simulate_fmu(str(bearing.path), input=signals, stop_time=2e-3,
                          output_interval=1e-4, logger=logger)
    assert (error.value.function, error.value.status) == ("fmi2SetReal", ERROR)
    # e_x reaches c at t = 1.5e-3 s: the step from there is the one discarded.
    discard, *warnings, failure = messages
    assert discard[:2] == (DISCARD, "logStatusDiscard")
    assert discard[2].startswith("fmi2DoStep: at t = 0.0015: film collapse: ")
    assert warnings, "the outputs were read after the discard"
    for status, category, message in warnings:
        assert (status, category) == (WARNING, "logStatusWarning")
        assert message.startswith("fmi2GetReal: ") and "last accepted point" in message
    assert failure[:2] == (ERROR, "logStatusError")
    assert failure[2].startswith("fmi2SetReal: not allowed in state StepFailed")
