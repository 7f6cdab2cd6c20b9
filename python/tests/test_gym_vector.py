"""fishtools.gym.vector: the batched vector environment.

Its results against Gymnasium's SyncVectorEnv over the same environments,
bit for bit (observations, rewards, flags, infos with their masks and
dtypes) in each autoreset mode, with blocks of unequal size in two
processes; its registration as the ids' vector entry point; bad actions,
a failing environment and a dead worker; call, get_attr, set_attr and
render.
"""

import os
import signal

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import fishtools.gym as fg
from fishtools.gym import InvalidAction
from fishtools.gym.vector import FishVectorEnv
from fishtools.gym.waypoint import FishWaypointEnv

#: Short episodes that end in both ways: a target 0.5 to 1 body length
#: ahead or aside is reached within a few seconds by some seeds' random
#: actions (termination), the others stop at the 2 s limit (truncation).
SHORT = {"time_limit": 2.0, "targets": 1, "target_distance": (0.5, 1.0), "radius": 0.4}


def make_pair(fmu_path, n, mode, processes=2, **kwargs):
    kw = {"fmu": str(fmu_path), **SHORT, **kwargs}
    batched = gymnasium.make_vec("FishWaypoint-v0", num_envs=n, processes=processes,
                                 autoreset_mode=mode, **kw)
    sync = gymnasium.make_vec("FishWaypoint-v0", num_envs=n, vectorization_mode="sync",
                              vector_kwargs={"autoreset_mode": mode}, **kw)
    return batched, sync


def assert_same(a, b, where=""):
    """Equal bit for bit, with the same types, dtypes and shapes; dicts
    key by key (Gymnasium's infos and their masks)."""
    if isinstance(a, (tuple, list)):
        assert type(a) is type(b) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, dict):
        assert isinstance(b, dict) and sorted(a) == sorted(b), f"{where}: {sorted(a)} {sorted(b)}"
        for k in a:
            assert_same(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, np.ndarray) and a.dtype == object:
        assert isinstance(b, np.ndarray) and b.dtype == object and a.shape == b.shape, where
        for i, (x, y) in enumerate(zip(a, b)):
            if x is None or y is None:
                assert x is None and y is None, f"{where}[{i}]"
            else:
                assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray), where
        assert a.dtype == b.dtype and a.shape == b.shape, f"{where}: {a.dtype}{a.shape} " \
                                                          f"{b.dtype}{b.shape}"
        assert a.tobytes() == b.tobytes(), f"{where}: {a} != {b}"
    else:
        assert type(a) is type(b) and a == b, f"{where}: {a!r} != {b!r}"


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP,
                                  AutoresetMode.DISABLED])
def test_batched_equals_sync_vector_env_bit_for_bit(fmu_path, mode):
    # 5 environments in blocks of 3 (here) and 2 (a worker): episodes of
    # at most 20 steps, 45 steps, so every environment ends at least twice.
    n, steps = 5, 45
    batched, sync = make_pair(fmu_path, n, mode)
    assert batched.blocks == [(0, 3), (3, 5)]
    rng = np.random.default_rng(5)
    out_b, out_s = batched.reset(seed=70), sync.reset(seed=70)
    assert_same(out_b, out_s, "reset")
    ended = {"terminated": 0, "truncated": 0, "final_obs": 0}
    for k in range(steps):
        a = rng.uniform(-1, 1, size=(n, 2)).astype(np.float32)
        a[:, 0] = 1.0  # full tail-beat frequency, so that targets are reached
        if mode == AutoresetMode.DISABLED and k and (out_b[2] | out_b[3]).any():
            mask = out_b[2] | out_b[3]
            out_b = batched.reset(options={"reset_mask": mask})
            out_s = sync.reset(options={"reset_mask": mask.copy()})
            assert_same(out_b, out_s, f"reset_mask before step {k}")
        out_b, out_s = batched.step(a), sync.step(a)
        assert_same(out_b, out_s, f"step {k}")
        ended["terminated"] += int(out_b[2].sum())
        ended["truncated"] += int(out_b[3].sum())
        ended["final_obs"] += int(out_b[4].get("_final_obs", np.zeros(n, bool)).sum())
    batched.close()
    sync.close()
    # both ways of ending were exercised
    assert ended["terminated"] >= 1 and ended["truncated"] >= 1, ended
    # same step: each ended episode's last observation is in the infos
    if mode == AutoresetMode.SAME_STEP:
        assert ended["final_obs"] == ended["terminated"] + ended["truncated"], ended


