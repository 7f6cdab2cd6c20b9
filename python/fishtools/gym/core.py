"""What the fish's environments share: one fish.fmu instance through fmpy,
resets from FMU states, the action mapping, the control step, the energy.

:class:`FishEnv` is the base class of :class:`~fishtools.gym.waypoint.FishWaypointEnv`
and :class:`~fishtools.gym.heading.FishHeadingEnv`; a task adds its own
observations, reward and termination (``_task_reset``, ``_task_step``).

The FMU is the model: every step is fmi2DoStep calls of the archive
through :class:`fmpy.fmi2.FMU2Slave`; nothing of the physics is computed in
Python. The FMU is instantiated and initialised once, in the constructor;
after initialization its state is saved with fmi2GetFMUstate, and so are
states along a warm-up swim (the fish started from rest with the warm-up
inputs, a state every ``warmup_interval`` seconds up to ``warmup_time``).
``reset`` restores one of them with fmi2SetFMUstate (the one after
initialization, or with ``random_start`` one drawn from all of them), never
by instantiating, resetting or initialising the FMU again. The warm-up is
the same in every process, and every random draw of an episode comes from
``self.np_random``, so ``reset(seed=s)`` and the same actions give the same
episode bit for bit.

One control step of ``control_period`` seconds: the action, scaled from
[-1, 1] onto each input's range (its min and max in modelDescription.xml,
or a narrower ``action_ranges``), is set with one fmi2SetReal; then
``control_period / substep`` fmi2DoSteps, each followed by one fmi2GetReal
of ``electrical_power``, ``speed`` and ``r`` (the electrical energy drawn
and the period means of speed and yaw rate come from these samples); then
one fmi2GetReal of the observed outputs.
"""

from __future__ import annotations

import ctypes
import math
import os
from collections.abc import Mapping, Sequence

import gymnasium
import numpy as np
from fmpy.fmi2 import fmi2False

from ..animate import joint_names
from ..experiment import parse_assignments
from ..fmu import FishFMU

#: Inputs that a task may take as actions (the FMU's continuous Real inputs).
ACTION_INPUTS = ("tbf", "tail_offset", "wavelength", "servo_voltage", "amplitude_scale", "ballast")

#: Sampled after every doStep.
SAMPLED = ("electrical_power", "speed", "r")


class InvalidAction(gymnasium.error.InvalidAction, ValueError):
    """An action that is not in the action space (shape, NaN, range)."""


