"""fish.fmu's fmi2GetDirectionalDerivative through fmpy, in Model Exchange
and Co-Simulation, against central differences through the FMU itself,
and the linearisation built from it (fishtools.linearize).

Central differences D_h = (f(x + h) - f(x - h)) / (2 h) err by the
truncation h^2 f''' / 6, bounded (margin 3) by the measured |D_2h - D_h|
= h^2 f''' / 2, plus the rounding kappa eps F / h of the two evaluations
(F the size of the values: the unknown's own, plus the largest of its
group, the derivatives or the outputs). kappa = 4e4 = 16 cond(M), with
cond(M) = 2.4e3 the condition number of the mass matrix measured at such
states by tests/directional_derivatives.rs (whose module doc derives the
same tolerance). h = 1e-5 max(|x|, 1).

In Co-Simulation the outputs answer for the last communication point, so
a set input shows in them only after a step: the difference quotient is
taken of the outputs after a step of eps, 2 eps and 4 eps, extrapolated to
eps = 0 (Richardson: 2 g(eps) - g(2 eps) errs by O(eps^2), and the same
from (2 eps, 4 eps) differs from it by three times that, which the
tolerance adds).
"""

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from fishtools.linearize import OUTPUTS, CoSimulation, ModelExchange, check_step

KAPPA = 4e4
EPS = np.finfo(float).eps
# Away from the servo constants' kinks at 6.0 and 7.4 V (the data-sheet
# points), turning so that no output is zero by symmetry.
START = {"servo_voltage": 6.5, "tail_offset": 0.1}
T0 = 2.0
INPUT_NAMES = ["tbf", "wavelength", "servo_voltage", "amplitude_scale", "tail_offset", "ballast"]


@pytest.fixture(scope="module")
def instances(fmu_path):
    cs = CoSimulation(fmu_path, START, T0)
    me = ModelExchange(fmu_path, START)
    x0 = cs.get(me.states)
    me.set_point(cs.t0, x0)
    yield cs, me, x0
    cs.close()
    me.close()


def tolerance(d_h, d_2h, values, group, h):
    """|D_2h - D_h| + kappa eps (F + group scale) / h (module doc)."""
    f = np.max(np.abs(values), axis=0)
    return np.abs(d_2h - d_h) + KAPPA * EPS * (f + group) / h


def test_fmpy_validates_it_and_both_interfaces_provide_directional_derivatives(fmu_path):
    assert validate_fmu(str(fmu_path)) == []
    md = read_model_description(str(fmu_path))
    assert md.modelExchange.providesDirectionalDerivative
    assert md.coSimulation.providesDirectionalDerivative


def test_model_exchange_derivatives_and_outputs_against_states_and_inputs(instances):
    cs, me, x0 = instances
    out_vrs = [me.vr(n) for n in OUTPUTS]
    u0 = {n: float(cs.get([n])[0]) for n in INPUT_NAMES}

    def f(x, inputs):
        me.set_point(cs.t0, x)
        for n, v in inputs.items():
            me.fmu.setReal([me.vr(n)], [v])
        return me.derivatives(), np.array(me.fmu.getReal(out_vrs))

    knowns = [("state", k) for k in range(me.nx)] + [("input", n) for n in INPUT_NAMES]
    worst = 0.0
    for kind, k in knowns:
        vr = me.state_vrs[k] if kind == "state" else me.vr(k)
        me.set_point(cs.t0, x0)
        f(x0, u0)
        exact_der = me.dd(me.der_vrs, [vr], [1.0])
        exact_out = me.dd(out_vrs, [vr], [1.0])
        value = x0[k] if kind == "state" else u0[k]
        h = 1e-5 * max(abs(value), 1.0)
        points = {}
        for s in (1, -1, 2, -2):
            x, u = x0.copy(), dict(u0)
            if kind == "state":
                x[k] += s * h
            else:
                u[k] += s * h
            points[s] = f(x, u)
        f(x0, u0)
        for g, exact in ((0, exact_der), (1, exact_out)):
            vals = np.array([points[s][g] for s in (1, -1, 2, -2)])
            d_h = (points[1][g] - points[-1][g]) / (2 * h)
            d_2h = (points[2][g] - points[-2][g]) / (4 * h)
            tol = tolerance(d_h, d_2h, vals, np.max(np.abs(vals)), h)
            err = np.abs(exact - d_h)
            worst = max(worst, float(np.max(err / tol)))
            assert np.all(err <= tol), (kind, k, g, exact, d_h, tol)
    print(f"Model Exchange: largest error / tolerance {worst:.3f}")


