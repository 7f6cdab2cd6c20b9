"""``FishWaypoint-v0``: swim to a target placed at random within a few body
lengths, then to the next one.

At each reset ``targets`` targets are drawn from ``self.np_random``: the
first at a distance uniform in ``target_distance`` (body lengths) from the
head's position at the start and a direction uniform over the circle, each
next one likewise from the one before. A target is reached when the head's
origin comes within ``radius`` of it; the episode terminates when the last
one is reached, and is truncated at ``time_limit``.

Reward per step: the progress towards the current target (metres the
distance shrank, times ``progress_weight``), ``arrival_bonus`` when a target
is reached, minus ``energy_weight`` per joule of electrical energy the
servos drew in the step (the integral of the positive part of the FMU's
``electrical_power``; power the servos return is not credited).

Observation (float32), in this order: the distance to the current target
[m] (clipped at 20 m), the cosine and sine of its bearing in the head frame
(0 ahead, positive to starboard), then what every task observes (see
:class:`~fishtools.gym.core.FishEnv`): the mean speed over ground and the
mean yaw rate over the last control period, the tail's joint angles and
their rates, and the last action.
"""

from __future__ import annotations

import math

from .core import FishEnv

#: Clip of the observed distance [m].
DISTANCE_CLIP = 20.0


class FishWaypointEnv(FishEnv):
    """Swim to ``targets`` random targets in turn (module doc)."""

    def __init__(self, *, targets: int = 3, target_distance: tuple[float, float] = (1.0, 4.0),
                 radius: float = 0.3, arrival_bonus: float = 1.0, progress_weight: float = 1.0,
                 time_limit: float = 120.0, **kwargs):
        if not (isinstance(targets, int) and targets >= 1):
            raise ValueError(f"targets = {targets!r}: must be an integer >= 1")
        lo, hi = (float(v) for v in target_distance)
        if not (0.0 < lo <= hi and math.isfinite(hi)):
            raise ValueError(f"target_distance = {target_distance!r}: expected (low, high) "
                             "body lengths with 0 < low <= high")
        for name, v in (("radius", radius), ("arrival_bonus", arrival_bonus),
                        ("progress_weight", progress_weight)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} = {v!r}: must be a finite number >= 0")
        if radius <= 0:
            raise ValueError(f"radius = {radius!r}: must be > 0")
        self.n_targets = targets
        self.target_distance = (lo, hi)
        self.radius = float(radius)
        self.arrival_bonus = float(arrival_bonus)
        self.progress_weight = float(progress_weight)
        super().__init__(time_limit=time_limit, **kwargs)
        self.targets = []

    def _task_layout(self):
        return ([0.0, -1.0, -1.0], [DISTANCE_CLIP, 1.0, 1.0],
                ["target_distance", "target_bearing_cos", "target_bearing_sin"],
                [2.0, 1.0, 1.0])

    def _task_reset(self, pose) -> None:
        # One draw of 2 n uniforms in [0, 1): n distances, then n directions.
        u = self.np_random.random(2 * self.n_targets).tolist()
        n = self.n_targets
        lo, hi = self.target_distance
        L = self.body_length
        targets = []
        px, py = pose[0], pose[1]
        for k in range(n):
            d = L * (lo + (hi - lo) * u[k])
            phi = math.pi * (2.0 * u[n + k] - 1.0)
            if k == 0:
                phi += pose[2]  # the first: its bearing from the start heading
            px, py = px + d * math.cos(phi), py + d * math.sin(phi)
            targets.append((px, py))
        self.targets = targets
        self.target = 0
        self._distance = self._distance_to(pose)

    def _distance_to(self, pose) -> float:
        tx, ty = self.targets[self.target]
        return math.hypot(tx - pose[0], ty - pose[1])

    def _task_step(self, pose, energy):
        d = self._distance_to(pose)
        reward = self.progress_weight * (self._distance - d)
        terminated = False
        if d <= self.radius:
            reward += self.arrival_bonus
            self.target += 1
            if self.target == self.n_targets:
                terminated = True
                self.target -= 1  # the observation stays on the last target
            else:
                d = self._distance_to(pose)
        self._distance = d
        # Few keys: a vector environment merges every key of every step.
        info = {"targets_reached": self.target + (1 if terminated else 0)}
        if terminated or self._steps >= self.max_steps:
            info["is_success"] = terminated
        return reward, terminated, info

    def _task_observation(self, pose) -> list[float]:
        tx, ty = self.targets[self.target]
        dx, dy = tx - pose[0], ty - pose[1]
        d = math.hypot(dx, dy)
        if d > 0.0:
            c, s = math.cos(pose[2]), math.sin(pose[2])
            cb, sb = (c * dx + s * dy) / d, (c * dy - s * dx) / d
        else:
            cb, sb = 1.0, 0.0
        return [d, cb, sb]

    def _scene(self) -> dict:
        return {"targets": self.targets, "target": self.target, "radius": self.radius,
                "done": self._done}
