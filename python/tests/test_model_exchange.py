"""fish.fmu through FMI 2.0 Model Exchange with fmpy's own integrators, against
Co-Simulation (the model's RK4 at the default 1 ms internal step).

The continuous states are the model's state vector (docs/MODEL.md, section
9.1), so ME and CS integrate the same ODE and differ only by their
integrators' errors. The tolerances come from those errors, measured in each
test against a reference: CS with RK4 at 0.1 ms (`internal_step` = 1e-4),
whose own error is (0.1)^4 = 1e-4 of RK4's at 1 ms (the method of
BENCHMARKS.md, "Integrators against the budget"). At 30 s and the three operating points below, the
maximum differences were (fmpy 0.3, rtol 1e-8):

    operating point       quantity  RK4 1 ms - ref  CVODE - ref  max |ref|
    defaults (1 Hz, 6 V)  x         9.1e-7 m        1.4e-7 m     3.1 m
                          thrust    9.5e-5 N        1.6e-6 N     1.3 N
                          theta2    1.4e-5 rad      3.6e-8 rad   0.44 rad
    2 Hz, 7.4 V           x         2.7e-6 m        8.7e-7 m     7.5 m
                          thrust    3.6e-4 N        1.3e-6 N     1.3 N
    turning (offset 0.2)  y         6.5e-6 m        6.7e-8 m     2.1 m
                          thrust    2.8e-4 N        2.4e-6 N     2.4 N

CVODE at rtol 1e-8 is 3 to 500 times closer to the reference than RK4 at
1 ms; its global error reached 1.3e-6 of max |ref| (100 rtol: the error
accumulates over 30 s and through the servo saturation kinks, where the
right-hand side is only continuous). So the tests assert
- ME (CVODE) within 1e-5 max |ref| of the reference (10x the worst seen;
  max |ref| over the quantities of a kind: x and y, the angles, thrust),
- ME (CVODE) within 1.5 (RK4 - ref) + 1e-5 max |ref| of CS: the
  difference between the interfaces is RK4's error, nothing else.

fmpy's Euler solver steps once per output interval, each step a few Python
calls (about 50 us): 30 s at h = 0.1 ms would take 15 s per run and the
error estimate needs a second run at 2h, so the Euler tests run 6 s (six
tail beats at 1 Hz, the start-up transient and the turn's onset included;
11 s per operating point).
Forward Euler's global error is first order, e(h) = C h + O(h^2), so
E(2h) - E(h) estimates e(h) (Richardson); measured at the defaults over 6 s,
|E(h) - ref| = 7.5e-5 m in x against the estimate 7.6e-5 m, 6.5e-3 N in
thrust against 6.6e-3 N. The tests assert |E(h) - ref| <= 1.5 |E(2h) - E(h)|
+ 1e-5 max |ref|, and that the error of the states halves with the step.
"""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

NAMES = ["x", "y", "yaw", "thrust", "theta1", "theta2"]
# Each quantity's error is measured against the size of its kind: the
# distance swum for x and y, the largest angle for yaw and the joints.
GROUPS = {"x": ("x", "y"), "y": ("x", "y"), "yaw": ("yaw", "theta1", "theta2"),
          "theta1": ("yaw", "theta1", "theta2"), "theta2": ("yaw", "theta1", "theta2"),
          "thrust": ("thrust",)}
# The states among them, whose Euler error is asymptotically first order
# (thrust, an output of the accelerations, is not near the servo kinks: at
# 2 Hz its error ratio at h and 2h is 3.1, the estimate still bounding it).
STATES = ["x", "y", "yaw", "theta1", "theta2"]
OUTPUT_INTERVAL = 0.01
CVODE_RTOL = 1e-8
# CVODE's global error allowance, relative to max |ref| (see above).
CVODE_ALLOWANCE = 1e-5
EULER_STEP = 1e-4
EULER_HORIZON = 6.0

OPERATING_POINTS = {
    "defaults": {},
    "2Hz_7.4V": {"tbf": 2.0, "servo_voltage": 7.4},
    "turning": {"tail_offset": 0.2},
}