def test_spawned_workers_give_the_same_results(fmu_path):
    # a fresh interpreter per worker (the default start method on macOS and
    # Windows, and on Linux from Python 3.14): the shared arrays and the
    # registration reach it too
    batched = FishVectorEnv(3, env_id="FishWaypoint-v0", processes=2, context="spawn",
                            fmu=str(fmu_path))
    sync = gymnasium.make_vec("FishWaypoint-v0", num_envs=3, vectorization_mode="sync",
                              fmu=str(fmu_path))
    assert_same(batched.reset(seed=9), sync.reset(seed=9), "reset")
    for k, a in enumerate(np.random.default_rng(2).uniform(-1, 1, (6, 3, 2))):
        assert_same(batched.step(a), sync.step(a), f"step {k}")
    batched.close()
    sync.close()


def test_make_vec_gives_the_batched_env_and_sync_async_stay_gymnasiums(fmu_path):
    for env_id in fg.ENVIRONMENTS:
        assert gymnasium.spec(env_id).vector_entry_point == fg.VECTOR_ENVIRONMENTS[env_id]
    envs = gymnasium.make_vec("FishHeading-v0", num_envs=3, fmu=str(fmu_path))
    try:
        assert isinstance(envs.unwrapped, FishVectorEnv)
        assert envs.unwrapped.num_processes == min(3, len(os.sched_getaffinity(0)))
        assert envs.observation_space.shape == (3, *envs.single_observation_space.shape)
        assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
        obs, infos = envs.reset(seed=1)
        assert obs.shape == (3, envs.single_observation_space.shape[0]) and obs.dtype == np.float32
        assert envs.observation_space.contains(obs)
    finally:
        envs.close()
    sync = gymnasium.make_vec("FishHeading-v0", num_envs=2, vectorization_mode="sync",
                              fmu=str(fmu_path))
    assert isinstance(sync, gymnasium.vector.SyncVectorEnv)
    sync.close()


def test_bad_actions_are_refused_before_any_environment_steps(fmu_path):
    envs = FishVectorEnv(4, env_id="FishWaypoint-v0", processes=2, fmu=str(fmu_path))
    envs.reset(seed=3)
    before = envs.get_attr("time")
    good = np.zeros((4, 2), dtype=np.float32)
    cases = [
        (np.zeros((3, 2)), "shape (3, 2)"),
        (np.zeros(8), "shape (8,)"),
        ("fast", "not an array of numbers"),
        (np.where(np.arange(8).reshape(4, 2) == 5, np.nan, 0.0), "actions[2] (environment 2)"),
        (np.where(np.arange(8).reshape(4, 2) == 6, 1.5, 0.0), "tbf = 1.5: outside [-1, 1]"),
    ]
    for bad, says in cases:
        with pytest.raises(InvalidAction, match=None) as e:
            envs.step(bad)
        assert says in str(e.value), str(e.value)
        assert envs.get_attr("time") == before  # nothing stepped
    obs, *_ = envs.step(good)  # still usable
    assert envs.get_attr("time") == tuple(t + 0.1 for t in before)
    assert np.isfinite(obs).all()
    envs.close()
    with pytest.raises(gymnasium.error.ClosedEnvironmentError):
        envs.step(good)


def test_step_before_reset_and_disabled_autoreset_say_what_to_do(fmu_path):
    envs = FishVectorEnv(2, env_id="FishWaypoint-v0", processes=2, fmu=str(fmu_path),
                         autoreset_mode="Disabled", time_limit=0.2)
    with pytest.raises(gymnasium.error.ResetNeeded, match="reset"):
        envs.step(np.zeros((2, 2)))
    envs.reset(seed=0)
    envs.step(np.zeros((2, 2)))
    _, _, _, truncated, _ = envs.step(np.zeros((2, 2)))
    assert truncated.all()
    with pytest.raises(gymnasium.error.ResetNeeded, match=r"environments \[0, 1\].*reset_mask"):
        envs.step(np.zeros((2, 2)))
    envs.reset(options={"reset_mask": np.array([True, True])})
    envs.step(np.zeros((2, 2)))
    envs.close()


