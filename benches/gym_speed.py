"""The Gymnasium environment's speed: steps per second on one core and
vectorised on all, where the time of a step goes, and the cost of a reset.

    FISH_FMU=target/fmu/fish.fmu PYTHONPATH=python .venv/bin/python benches/gym_speed.py
        [--env FishWaypoint-v0] [--steps 200] [--reps 15] [--vector-steps 3000] [--rounds 9]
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
   the sub-environments), in ``--rounds`` rounds; in each round every
   config runs about ``--vector-steps`` environment steps right after as
   many of one environment, and its rate is divided by that neighbouring
   one-environment rate (the shared machine's speed drifts by up to 2x
   within a minute; a ratio of neighbours is steadier). Medians over the rounds. The configs: one
   environment in this process; ``SyncVectorEnv`` of 2 (one process);
   ``AsyncVectorEnv`` of 2 (a process each, shared memory);
   ``FishVectorEnv`` (fishtools.gym.vector, the ids' vector entry point) of
   16 in one process, and of 4, 16 and 32 on two processes (this one
   steps the first half, one worker the other), and of 16 on two
   processes that sleep on their pipes at once (``spin=0``); and the
   machine's own ceiling, two processes that each step 1 (or 16)
   environments of their own, started together, exchanging no message.
   The 2-core figure (target: at least 1.8x one core) is FishVectorEnv of
   32 on two processes against one environment. With each, the CPU time
   of this process and of the workers per environment step (from /proc).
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


def vector(env_id: str, kwargs: dict, env_steps: int, rounds: int) -> dict:
    """{config: (steps/s, ratio to one environment, parent CPU per env step,
    workers' CPU per env step)}, medians over ``rounds``; each round runs
    every config for about ``env_steps`` environment steps, each right
    after as many steps of one environment, and each ratio is to that
    neighbouring one-environment rate."""
    configs = {
        "one environment, one process": None,
        "SyncVectorEnv of 2, one process": ("sync", 2, None),
        "AsyncVectorEnv of 2, two processes": ("async", 2, None),
        "FishVectorEnv of 16, one process": ("vector_entry_point", 16, 1),
        "FishVectorEnv of 4, two processes": ("vector_entry_point", 4, 2),
        "FishVectorEnv of 16, two processes": ("vector_entry_point", 16, 2),
        "FishVectorEnv of 32, two processes": ("vector_entry_point", 32, 2),
        "FishVectorEnv of 16, two processes, no polling": ("vector_entry_point", 16, 2, 0.0),
        "2 processes stepping 1 each, no pipes": ("free", 2, 2),
        "2 processes stepping 16 each, no pipes": ("free", 32, 2),
    }
    envs = {}
    for name, cfg in configs.items():
        if cfg is not None and cfg[0] == "free":
            envs[name] = (FreeRunners(env_id, kwargs, cfg[1] // cfg[2], cfg[2]), cfg[1])
            continue
        if cfg is None:
            e = gymnasium.make(env_id, time_limit=1e6, **kwargs)
            e.reset(seed=0)
            envs[name] = (e, 1)
        else:
            mode, n, processes, *spin = cfg
            extra = {} if processes is None else {"processes": processes}
            if spin:
                extra["spin"] = spin[0]
            e = gymnasium.make_vec(env_id, num_envs=n, vectorization_mode=mode,
                                   time_limit=1e6, **kwargs, **extra)
            e.reset(seed=list(range(n)))
            envs[name] = (e, n)
    def timed(name):
        """(environment steps per second, this process's and the workers'
        CPU per environment step) of about ``env_steps`` steps of ``name``."""
        e, n = envs[name]
        m = max(1, env_steps // n)
        if isinstance(e, FreeRunners):
            return e.rate(m), 0.0, 0.0
        a = ACTION if n == 1 else np.tile(ACTION, (n, 1))
        for _ in range(max(2, 40 // n)):
            e.step(a)
        workers = [p.pid for p in getattr(e, "processes", None) or getattr(e, "workers", [])]
        w0 = sum(_cpu_of(pid) for pid in workers)
        c0 = time.process_time()
        t = time.perf_counter()
        for _ in range(m):
            e.step(a)
        rate = n * m / (time.perf_counter() - t)
        own = (time.process_time() - c0) / (n * m)
        return rate, own, (sum(_cpu_of(pid) for pid in workers) - w0) / (n * m)

    baseline = next(iter(configs))
    rates = {k: [] for k in configs}
    ratios = {k: [] for k in configs}
    cpu = {k: [] for k in configs}  # (this process, the workers) per environment step
    for _ in range(rounds):
        for name in configs:
            if name == baseline:
                continue
            # the baseline right before each config: a ratio of neighbours
            one, own, theirs = timed(baseline)
            rates[baseline].append(one)
            ratios[baseline].append(1.0)
            cpu[baseline].append((own, theirs))
            rate, own, theirs = timed(name)
            rates[name].append(rate)
            ratios[name].append(rate / one)
            cpu[name].append((own, theirs))
    for e, _ in envs.values():
        e.close()
    med = statistics.median
    return {k: (med(v), med(ratios[k]), med(c[0] for c in cpu[k]), med(c[1] for c in cpu[k]))
            for k, v in rates.items()}


class FreeRunners:
    """``processes`` processes, each stepping ``k`` environments of its own
    (made as a FishVectorEnv block makes them) in turn, started together and
    never exchanging a message: what the machine's cores give when nothing
    is shared but the hardware."""

    def __init__(self, env_id: str, kwargs: dict, k: int, processes: int):
        import multiprocessing

        self.k = k
        self.conns, self.procs = [], []
        for _ in range(processes):
            parent, child = multiprocessing.Pipe()
            p = multiprocessing.Process(target=_free_runner, args=(child, env_id, kwargs, k),
                                        daemon=True)
            p.start()
            self.conns.append(parent)
            self.procs.append(p)
        for c in self.conns:
            c.recv()

    def rate(self, m: int) -> float:
        """Environment steps per second of all: each steps its k
        environments m times; the slowest one's time counts."""
        for c in self.conns:
            c.send(m)
        elapsed = [c.recv() for c in self.conns]
        return len(self.conns) * self.k * m / max(elapsed)

    def close(self):
        for c in self.conns:
            c.send(None)
        for p in self.procs:
            p.join()


def _free_runner(conn, env_id: str, kwargs: dict, k: int) -> None:
    # the environments as FishVectorEnv's blocks make them: one extracted
    # archive for the process, gymnasium.make for each
    from fishtools.gym.vector import _Block

    block = _Block(env_id, k, {"time_limit": 1e6, **kwargs})
    envs = block.envs
    for i, e in enumerate(envs):
        e.reset(seed=i)
    conn.send("ready")
    while (m := conn.recv()) is not None:
        for e in envs:
            e.step(ACTION)
        t = time.perf_counter()
        for _ in range(m):
            for e in envs:
                e.step(ACTION)
        conn.send(time.perf_counter() - t)
    block.close()


def _cpu_of(pid: int) -> float:
    """User and system CPU seconds of a process, from /proc (Linux)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="FishWaypoint-v0")
    p.add_argument("--steps", type=int, default=200, help="control steps per timed block")
    p.add_argument("--reps", type=int, default=15, help="timed blocks of each kind")
    p.add_argument("--vector-steps", type=int, default=3000,
                   help="environment steps of each vectorised config per round")
    p.add_argument("--rounds", type=int, default=9, help="rounds of the vectorised configs")
    p.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                   help="FMU parameters, e.g. tolerance=1e-6")
    p.add_argument("--skip-vector", action="store_true")
    p.add_argument("--vector-only", action="store_true", help="only the vectorised configs")
    a = p.parse_args(argv)
    kwargs = {"parameters": a.set} if a.set else {}
    print(f"{a.env}, control period 0.1 s (ten 10 ms doSteps), {os.cpu_count()} CPUs"
          + (f", FMU parameters {a.set}" if a.set else ""))
    if not a.vector_only:
        one_core_and_resets(a, kwargs)
    if not a.skip_vector:
        vectorised(a, kwargs)
    return 0


def one_core_and_resets(a, kwargs) -> None:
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


def vectorised(a, kwargs) -> None:
    v = vector(a.env, kwargs, a.vector_steps, a.rounds)
    print(f"\n3. vectorised: wall-clock environment steps per second, medians of {a.rounds} "
          f"rounds of about {a.vector_steps} environment steps each; the ratio to one "
          "environment is the median of the ratios to the one measured right before")
    for k, (x, ratio, own, theirs) in v.items():
        line = f"   {k:40s} {x:8.0f} steps/s  ({ratio:.2f}x one)"
        if own:
            line += f"; CPU per environment step: this process {own * 1e6:5.0f} us"
        if theirs:
            line += f", the workers {theirs * 1e6:5.0f} us"
        print(line)


if __name__ == "__main__":
    sys.exit(main())
