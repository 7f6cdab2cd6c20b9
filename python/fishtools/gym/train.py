"""Learns a policy for a fish environment with CMA-ES, from scratch.

``python -m fishtools.train [--env FishWaypoint-v0] [--out DIR]
[--time-budget S] [--generations G] [--popsize P] [--episodes K]
[--hidden H] [--inputs task|all] [--sigma S] [--workers W]
[--train-time-limit S] [--validation-episodes N] [--eval-episodes N]
[--seed S] [--fmu PATH] [--set NAME=VALUE ...] [--time-limit S]``

``python -m fishtools.train --evaluate DIR/policy.npz [--replays N] [--gif]``
replays a trained policy with rendering (a window where there is a
display, else ``evaluate.gif``) and compares it with the autopilot on the
same seeds.

The policy is :class:`fishtools.gym.policies.MLPPolicy`: linear by default
(``--hidden H`` for one tanh layer), reading the task's observations, the
period means of speed and yaw rate and the last action (``--inputs task``;
``all`` adds the tail's joint angles and rates). Its parameters are
searched by CMA-ES (the ``cma`` package, an optional extra: ``pip install
fishtools[train]``) from zero, with initial step ``--sigma``. Each
generation, every candidate and the distribution's mean run the same
``--episodes`` episodes (seeds ``g K`` to ``g K + K - 1`` in generation g:
common random numbers), cut at ``--train-time-limit`` seconds (default
45; shorter than the task's own limit, which only a failing episode
reaches, so that failing candidates cost fewer steps); a candidate's
fitness is its mean return. Every ``--validate-every`` generations the
mean runs ``--validation-episodes`` episodes of the environment itself
(seeds from 900,000 on): the learning curve's success rate. Episodes run
in ``--workers`` processes (default: every CPU), each with its own
environments. First the autopilot
(:class:`~fishtools.gym.policies.AutopilotPolicy`) runs the
``--eval-episodes`` held-out seeds (from 1,000,000 on, which neither
training nor validation uses): the reference. Training stops after
``--generations``, or when another generation and the trained policy's
evaluation (estimated from the last validation's episode length and the
last generation's steps per second) would overrun ``--time-budget``, the
wall seconds of the whole run (default 780). The result is the
distribution's mean, evaluated on the autopilot's seeds.

Writes into ``--out`` (default ``target/fishtools/train``): ``policy.npz``
(the policy and how it was trained), ``curve.csv`` and ``curve.png`` (return
and success rate against environment steps of training), and
``summary.json`` (times, steps, steps per second, success rates).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import multiprocessing
import os
import sys
import time
from pathlib import Path

import numpy as np

from ..fmu import REPO_ROOT
from .policies import AutopilotPolicy, MLPPolicy, run_episode, summary

#: Validation seeds (the learning curve on the environment itself) start
#: here, held-out seeds (the final evaluation) at EVAL_SEED0; training
#: seeds stay below both.
VALID_SEED0 = 900_000
EVAL_SEED0 = 1_000_000

_worker: dict = {}


def make_env(env_id: str, env_kwargs: dict, render_mode: str | None = None):
    import gymnasium

    from . import ENVIRONMENTS  # registers the ids

    if env_id not in ENVIRONMENTS:
        raise ValueError(f"--env {env_id!r}: expected one of {sorted(ENVIRONMENTS)}")
    return gymnasium.make(env_id, render_mode=render_mode, **env_kwargs)


def _init_worker(env_id: str, kwargs: dict, hidden: int, inputs) -> None:
    """A worker's environments (``kwargs``: ``{"train": ..., "eval": ...}``,
    the keyword arguments of each) and policies."""
    _worker["env"] = {k: make_env(env_id, v) for k, v in kwargs.items()}
    env = _worker["env"]["eval"]
    _worker["policy"] = MLPPolicy.for_env(env, hidden, inputs=inputs)
    _worker["autopilot"] = AutopilotPolicy(env)


def _episode(task) -> dict:
    """A worker's episode: ``(environment, params or None for the
    autopilot, seed)``."""
    which, params, seed = task
    if params is None:
        policy = _worker["autopilot"]
    else:
        policy = _worker["policy"]
        policy.set_params(params)
    return run_episode(_worker["env"][which], policy, seed=int(seed))


class Runner:
    """Episodes in ``workers`` processes (in this one when 1)."""

    def __init__(self, env_id: str, kwargs: dict, hidden: int, inputs, workers: int):
        self.workers = workers
        if workers > 1:
            self.pool = multiprocessing.get_context().Pool(
                workers, initializer=_init_worker, initargs=(env_id, kwargs, hidden, inputs))
        else:
            self.pool = None
            _init_worker(env_id, kwargs, hidden, inputs)

    def run(self, tasks: list) -> list[dict]:
        if self.pool is None:
            return [_episode(t) for t in tasks]
        return self.pool.map(_episode, tasks, chunksize=max(1, len(tasks) // (4 * self.workers)))

    def close(self) -> None:
        if self.pool is not None:
            self.pool.close()
            self.pool.join()


def train(args) -> dict:
    import cma

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    env_kwargs = env_kwargs_of(args)
    probe = make_env(args.env, env_kwargs)
    inputs = policy_inputs(probe, args.inputs)
    policy = MLPPolicy.for_env(probe, args.hidden, inputs=inputs)
    own_limit = probe.unwrapped.time_limit
    period = probe.unwrapped.control_period
    probe.close()
    t_start = time.perf_counter()
    train_kwargs = dict(env_kwargs)
    if args.train_time_limit is not None:
        train_kwargs["time_limit"] = min(args.train_time_limit, own_limit)
    runner = Runner(args.env, {"train": train_kwargs, "eval": env_kwargs}, args.hidden, inputs,
                    args.workers)
    es = cma.CMAEvolutionStrategy(np.zeros(policy.size), args.sigma,
                                  {"popsize": args.popsize, "seed": args.seed + 1,
                                   "verbose": -9})
    valid_seeds = list(range(VALID_SEED0, VALID_SEED0 + args.validation_episodes))
    eval_seeds = list(range(EVAL_SEED0, EVAL_SEED0 + args.eval_episodes))
    rows, steps, valid_steps, g = [], 0, 0, 0
    try:
        # The reference first: the autopilot on the held-out seeds (it does
        # not depend on the training, and its cost tells the budget what the
        # trained policy's evaluation will cost).
        t_eval = time.perf_counter()
        pilot = runner.run([("eval", None, s) for s in eval_seeds])
        pilot_wall = time.perf_counter() - t_eval
        rate = sum(r["steps"] for r in pilot) / pilot_wall if pilot_wall > 0 else math.inf
        valid_mean_steps = own_limit / period  # until validated: as long as can be
        gen_wall = 0.0
        t_train = time.perf_counter()
        while True:
            elapsed = time.perf_counter() - t_start
            if args.generations is not None and g >= args.generations:
                break
            if args.time_budget is not None:
                # Another generation, then the evaluation of the trained
                # policy (its episodes as long as in the last validation, at
                # the last generation's speed), must fit in the budget.
                left = args.time_budget - elapsed
                if g and (gen_wall + args.eval_episodes * valid_mean_steps / rate > left):
                    break
                if not g and left <= 0:
                    break
            if (g + 1) * args.episodes > VALID_SEED0:
                break  # the next seeds would be validation ones
            t_gen = time.perf_counter()
            seeds = list(range(g * args.episodes, (g + 1) * args.episodes))
            xs = es.ask()
            candidates = [np.asarray(x) for x in xs] + [np.asarray(es.mean)]
            results = runner.run([("train", x, s) for x in candidates for s in seeds])
            steps += sum(r["steps"] for r in results)
            per = [results[i * len(seeds):(i + 1) * len(seeds)] for i in range(len(candidates))]
            returns = np.array([np.mean([r["return"] for r in p]) for p in per])
            success = np.array([np.mean([r["success"] for r in p]) for p in per])
            es.tell(xs, (-returns[:-1]).tolist())
            g += 1
            row = {"generation": g, "env_steps": steps,
                   "population_return": float(returns[:-1].mean()),
                   "best_return": float(returns[:-1].max()),
                   "population_success": float(success[:-1].mean()),
                   "mean_policy_return": float(returns[-1]),
                   "mean_policy_success": float(success[-1]),
                   "sigma": float(es.sigma),
                   "validation_return": "", "validation_success": ""}
            if valid_seeds and (g == 1 or g % args.validate_every == 0):
                v = runner.run([("eval", np.asarray(es.mean), s) for s in valid_seeds])
                valid_steps += sum(r["steps"] for r in v)
                vs = summary(v)
                row["validation_return"] = vs["mean_return"]
                row["validation_success"] = vs["success_rate"]
                valid_mean_steps = vs["mean_steps"]
            gen_wall = time.perf_counter() - t_gen
            rate = sum(r["steps"] for r in results) / gen_wall if gen_wall > 0 else rate
            row["wall_s"] = round(time.perf_counter() - t_train, 2)  # of training
            rows.append(row)
            if not args.quiet:
                valid = ("" if row["validation_return"] == "" else
                         f"  validation {row['validation_return']:7.3f} "
                         f"(success {row['validation_success']:.2f})")
                print(f"gen {g:3d}  steps {steps:9d}  {row['wall_s']:7.1f} s  "
                      f"population {row['population_return']:7.3f}  "
                      f"mean policy {row['mean_policy_return']:7.3f}{valid}  "
                      f"sigma {es.sigma:.3f}", flush=True)
        train_wall = time.perf_counter() - t_train
        policy.set_params(np.asarray(es.mean))
        # Held-out evaluation of the trained policy, the autopilot's seeds.
        t_eval = time.perf_counter()
        learned = runner.run([("eval", policy.params, s) for s in eval_seeds])
        eval_wall = time.perf_counter() - t_eval
    finally:
        runner.close()
    total_wall = time.perf_counter() - t_start
    all_train = steps + valid_steps
    result = {
        "env": args.env, "env_kwargs": env_kwargs, "train_env_kwargs": train_kwargs,
        "learner": "CMA-ES (cma)",
        "policy": {"hidden": args.hidden, "parameters": policy.size, "inputs": inputs},
        "popsize": es.popsize, "episodes_per_candidate": args.episodes,
        "sigma0": args.sigma, "seed": args.seed, "workers": args.workers,
        "generations": g, "train_env_steps": steps, "validation_env_steps": valid_steps,
        "train_wall_s": round(train_wall, 1),
        "train_steps_per_s": round(all_train / train_wall, 1) if train_wall > 0 else None,
        "validation_seeds": [valid_seeds[0], valid_seeds[-1]] if valid_seeds else [],
        "eval_seeds": [eval_seeds[0], eval_seeds[-1]] if eval_seeds else [],
        "eval_wall_s": {"autopilot": round(pilot_wall, 1), "learned": round(eval_wall, 1)},
        "eval_env_steps": sum(r["steps"] for r in learned + pilot),
        "total_wall_s": round(total_wall, 1),
        "learned": summary(learned), "autopilot": summary(pilot),
    }
    policy.save(out / "policy.npz", env=args.env, env_kwargs=env_kwargs,
                generations=g, train_env_steps=steps)
    write_curve(rows, out / "curve.csv")
    plot_curve(rows, result, out / "curve.png")
    (out / "summary.json").write_text(json.dumps(result, indent=2) + "\n")
    return result


def policy_inputs(env, choice: str) -> list[str]:
    """The observations the policy reads: ``all``, or ``task`` (all but
    the tail's joint angles and rates, which oscillate at the beat)."""
    names = list(env.unwrapped.observation_names)
    if choice == "all":
        return names
    if choice == "task":
        tail = set(env.unwrapped.joints) | set(env.unwrapped.joint_rates)
        return [n for n in names if n not in tail]
    raise ValueError(f"--inputs {choice!r}: expected all or task")


def env_kwargs_of(args) -> dict:
    kwargs = {}
    if args.fmu:
        kwargs["fmu"] = str(args.fmu)
    if args.set:
        kwargs["parameters"] = list(args.set)
    if args.time_limit is not None:
        kwargs["time_limit"] = args.time_limit
    return kwargs


def write_curve(rows: list[dict], path: Path) -> None:
    if not rows:
        path.write_text("")
        return
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def plot_curve(rows: list[dict], result: dict, path: Path) -> None:
    """Return (above) and success rate (below) against training steps: the
    population and the mean policy on the training episodes, the mean
    policy on the validation seeds in the environment itself, and the
    held-out figures of the trained policy and the autopilot."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 5.0), dpi=80, layout="constrained")
    FigureCanvasAgg(fig)
    a1, a2 = fig.subplots(2, 1, sharex=True)
    s = np.array([r["env_steps"] for r in rows], dtype=float)
    v = [(r["env_steps"], r["validation_return"], r["validation_success"]) for r in rows
         if r["validation_return"] != ""]
    tl = result["train_env_kwargs"].get("time_limit")
    cut = f", cut at {tl:g} s" if tl else ""
    if rows:
        a1.plot(s, [r["population_return"] for r in rows], color="0.65", lw=1.0,
                label=f"population mean (training episodes{cut})")
        a1.plot(s, [r["mean_policy_return"] for r in rows], color="C1", lw=1.0,
                label="mean policy (training episodes)")
    if v:
        vs = np.array(v, dtype=float)
        n = result["validation_seeds"]
        a1.plot(vs[:, 0], vs[:, 1], "o-", color="C0", lw=1.5, ms=3,
                label=f"mean policy, validation seeds {n[0]}..{n[1]}")
        a2.plot(vs[:, 0], vs[:, 2], "o-", color="C0", lw=1.5, ms=3,
                label="mean policy, validation seeds")
    ap, le = result["autopilot"], result["learned"]
    n = result["learned"]["episodes"]
    a1.axhline(ap["mean_return"], color="C3", ls="--", lw=1.0,
               label=f"autopilot, {n} held-out seeds: {ap['mean_return']:.2f}")
    a1.axhline(le["mean_return"], color="C2", ls=":", lw=1.5,
               label=f"trained policy, held-out seeds: {le['mean_return']:.2f}")
    a2.axhline(ap["success_rate"], color="C3", ls="--", lw=1.0,
               label=f"autopilot, held-out: {ap['success_rate']:.2f}")
    a2.axhline(le["success_rate"], color="C2", ls=":", lw=1.5,
               label=f"trained policy, held-out: {le['success_rate']:.2f}")
    a1.set_ylabel("return per episode")
    a2.set_ylabel("success rate")
    a2.set_xlabel("environment steps of training")
    a2.set_ylim(-0.03, 1.03)
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        a.legend(loc="lower right", fontsize=7)
    hidden = result["policy"]["hidden"]
    kind = "linear policy" if not hidden else f"policy with {hidden} tanh units"
    fig.suptitle(f"{result['env']}: CMA-ES, {kind}, {result['generations']} generations, "
                 f"{result['train_wall_s']:.0f} s on {result['workers']} processes", fontsize=10)
    fig.savefig(path, dpi=80)
    small_png(path)


def small_png(path: Path, colors: int = 64) -> None:
    """Rewrites a PNG with a palette of ``colors`` (a line plot needs few):
    about a third of the bytes."""
    from PIL import Image

    with Image.open(path) as im:
        small = im.convert("RGB").quantize(colors=colors)
    small.save(path, optimize=True)


def evaluate_saved(args) -> int:
    """--evaluate: replays a trained policy with rendering."""
    from .render import display_available

    policy, meta = MLPPolicy.load(args.evaluate)
    env_kwargs = {**meta.get("env_kwargs", {}), **env_kwargs_of(args)}
    env_id = meta.get("env", args.env)
    human = display_available() and not args.gif
    env = make_env(env_id, env_kwargs, render_mode="human" if human else "rgb_array")
    if env.observation_space.shape[0] != policy.n_obs:
        raise ValueError(f"{args.evaluate} is a policy for {policy.n_obs} observations, "
                         f"{env_id} has {env.observation_space.shape[0]}")
    pilot = AutopilotPolicy(env)
    seeds = range(EVAL_SEED0, EVAL_SEED0 + args.replays)
    frames = None if human else []
    mine, theirs = [], []
    for k, s in enumerate(seeds):
        r = run_episode(env, policy, seed=s, frames=frames if k == 0 else None)
        a = run_episode(env, pilot, seed=s)
        mine.append(r)
        theirs.append(a)
        print(f"seed {s}: trained {fmt(r)} | autopilot {fmt(a)}")
    env.close()
    out = Path(args.out)
    if frames:
        out.mkdir(parents=True, exist_ok=True)
        gif = out / "evaluate.gif"
        write_gif(frames[::args.gif_every], gif, args.gif_every * env.unwrapped.control_period / 4)
        print(f"-> {gif} (episode of seed {seeds[0]}, 4x real time)")
    print(f"trained: {summary(mine)}")
    print(f"autopilot: {summary(theirs)}")
    return 0


def fmt(r: dict) -> str:
    s = "reached" if r["success"] else "missed"
    return f"return {r['return']:6.2f}, {s}, {r['time']:5.1f} s, {r['energy']:6.1f} J"


def write_gif(frames: list, path: Path, seconds_per_frame: float) -> None:
    from PIL import Image

    images = [Image.fromarray(f).convert("P", palette=Image.Palette.ADAPTIVE, colors=64)
              for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:],
                   duration=max(20, round(1000 * seconds_per_frame)), loop=0, optimize=True)


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m fishtools.train",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="FishWaypoint-v0", help="the environment id")
    p.add_argument("--out", default=str(REPO_ROOT / "target" / "fishtools" / "train"),
                   help="output folder (default: target/fishtools/train)")
    p.add_argument("--generations", type=int, default=None,
                   help="stop after this many generations (default: only the time budget)")
    p.add_argument("--time-budget", type=float, default=780.0,
                   help="wall seconds of the whole run, evaluations included (default 780)")
    p.add_argument("--popsize", type=int, default=None,
                   help="CMA-ES population (default: cma's, 4 + 3 ln n)")
    p.add_argument("--episodes", type=int, default=5,
                   help="episodes per candidate per generation (default 5)")
    p.add_argument("--hidden", type=int, default=0,
                   help="tanh units of the hidden layer (default 0: a linear policy)")
    p.add_argument("--inputs", choices=["task", "all"], default="task",
                   help="observations the policy reads: task (default: all but the tail's "
                        "joint angles and rates) or all")
    p.add_argument("--sigma", type=float, default=0.3, help="CMA-ES initial step (default 0.3)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="processes running episodes (default: every CPU)")
    p.add_argument("--eval-episodes", type=int, default=100,
                   help="held-out episodes of the trained policy and the autopilot (default 100)")
    p.add_argument("--seed", type=int, default=0, help="seed of CMA-ES's sampling")
    p.add_argument("--fmu", help="the FMU (default: $FISH_FMU, else target/fmu/fish.fmu)")
    p.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                   help="FMU parameters, e.g. servo_voltage=7.4")
    p.add_argument("--time-limit", type=float, default=None,
                   help="the environment's time limit [s] (default: the environment's)")
    p.add_argument("--validation-episodes", type=int, default=10,
                   help="validation episodes of the mean policy in the environment itself, "
                        "for the learning curve (default 10)")
    p.add_argument("--validate-every", type=int, default=2,
                   help="validate every this many generations (default 2)")
    p.add_argument("--train-time-limit", type=float, default=45.0,
                   help="time limit [s] of the training episodes (default 45; validation "
                        "and the held-out evaluation run the environment's own)")
    p.add_argument("--evaluate", metavar="POLICY", help="replay a trained policy.npz")
    p.add_argument("--replays", type=int, default=3,
                   help="with --evaluate: episodes replayed (default 3; the first rendered)")
    p.add_argument("--gif", action="store_true",
                   help="with --evaluate: write evaluate.gif even where there is a display")
    p.add_argument("--gif-every", type=int, default=5,
                   help="with --evaluate: one GIF frame per this many steps (default 5)")
    p.add_argument("--quiet", action="store_true", help="no line per generation")
    return p


def main(argv=None) -> int:
    p = parser()
    args = p.parse_args(argv)
    for name in ("episodes", "eval_episodes", "workers", "gif_every", "replays",
                 "validate_every"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    if args.popsize is not None and args.popsize < 2:
        p.error("--popsize must be at least 2")
    if args.hidden < 0:
        p.error("--hidden must be >= 0")
    if not args.sigma > 0:
        p.error("--sigma must be > 0")
    try:
        if args.evaluate:
            return evaluate_saved(args)
        try:
            import cma  # noqa: F401
        except ImportError:
            print("error: the learner needs the cma package: pip install fishtools[train] "
                  "(or pip install cma)", file=sys.stderr)
            return 2
        result = train(args)
    except (FileNotFoundError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    le, ap = result["learned"], result["autopilot"]
    print(f"trained in {result['train_wall_s']} s, {result['train_env_steps']} env steps "
          f"({result['train_steps_per_s']} per s), {result['generations']} generations")
    print(f"held-out seeds ({result['eval_seeds']}): trained success {le['success_rate']:.2f}, "
          f"return {le['mean_return']:.3f}; autopilot success {ap['success_rate']:.2f}, "
          f"return {ap['mean_return']:.3f}")
    print(f"-> {Path(args.out) / 'policy.npz'}, curve.png, curve.csv, summary.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
