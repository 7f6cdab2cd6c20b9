"""Linearisation of fish.fmu (or any of its archives: the n-link fish,
fish_fmi3.fmu) from its exact directional derivatives.

``python -m fishtools.linearize`` swims the fish (Co-Simulation) to a state
of steady swimming, hands that state to a Model Exchange instance and builds

    d(dx)/dt = A dx + B du,    dy = C dx + D du

column by column with ``fmi2GetDirectionalDerivative`` (one call per state
and per input: the FMU differentiates its own right-hand side and outputs
by forward-mode automatic differentiation, no finite differences). It
prints the eigenvalues of A and checks two linear predictions of the
response to a small input step against the FMU's nonlinear response
(two Co-Simulation runs from the same FMU state, with u and u + du):

- the frozen model (A, B, C, D at the start of the step, a linear
  time-invariant system, solved exactly with the matrix exponential);
- the tangent model along the swimming orbit: RK4 on the same 1 ms grid as
  the FMU's RK4 (the reference setting, ``tolerance`` 0, with which the two
  nonlinear runs are made), carrying dx with one directional derivative per stage
  (the Jacobian of the moment times dx plus B du). The derivative of an
  explicit Runge-Kutta step is that Runge-Kutta step applied to the
  variational equation (discretisation and linearisation commute for
  explicit RK methods: Hairer, Norsett and Wanner, *Solving ODEs I*, 2nd
  ed., sec. II.14), so this tangent is the derivative of the FMU's own
  discrete flow, and it must match the nonlinear difference up to its
  second-order term only.

The second-order term is measured, not guessed: with the nonlinear
difference N(du) = L du + Q du^2 + O(du^3), N(2 du) - 2 N(du) = 2 Q du^2,
twice the error of the linear prediction of N(du). The check allows that
(a margin of 2 on the quadratic term, for the cubic one), plus the
rounding of the runs (1e3 eps of the output's size). The default step is
du = 1e-5: the response is strongly curved (the servos' smoothed friction
tanh(dtheta / 0.05 rad/s) and their voltage limit), so at du = 1e-3 the
cubic term is as large as the quadratic one and the estimate does not
hold; N(du) / du was measured to converge to the tangent linearly in du
from du = 1e-4 down to 1e-7 (docs/MODEL.md, section on linearisation).

The steady swimming here is periodic, not an equilibrium: A changes along
the tail beat, and the frozen model's eigenvalues are those of one
instant (the phase's own eigenvalue is 0: the wave runs at 2 pi tbf
whatever the state). Over a short horizon the frozen model is still close;
how close, the report says.
"""

from __future__ import annotations

import argparse
import shutil
from dataclasses import dataclass

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave
from scipy.linalg import expm

from .fmu import resolve_fmu

#: Inputs of the linear model (the B and D columns).
INPUTS = ["tail_offset", "servo_voltage", "tbf", "amplitude_scale", "wavelength", "ballast"]
#: Internal step of the FMU's RK4 (the default ``internal_step``) [s].
RK4_STEP = 1e-3


