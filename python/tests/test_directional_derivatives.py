"""The archives' directional derivatives (fmi2GetDirectionalDerivative,
fmi3GetDirectionalDerivative) through fmpy, against central differences
through the same archive, over the model description rather than a list:
every Real output and every state derivative the archive declares, against
every known (every continuous state and every input in Model Exchange,
every input in Co-Simulation), for fish.fmu, the three-link fish and
fish_fmi3.fmu, at three operating points (steady swimming, turning with
``tail_offset``, and servo 1 at its voltage limit). An output added to the
table is covered without touching this file.

Central differences D_h = (f(x + h) - f(x - h)) / (2 h) err by the
truncation h^2 f''' / 6, bounded (margin 3) by the measured |D_2h - D_h|
= h^2 f''' / 2, plus the rounding kappa eps F / h of the two evaluations
(F the size of the values: the unknown's own, plus the largest of its
group, the derivatives or the outputs). kappa = 16 cond(M), with cond(M)
the condition number of the mass matrix at such states
(tests/directional_derivatives.rs derives the same tolerance and measures
cond(M): 2.4e3 for the two-link fish, 2.8e3 for the three-link fish), here
16 x 3e3 = 4.8e4 for both. h = 1e-5 max(|x|, 1).

In Co-Simulation the outputs answer for the last communication point, so
a set input shows in them only after a step: the difference quotient is
taken of the outputs after a step of eps, 2 eps and 4 eps, extrapolated to
eps = 0 (Richardson: 2 g(eps) - g(2 eps) errs by O(eps^2), and the same
from (2 eps, 4 eps) differs from it by three times that, which the
tolerance adds).
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from fishtools.linearize import CoSimulation, ModelExchange, check_step, real_outputs

KAPPA = 4.8e4
EPS = np.finfo(float).eps

#: The operating points: start values, how long to swim, and an input
#: step taken at the end of the swim (held for ``hold`` seconds) to reach
#: the point. All at 6.5 V, away from the servo constants' kinks at the
#: data-sheet voltages 6.0 and 7.4 V (there the exact derivative is
#: one-sided and a central difference the mean of both sides).
POINTS = {
    "swimming": dict(start={"servo_voltage": 6.5}, t0=3.0),
    "turning": dict(start={"servo_voltage": 6.5, "tail_offset": 0.15, "ballast": 0.01}, t0=2.0),
    # tail_offset stepped by 0.6 rad 20 ms before: joint 1's reference
    # jumps by 0.6 rad, Kp e = 200 V/rad * (about 0.5 rad left) = 100 V
    # against the 6.5 V supply, deep in saturation (h moves the error by
    # 1e-5 rad), which the test asserts: d servo_current1 / d theta1 = 0.
    "saturated": dict(start={"servo_voltage": 6.5}, t0=2.0, step={"tail_offset": 0.6}, hold=0.02),
}

ARCHIVES = ("fish", "fish3links", "fish_fmi3")


@pytest.fixture(scope="module")
def archive_paths(fmu_path, fmi3_path, link_archive) -> dict:
    return {"fish": fmu_path, "fish3links": link_archive(3), "fish_fmi3": fmi3_path}


class Point:
    """One archive at one operating point: a Co-Simulation instance whose
    FMU state is saved there, and a Model Exchange instance set to the same
    state and inputs."""

    def __init__(self, path, point: dict):
        self.cs = CoSimulation(path, point["start"], point["t0"])
        if "step" in point:
            cs = self.cs
            cs.set_reals([cs.vr(n) for n in point["step"]], list(point["step"].values()))
            t, h = cs.t0, 0.01
            while t < point["t0"] + point["hold"] - 1e-9:
                cs.step(t, h)
                t = round(t + h, 9)
            (cs.fmu.freeFMUState if cs.fmi3 else cs.fmu.freeFMUstate)(cs.saved)
            cs.t0, cs.saved = t, cs.save()
        self.me = ModelExchange(path, point["start"])
        md = self.me.md
        self.inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        self.outputs = real_outputs(md)
        self.u0 = dict(zip(self.inputs, self.cs.get(self.inputs)))
        self.x0 = self.cs.get(self.me.states)
        self.set(self.x0, self.u0)

    def set(self, x, inputs: dict) -> None:
        me = self.me
        me.set_point(self.cs.t0, x)
        me.set_reals([me.vr(n) for n in inputs], [float(v) for v in inputs.values()])

    def evaluate(self, x, inputs: dict) -> tuple[np.ndarray, np.ndarray]:
        """dy/dt and the outputs at (x, inputs), in Model Exchange."""
        self.set(x, inputs)
        return self.me.derivatives(), self.me.get(self.outputs)

    def close(self):
        self.cs.close()
        self.me.close()


@pytest.fixture(scope="module", params=[(a, p) for a in ARCHIVES for p in POINTS],
                ids=lambda ap: f"{ap[0]}-{ap[1]}")
def point(request, archive_paths):
    archive, name = request.param
    p = Point(archive_paths[archive], POINTS[name])
    p.name = name
    yield p
    p.close()


def tolerance(d_h, d_2h, values, group, h):
    """|D_2h - D_h| + kappa eps (F + group scale) / h (module doc)."""
    f = np.max(np.abs(values), axis=0)
    return np.abs(d_2h - d_h) + KAPPA * EPS * (f + group) / h


def test_fmpy_validates_it_and_both_interfaces_provide_directional_derivatives(fmu_path):
    assert validate_fmu(str(fmu_path)) == []
    md = read_model_description(str(fmu_path))
    assert md.modelExchange.providesDirectionalDerivative
    assert md.coSimulation.providesDirectionalDerivative


def test_the_unknowns_are_every_real_output_and_every_state_derivative(point):
    # The table's outputs, among them the earth-frame trailing edge, whose
    # derivative is a rotation's (d tail_tip_y / d yaw is about -0.5 m/rad
    # while swimming), and one derivative per continuous state.
    md = point.me.md
    assert {"thrust", "tail_tip_x", "tail_tip_y", "electrical_power"} <= set(point.outputs)
    assert len(point.me.der_vrs) == md.numberOfContinuousStates
    assert len(point.inputs) == 6


def test_model_exchange_derivatives_and_outputs_against_states_and_inputs(point):
    me = point.me
    out_vrs = [me.vr(n) for n in point.outputs]
    # Tilted in roll and pitch, so that no state is zero and the rotations
    # of the head frame are exercised in full.
    x0 = point.x0.copy()
    x0[me.states.index("roll")] += 0.05
    x0[me.states.index("pitch")] -= 0.04
    u0 = point.u0
    if point.name == "saturated":
        point.set(x0, u0)
        d = me.dd([me.vr("servo_current1")], [me.vr("theta1")], [1.0])
        assert d[0] == 0.0, "servo 1 is saturated: its current does not read theta1"
    knowns = [("state", k) for k in range(me.nx)] + [("input", n) for n in point.inputs]
    worst = 0.0
    for kind, k in knowns:
        vr = me.state_vrs[k] if kind == "state" else me.vr(k)
        point.set(x0, u0)
        exact = (me.dd(me.der_vrs, [vr], [1.0]), me.dd(out_vrs, [vr], [1.0]))
        value = x0[k] if kind == "state" else u0[k]
        h = 1e-5 * max(abs(value), 1.0)
        points = {}
        for s in (1, -1, 2, -2):
            x, u = x0.copy(), dict(u0)
            if kind == "state":
                x[k] += s * h
            else:
                u[k] += s * h
            points[s] = point.evaluate(x, u)
        for g in (0, 1):
            vals = np.array([points[s][g] for s in (1, -1, 2, -2)])
            d_h = (points[1][g] - points[-1][g]) / (2 * h)
            d_2h = (points[2][g] - points[-2][g]) / (4 * h)
            tol = tolerance(d_h, d_2h, vals, np.max(np.abs(vals)), h)
            err = np.abs(exact[g] - d_h)
            worst = max(worst, float(np.max(err / tol)))
            names = me.states if g == 0 else point.outputs
            wrong = [(names[i], exact[g][i], d_h[i], tol[i]) for i in np.flatnonzero(err > tol)]
            known = me.states[k] if kind == "state" else k
            assert not wrong, f"d(unknown)/d({known}): (unknown, exact, central, tol) {wrong}"
    point.set(point.x0, u0)
    print(f"Model Exchange at {point.name}: largest error / tolerance {worst:.3f}")


def test_co_simulation_outputs_against_inputs(point):
    cs, me = point.cs, point.me
    names = point.outputs + [d.variable.name for d in me.md.derivatives]
    unknowns = [me.vr(n) for n in names]
    u0 = point.u0
    if point.name == "saturated":
        cs.restore()
        d = cs.dd([me.vr("servo_current1")], [me.vr("tail_offset")], [1.0])
        assert d[0] == 0.0, "servo 1 is saturated: its current does not read its reference"
    epsilon = 1e-8
    worst = 0.0
    for name in point.inputs:
        vr = me.vr(name)
        cs.restore()
        exact = cs.dd(unknowns, [vr], [1.0])
        # The same numbers as Model Exchange at the same state and inputs
        # (one model, one evaluation): bit for bit.
        point.set(point.x0, u0)
        assert np.array_equal(exact, me.dd(unknowns, [vr], [1.0])), name
        h = 1e-5 * max(abs(u0[name]), 1.0)

        def after(value, step):
            cs.restore()
            cs.set_reals([vr], [value])
            cs.step(cs.t0, step)
            return cs.get_reals(unknowns)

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
        wrong = [(names[i], exact[i], d_h[i], tol[i]) for i in np.flatnonzero(err > tol)]
        assert not wrong, f"d(unknown)/d({name}): (unknown, exact, central, tol) {wrong}"
    cs.restore()
    print(f"Co-Simulation at {point.name}: largest error / tolerance {worst:.3f}")


def test_the_linear_model_predicts_a_small_step_of_the_tail_offset(fmu_path):
    # fishtools.linearize: the tangent model along the swimming orbit (one
    # directional derivative per RK4 stage) against two nonlinear runs,
    # within twice its measured second-order term (module doc there), for
    # every state and every Real output.
    lin, check = check_step(fmu_path, {"servo_voltage": 6.5}, 3.0, "tail_offset", 1e-5, 0.05)
    err = np.abs(check.tangent - check.nonlinear)
    assert np.all(err <= check.tolerance), list(zip(check.names, err, check.tolerance))
    assert check.relative_error(check.tangent) < 1e-2
    assert "tail_tip_y" in check.names
    # The eigenvalues: five zeros from the invariances (position x, y, z in
    # uniform water, heading yaw, and the phase, whose rate 2 pi tbf reads
    # no state), the rest damped.
    ev = lin.eigenvalues()
    scale = np.max(np.abs(ev))
    assert np.sum(np.abs(ev) <= 1e-12 * scale) == 5, ev
    assert np.all(ev.real <= 1e-12 * scale), ev
