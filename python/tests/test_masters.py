"""fish.fmu and the SSP of fish.fmu + controller.fmu under libcosim and Ecos.

Every comparison is bit for bit. Where a master starts or keeps time
differently from fmpy, the test names the difference and shows that it is
the only one: fmpy's own FMU2Slave, driven with that master's start-up or
clock (fishtools.masters.stepped_fish, jacobi_system), reproduces the
master exactly. docs/MASTERS.md explains each difference.
"""

import numpy as np
import pytest
from fmpy import read_model_description

from fishtools import masters, system
from fishtools.fmu import FishFMU

#: The SSP's communication step (fishtools.system's default) and a run
#: long enough for several control periods, the first turn of the route
#: and the controller's speed loop (shorter than the study's 120 s).
SSP_STEP = 0.02
SSP_STOP = 30.0

#: fish.fmu's integrator counts a time within GRID_SNAP * internal_step
#: (plus 4 ulps of t) of a grid point as the grid point
#: (src/model/integration/integrator.rs); further off, it takes a partial step.
GRID_SNAP = 1e-9


def assert_bitwise(a: np.ndarray, b: np.ndarray, label: str) -> None:
    assert len(a) == len(b), f"{label}: {len(a)} rows against {len(b)}"
    diff = {n: d for n, d in masters.differences(a, b).items() if d[1] is not None}
    assert not diff, f"{label}: (max |diff|, first row) {diff}"


@pytest.fixture(scope="module")
def ssp(fmu_path, controller_path, tmp_path_factory):
    return system.write_ssp(fmu_path, controller_path,
                            tmp_path_factory.mktemp("masters") / "system.ssp")


@pytest.fixture(scope="module")
def fmpy_alone(fmu_path):
    return masters.fmpy_fish(fmu_path)


@pytest.fixture(scope="module")
def ssp_runs(ssp):
    return {name: run(ssp, SSP_STOP, SSP_STEP) for name, run in (
        ("fmpy", masters.fmpy_system), ("libcosim", masters.libcosim_system),
        ("ecos", masters.ecos_system))}


# ---- fish.fmu alone ------------------------------------------------------

def test_libcosim_runs_fish_alone_as_fmpy_does(fmu_path, fmpy_alone):
    # Both start from the FMU's own start values and pass times on the grid
    # t_k = k dt (libcosim's integer nanoseconds over 1e9, fmpy's k * dt),
    # within an ulp of each other, so the step sizes h_k = t_{k+1} - t_k
    # differ by an ulp too. With RK4 (the reference setting) fish.fmu snaps
    # the times to its grid; with the default adaptive integrator it takes
    # each advance between grid points as whole internal steps: bit for bit
    # either way.
    run = masters.libcosim_fish(fmu_path)
    assert len(run) == 3001 and run["time"][-1] == 30.0
    assert_bitwise(run, fmpy_alone, "libcosim, 30 s")
    assert np.max(np.abs(run["time"] - fmpy_alone["time"])) < 1e-12
    assert run["x"][-1] > 2.5  # it swam
    rk4 = {"tolerance": 0.0}
    assert_bitwise(masters.libcosim_fish(fmu_path, start_values=rk4),
                   masters.fmpy_fish(fmu_path, start_values=rk4), "libcosim, RK4, 30 s")


@pytest.mark.parametrize("master", [masters.libcosim_fish, masters.ecos_fish])
def test_start_values_reach_the_fish_as_through_fmpy(fmu_path, master):
    # A parameter (servo_voltage), an input (tbf) and a Boolean parameter
    # (ideal_servo), each set the master's own way; 5 s, so that both
    # masters' clocks are still within the grid snap.
    values = {"tbf": 1.4, "servo_voltage": 7.4, "ideal_servo": True}
    run = master(fmu_path, stop_time=5.0, start_values=values)
    through_fmpy = masters.fmpy_fish(fmu_path, stop_time=5.0, start_values=values)
    # Ecos passes h = 0.01 at every step, as fmpy does; libcosim passes
    # differences of nanosecond times (the test above): bit for bit both.
    assert_bitwise(run, through_fmpy, f"{master.__name__} with start values")
    default = masters.fmpy_fish(fmu_path, stop_time=5.0)
    assert not np.array_equal(run["x"], default["x"])


def test_ecos_adds_up_its_time_and_the_fish_clock_keeps_it_on_the_grid(
        fmu_path, fmpy_alone, defaults):
    # Ecos keeps time as t += h and passes h = 0.01 every step (0.01 summed
    # 3000 times is 30.00000000000189); fmpy passes differences of k * dt,
    # which telescope back onto the grid. fish.fmu integrates from its own
    # clock, the compensated sum of the h it is given (src/model/fish/clock.rs),
    # which is the correctly rounded k * fl(0.01) for Ecos's constant h as
    # for fmpy's: both runs take the same internal steps, so Ecos is fmpy
    # bit for bit over the whole 30 s.
    run = masters.ecos_fish(fmu_path)
    n = len(run) - 1
    clock = masters.summed_clock(n, 0.01)
    # fmpy's FMU2Slave on Ecos's clock is Ecos, bit for bit.
    assert_bitwise(run, masters.stepped_fish(fmu_path, clock), "Ecos and its clock")
    # And on fmpy's clock it is fmpy.
    assert_bitwise(masters.stepped_fish(fmu_path, masters.grid_clock(n, 0.01)), fmpy_alone,
                   "fmpy and its clock")
    # The plain sum does leave the grid t_k = k dt by more than the fish's
    # snap tolerance during the run (at row 2445, docs/MASTERS.md), where a
    # naively summed clock would start sliver steps and differ in the last
    # digits...
    dt = defaults["internal_step"]
    t = np.array([0.0] + [t + h for t, h in clock])
    k = np.arange(n + 1)
    tol = GRID_SNAP * dt + 4 * np.finfo(float).eps * np.abs(t)
    off = np.abs(t - k * 0.01) > tol
    assert off.any() and 0 < int(np.argmax(off)) < n
    # ... and the compensated clock does not: Ecos equals fmpy throughout.
    assert_bitwise(run, fmpy_alone, "Ecos, 30 s")


