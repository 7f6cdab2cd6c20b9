"""A batched vector environment: N fish environments split into blocks, one
block per process, each process stepping its whole block per message.

Gymnasium's :class:`~gymnasium.vector.AsyncVectorEnv` runs one environment
per process, so every environment step pays a round trip through a pipe
and the parent's merging of its results, while the parent's core waits;
for an environment step of about 0.3 ms that fixed cost is as large as the
work it distributes (BENCHMARKS.md, "The Gymnasium environment").
:class:`FishVectorEnv` splits the environments into contiguous blocks, one
per process: this process steps the first block itself while each worker
steps one of the others, all in parallel. Per step a worker gets one
message and sends one reply; the actions, observations, rewards and flags
go through shared memory, and only the infos through the pipe. The
environments of a process share one extracted archive, so one loaded copy
of the FMU's code, each with its own FMU instance.

Its results are those of :class:`~gymnasium.vector.SyncVectorEnv` over the
same environments, bit for bit: the same observations, rewards, flags and
infos (each key with its ``_key`` mask), the same autoreset modes (next
step, the default; same step; disabled), the same seeding (``seed=s``
seeds environment i with s + i) and ``reset_mask``. Each environment is
made with :func:`gymnasium.make`.

>>> import gymnasium, fishtools.gym                              # doctest: +SKIP
>>> envs = gymnasium.make_vec("FishWaypoint-v0", num_envs=16)    # 8 here, 8 in a worker
>>> obs, infos = envs.reset(seed=0)                              # obs.shape == (16, 11)

What it does with bad input: actions of the wrong shape, NaN or outside
[-1, 1] raise :class:`~fishtools.gym.core.InvalidAction` naming the
environment and the input, before any environment steps. If an
environment raises while stepping (the FMU refused a step), the others
have stepped, that environment's episode has ended (the next step resets
it, as after termination; with the autoreset mode disabled, reset it with
``reset_mask``), and ``step`` raises the error naming the environment; the
vector environment goes on. A worker that exits closes the vector
environment with an error naming its environments, and so does an
interruption (Ctrl-C) in the middle of a step, since the replies it
left unread would put the pipes out of step.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import shutil
import time
import traceback
from collections.abc import Sequence
from typing import Any

import gymnasium
import numpy as np
from fmpy import extract
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..fmu import resolve_fmu
from .core import InvalidAction, check_action


class FishVectorEnv(VectorEnv):
    """``num_envs`` environments of ``env_id`` stepped by ``processes``
    processes.

    Arguments besides those of the environment (which go to
    :func:`gymnasium.make` of each, e.g. ``fmu``, ``control_period``,
    ``parameters``):

    - ``processes``: the processes that step environments, this one
      included (default: the CPUs this process may run on, at most
      ``num_envs``). The environments are split into contiguous blocks as
      even as possible, the first one stepped here, each other one by a
      worker process; ``processes=1`` steps them all here;
    - ``autoreset_mode``: as :class:`~gymnasium.vector.SyncVectorEnv`'s
      (default next step);
    - ``context``: the :mod:`multiprocessing` start method of the workers
      (default the platform's);
    - ``spin``: seconds a process polls its pipe before it sleeps on it
      (default 0.005; 0 sleeps at once). Polling keeps the wake-ups off the
      step's critical path; set 0 when the processes outnumber the cores.

    ``gymnasium.make_vec(env_id, num_envs=N)`` makes one for the fish's
    registered ids (their vector entry point); ``vectorization_mode="sync"``
    or ``"async"`` still give Gymnasium's own.
    """

    #: The registered id of the environments (subclasses set it).
    env_id: str | None = None

    def __init__(self, num_envs: int = 2, *, env_id: str | None = None,
                 processes: int | None = None,
                 autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
                 context: str | None = None, spin: float = 0.005, **env_kwargs):
        self._conns: list = []
        self.workers: list = []
        self._local = None
        env_id = env_id or self.env_id
        if env_id is None:
            raise ValueError("env_id: name a registered environment, e.g. 'FishWaypoint-v0'")
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError(f"num_envs = {num_envs!r}: must be an integer >= 1")
        if processes is None:
            processes = min(num_envs, _cpus())
        if not (isinstance(processes, int) and 1 <= processes <= num_envs):
            raise ValueError(f"processes = {processes!r}: must be an integer from 1 to "
                             f"num_envs = {num_envs}")
        if not (isinstance(spin, (int, float)) and 0 <= spin < 1):
            raise ValueError(f"spin = {spin!r}: seconds from 0 to 1")
        self._spin = float(spin)
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        self.env_id = env_id
        self.num_envs = num_envs
        self.num_processes = processes
        base, extra = divmod(num_envs, processes)
        sizes = [base + (1 if b < extra else 0) for b in range(processes)]
        #: (first, end) of each block of environments; block 0 is stepped here.
        self.blocks = [(sum(sizes[:b]), sum(sizes[:b + 1])) for b in range(processes)]

        try:
            # This block first: its spaces size the shared arrays.
            try:
                local = _Block(env_id, sizes[0], env_kwargs)
            except _BlockError as e:
                self._raise_first([(0, e)])
            self._local = local
            first = local.describe()
            self.single_observation_space = first["observation_space"]
            self.single_action_space = first["action_space"]
            self.action_names = first["actions"]
            self.render_mode = first["render_mode"]
            self.metadata = {**first["metadata"], "autoreset_mode": self.autoreset_mode}
            layout = _Layout(num_envs, self.single_observation_space, len(self.action_names))
            ctx = multiprocessing.get_context(context)
            self._raws = layout.allocate(ctx)
            self._arrays = layout.views(self._raws)
            local.attach(self._arrays, *self.blocks[0], self.autoreset_mode)
            for b, (lo, hi) in enumerate(self.blocks[1:], start=1):
                parent, child = ctx.Pipe()
                p = ctx.Process(target=_worker, name=f"FishVectorEnv-{b}", daemon=True,
                                args=(child, env_id, lo, hi, env_kwargs, self.autoreset_mode,
                                      layout, self._raws, self._spin))
                p.start()
                child.close()
                self._conns.append(parent)
                self.workers.append(p)
            described = [self._receive(b) for b in range(1, processes)]
            self._raise_first([(b, r) for b, r in enumerate(described, start=1)
                               if isinstance(r, _BlockError)])
        except BaseException:
            self._shut_down()
            raise
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._autoreset = np.zeros(num_envs, dtype=np.bool_)
        self._reset_once = False

    # ---- the VectorEnv API ----------------------------------------------
    def reset(self, *, seed: int | Sequence[int | None] | None = None,
              options: dict[str, Any] | None = None):
        """Resets the environments (those of ``options["reset_mask"]``),
        environment i with ``seed[i]`` (``seed + i`` for an int)."""
        self._require_open()
        n = self.num_envs
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed: a list of {len(seeds)} seeds for num_envs = {n}")
        options = dict(options) if options else {}
        mask = options.pop("reset_mask", None)
        if mask is not None:
            _check_mask(mask, n)
            if not self._reset_once and not mask.all():
                raise gymnasium.error.ResetNeeded(
                    "reset_mask: the first reset() must reset every environment")
        infos = self._run("reset", [
            (seeds[lo:hi], options or None, None if mask is None else mask[lo:hi])
            for lo, hi in self.blocks])
        infos[1:] = [_decode(r) for r in infos[1:]]
        if mask is None:
            self._autoreset[:] = False
        else:
            self._autoreset[mask] = False
        self._reset_once = True
        return self._arrays["obs"].copy(), self._merge_infos(infos)

    def step(self, actions):
        """Steps every environment with its row of ``actions`` (the
        autoreset mode decides what an ended episode's next step does)."""
        self._require_open()
        if not self._reset_once:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        a = self._check_actions(actions)
        if self.autoreset_mode == AutoresetMode.DISABLED and self._autoreset.any():
            ended = np.flatnonzero(self._autoreset).tolist()
            raise gymnasium.error.ResetNeeded(
                f"environments {ended} have ended their episodes and the autoreset mode is "
                "disabled: reset them with reset(options={'reset_mask': ...})")
        arrays = self._arrays
        arrays["actions"][:] = a
        replies = self._run("step", [()] * self.num_processes)
        replies[1:] = [(_decode(r[0]), r[1]) for r in replies[1:]]
        failed = [(lo + i, exc) for (lo, _), r in zip(self.blocks, replies) for i, exc in r[1]]
        terminations = arrays["terminations"].copy()
        truncations = arrays["truncations"].copy()
        np.logical_or(terminations, truncations, out=self._autoreset)
        for i, _ in failed:
            self._autoreset[i] = True
        if failed:
            i, exc = failed[0]
            raise _with_context(exc, f"environment {i} of {self.num_envs}: {exc} (its episode "
                                     "has ended; the next step() resets it)")
        return (arrays["obs"].copy(), arrays["rewards"].copy(), terminations, truncations,
                self._merge_infos([r[0] for r in replies]))

    def render(self):
        """The frames of the environments, in order (their ``render()``)."""
        return self.call("render")

    def call(self, name: str, *args, **kwargs) -> tuple:
        """``name(*args, **kwargs)`` of each environment (or its attribute
        ``name`` if that is not callable), in order."""
        self._require_open()
        replies = self._run("call", [(name, args, kwargs)] * self.num_processes)
        return tuple(x for r in replies for x in r)

    def get_attr(self, name: str) -> tuple:
        """The attribute ``name`` of each environment, in order."""
        return self.call(name)

    def set_attr(self, name: str, values) -> None:
        """Sets the attribute ``name`` of each environment: to ``values[i]``
        for a list or tuple of ``num_envs``, else to ``values``."""
        self._require_open()
        if not isinstance(values, (list, tuple)):
            values = [values] * self.num_envs
        if len(values) != self.num_envs:
            raise ValueError(f"set_attr: {len(values)} values for num_envs = {self.num_envs}")
        self._run("set_attr", [(name, list(values[lo:hi])) for lo, hi in self.blocks])

    def close_extras(self, **kwargs) -> None:
        self._shut_down()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    # ---- the parent's side ----------------------------------------------
    def _run(self, command: str, args: list[tuple]) -> list:
        """``command`` on every block with its arguments: sent to the
        workers, run here on block 0, then the workers' replies; every reply
        is read before an error is raised, so the pipes stay in step. An
        interruption before they are all read (Ctrl-C) closes the vector
        environment."""
        for b, (conn, a) in enumerate(zip(self._conns, args[1:]), start=1):
            try:
                conn.send_bytes(pickle.dumps((command, a), pickle.HIGHEST_PROTOCOL))
            except OSError as e:
                self._worker_exited(b, e)
        try:
            try:
                here = getattr(self._local, command)(*args[0])
            except _BlockError as e:
                here = e
            replies = [here] + [self._receive(b) for b in range(1, self.num_processes)]
        except BaseException:
            # interrupted (or a worker gone) with replies unread: the pipes
            # are out of step, so nothing more can be asked of them
            self._shut_down()
            self.closed = True
            raise
        self._raise_first([(b, r) for b, r in enumerate(replies) if isinstance(r, _BlockError)])
        return replies

    def _raise_first(self, errors: list) -> None:
        if not errors:
            return
        b, e = errors[0]
        i = self.blocks[b][0] + e.index
        raise _with_context(e.error, f"environment {i} of {self.num_envs}: {e.error}")

    def _receive(self, b: int):
        """Block ``b``'s reply (a :class:`_BlockError` for an error)."""
        try:
            conn = self._conns[b - 1]
            _spin_until_readable(conn, self._spin)
            kind, payload = pickle.loads(conn.recv_bytes())
        except (EOFError, OSError) as e:
            self._worker_exited(b, e)
        return payload if kind == "ok" else _BlockError(*payload)

    def _worker_exited(self, b: int, e: BaseException):
        lo, hi = self.blocks[b]
        self._shut_down()
        self.closed = True
        raise RuntimeError(f"FishVectorEnv: the worker of environments {lo} to {hi - 1} "
                           f"exited ({e!r}); the vector environment is closed") from None

    def _check_actions(self, actions) -> np.ndarray:
        n = self.num_envs
        names = self.action_names
        try:
            a = np.asarray(actions)
        except (TypeError, ValueError):
            a = None
        if a is None or a.dtype.kind not in "fiu":
            raise InvalidAction(f"actions {actions!r} are not an array of numbers; expected "
                                f"shape ({n}, {len(names)}) ({', '.join(names)}) in [-1, 1]")
        if a.shape != (n, len(names)):
            raise InvalidAction(f"actions of shape {a.shape}: expected shape ({n}, {len(names)}), "
                                f"a row per environment ({', '.join(names)}) in [-1, 1]")
        if not (a.min() >= -1.0 and a.max() <= 1.0):
            for i, row in enumerate(a):
                try:
                    check_action(row, names)
                except InvalidAction as e:
                    raise InvalidAction(f"actions[{i}] (environment {i}): {e}") from None
        return a

    def _merge_infos(self, parts: list[dict]) -> dict:
        """The blocks' infos (each batched as Gymnasium batches them) as one
        of ``num_envs``."""
        if len(parts) == 1:
            return parts[0]
        out = {}
        for (lo, hi), part in zip(self.blocks, parts):
            _place(out, part, lo, hi, self.num_envs)
        return out

    def _require_open(self):
        if self.closed:
            raise gymnasium.error.ClosedEnvironmentError("the vector environment is closed")

    def _shut_down(self):
        for conn in self._conns:
            try:
                conn.send_bytes(pickle.dumps(("close", ())))
            except (OSError, ValueError):
                pass
        for p in self.workers:
            p.join(timeout=10)
            if p.is_alive():
                p.terminate()
                p.join()
        for conn in self._conns:
            conn.close()
        self._conns = []
        self.workers = []
        if self._local is not None:
            self._local.close()
            self._local = None


class FishWaypointVectorEnv(FishVectorEnv):
    """``FishWaypoint-v0`` batched over processes (its vector entry point)."""

    env_id = "FishWaypoint-v0"


class FishHeadingVectorEnv(FishVectorEnv):
    """``FishHeading-v0`` batched over processes (its vector entry point)."""

    env_id = "FishHeading-v0"


class _Layout:
    """The arrays every process reads and writes, in shared memory: the
    actions (float64: the environments take them as float64), the
    observations, the rewards, the terminations and the truncations."""

    def __init__(self, n: int, observation_space, n_actions: int):
        self.shapes = {
            "actions": ((n, n_actions), np.dtype(np.float64)),
            "obs": ((n, *observation_space.shape), np.dtype(observation_space.dtype)),
            "rewards": ((n,), np.dtype(np.float64)),
            "terminations": ((n,), np.dtype(np.bool_)),
            "truncations": ((n,), np.dtype(np.bool_)),
        }

    def allocate(self, ctx) -> dict:
        return {name: ctx.RawArray("b", max(1, int(np.prod(shape)) * dtype.itemsize))
                for name, (shape, dtype) in self.shapes.items()}

    def views(self, raws: dict) -> dict:
        return {name: np.frombuffer(raws[name], dtype=dtype,
                                    count=int(np.prod(shape))).reshape(shape)
                for name, (shape, dtype) in self.shapes.items()}


class _BlockError(Exception):
    """``error`` raised by environment ``index`` of a block."""

    def __init__(self, index: int, error: BaseException):
        super().__init__(index, error)
        self.index = index
        self.error = error


class _Block(VectorEnv):
    """A block of ``n`` environments stepped one after the other, with
    SyncVectorEnv's autoreset and its batching of infos
    (``VectorEnv._add_info``), reading its actions from and writing its
    results to its rows of the shared arrays; in a worker or the parent."""

    def __init__(self, env_id: str, n: int, env_kwargs: dict):
        self.num_envs = n
        self.envs = []
        self._unzip_dir = None
        kwargs = dict(env_kwargs)
        try:
            if kwargs.get("unzip_dir") is None:
                # one extracted archive, so one loaded copy of the FMU's code
                self._unzip_dir = extract(str(resolve_fmu(kwargs.get("fmu"))))
                kwargs["unzip_dir"] = self._unzip_dir
            for _ in range(n):
                self.envs.append(gymnasium.make(env_id, **kwargs))
        except Exception as e:
            index = len(self.envs)
            self.close()
            raise _BlockError(index, _portable(e)) from e

    def attach(self, arrays: dict, lo: int, hi: int, autoreset_mode: AutoresetMode) -> None:
        self.actions = arrays["actions"][lo:hi]
        self.obs = arrays["obs"][lo:hi]
        self.rewards = arrays["rewards"][lo:hi]
        self.terminations = arrays["terminations"][lo:hi]
        self.truncations = arrays["truncations"][lo:hi]
        self.autoreset = np.zeros(hi - lo, dtype=np.bool_)
        self.same_step = autoreset_mode == AutoresetMode.SAME_STEP
        self.next_step = autoreset_mode == AutoresetMode.NEXT_STEP

    def describe(self) -> dict:
        first = self.envs[0]
        return {"observation_space": first.observation_space,
                "action_space": first.action_space,
                "actions": tuple(first.unwrapped.actions),
                "render_mode": first.render_mode,
                "metadata": dict(first.metadata)}

    def step(self):
        """Steps the block; (infos, failed) with ``failed`` the (index,
        error) of the environments that raised."""
        infos: dict = {}
        failed = []
        actions, obs, rewards = self.actions, self.obs, self.rewards
        te_, tr_, autoreset = self.terminations, self.truncations, self.autoreset
        same_step, add = self.same_step, self._add_info
        for i, env in enumerate(self.envs):
            try:
                if autoreset[i]:
                    # an ended episode (or a failed step): reset
                    o, info = env.reset()
                    r, te, tr = 0.0, False, False
                else:
                    o, r, te, tr, info = env.step(actions[i])
                    if same_step and (te or tr):
                        infos = add(infos, {"final_obs": o, "final_info": info}, i)
                        o, info = env.reset()
            except Exception as e:
                failed.append((i, _portable(e)))
                te_[i] = tr_[i] = False
                rewards[i] = 0.0
                continue
            obs[i] = o
            rewards[i] = r
            te_[i] = te
            tr_[i] = tr
            infos = add(infos, info, i)
        if self.next_step:
            np.logical_or(te_, tr_, out=autoreset)
        else:
            autoreset[:] = False
        for i, _ in failed:
            autoreset[i] = True
        return infos, failed

    def reset(self, seeds, options, mask):
        infos: dict = {}
        for i, env in enumerate(self.envs):
            if mask is None or mask[i]:
                try:
                    self.obs[i], info = env.reset(seed=seeds[i], options=options)
                except Exception as e:
                    raise _BlockError(i, _portable(e)) from e
                infos = self._add_info(infos, info, i)
                self.autoreset[i] = False
                self.terminations[i] = self.truncations[i] = False
        return infos

    def call(self, name, args, kwargs) -> list:
        out = []
        for i, env in enumerate(self.envs):
            try:
                f = env.get_wrapper_attr(name)
                out.append(f(*args, **kwargs) if callable(f) else f)
            except Exception as e:
                raise _BlockError(i, _portable(e)) from e
        return out

    def set_attr(self, name, values) -> None:
        for i, (env, value) in enumerate(zip(self.envs, values)):
            try:
                env.set_wrapper_attr(name, value)
            except Exception as e:
                raise _BlockError(i, _portable(e)) from e

    def close(self, **kwargs) -> None:
        try:
            for env in self.envs:
                env.close()
        finally:
            self.envs = []
            if self._unzip_dir is not None:
                shutil.rmtree(self._unzip_dir, ignore_errors=True)
                self._unzip_dir = None


def _worker(conn, env_id: str, lo: int, hi: int, env_kwargs: dict,
            autoreset_mode: AutoresetMode, layout: _Layout, raws: dict, spin: float):
    """A worker's loop: makes its block of environments lo to hi, then runs
    the parent's commands on it until ``close`` or the pipe's end."""
    import fishtools.gym  # noqa: F401  (registers the ids in a spawned interpreter)

    def send(kind, payload):
        conn.send_bytes(pickle.dumps((kind, payload), pickle.HIGHEST_PROTOCOL))

    block = None
    try:
        try:
            block = _Block(env_id, hi - lo, env_kwargs)
            block.attach(layout.views(raws), lo, hi, autoreset_mode)
            send("ok", None)
        except _BlockError as e:
            send("error", (e.index, e.error))
            return
        while True:
            try:
                _spin_until_readable(conn, spin)
                command, args = pickle.loads(conn.recv_bytes())
            except (EOFError, OSError):
                return
            if command == "close":
                return
            try:
                result = getattr(block, command)(*args)
                if command == "step":
                    result = (_encode(result[0]), result[1])
                elif command == "reset":
                    result = _encode(result)
                send("ok", result)
            except _BlockError as e:
                send("error", (e.index, e.error))
    finally:
        if block is not None:
            block.close()
        conn.close()


def _spin_until_readable(conn, seconds: float) -> None:
    """Polls ``conn`` for up to ``seconds`` before the caller blocks on it.

    A process blocked on a pipe sleeps, and waking it takes tens of
    microseconds on a virtual machine, on the critical path of every step
    twice: the worker waking for its command, the parent for the reply.
    The other side's answer usually comes within a block's step (a few
    milliseconds), so polling that long costs a core that would wait idle
    anyway. BENCHMARKS.md has the rates with and without it."""
    if seconds <= 0 or conn.poll():
        return
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        if conn.poll():
            return


def _place(out: dict, part: dict, lo: int, hi: int, n: int) -> None:
    """Copies a block's batched infos into rows lo to hi of ``out``; a key
    first seen here gets the array Gymnasium would have made for it (zeros
    of its dtype, None for objects, False for a mask)."""
    for key, value in part.items():
        if isinstance(value, dict):
            _place(out.setdefault(key, {}), value, lo, hi, n)
            continue
        array = out.get(key)
        if array is None:
            if value.dtype == object:
                array = np.full(n, None, dtype=object)
            else:
                array = np.zeros((n, *value.shape[1:]), dtype=value.dtype)
            out[key] = array
        array[lo:hi] = value


def _encode(infos: dict) -> list:
    """A block's batched infos for the pipe: each numeric array as its
    dtype, shape and bytes (pickling those is several times cheaper than
    pickling arrays), nested dicts likewise, anything else as itself."""
    out = []
    for key, value in infos.items():
        if isinstance(value, dict):
            out.append((key, None, None, _encode(value)))
        elif value.dtype == object:
            out.append((key, None, (), value))
        else:
            out.append((key, value.dtype.str, value.shape, value.tobytes()))
    return out


def _decode(items: list) -> dict:
    """The inverse of :func:`_encode` (arrays read-only, as the merge
    copies them)."""
    out = {}
    for key, dtype, shape, data in items:
        if dtype is None:
            out[key] = _decode(data) if shape is None else data
        else:
            out[key] = np.frombuffer(data, dtype=dtype).reshape(shape)
    return out


def _check_mask(mask, n: int) -> None:
    if not isinstance(mask, np.ndarray):
        raise TypeError(f"options['reset_mask'] must be a numpy array, got {type(mask)}")
    if mask.shape != (n,):
        raise ValueError(f"options['reset_mask'] must have shape ({n},), got {mask.shape}")
    if mask.dtype != np.bool_:
        raise TypeError(f"options['reset_mask'] must have dtype bool, got {mask.dtype}")
    if not mask.any():
        raise ValueError("options['reset_mask'] must reset at least one environment")


def _portable(e: BaseException) -> BaseException:
    """The exception if it survives pickling, else a RuntimeError with its
    type and message."""
    try:
        pickle.loads(pickle.dumps(e))
        return e
    except Exception:
        text = "".join(traceback.format_exception_only(type(e), e)).strip()
        return RuntimeError(text)


def _with_context(exc: BaseException, message: str) -> BaseException:
    """An exception of the same type as ``exc`` (where its constructor takes
    a message) saying ``message``, caused by ``exc``."""
    try:
        new = type(exc)(message)
    except Exception:
        new = RuntimeError(message)
    new.__cause__ = exc
    return new


def _cpus() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


__all__ = ["FishVectorEnv", "FishWaypointVectorEnv", "FishHeadingVectorEnv"]