class FishEnv(gymnasium.Env):
    """Base class: one fish.fmu instance, reset from saved FMU states.

    Constructor arguments (every task takes these):

    - ``fmu``: the archive (default: ``$FISH_FMU``, else
      ``target/fmu/fish.fmu`` in the repository);
    - ``control_period``: seconds between actions (default 0.1);
    - ``substep``: the communication step of each fmi2DoStep (default
      0.01 s; ``control_period`` must be a whole number of them);
    - ``time_limit``: seconds after which the episode is truncated;
    - ``parameters``: start values of the FMU's parameters and of inputs
      that are not actions, set before initialization, as a mapping or
      as ``NAME=VALUE`` strings (as ``--start`` of the tools), e.g.
      ``{"servo_voltage": 7.4}`` or ``["tolerance=1e-6"]``;
    - ``actions``: the inputs the action drives, in order;
    - ``action_ranges``: ``{name: (low, high)}`` narrowing an input's range
      from modelDescription.xml (it must lie inside it);
    - ``random_start``: reset to a state drawn from the warm-up swim's
      (default True) or always to the state after initialization;
    - ``warmup_time``, ``warmup_interval``, ``warmup_inputs``: the warm-up
      swim (default 10 s at the FMU's start inputs, tbf 1 Hz straight
      ahead, a state every second);
    - ``energy_weight``: reward per joule of electrical energy drawn;
    - ``render_mode``: None, ``"rgb_array"`` or ``"human"``;
    - ``unzip_dir``: the archive ``fmu`` already extracted there, to load
      instead of extracting it again (the caller removes it after
      :meth:`close`). Environments of one process that share it share one
      loaded copy of the FMU's code, each with its own instance, and skip
      an extraction each.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    #: Default inputs driven by the action (a task may override).
    default_actions: tuple[str, ...] = ("tbf", "tail_offset")

    def __init__(
        self,
        fmu: str | os.PathLike | None = None,
        control_period: float = 0.1,
        substep: float = 0.01,
        time_limit: float = 60.0,
        parameters: Mapping[str, float] | Sequence[str] | None = None,
        actions: Sequence[str] | None = None,
        action_ranges: Mapping[str, tuple[float, float]] | None = None,
        random_start: bool = True,
        warmup_time: float = 10.0,
        warmup_interval: float = 1.0,
        warmup_inputs: Mapping[str, float] | None = None,
        energy_weight: float = 0.01,
        render_mode: str | None = None,
        unzip_dir: str | os.PathLike | None = None,
    ):
        super().__init__()
        control_period = _positive("control_period", control_period)
        substep = _positive("substep", substep)
        n_sub = round(control_period / substep)
        if n_sub < 1 or abs(n_sub * substep - control_period) > 1e-9 * control_period:
            raise ValueError(
                f"control_period = {control_period} s is not a whole number of "
                f"substep = {substep} s"
            )
        time_limit = _positive("time_limit", time_limit)
        self.max_steps = max(1, round(time_limit / control_period))
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode = {render_mode!r}: expected None or one of "
                f"{self.metadata['render_modes']}"
            )
        if not (isinstance(energy_weight, (int, float)) and math.isfinite(energy_weight)
                and energy_weight >= 0):
            raise ValueError(f"energy_weight = {energy_weight!r}: must be a finite number >= 0")
        self.control_period = float(control_period)
        self.substep = float(substep)
        self.n_sub = n_sub
        self.time_limit = self.max_steps * self.control_period
        self.energy_weight = float(energy_weight)
        self.render_mode = render_mode
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / self.control_period}

        self._fish = None
        self._states: list = []
        self._renderer = None
        self._closed = False
        fish = FishFMU(fmu, instance_name=type(self).__name__, unzip_dir=unzip_dir)
        self._fish = fish
        self.fmu_path = fish.path
        variables = fish.variables
        self.actions = tuple(actions if actions is not None else self.default_actions)
        values = self._check_parameters(parameters, variables)
        self.parameters = values
        lo, hi = self._action_bounds(self.actions, action_ranges or {}, variables)
        self.action_low, self.action_high = lo, hi
        self._centre = 0.5 * (lo + hi)
        self._half = 0.5 * (hi - lo)
        self._lo, self._hi = lo.tolist(), hi.tolist()
        self.joints = joint_names(variables.values())
        rates = [f"d{j}" for j in self.joints]
        for name in rates:
            if name not in variables:
                raise ValueError(f"{self.fmu_path} has joint {name[1:]} but no rate {name}")
        self.joint_rates = rates

        slave = fish.slave
        self._slave = slave
        self._do_step = slave.fmi2DoStep
        self._get_real = slave.fmi2GetReal
        self._set_real = slave.fmi2SetReal
        self._component = slave.component
        # Preallocated arguments of the calls made at every step.
        self._act_vr = _vrs(fish, self.actions)
        self._act_val = (ctypes.c_double * len(self.actions))()
        self._smp_vr = _vrs(fish, SAMPLED)
        self._smp_val = (ctypes.c_double * len(SAMPLED))()
        self._obs_names = ("x", "y", "yaw") + tuple(self.joints) + tuple(rates) + tuple(
            self._task_outputs())
        self._obs_vr = _vrs(fish, self._obs_names)
        self._obs_val = (ctypes.c_double * len(self._obs_names))()

        fish.start(values)
        self._start_states(warmup_time, warmup_interval, warmup_inputs or {}, random_start)
        self.random_start = bool(random_start)
        self.geometry = self._geometry()
        self.body_length = self.geometry.length

        n = len(self.actions)
        self.action_space = gymnasium.spaces.Box(-1.0, 1.0, shape=(n,), dtype=np.float32)
        low, high, names, scale = self._observation_layout()
        self.observation_names = tuple(names)
        self.observation_scale = np.asarray(scale, dtype=np.float32)
        self._obs_low = np.asarray(low, dtype=np.float32)
        self._obs_high = np.asarray(high, dtype=np.float32)
        self.observation_space = gymnasium.spaces.Box(self._obs_low, self._obs_high,
                                                      dtype=np.float32)
        self._episode = False
        self._done = False

    # ---- construction ---------------------------------------------------
    def _check_parameters(self, parameters, variables) -> dict:
        if parameters is None:
            return {}
        if isinstance(parameters, str):
            parameters = [parameters]
        if not isinstance(parameters, Mapping):
            parameters = parse_assignments(list(parameters))
        out = {}
        for name, value in parameters.items():
            var = variables.get(name)
            if var is None:
                raise ValueError(f"parameters: {self.fmu_path.name} has no variable {name!r}")
            if name in self.actions:
                raise ValueError(f"parameters: {name} is an action of this environment, "
                                 "set at every step by the action")
            if var.causality not in ("parameter", "input"):
                raise ValueError(f"parameters: {name} is an {var.causality}, "
                                 "not a parameter or an input")
            if var.type == "Boolean":
                if isinstance(value, str):
                    value = parse_assignments([f"{name}={value}"])[name]
                out[name] = bool(value)
                continue
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"parameters: {name} = {value!r} is not a number") from None
            lo = -math.inf if var.min is None else float(var.min)
            hi = math.inf if var.max is None else float(var.max)
            if not (math.isfinite(value) and lo <= value <= hi):
                raise ValueError(f"parameters: {name} = {value!r} is outside its range "
                                 f"[{lo:g}, {hi:g}] in modelDescription.xml")
            out[name] = value
        return out

    def _action_bounds(self, actions, ranges, variables):
        if not actions:
            raise ValueError("actions: at least one input is needed")
        if len(set(actions)) != len(actions):
            raise ValueError(f"actions: {list(actions)} names an input twice")
        for name in ranges:
            if name not in actions:
                raise ValueError(f"action_ranges: {name!r} is not one of the actions {list(actions)}")
        lo, hi = [], []
        for name in actions:
            var = variables.get(name)
            if var is None or name not in ACTION_INPUTS or var.causality != "input":
                raise ValueError(f"actions: {name!r} is not one of the FMU's continuous inputs "
                                 f"{list(ACTION_INPUTS)}")
            xml = (float(var.min), float(var.max))
            a, b = ranges.get(name, xml)
            a, b = float(a), float(b)
            if not (xml[0] <= a < b <= xml[1]):
                raise ValueError(f"action_ranges: {name} ({a:g}, {b:g}) must be an interval "
                                 f"inside [{xml[0]:g}, {xml[1]:g}] of modelDescription.xml")
            lo.append(a)
            hi.append(b)
        return np.array(lo), np.array(hi)

    def _start_states(self, warmup_time, warmup_interval, warmup_inputs, random_start):
        """Saves the state after initialization and, with ``random_start``,
        states along the warm-up swim."""
        slave = self._slave
        self._states = [(0.0, slave.getFMUstate())]
        if not random_start:
            return
        warmup_time = _positive("warmup_time", warmup_time)
        warmup_interval = _positive("warmup_interval", warmup_interval)
        every = round(warmup_interval / self.substep)
        if every < 1 or abs(every * self.substep - warmup_interval) > 1e-9 * warmup_interval:
            raise ValueError(f"warmup_interval = {warmup_interval} s is not a whole number of "
                             f"substep = {self.substep} s")
        inputs = dict(warmup_inputs)
        for name in inputs:
            if name not in self.actions:
                raise ValueError(f"warmup_inputs: {name!r} is not one of the actions "
                                 f"{list(self.actions)}")
        if inputs:
            self._fish.set(inputs)
        total = round(warmup_time / self.substep)
        h = self.substep
        for k in range(1, total + 1):
            self._do_step(self._component, (k - 1) * h, h, fmi2False)
            if k % every == 0:
                self._states.append((k * h, slave.getFMUstate()))
        slave.setFMUstate(self._states[0][1])

    def _geometry(self):
        from ..animate import geometry_of

        fish = self._fish
        names = ["head_length", "body_mass", "water_density", "fin_span"]
        names += [f"link{k}_length" for k in range(1, len(self.joints) + 1)]
        names += [f"link{k}_mass" for k in range(1, len(self.joints) + 1)]
        values = {n: self.parameters.get(n, fish.start_value(n)) for n in names}
        return geometry_of(values, len(self.joints))

    def _observation_layout(self):
        """(low, high, names, typical scale) of the observation vector: the
        task's entries, then what every task observes."""
        low, high, names, scale = self._task_layout()
        n = len(self.joints)
        low += [0.0, -5.0] + [-math.pi] * n + [-50.0] * n + [-1.0] * len(self.actions)
        high += [2.0, 5.0] + [math.pi] * n + [50.0] * n + [1.0] * len(self.actions)
        names += (["speed", "yaw_rate"] + list(self.joints) + list(self.joint_rates)
                  + [f"last_{a}" for a in self.actions])
        scale += [0.2, 0.3] + [0.3] * n + [3.0] * n + [1.0] * len(self.actions)
        return low, high, names, scale

    # ---- the task's part (overridden) -----------------------------------
    def _task_outputs(self) -> tuple[str, ...]:
        """More outputs read at the end of each step."""
        return ()

    def _task_layout(self):
        raise NotImplementedError

    def _task_reset(self, pose) -> None:
        raise NotImplementedError

    def _task_step(self, pose, energy: float):
        """(task observations, reward, terminated, info) after a step."""
        raise NotImplementedError

    def _task_observation(self, pose) -> list[float]:
        raise NotImplementedError

    # ---- actions --------------------------------------------------------
    def action_of(self, values: Mapping[str, float]) -> np.ndarray:
        """The action (in [-1, 1], clipped) that commands these input values
        (by name, in their units); inputs not named keep the current command."""
        phys = np.array(self._command, dtype=np.float64)
        for name, value in values.items():
            phys[self.actions.index(name)] = value
        a = (phys - self._centre) / self._half
        return np.clip(a, -1.0, 1.0).astype(np.float32)

    def inputs_of(self, action) -> dict[str, float]:
        """The input values (by name, in their units) an action commands:
        ``((1 - a) low + (1 + a) high) / 2``, exactly ``low`` at -1 and
        ``high`` at 1."""
        return dict(zip(self.actions, self._scaled(self._check_action(action).tolist())))

    def _scaled(self, a: list[float]) -> list[float]:
        return [0.5 * ((1.0 - x) * lo + (1.0 + x) * hi) for x, lo, hi in zip(a, self._lo, self._hi)]

    def _check_action(self, action) -> np.ndarray:
        return check_action(action, self.actions)

    # ---- the Gymnasium API ----------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._require_open()
        if options:
            unknown = set(options) - {"start"}
            if unknown:
                raise ValueError(f"options: unknown keys {sorted(unknown)}; known: ['start']")
        k = 0
        if options and "start" in options:
            k = int(options["start"])
            if not 0 <= k < len(self._states):
                raise ValueError(f"options: start = {k} is not a saved state 0 .. "
                                 f"{len(self._states) - 1}")
        elif self.random_start:
            # uniform over the saved states (random() is cheaper than integers())
            k = min(int(self.np_random.random() * len(self._states)), len(self._states) - 1)
        t0, state = self._states[k]
        self._slave.setFMUstate(state)
        self._start_index = k
        self._t0 = t0
        self._n = 0  # substeps since the episode's start
        self._steps = 0
        self._energy = 0.0
        val = self._act_val
        self._get_real(self._component, self._act_vr, len(val), val)
        self._command = val[:]
        self._last = [(u - 0.5 * (lo + hi)) / (0.5 * (hi - lo))
                      for u, lo, hi in zip(self._command, self._lo, self._hi)]
        pose = self._read()
        self._get_real(self._component, self._smp_vr, 3, self._smp_val)
        self._speed_mean = self._smp_val[1]
        self._r_mean = self._smp_val[2]
        self._trail = [(pose[0], pose[1])]
        self._task_reset(pose)
        self._episode = True
        self._done = False
        obs = self._observation(pose)
        if self._renderer is not None:
            self._renderer.reset()
        if self.render_mode == "human":
            self.render()
        return obs, self._info()

    def step(self, action):
        if not self._episode:
            self._require_open()
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        if self._done:
            raise gymnasium.error.ResetNeeded(
                "the episode has ended (terminated or truncated): call reset()")
        a = self._check_action(action).tolist()
        u = self._scaled(a)
        val = self._act_val
        for i, x in enumerate(u):
            val[i] = x
        self._set_real(self._component, self._act_vr, len(val), val)
        self._command = u
        self._last = a
        h, c = self.substep, self._component
        do_step, get_real = self._do_step, self._get_real
        svr, sval = self._smp_vr, self._smp_val
        t0, n = self._t0, self._n
        energy = speed = r = 0.0
        try:
            for j in range(1, self.n_sub + 1):
                do_step(c, t0 + (n + j - 1) * h, h, fmi2False)
                get_real(c, svr, 3, sval)
                p = sval[0]
                if p > 0.0:
                    energy += p
                speed += sval[1]
                r += sval[2]
        except Exception as e:
            # fmi2Discard keeps the last good state; either way this episode
            # cannot go on, and reset() restores a saved state.
            self._done = True
            raise RuntimeError(
                f"fish.fmu refused a step at t = {t0 + (n + j - 1) * h:g} s with inputs "
                f"{self.inputs_of(a)}: {e}; call reset()") from e
        self._n = n + self.n_sub
        self._steps += 1
        energy *= h
        self._energy += energy
        self._speed_mean = speed / self.n_sub
        self._r_mean = r / self.n_sub
        pose = self._read()
        self._trail.append((pose[0], pose[1]))
        reward, terminated, info = self._task_step(pose, energy)
        reward -= self.energy_weight * energy
        truncated = self._steps >= self.max_steps and not terminated
        self._done = terminated or truncated
        obs = self._observation(pose)
        info["time"] = self._n * self.substep
        info["energy"] = energy
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def _read(self) -> list[float]:
        """The observed outputs now: x, y, yaw, joints, rates, the task's."""
        val = self._obs_val
        self._get_real(self._component, self._obs_vr, len(val), val)
        return val[:]

    def _observation(self, pose) -> np.ndarray:
        n = len(self.joints)
        vals = self._task_observation(pose)
        vals.append(self._speed_mean)
        vals.append(self._r_mean)
        vals.extend(pose[3: 3 + 2 * n])
        vals.extend(self._last)
        obs = np.array(vals, dtype=np.float32)
        return np.minimum(np.maximum(obs, self._obs_low, out=obs), self._obs_high, out=obs)

    def _info(self) -> dict:
        return {"time": self._n * self.substep, "episode_energy": self._energy}

    @property
    def episode_energy(self) -> float:
        """Joules of electrical energy drawn since the episode's start."""
        return self._energy

    # ---- episodes as data -----------------------------------------------
    @property
    def time(self) -> float:
        """Seconds since the episode's start."""
        return self._n * self.substep

    @property
    def start_states(self) -> int:
        """How many saved states a reset chooses from."""
        return len(self._states)

    def serialized_start_state(self, k: int = 0) -> bytes:
        """The saved start state ``k`` as fmi2SerializeFMUstate writes it
        (the same bytes in every process)."""
        return self._slave.serializeFMUstate(self._states[k][1])

    def pose(self) -> dict[str, float]:
        """The head's pose and the joint angles now (for drawing)."""
        names = ["x", "y", "roll", "pitch", "yaw"] + list(self.joints)
        return dict(zip(names, self._fish.get(names).tolist()))

    # ---- rendering ------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn("render() without a render_mode: pass render_mode="
                                  "'rgb_array' or 'human' to the constructor")
            return None
        if not self._episode:
            raise gymnasium.error.ResetNeeded("call reset() before render()")
        if self._renderer is None:
            from .render import Renderer

            self._renderer = Renderer(self, human=self.render_mode == "human")
        frame = self._renderer.draw()
        return frame if self.render_mode == "rgb_array" else None

    def _scene(self) -> dict:
        """What the renderer draws besides the fish (overridden)."""
        return {}

    # ---- lifetime -------------------------------------------------------
    def _require_open(self):
        if self._closed:
            raise gymnasium.error.ClosedEnvironmentError("the environment is closed")

    def close(self):
        if self._closed:
            return
        self._closed = True
        self._episode = False
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        fish = self._fish
        if fish is not None:
            try:
                for _, state in self._states:
                    fish.slave.freeFMUstate(state)
            finally:
                self._states = []
                fish.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass


