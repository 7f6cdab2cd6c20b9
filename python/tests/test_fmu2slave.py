"""fish.fmu through fmpy's FMU2Slave, the way a Python importer drives it.

Every exported function is called; the error paths of the FMU issue (NaN,
unknown value references, out-of-range values, illegal call sequences,
unsupported functions) return errors and leave the instance's values intact;
FMU states and their serialized bytes continue bit-identically; Reset
reproduces a fresh run bit-identically.
"""

import math
import shutil

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2LastSuccessfulTime, fmi2Terminated, fmi2DoStepStatus

H = 0.01  # communication step [s]


@pytest.fixture(scope="module")
def unzipped(fmu_path):
    directory = extract(str(fmu_path))
    yield directory
    shutil.rmtree(directory, ignore_errors=True)


@pytest.fixture(scope="module")
def md(fmu_path):
    return read_model_description(str(fmu_path))


@pytest.fixture(scope="module")
def vr(md):
    return {v.name: v.valueReference for v in md.modelVariables}


def new_slave(md, unzipped, name="inst"):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    return s


def start(s, t0=0.0, vr=None, **parameters):
    """Sets up the experiment at `t0`, sets the named parameters (Real
    ones, then Boolean ones, by their Python type) and initializes."""
    s.setupExperiment(startTime=t0)
    set_parameters(s, vr, parameters)
    s.enterInitializationMode()
    s.exitInitializationMode()


def set_parameters(s, vr, parameters):
    reals = {n: v for n, v in parameters.items() if not isinstance(v, bool)}
    booleans = {n: v for n, v in parameters.items() if isinstance(v, bool)}
    if reals:
        s.setReal([vr[n] for n in reals], list(reals.values()))
    if booleans:
        s.setBoolean([vr[n] for n in booleans], list(booleans.values()))


def run(s, vr, seconds, t=0.0):
    """Steps `seconds` from `t`; returns the outputs' bits at the end."""
    for k in range(round(seconds / H)):
        s.doStep(t + k * H, H)
    names = ["x", "y", "yaw", "speed", "thrust", "theta1", "theta2", "electrical_power"]
    return s.getReal([vr[n] for n in names])


def test_every_function_answers(md, unzipped, vr):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="all")
    assert s.getTypesPlatform() == "default"
    assert s.getVersion() == "2.0"
    s.instantiate(loggingOn=True)
    s.setDebugLogging(True, ["logAll", "logCalls"])
    s.setDebugLogging(False, [])
    s.setupExperiment(tolerance=1e-6, startTime=0.0, stopTime=10.0)
    s.setReal([vr["tbf"]], [1.5])
    s.setBoolean([vr["ideal_servo"]], [False])
    s.setInteger([], [])
    s.setString([], [])
    s.enterInitializationMode()
    s.exitInitializationMode()
    assert s.getReal([vr["tbf"]]) == [1.5]
    assert s.getBoolean([vr["clamped"]]) == [False]
    assert s.getInteger([]) == []
    assert s.getString([]) == []
    # Input derivatives (canInterpolateInputs): a ramp of the tail offset.
    s.setRealInputDerivatives([vr["tail_offset"]], [1], [0.01])
    s.doStep(0.0, H)
    assert s.getStatus(fmi2DoStepStatus) == 0
    assert s.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(H, abs=1e-15)
    assert s.getBooleanStatus(fmi2Terminated) is False
    # Declared unsupported (flags false in the XML): errors, logged.
    with pytest.raises(FMICallException):
        s.getRealOutputDerivatives([vr["x"]], [1])
    s.reset()
    start(s)
    # Directional derivatives (providesDirectionalDerivative): the state x
    # does not feed through from tbf; a state is no known in Co-Simulation.
    assert s.getDirectionalDerivative([vr["x"]], [vr["tbf"]], [1.0]) == [0.0]
    assert math.isfinite(s.getDirectionalDerivative([vr["thrust"]], [vr["tail_offset"]], [1.0])[0])
    with pytest.raises(FMICallException):
        s.getDirectionalDerivative([vr["thrust"]], [vr["x"]], [1.0])
    s.reset()
    start(s)
    with pytest.raises(FMICallException):
        s.cancelStep()  # never pending: an illegal call
    s.reset()
    start(s)
    state = s.getFMUstate()
    serialized = s.serializeFMUstate(state)
    assert len(serialized) > 0
    state2 = s.deSerializeFMUstate(serialized)
    s.setFMUstate(state2)
    s.freeFMUstate(state)
    s.freeFMUstate(state2)
    s.doStep(0.0, H)
    s.terminate()
    s.freeInstance()


