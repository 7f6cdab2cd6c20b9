"""fish_fmi3.fmu, the FMI 3.0 archive of the fish, through fmpy: it
validates, it has fish.fmu's variables, its Co-Simulation and Model
Exchange results are fish.fmu's bit for bit at the same settings, its FMU
states round-trip, and a call in the wrong state is an error that is
logged.

``FISH_FMI3_FMU`` names the archive to test; without it the packager
builds it (``cargo run --release -p fmu --bin fish_fmi3``).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from fishtools.fmu import build_fmu


def test_the_archive_validates_and_is_fmi3(fmi3_path):
    assert fmi3_path.name == "fish_fmi3.fmu"
    assert validate_fmu(str(fmi3_path)) == []
    md = read_model_description(str(fmi3_path))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.modelIdentifier == "fish_fmi3"
    assert md.modelExchange.modelIdentifier == "fish_fmi3"
    # fmpy keeps FMI 2.0's spelling for both versions' attributes.
    assert md.coSimulation.canGetAndSetFMUstate
    assert md.coSimulation.canSerializeFMUstate
    assert md.coSimulation.providesDirectionalDerivative
    assert md.modelExchange.providesDirectionalDerivative


def test_it_has_fish_fmus_variables_and_guid(fmu_path, fmi3_path):
    md2 = read_model_description(str(fmu_path))
    md3 = read_model_description(str(fmi3_path))
    assert md3.instantiationToken == md2.guid
    by_name = {v.name: v for v in md3.modelVariables}
    assert by_name.pop("time").causality == "independent"
    assert len(by_name) == len(md2.modelVariables)
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}
    for v2 in md2.modelVariables:
        v3 = by_name[v2.name]
        # FMI 3.0's value references are the one-based positions (the next
        # test), FMI 2.0's the table's from 0: one more in fish_fmi3.fmu.
        assert v3.valueReference == v2.valueReference + 1, v2.name
        assert v3.type == types[v2.type], v2.name
        assert (v3.causality, v3.variability) == (v2.causality, v2.variability), v2.name
        assert v3.start == v2.start, v2.name
        assert v3.unit == v2.unit, v2.name
    assert len(md3.derivatives) == len(md2.derivatives) == 17
    assert [u.variable.name for u in md3.outputs] == [u.variable.name for u in md2.outputs]


def test_value_references_are_the_one_based_positions_as_omsimulator_reads_them(fmi3_path):
    # OMSimulator 3.0 reads the ModelStructure's dependencies as FMI 2.0's
    # one-based indices into ModelVariables, where FMI 3.0 has value
    # references (docs/MASTERS.md): with every value reference equal to its
    # variable's one-based position, both readings name the same variables.
    with zipfile.ZipFile(fmi3_path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    variables = list(root.find("ModelVariables"))
    assert [int(v.get("valueReference")) for v in variables] == list(range(1, len(variables) + 1))
    assert variables[-1].get("name") == "time"
    by_vr = {int(v.get("valueReference")): v.get("name") for v in variables}
    structure = list(root.find("ModelStructure"))
    assert len(structure) > 40
    for unknown in structure:
        deps = [int(d) for d in unknown.get("dependencies", "").split()]
        as_indices = [variables[d - 1].get("name") for d in deps]
        assert as_indices == [by_vr[d] for d in deps], unknown.get("valueReference")
    # thrust depends on tbf, the first variable: value reference 1, not 0.
    thrust = next(u for u in structure if u.tag == "Output"
                  and by_vr[int(u.get("valueReference"))] == "thrust")
    assert "1" in thrust.get("dependencies").split()


def test_value_reference_zero_is_unknown(fish3):
    f = fish3.fmu
    f.enterInitializationMode(startTime=0.0)
    with pytest.raises(Exception):
        f.getFloat64([0])
    assert any("unknown value reference 0" in m for _, m in fish3.messages), fish3.messages


def _same(r2, r3):
    assert r2.dtype.names == r3.dtype.names
    for name in r2.dtype.names:
        assert np.array_equal(r2[name], r3[name]), name


def test_co_simulation_is_fish_fmus_bit_for_bit(fmu_path, fmi3_path):
    settings = dict(fmi_type="CoSimulation", stop_time=10.0, output_interval=0.01,
                    start_values={"tbf": 1.5, "tail_offset": 0.1})
    r2 = simulate_fmu(str(fmu_path), **settings)
    r3 = simulate_fmu(str(fmi3_path), **settings)
    assert len(r3) == 1001
    _same(r2, r3)
    # The fish swam: a result that would also be equal if both were empty is not.
    assert r3["x"][-1] > 0.2


@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_model_exchange_is_fish_fmus_bit_for_bit(fmu_path, fmi3_path, solver):
    settings = dict(fmi_type="ModelExchange", solver=solver, stop_time=3.0,
                    output_interval=0.01, step_size=1e-4 if solver == "Euler" else None)
    r2 = simulate_fmu(str(fmu_path), **settings)
    r3 = simulate_fmu(str(fmi3_path), **settings)
    _same(r2, r3)
    assert r3["x"][-1] > 0.05
    if solver == "CVode":
        cs = simulate_fmu(str(fmi3_path), fmi_type="CoSimulation", stop_time=3.0,
                          output_interval=0.01)
        # CVODE integrates the same model as the FMU's own RK4: close.
        assert abs(r3["x"][-1] - cs["x"][-1]) < 1e-3


class _Fish3:
    """One FMU3Slave of fish_fmi3.fmu that records what it logs."""

    def __init__(self, path: Path):
        self.dir = tempfile.mkdtemp()
        extract(str(path), self.dir)
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages: list[tuple[int, str]] = []

        def log(_env, status, _category, message):
            self.messages.append((status, message.decode()))

        self.fmu = FMU3Slave(guid=self.md.instantiationToken, unzipDirectory=self.dir,
                             modelIdentifier="fish_fmi3", instanceName="t")
        self.fmu.instantiate(logMessage=log)

    def close(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.fixture
def fish3(fmi3_path):
    f = _Fish3(fmi3_path)
    yield f
    f.close()


def test_fmu_states_round_trip_in_memory_and_serialized(fish3):
    f, x = fish3.fmu, fish3.vr["x"]
    f.enterInitializationMode(startTime=0.0)
    f.exitInitializationMode()
    t, h = 0.0, 0.01
    for _ in range(50):
        f.doStep(t, h)
        t += h
    state = f.getFMUState()
    saved_t = t
    for _ in range(50):
        f.doStep(t, h)
        t += h
    after = f.getFloat64([x])[0]
    f.setFMUState(state)
    t = saved_t
    for _ in range(50):
        f.doStep(t, h)
        t += h
    assert f.getFloat64([x])[0] == after
    data = f.serializeFMUState(state)
    f.freeFMUState(state)
    back = f.deserializeFMUState(data)
    f.setFMUState(back)
    t = saved_t
    for _ in range(50):
        event, terminate, early, last = f.doStep(t, h)
        t += h
    assert (event, terminate, early) == (False, False, False)
    assert last == pytest.approx(t, abs=1e-12)
    assert f.getFloat64([x])[0] == after
    assert f.getFloat64([fish3.vr["time"]])[0] == last
    f.freeFMUState(back)
    f.terminate()


def test_directional_derivatives_are_fish_fmus_bit_for_bit(fmu_path, fish3):
    # fmi3GetDirectionalDerivative is the FMI 2.0 instance's
    # (python/tests/test_directional_derivatives.py checks that one against
    # central differences): after the same steps, the same unknowns against
    # the same knowns and seeds give the same bits; a seed count other than
    # the knowns' is a logged error.
    from fmpy.fmi2 import FMU2Slave

    unknowns = ["thrust", "side_force", "theta1", "servo_torque2", "der(u)"]
    knowns = ["tail_offset", "servo_voltage", "tbf"]
    seed = [1.0, 0.25, -0.5]
    md2 = read_model_description(str(fmu_path))
    dir2 = extract(str(fmu_path))
    f2 = FMU2Slave(guid=md2.guid, unzipDirectory=dir2, modelIdentifier="fish",
                   instanceName="t2")
    f2.instantiate()
    f2.setupExperiment(startTime=0.0)
    f2.enterInitializationMode()
    f2.exitInitializationMode()
    f3 = fish3.fmu
    f3.enterInitializationMode(startTime=0.0)
    f3.exitInitializationMode()
    t, h = 0.0, 0.01
    for _ in range(120):
        f2.doStep(t, h)
        f3.doStep(t, h)
        t += h
    vr, vr2 = fish3.vr, {v.name: v.valueReference for v in md2.modelVariables}
    d2 = f2.getDirectionalDerivative([vr2[n] for n in unknowns], [vr2[n] for n in knowns], seed)
    d3 = f3.getDirectionalDerivative([vr[n] for n in unknowns], [vr[n] for n in knowns], seed)
    assert np.array(d3).tobytes() == np.array(d2).tobytes()
    assert any(abs(d) > 1e-6 for d in d3)
    f2.terminate()
    f2.freeInstance()
    shutil.rmtree(dir2, ignore_errors=True)
    with pytest.raises(Exception):
        f3.getDirectionalDerivative([vr["thrust"]], [vr["tbf"]], [1.0, 2.0])
    assert any("nSeed is 2 but nKnowns is 1" in m for _, m in fish3.messages), fish3.messages


def test_a_call_in_the_wrong_state_is_a_logged_error(fish3):
    f = fish3.fmu
    with pytest.raises(Exception):
        f.doStep(0.0, 0.01)
    assert any(status == 3 and "fmi3DoStep: Illegal call sequence" in m
               for status, m in fish3.messages), fish3.messages
    f.reset()
    with pytest.raises(Exception):
        f.fmi3EnterConfigurationMode(f.component)
    assert any("no structural parameters" in m for _, m in fish3.messages)


@pytest.fixture(scope="module")
def controller3_path() -> Path:
    named = os.environ.get("CONTROLLER_FMI3_FMU")
    if named:
        path = Path(named)
        assert path.is_file(), f"CONTROLLER_FMI3_FMU={named} does not exist"
        return path
    return build_fmu(model="controller_fmi3")


def test_the_controllers_fmi3_twin_validates_and_steps_as_controller_fmu(
        controller_path, controller3_path):
    assert controller3_path.name == "controller_fmi3.fmu"
    assert validate_fmu(str(controller3_path)) == []
    md = read_model_description(str(controller3_path))
    assert md.fmiVersion == "3.0"
    assert md.modelExchange is None
    assert md.instantiationToken == read_model_description(str(controller_path)).guid
    settings = dict(fmi_type="CoSimulation", stop_time=20.0, output_interval=0.02,
                    start_values={"yaw": 0.5, "x": 1.0})
    r2 = simulate_fmu(str(controller_path), **settings)
    r3 = simulate_fmu(str(controller3_path), **settings)
    _same(r2, r3)
    assert np.any(r3["tail_offset"] != 0.0)
