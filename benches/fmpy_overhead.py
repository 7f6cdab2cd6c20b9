"""fish.fmu's doStep through fmpy against fmpy's own call overhead, measured
in the same run (BENCHMARKS.md, "Through fmpy").

    .venv/bin/python benches/fmpy_overhead.py [--fish PATH] [--controller PATH]
        [--step 0.01] [--steps 200] [--reps 15] [--get] [--set NAME=VALUE ...]
        [--simulate] [--getreal]

The overhead is measured on controller.fmu, a second FMU exported by the
same Rust FMI layer, stepped the same way (FMU2Slave.doStep at the same
communication step): its own work per step is a few hundred nanoseconds
(record one sample; every 0.1 s one control update over about 50 samples),
so its doStep time through fmpy is fmpy's ctypes call, the layer's checks
and that small model. The two FMUs are timed in alternating blocks of
``--steps`` doSteps so that both see the same machine load; the figures are
medians over ``--reps`` blocks. With ``--get`` each step also reads the
fish's pose (6 Reals with one getReal), as a controller loop would. With
``--set tolerance=1e-6`` (repeatable) fish.fmu's parameters are set before
initialization, e.g. to time the adaptive integrator (a Boolean parameter
is set true by a non-zero value: ``--set high_order=1``).

With ``--simulate`` the same comparison runs through ``fmpy.simulate_fmu``,
fmpy's whole simulation loop (input handling, doStep, recording every
output; here five outputs of each FMU), the way ``fmpy simulate`` runs an
FMU: the marginal cost of one
communication step is the difference of two simulations of different
lengths divided by the difference of their step counts (so extracting,
loading and instantiating cancel), median of ``--reps`` pairs.

Prints one line per FMU (median and minimum microseconds per doStep) and
the ratio fish / controller.

With ``--getreal`` the yardstick is a bare getReal instead: blocks of fish.fmu
doSteps alternate with blocks of as many bare ``getReal`` calls of one
variable (``x``) on the same instance, and the ratio doStep / getReal is
printed (the target: at most 3).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[1]


def open_slave(path: Path, name: str, parameters: dict[str, float]):
    md = read_model_description(str(path))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave.instantiate()
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    types = {v.name: v.type for v in md.modelVariables}
    for key, value in parameters.items():
        if types[key] == "Boolean":
            slave.setBoolean([vrs[key]], [value != 0])
        else:
            slave.setReal([vrs[key]], [value])
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return slave, vrs


def simulate_step_cost(path: Path, step: float, steps: int, parameters: dict[str, float],
                       output: list[str]) -> float:
    """Marginal seconds per communication step of fmpy.simulate_fmu,
    recording ``output`` at every step."""
    from fmpy import simulate_fmu

    def timed(n: int) -> float:
        t0 = time.perf_counter()
        simulate_fmu(str(path), step_size=step, output_interval=step, stop_time=n * step,
                     start_values=parameters, output=output)
        return time.perf_counter() - t0

    return (timed(2 * steps) - timed(steps)) / steps


def parse_set(items: list[str]) -> dict[str, float]:
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        out[key] = float(value)
    return out


class Stepper:
    def __init__(self, path: Path, name: str, step: float, read: list[str],
                 parameters: dict[str, float] | None = None):
        self.slave, vrs = open_slave(path, name, parameters or {})
        self.step = step
        self.k = 0
        self.read = [vrs[n] for n in read]

    def get_block(self, calls: int) -> float:
        """Seconds per getReal of the first variable of ``read``."""
        s, one = self.slave, self.read[:1]
        t0 = time.perf_counter()
        for _ in range(calls):
            s.getReal(one)
        return (time.perf_counter() - t0) / calls

    def block(self, steps: int) -> float:
        """Seconds per doStep over ``steps`` steps."""
        s, h, read = self.slave, self.step, self.read
        t0 = time.perf_counter()
        for _ in range(steps):
            s.doStep(currentCommunicationPoint=self.k * h, communicationStepSize=h)
            if read:
                s.getReal(read)
            self.k += 1
        return (time.perf_counter() - t0) / steps


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--fish", default=ROOT / "target" / "fmu" / "fish.fmu", type=Path)
    p.add_argument("--controller", default=None, type=Path,
                   help="default: controller.fmu next to fish.fmu")
    p.add_argument("--step", type=float, default=0.01, help="communication step [s]")
    p.add_argument("--steps", type=int, default=200, help="doSteps per timed block")
    p.add_argument("--reps", type=int, default=15, help="timed blocks per FMU")
    p.add_argument("--get", action="store_true", help="also getReal 6 outputs per step")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a fish.fmu parameter set before initialization (repeatable)")
    p.add_argument("--simulate", action="store_true",
                   help="time fmpy.simulate_fmu's loop instead of FMU2Slave.doStep")
    p.add_argument("--getreal", action="store_true",
                   help="compare a doStep with a bare getReal of one variable")
    a = p.parse_args(argv)
    if a.getreal:
        return dostep_against_getreal(a)
    controller = a.controller or a.fish.with_name("controller.fmu")
    parameters = parse_set(a.set)
    if a.simulate:
        tf, tc = [], []
        # Both record five outputs per step, so fmpy's recording costs the same.
        fish_out = ["x", "y", "yaw", "speed", "thrust"]
        ctrl_out = ["tbf", "tail_offset", "heading_setpoint", "mean_speed", "distance"]
        for _ in range(a.reps):
            tf.append(simulate_step_cost(a.fish, a.step, a.steps, parameters, fish_out))
            tc.append(simulate_step_cost(controller, a.step, a.steps, {}, ctrl_out))
        mf, mc = statistics.median(tf), statistics.median(tc)
        print(f"fmpy.simulate_fmu, communication step {a.step} s, {a.reps} pairs of "
              f"{a.steps} and {2 * a.steps} steps" + (f", fish with {parameters}" if parameters else ""))
        print(f"fish.fmu        per step: median {mf * 1e6:8.1f} us")
        print(f"controller.fmu  per step: median {mc * 1e6:8.1f} us  (fmpy's loop + layer overhead)")
        print(f"ratio fish / controller: median {mf / mc:.1f}")
        return 0
    fish_read = ["x", "y", "z", "yaw", "thrust", "side_force"] if a.get else []
    ctrl_read = ["tbf", "tail_offset", "heading_setpoint", "mean_speed", "distance", "x"] if a.get else []
    fish = Stepper(a.fish, "fish", a.step, fish_read, parameters)
    ctrl = Stepper(controller, "controller", a.step, [] if not a.get else ctrl_read[:5] + [])
    # Warm-up: 2 s of swimming, past the start transient of the first steps.
    fish.block(max(1, round(2.0 / a.step)))
    ctrl.block(max(1, round(2.0 / a.step)))
    tf, tc = [], []
    for _ in range(a.reps):
        tf.append(fish.block(a.steps))
        tc.append(ctrl.block(a.steps))
    mf, mc = statistics.median(tf), statistics.median(tc)
    print(f"communication step {a.step} s, {a.reps} blocks of {a.steps} doSteps"
          + (", with getReal of 5-6 outputs" if a.get else "")
          + (f", fish with {parameters}" if parameters else ""))
    print(f"fish.fmu        doStep: median {mf * 1e6:8.1f} us, min {min(tf) * 1e6:8.1f} us")
    print(f"controller.fmu  doStep: median {mc * 1e6:8.1f} us, min {min(tc) * 1e6:8.1f} us"
          "  (fmpy + layer overhead)")
    print(f"ratio fish / controller: median {mf / mc:.1f}, of minima {min(tf) / min(tc):.1f}")
    print(f"fish real-time factor through fmpy: {a.step / mf:.0f}")
    return 0


def dostep_against_getreal(a) -> int:
    """fish.fmu's doStep against a bare getReal of one variable, in
    alternating blocks on the same instance."""
    fish = Stepper(a.fish, "fish", a.step, [], parse_set(a.set))
    vrs = {v.name: v.valueReference for v in read_model_description(str(a.fish)).modelVariables}
    fish.read = [vrs["x"]]
    fish.block(max(1, round(2.0 / a.step)))
    fish.read = []
    ts, tg = [], []
    for _ in range(a.reps):
        ts.append(fish.block(a.steps))
        fish.read = [vrs["x"]]
        tg.append(fish.get_block(a.steps))
        fish.read = []
    ms, mg = statistics.median(ts), statistics.median(tg)
    print(f"communication step {a.step} s, {a.reps} blocks of {a.steps} doSteps and of "
          f"{a.steps} getReal([x])" + (f", fish with {parse_set(a.set)}" if a.set else ""))
    print(f"fish.fmu doStep:       median {ms * 1e6:8.2f} us, min {min(ts) * 1e6:8.2f} us")
    print(f"fish.fmu getReal([x]): median {mg * 1e6:8.2f} us, min {min(tg) * 1e6:8.2f} us")
    print(f"ratio doStep / getReal: median {ms / mg:.1f}, of minima {min(ts) / min(tg):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