# ---- the SSP ---------------------------------------------------------------

def test_fmpy_ssp_runner_takes_one_step_more_when_its_sum_falls_short(ssp):
    # 0.02 added 1500 times is 29.99999999999945 < 30: fmpy's `while time <
    # stop_time` takes a 1501st step, which masters.fmpy_system cuts.
    n = masters.steps(SSP_STOP, SSP_STEP)
    t_end = sum(h for _, h in masters.summed_clock(n, SSP_STEP))
    assert t_end < SSP_STOP
    assert len(system.simulate(ssp, SSP_STOP, SSP_STEP)) == n + 1


def test_each_master_is_fmpy_ssp_algorithm_with_its_start_and_clock(
        ssp_runs, fmu_path, controller_path):
    n = masters.steps(SSP_STOP, SSP_STEP)
    summed = masters.summed_clock(n, SSP_STEP)
    nanoseconds = masters.nanosecond_clock(n, SSP_STEP)
    # fmpy: connectors start at 0.0, t += h.
    assert_bitwise(ssp_runs["fmpy"], masters.jacobi_system(
        fmu_path, controller_path, summed, exchange_at_start=False), "fmpy")
    # Ecos: initial outputs exchanged in initialization mode, t += h.
    assert_bitwise(ssp_runs["ecos"], masters.jacobi_system(
        fmu_path, controller_path, summed, exchange_at_start=True), "Ecos")
    # libcosim: initial outputs exchanged, integer nanoseconds.
    assert_bitwise(ssp_runs["libcosim"], masters.jacobi_system(
        fmu_path, controller_path, nanoseconds, exchange_at_start=True), "libcosim")
    # The clock alone matters too: the controller averages over time
    # stamps, whose last bits differ between the two clocks.
    assert not np.array_equal(ssp_runs["ecos"]["controller.tail_offset"],
                              ssp_runs["libcosim"]["controller.tail_offset"])


def test_the_first_step_differs_by_the_initial_commands(ssp_runs, fmu_path, controller_path):
    # What reaches fish.fmu at t = 0: fmpy passes tbf = 0 and tail_offset = 0
    # (its connectors start at 0.0), libcosim and Ecos the controller's
    # initial commands, the feed-forward tbf of the speed set point.
    with FishFMU(controller_path, instance_name="controller") as ctrl:
        ctrl.start()
        tbf0, offset0 = ctrl.get(["tbf", "tail_offset"])
    # The feed-forward tbf = U_d / stride at the controller's start values.
    md = read_model_description(str(controller_path))
    start = {v.name: float(v.start) for v in md.modelVariables
             if v.name in ("speed_setpoint", "stride")}
    assert tbf0 == pytest.approx(start["speed_setpoint"] / start["stride"]) and offset0 == 0.0

    def one_step(tbf: float, offset: float) -> np.ndarray:
        with FishFMU(fmu_path) as fish:
            fish.start()
            fish.set({"tbf": tbf, "tail_offset": offset})
            fish.step(SSP_STEP)
            return fish.get(["x", "y", "yaw", "thrust"])

    fish_cols = ["fish.x", "fish.y", "fish.yaw", "fish.thrust"]
    ctrl_cols = ["controller.tbf", "controller.tail_offset"]
    expected = {"fmpy": one_step(0.0, 0.0), "libcosim": one_step(tbf0, offset0),
                "ecos": one_step(tbf0, offset0)}
    assert not np.array_equal(expected["fmpy"], expected["ecos"])
    for name, run in ssp_runs.items():
        assert np.array_equal([run[c][0] for c in fish_cols], expected[name]), name
    # The controller's first step saw x = y = yaw = 0 in every master (fmpy's
    # zeros are the fish's initial outputs), so its first commands agree.
    for name in ("libcosim", "ecos"):
        for c in ctrl_cols:
            assert ssp_runs[name][c][0] == ssp_runs["fmpy"][c][0], (name, c)
    # After that the loop carries the start's difference on: 1.4 cm and
    # 0.13 rad over 30 s, as measured in docs/MASTERS.md (the bounds leave a
    # factor of 3 around those figures).
    diff = masters.differences(ssp_runs["ecos"], ssp_runs["fmpy"])
    assert 5e-3 < diff["fish.x"][0] < 5e-2, diff
    assert 4e-2 < diff["fish.yaw"][0] < 0.4, diff