def cs(fmu_path, start_values, stop_time, **extra):
    """Co-Simulation with RK4 (the reference setting, ``tolerance`` 0), at
    its 1 ms or the ``internal_step`` in ``extra``."""
    return simulate_fmu(str(fmu_path), fmi_type="CoSimulation", stop_time=stop_time,
                        output_interval=OUTPUT_INTERVAL, output=NAMES,
                        start_values=dict(start_values, tolerance=0.0, **extra))


def me(fmu_path, start_values, stop_time, solver, **kw):
    return simulate_fmu(str(fmu_path), fmi_type="ModelExchange", solver=solver,
                        stop_time=stop_time, output=NAMES,
                        start_values=dict(start_values), **kw)


def max_abs(a, b, name):
    return float(np.max(np.abs(a[name] - b[name])))


def scale_of(ref, name):
    """max |ref| over the quantities of `name`'s kind (GROUPS)."""
    return max(float(np.max(np.abs(ref[n]))) for n in GROUPS[name])


def test_fmpy_validates_the_model_exchange_interface(fmu_path):
    assert validate_fmu(str(fmu_path)) == []
    from fmpy import read_model_description
    md = read_model_description(str(fmu_path))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfContinuousStates == 17
    assert [d.variable.name for d in md.derivatives][:3] == ["der(x)", "der(y)", "der(z)"]


@pytest.mark.parametrize("point", OPERATING_POINTS)
def test_cvode_agrees_with_co_simulation_within_rk4s_error(fmu_path, point):
    sv = OPERATING_POINTS[point]
    ref = cs(fmu_path, sv, 30.0, internal_step=1e-4)
    rk4 = cs(fmu_path, sv, 30.0)
    cvode = me(fmu_path, sv, 30.0, "CVode", relative_tolerance=CVODE_RTOL,
               output_interval=OUTPUT_INTERVAL)
    assert cvode["time"][-1] == pytest.approx(30.0)
    assert len(cvode) == len(rk4) == len(ref)
    for name in NAMES:
        scale = scale_of(ref, name)
        allowance = CVODE_ALLOWANCE * scale
        rk4_error = max_abs(rk4, ref, name)
        cvode_error = max_abs(cvode, ref, name)
        difference = max_abs(cvode, rk4, name)
        print(f"{point} {name}: RK4 - ref {rk4_error:.2e}, CVODE - ref {cvode_error:.2e}, "
              f"CVODE - RK4 {difference:.2e}, max |ref| {scale:.2e}")
        assert cvode_error <= allowance, name
        assert difference <= 1.5 * rk4_error + allowance, name


@pytest.mark.parametrize("point", OPERATING_POINTS)
def test_euler_agrees_with_co_simulation_within_its_first_order_error(fmu_path, point):
    sv = OPERATING_POINTS[point]
    ref = cs(fmu_path, sv, EULER_HORIZON, internal_step=1e-4)
    rk4 = cs(fmu_path, sv, EULER_HORIZON)
    runs = {}
    for h in (EULER_STEP, 2 * EULER_STEP):
        # fmpy's Euler takes one step per output interval.
        r = me(fmu_path, sv, EULER_HORIZON, "Euler", step_size=h, output_interval=h)
        runs[h] = r[::int(round(OUTPUT_INTERVAL / h))]
        assert len(runs[h]) == len(ref)
        assert np.allclose(runs[h]["time"], ref["time"])
    fine, coarse = runs[EULER_STEP], runs[2 * EULER_STEP]
    for name in NAMES:
        scale = scale_of(ref, name)
        error = max_abs(fine, ref, name)
        coarse_error = max_abs(coarse, ref, name)
        estimate = max_abs(coarse, fine, name)
        rk4_error = max_abs(rk4, ref, name)
        print(f"{point} {name}: Euler(h) - ref {error:.2e}, estimate {estimate:.2e}, "
              f"Euler(2h) - ref {coarse_error:.2e}, Euler(h) - RK4 {max_abs(fine, rk4, name):.2e}")
        assert error <= 1.5 * estimate + CVODE_ALLOWANCE * scale, name
        # Against CS itself: Euler's error and RK4's.
        assert max_abs(fine, rk4, name) <= 1.5 * estimate + rk4_error + CVODE_ALLOWANCE * scale
        # First order: halving the step halves the error (where it is
        # above the reference's own).
        if name in STATES:
            assert 1.6 < coarse_error / error < 2.4, (name, coarse_error / error)
