"""The Gymnasium environment's speed: steps per second on one core and
vectorised on all, where the time of a step goes, and the cost of a reset.

    FISH_FMU=target/fmu/fish.fmu PYTHONPATH=python .venv/bin/python benches/gym_speed.py
        [--env FishWaypoint-v0] [--steps 200] [--reps 15] [--vector-steps 1500]
        [--set NAME=VALUE ...] [--skip-vector]

1. One core, CPU time per control step (time.process_time, so other
   processes' load does not count), in alternating blocks of ``--steps``
   steps on one environment, medians over ``--reps`` blocks:

   - ``env.step``: the environment (unwrapped);
   - ``gymnasium.make``'s: the same through the wrappers gymnasium.make
     adds (order enforcing, the passive checker);
   - its FMU calls: exactly the fmpy calls ``env.step`` makes (one
     fmi2SetReal of the action, per substep one fmi2DoStep and one
     fmi2GetReal of 3 samples, one fmi2GetReal of the observed outputs),
     with the same preallocated arguments, and nothing else;
   - the reference: ten ``FMU2Slave.doStep`` and one ``FMU2Slave.getReal``
     of 8 outputs, fmpy's public calls;
   - the FMU alone: the FMU calls straight to the ctypes function pointers
     fmpy loaded, without fmpy's Python wrappers (``_call``, its status
     check): the FMU's own work plus ctypes' argument conversion.

   The environment's own Python is ``env.step`` minus its FMU calls, as a
   share of them (target: at most 30 %); fmpy's wrappers are its FMU calls
   minus the FMU alone.

2. Resets, wall time per call (medians): ``env.reset(seed=...)`` (which
   seeds a new generator, gymnasium's ``np_random``), ``env.reset()``; the
   fmi2SetFMUstate in them alone; instantiate, setupExperiment, initialize,
   terminate and free a new FMU2Slave of the same extracted archive (what
   a re-instantiating reset costs, extraction not counted); the
   environment's constructor (extraction, instantiation, the warm-up swim).

3. Vectorised, wall-clock steps per second (environment steps, summed over
   the sub-environments) over ``--vector-steps`` vector steps each, three
   rounds alternating, medians: one environment in this process;
   ``SyncVectorEnv`` of 2 (one process); ``AsyncVectorEnv`` of 2 and of 4
   (one process each, shared memory). The ratio AsyncVectorEnv(2) / one
   environment is the 2-core figure (target: at least 1.8). With each,
   the CPU time of this process per vector step and, for the asynchronous
   ones, of the workers per environment step (from /proc): on free cores
   the workers' figure bounds the rate.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python"))

import gymnasium  # noqa: E402
from fmpy.fmi2 import FMU2Slave, fmi2False  # noqa: E402

import fishtools.gym  # noqa: E402, F401  (registers the ids)

ACTION = np.array([-0.2, 0.25], dtype=np.float32)  # 2 Hz, a steady turn
REFERENCE_OUTPUTS = ["x", "y", "yaw", "speed", "r", "theta1", "theta2", "electrical_power"]


def one_core(env_id: str, kwargs: dict, steps: int, reps: int) -> dict:
    wrapped = gymnasium.make(env_id, time_limit=1e6, **kwargs)
    env = wrapped.unwrapped
    wrapped.reset(seed=0)
    slave, c, h = env._slave, env._component, env.substep
    n_sub = env.n_sub
    raw = {name: slave._functions[name] for name in ("fmi2DoStep", "fmi2GetReal", "fmi2SetReal")}
    ref_vr = [env._fish.vr(n) for n in REFERENCE_OUTPUTS]
    env._check_action(ACTION)
    env_action = env._scaled(ACTION.tolist())
    for i, x in enumerate(env_action):
        env._act_val[i] = x

    def block_env(e):
        t = time.process_time()
        for _ in range(steps):
            e.step(ACTION)
        return (time.process_time() - t) / steps

    def block_calls(do_step, get_real, set_real):
        avr, aval, svr, sval = env._act_vr, env._act_val, env._smp_vr, env._smp_val
        ovr, oval = env._obs_vr, env._obs_val
        t = time.process_time()
        for _ in range(steps):
            set_real(c, avr, len(aval), aval)
            t0 = env._t0 + env._n * h
            for j in range(n_sub):
                do_step(c, t0 + j * h, h, fmi2False)
                get_real(c, svr, 3, sval)
            get_real(c, ovr, len(oval), oval)
            env._n += n_sub
        return (time.process_time() - t) / steps

    def block_reference():
        t = time.process_time()
        for _ in range(steps):
            t0 = env._t0 + env._n * h
            for j in range(n_sub):
                slave.doStep(t0 + j * h, h)
            slave.getReal(ref_vr)
            env._n += n_sub
        return (time.process_time() - t) / steps

    blocks = {
        "env.step": lambda: block_env(env),
        "gymnasium.make'd env.step": lambda: block_env(wrapped),
        "its FMU calls through fmpy": lambda: block_calls(
            slave.fmi2DoStep, slave.fmi2GetReal, slave.fmi2SetReal),
        "reference: 10 doStep + getReal(8)": block_reference,
        "the FMU alone (ctypes)": lambda: block_calls(
            raw["fmi2DoStep"], raw["fmi2GetReal"], raw["fmi2SetReal"]),
    }
    for f in blocks.values():  # warm-up
        f()
    times = {k: [] for k in blocks}
    for _ in range(reps):
        for k, f in blocks.items():
            times[k].append(f())
    wrapped.close()
    return {k: statistics.median(v) for k, v in times.items()}


def resets(env_id: str, kwargs: dict, reps: int) -> dict:
    out = {}
    t = time.perf_counter()
    env = gymnasium.make(env_id, **kwargs).unwrapped
    out["environment constructor (extract, instantiate, warm-up)"] = time.perf_counter() - t
    env.reset(seed=0)
    for a in np.zeros((20, 2), dtype=np.float32):
        env.step(a)
    n = 200
    samples = []
    for r in range(reps):
        t = time.perf_counter()
        for k in range(n):
            env.reset(seed=r * n + k)
        samples.append((time.perf_counter() - t) / n)
    out["env.reset(seed=...)"] = statistics.median(samples)
    samples = []
    for r in range(reps):
        t = time.perf_counter()
        for k in range(n):
            env.reset()
        samples.append((time.perf_counter() - t) / n)
    out["env.reset() (the seed's generator goes on)"] = statistics.median(samples)
    state = env._states[-1][1]
    samples = []
    for r in range(reps):
        t = time.perf_counter()
        for k in range(n):
            env._slave.setFMUstate(state)
        samples.append((time.perf_counter() - t) / n)
    out["fmi2SetFMUstate alone"] = statistics.median(samples)
    md = env._fish.model_description
    unzip = env._fish.unzip_dir
    samples = []
    for r in range(max(5, reps)):
        t = time.perf_counter()
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="again")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.terminate()
        s.freeInstance()
        samples.append(time.perf_counter() - t)
    out["instantiate + setup + initialize + terminate + free"] = statistics.median(samples)
    env.close()
    return out


def vector(env_id: str, kwargs: dict, vector_steps: int) -> dict:
    configs = {
        "one environment, one process": None,
        "SyncVectorEnv of 2, one process": ("sync", 2),
        "AsyncVectorEnv of 2, two processes": ("async", 2),
        "AsyncVectorEnv of 4, four processes": ("async", 4),
    }
    envs = {}
    for name, cfg in configs.items():
        if cfg is None:
            e = gymnasium.make(env_id, time_limit=1e6, **kwargs)
            e.reset(seed=0)
            envs[name] = (e, 1)
        else:
            mode, n = cfg
            e = gymnasium.make_vec(env_id, num_envs=n, vectorization_mode=mode,
                                   time_limit=1e6, **kwargs)
            e.reset(seed=list(range(n)))
            envs[name] = (e, n)
    rates = {k: [] for k in configs}
    cpu = {k: [] for k in configs}  # (this process per vector step, workers per env step)
    for _ in range(3):
        for name, (e, n) in envs.items():
            a = ACTION if n == 1 else np.tile(ACTION, (n, 1))
            for _ in range(20):
                e.step(a)
            workers = [p.pid for p in getattr(e, "processes", [])]
            w0 = sum(_cpu_of(pid) for pid in workers)
            c0 = time.process_time()
            t = time.perf_counter()
            for _ in range(vector_steps):
                e.step(a)
            rates[name].append(n * vector_steps / (time.perf_counter() - t))
            own = (time.process_time() - c0) / vector_steps
            theirs = (sum(_cpu_of(pid) for pid in workers) - w0) / (n * vector_steps)
            cpu[name].append((own, theirs))
    for e, _ in envs.values():
        e.close()
    return {k: (statistics.median(v), statistics.median(c[0] for c in cpu[k]),
                statistics.median(c[1] for c in cpu[k])) for k, v in rates.items()}


def _cpu_of(pid: int) -> float:
    """User and system CPU seconds of a process, from /proc (Linux)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="FishWaypoint-v0")
    p.add_argument("--steps", type=int, default=200, help="control steps per timed block")
    p.add_argument("--reps", type=int, default=15, help="timed blocks of each kind")
    p.add_argument("--vector-steps", type=int, default=1500,
                   help="vector steps per timed round")
    p.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                   help="FMU parameters, e.g. tolerance=1e-6")
    p.add_argument("--skip-vector", action="store_true")
    a = p.parse_args(argv)
    kwargs = {"parameters": a.set} if a.set else {}
    print(f"{a.env}, control period 0.1 s (ten 10 ms doSteps), {os.cpu_count()} CPUs"
          + (f", FMU parameters {a.set}" if a.set else ""))
    t = one_core(a.env, kwargs, a.steps, a.reps)
    print(f"\n1. one core: CPU per control step, medians of {a.reps} blocks of {a.steps}")
    for k, v in t.items():
        print(f"   {k:40s} {v * 1e6:8.1f} us  ({1.0 / v:6.0f} steps/s)")
    env_, calls, alone = t["env.step"], t["its FMU calls through fmpy"], t["the FMU alone (ctypes)"]
    made = t["gymnasium.make'd env.step"]
    print(f"   the environment's own Python: {(env_ - calls) * 1e6:.1f} us per step, "
          f"{100 * (env_ / calls - 1):.1f} % over its FMU calls "
          f"({100 * (made / calls - 1):.1f} % through gymnasium.make's wrappers)")
    print(f"   fmpy's wrappers: {(calls - alone) * 1e6:.1f} us per step "
          f"({100 * (calls - alone) / calls:.1f} % of the FMU calls); the FMU with ctypes: "
          f"{alone * 1e6:.1f} us ({alone / t['reference: 10 doStep + getReal(8)']:.2f} of the "
          "reference)")
    r = resets(a.env, kwargs, a.reps)
    print("\n2. resets: wall time per call, medians")
    for k, v in r.items():
        print(f"   {k:55s} {v * 1e6:10.1f} us")
    fresh = r["instantiate + setup + initialize + terminate + free"]
    print(f"   a fresh instance costs {fresh / r['env.reset(seed=...)']:.0f}x env.reset(seed=...), "
          f"{fresh / r['fmi2SetFMUstate alone']:.0f}x fmi2SetFMUstate")
    if not a.skip_vector:
        v = vector(a.env, kwargs, a.vector_steps)
        print(f"\n3. vectorised: wall-clock environment steps per second, medians of 3 rounds "
              f"of {a.vector_steps} vector steps")
        one = v["one environment, one process"][0]
        for k, (x, own, theirs) in v.items():
            line = f"   {k:40s} {x:8.0f} steps/s  ({x / one:.2f}x one); CPU: this process " \
                   f"{own * 1e6:6.0f} us per vector step"
            if theirs:
                line += f", the workers {theirs * 1e6:5.0f} us per environment step"
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