@dataclass
class Linearization:
    """The linear model at one state and inputs."""

    t0: float
    x0: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A, by decreasing real part."""
        ev = np.linalg.eigvals(self.A)
        return ev[np.argsort(-ev.real)]

    def frozen_step(self, k: int, du: float, horizon: float) -> tuple[np.ndarray, np.ndarray]:
        """(dx, dy) at ``horizon`` after a step ``du`` on input ``k`` of the
        time-invariant model: dx = int_0^T e^(A s) ds B du, the exponential
        of the augmented matrix [[A, B du], [0, 0]] T (Van Loan, IEEE TAC
        23, 1978)."""
        n = self.A.shape[0]
        m = np.zeros((n + 1, n + 1))
        m[:n, :n] = self.A
        m[:n, n] = self.B[:, k] * du
        dx = expm(m * horizon)[:n, n]
        return dx, self.C @ dx + self.D[:, k] * du


class _Instance:
    """One instance of the archive through fmpy, FMI 2.0 or 3.0 alike (the
    version is the model description's): the calls this module makes, under
    one name each."""

    def __init__(self, path, interface: str, start_values: dict, name: str):
        self.md = read_model_description(str(path))
        self.fmi3 = self.md.fmiVersion.startswith("3")
        self.dir = extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        kind = {("me", False): FMU2Model, ("cs", False): FMU2Slave,
                ("me", True): FMU3Model, ("cs", True): FMU3Slave}[(interface, self.fmi3)]
        info = self.md.modelExchange if interface == "me" else self.md.coSimulation
        guid = self.md.instantiationToken if self.fmi3 else self.md.guid
        self.fmu = kind(guid=guid, unzipDirectory=self.dir,
                        modelIdentifier=info.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        if not self.fmi3:
            self.fmu.setupExperiment(startTime=0.0)
        self.set_reals([self.vr(n) for n in start_values], [float(v) for v in start_values.values()])
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def vr(self, name: str) -> int:
        return self.vars[name].valueReference

    def set_reals(self, vrs: list[int], values: list[float]) -> None:
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(vrs, values)

    def get_reals(self, vrs: list[int]) -> np.ndarray:
        return np.array((self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)(vrs))

    def get(self, names: list[str]) -> np.ndarray:
        return self.get_reals([self.vr(n) for n in names])

    def dd(self, unknowns: list[int], knowns: list[int], seeds) -> np.ndarray:
        return np.array(self.fmu.getDirectionalDerivative(unknowns, knowns, list(seeds)))

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


class ModelExchange(_Instance):
    """A Model Exchange instance of the archive in Continuous-time mode."""

    def __init__(self, path, start_values: dict):
        super().__init__(path, "me", start_values, "linearize")
        while True:
            pending = (self.fmu.updateDiscreteStates()[0] if self.fmi3
                       else self.fmu.newDiscreteStates()[0])
            if not pending:
                break
        self.fmu.enterContinuousTimeMode()
        self.der_vrs = [d.variable.valueReference for d in self.md.derivatives]
        self.state_vrs = [d.variable.derivative.valueReference for d in self.md.derivatives]
        self.states = [d.variable.derivative.name for d in self.md.derivatives]
        self.nx = len(self.der_vrs)

    def set_point(self, t: float, x: np.ndarray) -> None:
        self.fmu.setTime(t)
        self.fmu.setContinuousStates((ctypes_real * self.nx)(*x), self.nx)

    def derivatives(self) -> np.ndarray:
        dx = (ctypes_real * self.nx)()
        if self.fmi3:
            self.fmu.getContinuousStateDerivatives(dx, self.nx)
        else:
            self.fmu.getDerivatives(dx, self.nx)
        return np.array(dx[:])

    def linearize(self, t0: float, x0: np.ndarray, inputs=INPUTS, outputs=None) -> Linearization:
        """A, B, C, D at (t0, x0); ``outputs`` every Real output by default."""
        outputs = real_outputs(self.md) if outputs is None else outputs
        self.set_point(t0, x0)
        out_vrs = [self.vr(n) for n in outputs]
        in_vrs = [self.vr(n) for n in inputs]
        a = np.column_stack([self.dd(self.der_vrs, [s], [1.0]) for s in self.state_vrs])
        b = np.column_stack([self.dd(self.der_vrs, [u], [1.0]) for u in in_vrs])
        c = np.column_stack([self.dd(out_vrs, [s], [1.0]) for s in self.state_vrs])
        d = np.column_stack([self.dd(out_vrs, [u], [1.0]) for u in in_vrs])
        return Linearization(t0, x0.copy(), a, b, c, d, self.states, list(inputs), list(outputs))

    def tangent_step(self, t0: float, x0: np.ndarray, input_name: str, du: float,
                     horizon: float, outputs: list[str]) -> tuple[np.ndarray, np.ndarray]:
        """(dx, dy) at ``horizon`` after the step ``du`` on ``input_name``
        by the tangent model along the orbit (module doc): RK4 with step
        :data:`RK4_STEP` on the nominal state and its tangent together."""
        steps = int(round(horizon / RK4_STEP))
        h = horizon / steps
        knowns = self.state_vrs + [self.vr(input_name)]
        x, dx, t = x0.copy(), np.zeros(self.nx), t0

        def f(t, x, dx):
            self.set_point(t, x)
            return self.derivatives(), self.dd(self.der_vrs, knowns, list(dx) + [du])

        for _ in range(steps):
            k1, l1 = f(t, x, dx)
            k2, l2 = f(t + h / 2, x + h / 2 * k1, dx + h / 2 * l1)
            k3, l3 = f(t + h / 2, x + h / 2 * k2, dx + h / 2 * l2)
            k4, l4 = f(t + h, x + h * k3, dx + h * l3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            dx = dx + h / 6 * (l1 + 2 * l2 + 2 * l3 + l4)
            t += h
        self.set_point(t, x)
        dy = self.dd([self.vr(n) for n in outputs], knowns, list(dx) + [du])
        return dx, dy


from ctypes import c_double as ctypes_real  # noqa: E402  (fmi2Real, fmi3Float64)


def real_outputs(md) -> list[str]:
    """The names of every Real (Float64) output of the model description, in
    its order."""
    return [u.variable.name for u in md.outputs if u.variable.type in ("Real", "Float64")]


class CoSimulation(_Instance):
    """A Co-Simulation instance of the archive that swims to ``t0`` and then
    runs steps of the inputs from the FMU state saved there."""

    def __init__(self, path, start_values: dict, t0: float):
        super().__init__(path, "cs", start_values, "swim")
        t, h = 0.0, 0.01
        while t < t0 - 1e-9:
            self.step(t, h)
            t = round(t + h, 9)
        self.t0 = t
        self.start_values = start_values
        self.saved = self.save()

    def step(self, t: float, h: float) -> None:
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def save(self):
        return self.fmu.getFMUState() if self.fmi3 else self.fmu.getFMUstate()

    def restore(self, state=None) -> None:
        state = self.saved if state is None else state
        (self.fmu.setFMUState if self.fmi3 else self.fmu.setFMUstate)(state)

    def run(self, input_name: str, value: float, horizon: float, names: list[str]) -> np.ndarray:
        """``names`` at t0 + horizon with ``input_name`` = ``value`` from t0."""
        self.restore()
        self.set_reals([self.vr(input_name)], [value])
        self.step(self.t0, horizon)
        return self.get(names)

    def close(self) -> None:
        (self.fmu.freeFMUState if self.fmi3 else self.fmu.freeFMUstate)(self.saved)
        super().close()


@dataclass
class StepCheck:
    """The linear predictions of one input step against the FMU."""

    names: list[str]
    nonlinear: np.ndarray     # N(du): the FMU's response
    tangent: np.ndarray       # the tangent model's prediction
    frozen: np.ndarray        # the frozen (time-invariant) model's prediction
    tolerance: np.ndarray     # |N(2 du) - 2 N(du)| + rounding

    def tangent_ok(self) -> bool:
        return bool(np.all(np.abs(self.tangent - self.nonlinear) <= self.tolerance))

    def relative_error(self, prediction: np.ndarray) -> float:
        """max |prediction - N| / max |N|."""
        return float(np.max(np.abs(prediction - self.nonlinear)) / np.max(np.abs(self.nonlinear)))


def check_step(path, start_values: dict, t0: float, input_name: str, du: float,
               horizon: float) -> tuple[Linearization, StepCheck]:
    """Linearises at the state swum to ``t0`` and checks the response to
    ``du`` on ``input_name`` over ``horizon`` (module doc)."""
    # The tangent model is the derivative of RK4's discrete flow on its
    # 1 ms grid (module doc): the nonlinear runs use that integrator, the
    # reference setting (tolerance 0), whatever the FMU's default.
    cs = CoSimulation(path, {"tolerance": 0.0, **start_values}, t0)
    me = ModelExchange(path, start_values)
    try:
        x0 = cs.get(me.states)
        lin = me.linearize(cs.t0, x0)
        # The outputs that are not states too (x, ..., theta2 are both).
        outputs = [n for n in lin.outputs if n not in me.states]
        names = me.states + outputs
        u0 = float(cs.get([input_name])[0])
        base = cs.run(input_name, u0, horizon, names)
        one = cs.run(input_name, u0 + du, horizon, names) - base
        two = cs.run(input_name, u0 + 2 * du, horizon, names) - base
        dx, dy = me.tangent_step(cs.t0, x0, input_name, du, horizon, outputs)
        fx, fy = lin.frozen_step(INPUTS.index(input_name), du, horizon)
        fy = fy[[lin.outputs.index(n) for n in outputs]]
        rounding = 1e3 * np.finfo(float).eps * np.maximum(np.abs(base), 1e-300)
        check = StepCheck(names, one, np.concatenate([dx, dy]), np.concatenate([fx, fy]),
                          np.abs(two - 2 * one) + rounding)
        return lin, check
    finally:
        cs.close()
        me.close()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", help="fish.fmu (default: $FISH_FMU or target/fmu/fish.fmu)")
    ap.add_argument("--t0", type=float, default=3.0, help="swim this long first [s]")
    ap.add_argument("--input", default="tail_offset", choices=INPUTS)
    ap.add_argument("--du", type=float, default=1e-5, help="input step")
    ap.add_argument("--horizon", type=float, default=0.05, help="[s]")
    ap.add_argument("--servo-voltage", type=float, default=6.5,
                    help="supply [V] (6.0, the default, is a data-sheet point where "
                         "the servo constants have a kink)")
    args = ap.parse_args(argv)
    path = resolve_fmu(args.fmu)
    lin, check = check_step(path, {"servo_voltage": args.servo_voltage}, args.t0,
                            args.input, args.du, args.horizon)
    np.set_printoptions(precision=4, linewidth=120)
    print(f"Linearisation at t0 = {lin.t0} s of steady swimming "
          f"(servo_voltage {args.servo_voltage} V, other inputs at their defaults)")
    print("eigenvalues of A [1/s]:")
    for ev in lin.eigenvalues():
        print(f"  {ev.real:12.4f} {ev.imag:+12.4f}j")
    print(f"step {args.input} + {args.du:g} over {args.horizon} s:")
    print(f"  {'variable':>18} {'nonlinear':>12} {'tangent':>12} {'frozen':>12} {'tolerance':>10}")
    for i, name in enumerate(check.names):
        print(f"  {name:>18} {check.nonlinear[i]:12.4e} {check.tangent[i]:12.4e} "
              f"{check.frozen[i]:12.4e} {check.tolerance[i]:10.2e}")
    print(f"tangent model within tolerance: {check.tangent_ok()}; max relative error "
          f"tangent {check.relative_error(check.tangent):.2e}, "
          f"frozen {check.relative_error(check.frozen):.2e}")
    return 0 if check.tangent_ok() else 1


if __name__ == "__main__":
    raise SystemExit(main())
