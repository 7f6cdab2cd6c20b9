"""Policies for the fish's environments, and running them.

- :class:`AutopilotPolicy`: fishtools.autopilot's heading and speed control
  law (:class:`fishtools.autopilot.Autopilot`, its gains) acting on the
  environment's observations only, the baseline that gives the reference
  return and success rate;
- :class:`MLPPolicy`: a small numpy network (no hidden layer: a linear
  policy), ``tanh`` output in the action Box, the learner's policy;
- :func:`run_episode` and :func:`evaluate`: episodes of a policy on given
  seeds.

A policy is a callable ``policy(obs) -> action`` with a ``reset()`` called
at the start of each episode.
"""

from __future__ import annotations

import json
import math
from collections import deque
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..autopilot import Autopilot, Gains


class AutopilotPolicy:
    """The autopilot's control law on the observations.

    fishtools.autopilot steers by the heading error and damps with the yaw
    rate, and sets ``tbf`` from the speed error (feed-forward plus PI),
    all on means over the last tail-beat period. Here those means are
    taken over the observations of the last tail-beat period (at least one
    control period): the heading error is the circular mean of the target's
    bearing (FishWaypoint-v0) or of the heading error (FishHeading-v0), the
    yaw rate and speed the means of the observed period means. The speed
    set point is ``speed`` for the waypoint task and the commanded one for
    the heading task. The law itself is :meth:`Autopilot.update`, with the
    target placed one metre away along the mean heading error (the
    environment, not the autopilot, decides when a target is reached).
    """

    def __init__(self, env, speed: float = 0.15, gains: Gains | None = None):
        env = env.unwrapped
        self.env = env
        self.speed = float(speed)
        self.gains = replace(gains or Gains(), period=env.control_period)
        names = env.observation_names
        self._idx = {n: i for i, n in enumerate(names)}
        if "target_bearing_cos" in self._idx:
            self._cos, self._sin = self._idx["target_bearing_cos"], self._idx["target_bearing_sin"]
            self._setpoint = None
        elif "heading_error_cos" in self._idx:
            self._cos, self._sin = self._idx["heading_error_cos"], self._idx["heading_error_sin"]
            self._setpoint = self._idx["speed_setpoint"]
        else:
            raise ValueError(f"{type(env).__name__} observes neither a target bearing nor a "
                             "heading error")
        for name in ("tbf", "tail_offset"):
            if name not in env.actions:
                raise ValueError(f"the autopilot commands tbf and tail_offset; {name} is not "
                                 f"an action of this environment ({list(env.actions)})")
        self.reset()

    def reset(self) -> None:
        self.pilot = Autopilot([(1.0, 0.0)], speed=self.speed, radius=0.0, gains=self.gains)
        self.history: deque = deque()
        self.tbf = None

    def __call__(self, obs) -> np.ndarray:
        g, i = self.gains, self._idx
        obs = np.asarray(obs, dtype=float)
        if self._setpoint is not None:
            self.pilot.speed = float(obs[self._setpoint])
        if self.tbf is None:
            # As fishtools.autopilot.follow starts: the feed-forward of the set point.
            self.tbf = min(g.tbf_max, self.pilot.speed / g.stride)
        self.history.append((obs[self._cos], obs[self._sin], obs[i["yaw_rate"]], obs[i["speed"]]))
        window = max(1, round(1.0 / (max(self.tbf, 0.1) * g.period)))
        while len(self.history) > window:
            self.history.popleft()
        h = np.asarray(self.history)
        e = math.atan2(h[:, 1].mean(), h[:, 0].mean())
        self.pilot.waypoints[0] = (math.cos(e), math.sin(e))
        self.pilot.target = 0
        tbf, offset = self.pilot.update(0.0, 0.0, 0.0, float(h[:, 2].mean()), float(h[:, 3].mean()))
        self.tbf = tbf
        return self.env.action_of({"tbf": tbf, "tail_offset": offset})


