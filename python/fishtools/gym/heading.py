"""``FishHeading-v0``: hold a commanded heading and speed that change at
random times.

This is the inner loop of every autopilot of a vehicle (course keeping
with a speed set point), the loop a waypoint guidance law or a human
operator commands: the task a controller designer tunes first on a new
vehicle, and the one fishtools.autopilot's heading and speed laws solve.

At each reset a schedule is drawn from ``self.np_random``: segments of a
duration uniform in ``segment`` seconds, each with a heading uniform over
the circle (the first relative to the start heading) and a speed set point
uniform in ``speed_range`` [m/s]. The episode has no terminal state; it is
truncated at ``time_limit``.

Reward per step, for the heading error e (wrapped to [-pi, pi]) and the
speed error of the period's mean speed at the end of the step:
``-control_period * (|e| / pi + |U - U_d| / speed_scale)`` minus
``energy_weight`` per joule of electrical energy drawn. The step is "on
course" when ``|e| < on_course_heading`` and ``|U - U_d| <
on_course_speed * U_d``; the episode's ``is_success`` (in the last step's
info) is an on-course share of at least ``success_share`` of the steps.

Observation (float32), in this order: the cosine and sine of the heading
error (the commanded heading in the head frame, positive to starboard),
the speed set point [m/s], then what every task observes (see
:class:`~fishtools.gym.core.FishEnv`).
"""

from __future__ import annotations

import math

from .core import FishEnv


class FishHeadingEnv(FishEnv):
    """Hold a heading and speed schedule (module doc)."""

    def __init__(self, *, segment: tuple[float, float] = (10.0, 20.0),
                 speed_range: tuple[float, float] = (0.08, 0.2), speed_scale: float = 0.1,
                 on_course_heading: float = math.radians(15.0), on_course_speed: float = 0.25,
                 success_share: float = 0.5, time_limit: float = 60.0, **kwargs):
        a, b = (float(v) for v in segment)
        if not (0.0 < a <= b and math.isfinite(b)):
            raise ValueError(f"segment = {segment!r}: expected (low, high) seconds, 0 < low <= high")
        u0, u1 = (float(v) for v in speed_range)
        if not (0.0 < u0 <= u1 and math.isfinite(u1)):
            raise ValueError(f"speed_range = {speed_range!r}: expected (low, high) m/s, "
                             "0 < low <= high")
        for name, v in (("speed_scale", speed_scale), ("on_course_heading", on_course_heading),
                        ("on_course_speed", on_course_speed)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} = {v!r}: must be a finite number > 0")
        if not 0.0 <= success_share <= 1.0:
            raise ValueError(f"success_share = {success_share!r}: must be in [0, 1]")
        self.segment = (a, b)
        self.speed_range = (u0, u1)
        self.speed_scale = float(speed_scale)
        self.on_course_heading = float(on_course_heading)
        self.on_course_speed = float(on_course_speed)
        self.success_share = float(success_share)
        super().__init__(time_limit=time_limit, **kwargs)
        self.schedule = []

    def _task_layout(self):
        hi = max(1.0, self.speed_range[1])
        return ([-1.0, -1.0, 0.0], [1.0, 1.0, hi],
                ["heading_error_cos", "heading_error_sin", "speed_setpoint"], [1.0, 1.0, 0.2])

    def _task_reset(self, pose) -> None:
        a, b = self.segment
        u0, u1 = self.speed_range
        # Enough segments for the time limit at their shortest, 3 uniforms
        # each (heading, speed, duration), in one draw.
        n = math.ceil(self.time_limit / a) + 1
        u = self.np_random.random(3 * n).tolist()
        t, schedule = 0.0, []
        yaw0 = pose[2]
        for k in range(n):
            if t >= self.time_limit:
                break
            heading = yaw0 + math.pi * (2.0 * u[3 * k] - 1.0)
            schedule.append((t, heading, u0 + (u1 - u0) * u[3 * k + 1]))
            t += a + (b - a) * u[3 * k + 2]
        self.schedule = schedule
        self._segment = 0
        self._on_course = 0

    def _set_point(self) -> tuple[float, float]:
        t = self.time
        while self._segment + 1 < len(self.schedule) and self.schedule[self._segment + 1][0] <= t:
            self._segment += 1
        _, heading, speed = self.schedule[self._segment]
        return heading, speed

    def _task_step(self, pose, energy):
        heading, u_d = self._set_point()
        e = (heading - pose[2] + math.pi) % (2.0 * math.pi) - math.pi
        du = self._speed_mean - u_d
        reward = -self.control_period * (abs(e) / math.pi + abs(du) / self.speed_scale)
        on = abs(e) < self.on_course_heading and abs(du) < self.on_course_speed * u_d
        self._on_course += on
        # Few keys: a vector environment merges every key of every step.
        info = {"heading_error": e, "speed_error": du}
        if self._steps >= self.max_steps:
            share = self._on_course / self._steps
            info["on_course_share"] = share
            info["is_success"] = share >= self.success_share
        return reward, False, info

    def _task_observation(self, pose) -> list[float]:
        heading, u_d = self._set_point()
        e = heading - pose[2]
        return [math.cos(e), math.sin(e), u_d]

    def _scene(self) -> dict:
        heading, u_d = self._set_point()
        return {"heading": heading, "speed_setpoint": u_d}