def test_nan_and_out_of_range_values_are_rejected_and_the_old_value_kept(md, unzipped, vr):
    s = new_slave(md, unzipped, "bad-values")
    for name, bad in [("tbf", math.nan), ("tbf", math.inf), ("tbf", -1.0),
                      ("wavelength", 0.0), ("servo_voltage", -math.inf), ("fin_span", math.nan)]:
        # Gets are legal from Initialization mode on (FMI 2.0 state table).
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        before = s.getReal([vr[name]])
        with pytest.raises(FMICallException):
            s.setReal([vr[name]], [bad])
        # After an error only gets, Reset and FreeInstance work: the value is intact.
        assert s.getReal([vr[name]]) == before, name
        s.reset()
    s.freeInstance()


def test_unknown_value_reference_is_an_error(md, unzipped, vr):
    s = new_slave(md, unzipped, "unknown-vr")
    unknown = max(vr.values()) + 1
    with pytest.raises(FMICallException):
        s.getReal([unknown])
    s.reset()
    with pytest.raises(FMICallException):
        s.setReal([unknown], [1.0])
    s.freeInstance()


def test_illegal_call_sequences_are_errors_and_only_get_reset_free_work_after(md, unzipped, vr):
    s = new_slave(md, unzipped, "sequence")
    with pytest.raises(FMICallException):
        s.doStep(0.0, H)  # before initialization
    # In the Error state a get still answers; another step does not.
    assert s.getReal([vr["tbf"]]) == [1.0]
    with pytest.raises(FMICallException):
        s.setReal([vr["tbf"]], [1.2])
    s.reset()
    start(s)
    with pytest.raises(FMICallException):
        s.doStep(0.0, -H)  # negative step
    s.reset()
    start(s)
    with pytest.raises(FMICallException):
        s.doStep(5.0, H)  # not the current communication point
    s.reset()
    start(s)
    with pytest.raises(FMICallException):
        s.setReal([vr["fin_span"]], [0.1])  # a fixed parameter after initialization
    s.freeInstance()