class MLPPolicy:
    """``action = tanh(W_out f(obs / scale) + b_out)``, with ``f`` the
    identity (``hidden = 0``, a linear policy) or one ``tanh`` layer of
    ``hidden`` units. ``scale`` is the environment's
    ``observation_scale`` (typical magnitudes), so every input is of order
    one. The parameters are one flat vector (what CMA-ES searches)."""

    def __init__(self, n_obs: int, n_act: int, hidden: int = 0, scale=None, params=None,
                 inputs=None):
        self.n_obs, self.n_act, self.hidden = int(n_obs), int(n_act), int(hidden)
        scale = np.ones(self.n_obs) if scale is None else np.asarray(scale, dtype=float)
        if scale.shape != (self.n_obs,):
            raise ValueError(f"scale has shape {scale.shape}, expected ({self.n_obs},)")
        self.obs_size = self.n_obs
        #: the observation entries the policy reads (default: all)
        self.inputs = np.arange(self.n_obs) if inputs is None else np.asarray(inputs, dtype=int)
        if self.inputs.size == 0 or self.inputs.min() < 0 or self.inputs.max() >= self.n_obs:
            raise ValueError(f"inputs {self.inputs.tolist()} are not entries of {self.n_obs} "
                             "observations")
        self.scale = scale
        self._inv = 1.0 / scale[self.inputs]
        self.n_in = len(self.inputs)
        self.params = np.zeros(self.size) if params is None else np.asarray(params, dtype=float)
        self.set_params(self.params)

    @classmethod
    def for_env(cls, env, hidden: int = 0, params=None, inputs=None) -> "MLPPolicy":
        """For ``env``'s spaces and scales; ``inputs`` names the observations
        read (default: all)."""
        env = env.unwrapped
        names = list(env.observation_names)
        idx = None
        if inputs is not None:
            unknown = [n for n in inputs if n not in names]
            if unknown:
                raise ValueError(f"inputs {unknown} are not observations of "
                                 f"{type(env).__name__}: {names}")
            idx = [names.index(n) for n in inputs]
        return cls(env.observation_space.shape[0], env.action_space.shape[0], hidden,
                   env.observation_scale, params, idx)

    @property
    def size(self) -> int:
        if self.hidden:
            return self.hidden * (self.n_in + 1) + self.n_act * (self.hidden + 1)
        return self.n_act * (self.n_in + 1)

    def set_params(self, params) -> None:
        p = np.asarray(params, dtype=float)
        if p.shape != (self.size,):
            raise ValueError(f"{p.shape[0] if p.ndim == 1 else p.shape} parameters for a policy "
                             f"of {self.size}")
        self.params = p
        k = 0
        if self.hidden:
            n = self.hidden * self.n_in
            self.w1 = p[k:k + n].reshape(self.hidden, self.n_in)
            k += n
            self.b1 = p[k:k + self.hidden]
            k += self.hidden
            n_in = self.hidden
        else:
            n_in = self.n_in
        n = self.n_act * n_in
        self.w2 = p[k:k + n].reshape(self.n_act, n_in)
        k += n
        self.b2 = p[k:k + self.n_act]

    def reset(self) -> None:
        pass

    def __call__(self, obs) -> np.ndarray:
        x = np.asarray(obs, dtype=float)[self.inputs] * self._inv
        if self.hidden:
            x = np.tanh(self.w1 @ x + self.b1)
        return np.tanh(self.w2 @ x + self.b2).astype(np.float32)

    # ---- files ------------------------------------------------------------
    def save(self, path, **meta) -> Path:
        """Writes the policy as .npz (the arrays, and ``meta`` as JSON)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez(path, params=self.params, scale=self.scale, inputs=self.inputs,
                 shape=np.array([self.n_obs, self.n_act, self.hidden]),
                 meta=np.array(json.dumps(meta)))
        return path

    @classmethod
    def load(cls, path) -> tuple["MLPPolicy", dict]:
        """(policy, meta) from a file :meth:`save` wrote."""
        with np.load(path, allow_pickle=False) as f:
            n_obs, n_act, hidden = (int(v) for v in f["shape"])
            policy = cls(n_obs, n_act, hidden, f["scale"], f["params"], f["inputs"])
            meta = json.loads(str(f["meta"]))
        return policy, meta


def run_episode(env, policy, seed: int | None = None, options=None, frames: list | None = None):
    """One episode: returns dict(return, steps, success, time, energy,
    targets_reached where the task has targets). With ``frames`` a list,
    ``env.render()``'s frames are appended to it."""
    obs, info = env.reset(seed=seed, options=options)
    policy.reset()
    total, steps = 0.0, 0
    if frames is not None:
        frames.append(env.render())
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += float(reward)
        steps += 1
        if frames is not None:
            frames.append(env.render())
        if terminated or truncated:
            break
    out = {"return": total, "steps": steps, "success": bool(info.get("is_success", False)),
           "time": float(info["time"]), "energy": float(env.unwrapped.episode_energy)}
    if "targets_reached" in info:
        out["targets_reached"] = int(info["targets_reached"])
    if "on_course_share" in info:
        out["on_course_share"] = float(info["on_course_share"])
    return out


def evaluate(env, policy, seeds) -> list[dict]:
    """:func:`run_episode` on each seed."""
    return [run_episode(env, policy, int(s)) for s in seeds]


def summary(results: list[dict]) -> dict:
    """Mean return, success rate, mean steps and energy of episodes."""
    r = np.array([e["return"] for e in results])
    out = {"episodes": len(results), "mean_return": float(r.mean()),
           "std_return": float(r.std()),
           "success_rate": float(np.mean([e["success"] for e in results])),
           "mean_steps": float(np.mean([e["steps"] for e in results])),
           "mean_energy": float(np.mean([e["energy"] for e in results]))}
    if results and "targets_reached" in results[0]:
        out["mean_targets_reached"] = float(np.mean([e["targets_reached"] for e in results]))
    return out