def check_action(action, names: Sequence[str]) -> np.ndarray:
    """``action`` as a float64 array if it is in Box(-1, 1, (len(names),)),
    ordered as ``names``; else :class:`InvalidAction` saying what is wrong
    (the shape, a NaN, a value outside [-1, 1]) and naming the inputs."""
    n = len(names)
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidAction(
            f"action {action!r} is not an array of numbers; expected shape "
            f"({n},) ({', '.join(names)}) in [-1, 1]") from None
    if a.shape != (n,):
        raise InvalidAction(
            f"action of shape {a.shape}: expected shape ({n},) ({', '.join(names)}) in [-1, 1]")
    # One comparison each way catches NaN too (a NaN minimum fails it).
    if not (a.min() >= -1.0 and a.max() <= 1.0):
        bad = [f"{name} = {v!r}" for name, v in zip(names, a.tolist()) if not -1.0 <= v <= 1.0]
        what = "not a number" if np.isnan(a).any() else "outside [-1, 1]"
        raise InvalidAction(
            f"action {a.tolist()} has {', '.join(bad)}: {what} (the action space is "
            f"Box(-1, 1, ({n},)), ordered {', '.join(names)})")
    return a


def _vrs(fish: FishFMU, names) -> ctypes.Array:
    refs = [fish.vr(n) for n in names]
    return (ctypes.c_uint * len(refs))(*refs)


def _positive(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} is not a number") from None
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return v


__all__ = ["FishEnv", "InvalidAction", "ACTION_INPUTS", "check_action"]