def test_fmu_state_and_serialized_state_continue_bit_identically(md, unzipped, vr):
    s = new_slave(md, unzipped, "states")
    start(s)
    run(s, vr, 1.0)
    state = s.getFMUstate()
    serialized = s.serializeFMUstate(state)
    first = run(s, vr, 1.0, t=1.0)
    s.setFMUstate(state)
    again = run(s, vr, 1.0, t=1.0)
    assert again == first  # floats compared exactly: bit-identical
    # A fresh instance continues from the serialized bytes.
    other = new_slave(md, unzipped, "states-2")
    start(other)
    restored = other.deSerializeFMUstate(serialized)
    other.setFMUstate(restored)
    assert run(other, vr, 1.0, t=1.0) == first
    # Truncated or corrupted bytes are errors, never a crash.
    with pytest.raises(FMICallException):
        other.deSerializeFMUstate(serialized[:-9])
    corrupted = bytearray(serialized)
    corrupted[len(corrupted) // 2] ^= 0x40
    with pytest.raises(FMICallException):
        other.deSerializeFMUstate(bytes(corrupted))
    s.freeFMUstate(state)
    other.freeFMUstate(restored)
    s.freeInstance()
    other.freeInstance()


def test_reset_reproduces_a_fresh_run_bit_identically(md, unzipped, vr):
    s = new_slave(md, unzipped, "reset")
    start(s, vr=vr, tbf=1.7, fin_span=0.08)
    run(s, vr, 0.5)
    s.reset()
    # Every start value is back exactly (read in Initialization mode).
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    for v in md.modelVariables:
        if v.type == "Real" and v.start is not None:
            assert s.getReal([v.valueReference]) == [float(v.start)], v.name
    s.exitInitializationMode()
    after_reset = run(s, vr, 1.0)
    fresh = new_slave(md, unzipped, "fresh")
    start(fresh)
    assert run(fresh, vr, 1.0) == after_reset
    s.freeInstance()
    fresh.freeInstance()


def test_adaptive_integrator_agrees_with_rk4_and_restores_bit_identically(md, unzipped, vr):
    # tolerance > 0 selects Dormand-Prince 5(4) (here at rtol 1e-6 and
    # max_step 3 ms). Against RK4 at 1 ms (tolerance 0, the reference
    # setting), 2 s at the defaults agree to the integrators' errors. From
    # the FMU's start (the tail straight, off its reference, so the servos
    # saturate at once) RK4 at 1 ms is 1.6e-7 m off RK4 at 0.1 ms in x after
    # 2 s, DOPRI5 at 1e-6 6.0e-9 m (measured with the model in Rust); from
    # the tail on its reference, tests/physics_adaptive.rs bounds DOPRI5 at
    # 4.8e-9 m and 3.2e-6 of the rms thrust over 4 s, RK4's error being
    # 5.1e-9 m and 8.2e-5 of the rms thrust (about 5.5e-6 N). Asserted, with
    # margin: 3e-7 m, 1e-5 N of thrust (1.5e-4 of its rms), 1e-6 in the
    # angles and speed.
    rk4 = new_slave(md, unzipped, "rk4")
    start(rk4, vr=vr, tolerance=0.0)
    a = run(rk4, vr, 2.0)
    dp = new_slave(md, unzipped, "dopri5")
    start(dp, vr=vr, tolerance=1e-6, max_step=0.003)
    b = run(dp, vr, 2.0)
    for name, x, y, tol in zip(
        ["x", "y", "yaw", "speed", "thrust", "theta1", "theta2"], a, b,
        [3e-7, 3e-7, 1e-6, 1e-6, 1e-5, 1e-6, 1e-6],
    ):
        assert abs(x - y) < tol, (name, x, y)
    assert a != b  # a different integrator, not the same code path
    # Its FMU state continues bit-identically, in place and in a fresh
    # instance (the step the adaptive integrator carries from one step to
    # the next is part of the FMU state).
    state = dp.getFMUstate()
    serialized = dp.serializeFMUstate(state)
    first = run(dp, vr, 0.5, t=2.0)
    dp.setFMUstate(state)
    assert run(dp, vr, 0.5, t=2.0) == first
    other = new_slave(md, unzipped, "dopri5-2")
    start(other)
    restored = other.deSerializeFMUstate(serialized)
    other.setFMUstate(restored)
    assert run(other, vr, 0.5, t=2.0) == first
    dp.freeFMUstate(state)
    other.freeFMUstate(restored)
    for s in (rk4, dp, other):
        s.freeInstance()


def test_the_order_8_integrator_is_selected_and_within_its_measured_errors(
        md, unzipped, vr):
    # high_order = true with tolerance > 0 selects DOP853. From the FMU's
    # start (at rest, the tail straight: the servos' start-up transient
    # saturates them) RK4 at 1 ms is itself 1.6e-7 m off RK4 at 0.1 ms in x
    # after 2 s, DOP853 at rtol 1e-6 and max_step 10 ms 5.7e-9 m (the
    # model's Fish, 200 steps of 10 ms); with the tail started on its
    # reference the step study has RK4 within 5.1e-9 m, 2.1e-7 rad and
    # 8.2e-5 of the rms thrust (about 3.7e-5 N), DOP853 within 3.3e-9 m,
    # 1.4e-9 rad and 1.0e-6 (tests/physics_high_order.rs). Measured here
    # against RK4 after 2 s: 1.7e-7 m in x, 3.5e-10 rad, 4.3e-8 N; asserted
    # with a margin of 2 to 30: 4e-7 m, 1e-8 rad, 1e-6 N.
    rk4 = new_slave(md, unzipped, "rk4")
    start(rk4, vr=vr, tolerance=0.0)
    a = run(rk4, vr, 2.0)
    dp8 = new_slave(md, unzipped, "dop853")
    start(dp8, vr=vr, tolerance=1e-6, max_step=0.01, high_order=True)
    b = run(dp8, vr, 2.0)
    for name, x, y, tol in zip(["x", "y", "theta1", "theta2", "thrust"],
                               [a[0], a[1], a[5], a[6], a[4]],
                               [b[0], b[1], b[5], b[6], b[4]],
                               [4e-7, 4e-7, 1e-8, 1e-8, 1e-6]):
        assert abs(x - y) < tol, (name, x, y)
    assert b != a  # a different integrator, not the same code path
    state = dp8.getFMUstate()
    first = run(dp8, vr, 0.5, t=2.0)
    dp8.setFMUstate(state)
    assert run(dp8, vr, 0.5, t=2.0) == first
    dp8.freeFMUstate(state)
    # With implicit_servos as well, two integrators are asked for: refused
    # with a message, at the end of initialization.
    both = new_slave(md, unzipped, "both")
    both.setupExperiment(startTime=0.0)
    set_parameters(both, vr, dict(tolerance=1e-6, high_order=True, implicit_servos=True))
    both.enterInitializationMode()
    with pytest.raises(FMICallException):
        both.exitInitializationMode()
    for s in (rk4, dp8, both):
        s.freeInstance()


def test_the_linearly_implicit_integrator_is_selected_and_within_its_measured_errors(
        md, unzipped, vr):
    # implicit_servos = true with tolerance > 0 selects ROS34PW2; with
    # max_step 10 ms and tolerance 1e-2 (its loose end) the step study
    # measured, at the defaults over 4 s against a 0.1 ms reference, at
    # most 8.1e-5 m in position, 2.7e-4 rad in the joint angles and 4.9 % of
    # the rms thrust (`step_study ROW`, 2026-12-17); RK4 at 1 ms is
    # within 5.1e-9 m and 2.1e-7 rad of that reference. Asserted after 2 s,
    # with a margin of 3: 2.4e-4 m, 8.1e-4 rad, and 15 % of the rms thrust,
    # about 0.067 N (see the test above), i.e. 1e-2 N.
    rk4 = new_slave(md, unzipped, "rk4")
    start(rk4, vr=vr, tolerance=0.0)
    a = run(rk4, vr, 2.0)
    row = new_slave(md, unzipped, "ros34pw2")
    start(row, vr=vr, tolerance=1e-2, max_step=0.01, implicit_servos=True)
    b = run(row, vr, 2.0)
    dp = new_slave(md, unzipped, "dopri5")
    start(dp, vr=vr, tolerance=1e-2, max_step=0.01)
    c = run(dp, vr, 2.0)
    for name, x, y, tol in zip(["x", "y", "theta1", "theta2", "thrust"],
                               [a[0], a[1], a[5], a[6], a[4]],
                               [b[0], b[1], b[5], b[6], b[4]],
                               [2.4e-4, 2.4e-4, 8.1e-4, 8.1e-4, 1e-2]):
        assert abs(x - y) < tol, (name, x, y)
    # A third integrator: not RK4's results, nor DOPRI5's at the same
    # settings.
    assert b != a and b != c
    # The step carried between calls is in the FMU state: it continues bit
    # for bit.
    state = row.getFMUstate()
    first = run(row, vr, 0.5, t=2.0)
    row.setFMUstate(state)
    assert run(row, vr, 0.5, t=2.0) == first
    row.freeFMUstate(state)
    for s in (rk4, row, dp):
        s.freeInstance()