def test_co_simulation_outputs_against_inputs(instances):
    cs, me, x0 = instances
    unknowns = [me.vr(n) for n in OUTPUTS] + me.der_vrs
    u0 = {n: float(cs.get([n])[0]) for n in INPUT_NAMES}
    epsilon = 1e-8
    worst = 0.0
    for name in INPUT_NAMES:
        vr = me.vr(name)
        cs.fmu.setFMUstate(cs.saved)
        exact = np.array(cs.fmu.getDirectionalDerivative(unknowns, [vr], [1.0]))
        # The same numbers as Model Exchange at the same state and inputs
        # (one model, one evaluation): bit for bit.
        me.set_point(cs.t0, x0)
        for n, v in u0.items():
            me.fmu.setReal([me.vr(n)], [v])
        assert np.array_equal(exact, me.dd(unknowns, [vr], [1.0])), name
        h = 1e-5 * max(abs(u0[name]), 1.0)

        def after(value, step):
            cs.fmu.setFMUstate(cs.saved)
            cs.fmu.setReal([vr], [value])
            cs.fmu.doStep(currentCommunicationPoint=cs.t0, communicationStepSize=step)
            return np.array(cs.fmu.getReal(unknowns))

        ext, ext2, vals = {}, {}, []
        for s in (1, -1, 2, -2):
            g1, g2, g4 = (after(u0[name] + s * h, m * epsilon) for m in (1, 2, 4))
            ext[s], ext2[s] = 2 * g1 - g2, 2 * g2 - g4
            vals.append(g1)
        d_h = (ext[1] - ext[-1]) / (2 * h)
        d_2h = (ext[2] - ext[-2]) / (4 * h)
        richardson = np.abs((ext2[1] - ext2[-1]) / (2 * h) - d_h)
        vals = np.array(vals)
        # 3 = the rounding of 2 g1 - g2 (two values, one of them doubled).
        tol = tolerance(d_h, d_2h, 3 * vals, 3 * np.max(np.abs(vals)), h) + richardson
        err = np.abs(exact - d_h)
        worst = max(worst, float(np.max(err / tol)))
        assert np.all(err <= tol), (name, exact, d_h, tol)
    cs.fmu.setFMUstate(cs.saved)
    print(f"Co-Simulation: largest error / tolerance {worst:.3f}")


def test_the_linear_model_predicts_a_small_step_of_the_tail_offset(fmu_path):
    # fishtools.linearize: the tangent model along the swimming orbit (one
    # directional derivative per RK4 stage) against two nonlinear runs,
    # within twice its measured second-order term (module doc there).
    lin, check = check_step(fmu_path, {"servo_voltage": 6.5}, 3.0, "tail_offset", 1e-5, 0.05)
    err = np.abs(check.tangent - check.nonlinear)
    assert np.all(err <= check.tolerance), list(zip(check.names, err, check.tolerance))
    assert check.relative_error(check.tangent) < 1e-2
    # The eigenvalues: five zeros from the invariances (position x, y, z in
    # uniform water, heading yaw, and the phase, whose rate 2 pi tbf reads
    # no state), the rest damped.
    ev = lin.eigenvalues()
    scale = np.max(np.abs(ev))
    assert np.sum(np.abs(ev) <= 1e-12 * scale) == 5, ev
    assert np.all(ev.real <= 1e-12 * scale), ev