def test_call_get_attr_set_attr_and_render(fmu_path):
    envs = FishVectorEnv(3, env_id="FishWaypoint-v0", processes=2, fmu=str(fmu_path),
                         render_mode="rgb_array")
    envs.reset(seed=[4, 5, 6])
    assert envs.get_attr("start_states") == (11, 11, 11)
    envs.set_attr("energy_weight", [0.0, 0.5, 1.0])
    assert envs.get_attr("energy_weight") == (0.0, 0.5, 1.0)
    envs.set_attr("energy_weight", 0.25)
    assert envs.get_attr("energy_weight") == (0.25,) * 3
    frames = envs.render()
    assert len(frames) == 3 and all(f.shape == (360, 480, 3) and f.dtype == np.uint8
                                    for f in frames)
    assert envs.call("action_of", {"tbf": 0.2})[2].shape == (2,)
    with pytest.raises(ValueError, match="set_attr: 2 values for num_envs = 3"):
        envs.set_attr("energy_weight", [1.0, 2.0])
    with pytest.raises(AttributeError, match="environment 0 of 3"):
        envs.get_attr("no_such_attribute")
    envs.step(np.zeros((3, 2)))  # the pipes are still in step
    envs.close()


def test_bad_arguments_are_named(fmu_path):
    with pytest.raises(ValueError, match="processes = 3: must be an integer from 1 to "
                                         "num_envs = 2"):
        FishVectorEnv(2, env_id="FishWaypoint-v0", processes=3)
    with pytest.raises(ValueError, match="env_id"):
        FishVectorEnv(2)
    # an environment's own argument error, from a worker's block too
    with pytest.raises(ValueError, match=r"environment 0 of 2: .*no variable 'no_such'"):
        FishVectorEnv(2, env_id="FishWaypoint-v0", processes=2, fmu=str(fmu_path),
                      parameters={"no_such": 1.0})


class _FailingWaypointEnv(FishWaypointEnv):
    """Raises as the FMU's refusal does (RuntimeError) at its third step of
    each episode when ``fail`` is set."""

    fail = False

    def step(self, action):
        if self.fail and self._steps == 2:
            self._done = True
            raise RuntimeError("fish.fmu refused a step (test)")
        return super().step(action)


@pytest.fixture
def failing_id():
    env_id = "FishFailingTest-v0"
    gymnasium.register(id=env_id, entry_point=_FailingWaypointEnv)
    yield env_id
    del gymnasium.registry[env_id]


def test_a_failing_environment_ends_its_episode_and_the_rest_go_on(fmu_path, failing_id):
    # fork: the worker has the test's registration
    envs = FishVectorEnv(4, env_id=failing_id, processes=2, context="fork", fmu=str(fmu_path))
    envs.reset(seed=0)
    envs.set_attr("fail", [False, False, False, True])  # environment 3, in the worker
    a = np.zeros((4, 2))
    envs.step(a)
    envs.step(a)
    with pytest.raises(RuntimeError, match=r"environment 3 of 4: fish.fmu refused a step "
                                           r"\(test\) \(its episode has ended"):
        envs.step(a)
    assert envs.get_attr("time") == (0.3, 0.3, 0.3, 0.2)
    envs.set_attr("fail", False)
    obs, rewards, terminated, truncated, infos = envs.step(a)  # 3 resets (next-step mode)
    assert envs.get_attr("time") == (0.4, 0.4, 0.4, 0.0)
    assert rewards[3] == 0.0 and not terminated[3] and not truncated[3]
    envs.close()


def test_a_dead_worker_closes_the_vector_env_with_an_error(fmu_path):
    envs = FishVectorEnv(2, env_id="FishWaypoint-v0", processes=2, fmu=str(fmu_path))
    envs.reset(seed=0)
    os.kill(envs.workers[0].pid, signal.SIGKILL)
    envs.workers[0].join()
    with pytest.raises(RuntimeError, match="the worker of environments 1 to 1 exited"):
        envs.step(np.zeros((2, 2)))
    assert envs.workers == [] and envs.closed
    with pytest.raises(gymnasium.error.ClosedEnvironmentError):
        envs.step(np.zeros((2, 2)))
    envs.close()


def test_an_interrupted_step_closes_the_vector_env_rather_than_desynchronise(fmu_path,
                                                                             monkeypatch):
    envs = FishVectorEnv(2, env_id="FishWaypoint-v0", processes=2, fmu=str(fmu_path))
    envs.reset(seed=0)
    worker = envs.workers[0]

    def interrupted(self):
        raise KeyboardInterrupt

    # Ctrl-C while this process steps its block, the worker's reply unread
    monkeypatch.setattr(type(envs._local), "step", interrupted)
    with pytest.raises(KeyboardInterrupt):
        envs.step(np.zeros((2, 2)))
    assert envs.closed and not worker.is_alive()
    with pytest.raises(gymnasium.error.ClosedEnvironmentError):
        envs.step(np.zeros((2, 2)))
