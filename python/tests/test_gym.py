"""fishtools.gym: the Gymnasium environments over fish.fmu.

The API (gymnasium's own checker, with rendering), determinism (bit for
bit, across resets and processes), resets by FMU state and never by
instantiation, bad actions and arguments, the vector environments against
single ones, the environment's steps against the same FMU calls made
directly, the reward's accounting, and the autopilot as a policy.
"""

import math
import multiprocessing
import warnings

import gymnasium
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from gymnasium.utils.env_checker import check_env

import fishtools.gym as fg
from fishtools.fmu import FishFMU
from fishtools.gym.policies import AutopilotPolicy, MLPPolicy, run_episode

IDS = ["FishWaypoint-v0", "FishHeading-v0"]


def make(fmu_path, env_id="FishWaypoint-v0", **kwargs):
    return gymnasium.make(env_id, fmu=str(fmu_path), **kwargs)


def actions(n, seed=7, dim=2):
    return np.random.default_rng(seed).uniform(-1, 1, size=(n, dim)).astype(np.float32)


def rollout(env, seed, acts, **reset_kwargs):
    """Observations (reset's first), rewards and flags of ``acts`` after
    ``reset(seed=seed)``."""
    obs, _ = env.reset(seed=seed, **reset_kwargs)
    out, rewards = [obs], []
    for a in acts:
        obs, r, term, trunc, _ = env.step(a)
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rewards)


@pytest.fixture(scope="module")
def env(fmu_path):
    e = make(fmu_path).unwrapped
    yield e
    e.close()


# ---- the API --------------------------------------------------------------

def test_registered_on_import():
    for env_id, entry in fg.ENVIRONMENTS.items():
        assert gymnasium.spec(env_id).entry_point == entry


@pytest.mark.parametrize("env_id", IDS)
def test_check_env_passes_with_rendering(fmu_path, env_id):
    env = make(fmu_path, env_id, render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    # The checker also makes the "human" mode; where there is no display
    # that mode says so and draws nothing. No other warning is allowed.
    others = [str(w.message) for w in caught if "no display" not in str(w.message)]
    assert others == []
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_rgb_array_draws_the_fish_and_its_task(fmu_path, env_id):
    env = make(fmu_path, env_id, render_mode="rgb_array")
    env.reset(seed=3)
    first = env.render()
    assert first.shape == (360, 480, 3) and first.dtype == np.uint8
    for a in actions(20):
        env.step(a)
    frame = env.render()
    assert frame.shape == first.shape
    assert not np.array_equal(frame, first)  # the fish moved, the text changed

    def pixels(rgb):  # how many within 30 of a colour, of 255
        return np.sum(np.all(np.abs(frame.astype(int) - rgb) < 30, axis=-1))

    # The head (matplotlib's C1) and the fin (C3; the targets too), a few
    # pixels at the least: the fin is 5 cm in a view 4 body lengths wide.
    assert pixels((255, 127, 14)) > 100
    assert pixels((214, 39, 40)) > 8
    env.close()


def test_human_mode_without_a_display_warns_and_returns_none(fmu_path):
    from fishtools.gym.render import display_available

    if display_available():
        pytest.skip("a display is available here")
    env = make(fmu_path, render_mode="human")
    with pytest.warns(UserWarning, match="no display"):
        env.reset(seed=0)
    assert env.render() is None
    env.close()


def test_spaces_and_bounds_are_stated(env):
    assert env.action_space == gymnasium.spaces.Box(-1, 1, (2,), np.float32)
    space = env.observation_space
    assert space.dtype == np.float32 and np.all(np.isfinite(space.low))
    assert np.all(np.isfinite(space.high))
    assert len(env.observation_names) == space.shape[0] == 11
    obs, _ = env.reset(seed=0)
    assert obs.dtype == np.float32 and space.contains(obs)


def test_actions_map_onto_the_model_description_ranges(env, fmu_path):
    md = {v.name: v for v in read_model_description(str(fmu_path)).modelVariables}
    lo = {n: float(md[n].min) for n in env.actions}
    hi = {n: float(md[n].max) for n in env.actions}
    assert env.inputs_of([-1.0, -1.0]) == lo
    assert env.inputs_of([1.0, 1.0]) == hi
    mid = env.inputs_of([0.0, 0.0])
    assert mid == {n: 0.5 * (lo[n] + hi[n]) for n in env.actions}
    env.reset(seed=0)
    env.step(np.array([0.5, -0.25], dtype=np.float32))
    fish_vr = [md[n].valueReference for n in env.actions]
    assert env._slave.getReal(fish_vr) == list(env.inputs_of([0.5, -0.25]).values())


def test_action_ranges_narrow_and_wavelength_is_an_action(fmu_path):
    env = make(fmu_path, actions=("tbf", "tail_offset", "wavelength"),
               action_ranges={"tbf": (0.2, 2.2), "wavelength": (0.5, 1.5)}).unwrapped
    assert env.action_space.shape == (3,)
    assert env.inputs_of([-1, 1, 0]) == {"tbf": 0.2, "tail_offset": 0.8, "wavelength": 1.0}
    env.reset(seed=0)
    env.step(np.zeros(3, dtype=np.float32))
    env.close()


# ---- determinism ----------------------------------------------------------

def test_same_seed_and_actions_are_bit_identical_across_resets(env):
    acts = actions(40)
    o1, r1 = rollout(env, 11, acts)
    rollout(env, 12, actions(55, seed=8))  # another episode in between
    o2, r2 = rollout(env, 11, acts)
    assert o1.tobytes() == o2.tobytes()
    assert r1.tobytes() == r2.tobytes()
    # and another seed is another episode (targets, and the start state)
    o3, _ = rollout(env, 13, acts)
    assert o3.tobytes() != o1.tobytes()


def _episode_in_subprocess(fmu_path, seed, acts):
    env = gymnasium.make("FishWaypoint-v0", fmu=fmu_path).unwrapped
    obs, rewards = rollout(env, seed, acts)
    states = [env.serialized_start_state(k) for k in range(env.start_states)]
    env.close()
    return obs.tobytes(), rewards.tobytes(), states


def test_same_episode_bit_for_bit_in_another_process(env, fmu_path):
    acts = actions(30, seed=3)
    ctx = multiprocessing.get_context("spawn")  # a fresh interpreter
    with ctx.Pool(1) as pool:
        obs, rewards, states = pool.apply(_episode_in_subprocess, (str(fmu_path), 21, acts))
    o, r = rollout(env, 21, acts)
    assert o.tobytes() == obs and r.tobytes() == rewards
    # the saved start states themselves, serialized: the same bytes
    assert states == [env.serialized_start_state(k) for k in range(env.start_states)]


# ---- resets from FMU states -------------------------------------------------

def test_no_reset_instantiates_initializes_or_resets_the_fmu(fmu_path, monkeypatch):
    calls = {"instantiate": 0, "reset": 0, "enterInitializationMode": 0, "setFMUstate": 0,
             "freeInstance": 0}

    def counting(name):
        original = getattr(FMU2Slave, name)

        def wrapper(self, *args, **kwargs):
            calls[name] += 1
            return original(self, *args, **kwargs)
        return wrapper

    for name in calls:
        monkeypatch.setattr(FMU2Slave, name, counting(name))
    env = make(fmu_path)
    assert calls == {"instantiate": 1, "reset": 0, "enterInitializationMode": 1,
                     # the warm-up goes back to the state after initialization
                     "setFMUstate": 1, "freeInstance": 0}
    component = env.unwrapped._slave.component
    for seed in range(12):
        env.reset(seed=seed)
        for a in actions(3, seed=seed):
            env.step(a)
    assert calls["instantiate"] == 1 and calls["reset"] == 0
    assert calls["enterInitializationMode"] == 1 and calls["freeInstance"] == 0
    assert calls["setFMUstate"] == 1 + 12
    assert env.unwrapped._slave.component == component
    env.close()
    assert calls["freeInstance"] == 1


def test_random_starts_come_from_the_warm_up_swim(env):
    # 10 s of warm-up, a state every second, and the one after initialization.
    assert env.start_states == 1 + 10
    seen = set()
    for seed in range(40):
        env.reset(seed=seed)
        seen.add(env._start_index)
    assert len(seen) >= 8  # 40 uniform draws of 11: all but a few states
    env.reset(seed=0, options={"start": 0})
    at_rest = env._speed_mean
    env.reset(seed=0, options={"start": 10})  # 10 s into the warm-up swim at 1 Hz
    # Past one surge time constant (about 7 s) towards the steady 0.14 m/s
    # of 1 Hz: above 0.14 (1 - exp(-10 / 7)) / 2.
    assert at_rest == 0.0 and env._speed_mean > 0.05
    with pytest.raises(ValueError, match="start = 11"):
        env.reset(options={"start": 11})


def test_a_step_is_the_fmu_stepped_directly(env, fmu_path):
    # The environment adds nothing to the physics: its outputs are those of
    # the FMU driven the same way through fishtools.fmu, bit for bit.
    acts = actions(15, seed=5)
    env.reset(seed=0, options={"start": 0})
    pose_env, energy_env = [], []
    for a in acts:
        _, _, _, _, info = env.step(a)
        pose_env.append(env._fish.get(["x", "y", "yaw", "theta1", "theta2"]))
        energy_env.append(info["energy"])
    with FishFMU(fmu_path) as fish:
        fish.start({})
        pose, energy = [], []
        for a in acts:
            fish.set(env.inputs_of(a))
            e = 0.0
            for _ in range(10):
                fish.step(0.01)
                e += max(float(fish.get(["electrical_power"])[0]), 0.0) * 0.01
            pose.append(fish.get(["x", "y", "yaw", "theta1", "theta2"]))
            energy.append(e)
    assert np.array(pose_env).tobytes() == np.array(pose).tobytes()
    # The same samples summed in another order: equal to rounding.
    np.testing.assert_allclose(energy_env, energy, rtol=1e-12)


# ---- reward and termination ---------------------------------------------------

def test_waypoint_return_is_progress_plus_bonuses_minus_energy(fmu_path):
    # With every target far (no arrival), the return telescopes to the
    # distance gained minus the energy cost; with a target reached, each
    # arrival adds the bonus.
    env = make(fmu_path, target_distance=(8.0, 8.0), time_limit=3.0).unwrapped
    obs, _ = env.reset(seed=4)
    d0, total, energy = float(env._distance), 0.0, 0.0
    done = False
    while not done:
        obs, r, term, trunc, info = env.step(np.array([-0.5, 0.0], dtype=np.float32))
        total += r
        energy += info["energy"]
        done = term or trunc
    assert trunc and not term and info["is_success"] is False
    assert env.time == pytest.approx(3.0) == info["time"]
    assert env.episode_energy == pytest.approx(energy, rel=1e-12)
    expected = d0 - env._distance - env.energy_weight * energy
    assert total == pytest.approx(expected, abs=1e-9)
    env.close()


def test_waypoint_terminates_on_the_last_target(fmu_path):
    # One target half a body length ahead-ish inside a large radius: the
    # first step arrives (the bonus), and that ends the episode.
    env = make(fmu_path, targets=2, target_distance=(0.1, 0.1), radius=1.0).unwrapped
    env.reset(seed=0)
    _, r, term, trunc, info = env.step(np.zeros(2, dtype=np.float32))
    assert info["targets_reached"] == 1 and not term
    assert r > env.arrival_bonus - 0.2
    _, r, term, trunc, info = env.step(np.zeros(2, dtype=np.float32))
    assert term and not trunc and info["is_success"] is True and info["targets_reached"] == 2
    with pytest.raises(gymnasium.error.ResetNeeded, match="ended"):
        env.step(np.zeros(2, dtype=np.float32))
    env.close()


def test_bearing_is_positive_to_starboard(env):
    env.reset(seed=0, options={"start": 0})  # at rest, heading north (yaw 0)
    pose = env._read()
    x, y = pose[0], pose[1]
    env.targets = [(x, y + 2.0)]  # due east: to starboard
    env.target = 0
    d, cb, sb = env._task_observation(pose)
    assert d == pytest.approx(2.0) and sb == pytest.approx(1.0, abs=1e-3)
    env.targets = [(x + 2.0, y)]  # due north: ahead
    d, cb, sb = env._task_observation(pose)
    assert cb == pytest.approx(1.0, abs=1e-6)


# ---- bad input ------------------------------------------------------------------

@pytest.mark.parametrize("bad, words", [
    ([1.5, 0.0], ["tbf = 1.5", "outside [-1, 1]"]),
    ([0.0, -1.01], ["tail_offset = -1.01", "outside"]),
    ([math.nan, 0.0], ["tbf = nan", "not a number"]),
    ([0.0, math.inf], ["tail_offset = inf"]),
    ([0.0, 0.0, 0.0], ["shape (3,)", "(2,)"]),
    (0.5, ["shape ()"]),
    (["fast", "left"], ["not an array of numbers"]),
    (None, ["shape ()"]),
])
def test_bad_actions_are_refused_by_name_and_the_instance_goes_on(env, bad, words):
    acts = actions(6, seed=2)
    ref, _ = rollout(env, 5, acts)
    env.reset(seed=5)
    env.step(acts[0])
    env.step(acts[1])
    with pytest.raises(fg.InvalidAction) as err:
        env.step(bad)
    for w in words:
        assert w in str(err.value)
    assert isinstance(err.value, ValueError)
    rest = [env.step(a)[0] for a in acts[2:]]
    # The refused action changed nothing: the episode goes on as without it.
    assert np.array(rest).tobytes() == ref[3:].tobytes()


def test_step_before_reset_is_refused(fmu_path):
    env = make(fmu_path, disable_env_checker=True).unwrapped
    with pytest.raises(gymnasium.error.ResetNeeded, match="reset"):
        env.step(np.zeros(2, dtype=np.float32))
    env.close()
    with pytest.raises(gymnasium.error.ClosedEnvironmentError):
        env.reset()
    env.close()  # twice is allowed


@pytest.mark.filterwarnings("ignore:.*render_mode='ascii'")
@pytest.mark.parametrize("kwargs, words", [
    ({"parameters": {"no_such": 1.0}}, "no variable 'no_such'"),
    ({"parameters": ["servo_voltage=99"]}, "servo_voltage = 99.0 is outside its range"),
    ({"parameters": {"tbf": 1.0}}, "tbf is an action"),
    ({"parameters": {"x": 1.0}}, "x is an output"),
    ({"parameters": ["servo_voltage"]}, "expected NAME=VALUE"),
    ({"actions": ("tbf", "x")}, "'x' is not one of the FMU's continuous inputs"),
    ({"action_ranges": {"tbf": (0.0, 9.0)}}, "inside [0, 5]"),
    ({"action_ranges": {"wavelength": (0.5, 1.0)}}, "not one of the actions"),
    ({"control_period": 0.015}, "not a whole number of substep"),
    ({"control_period": -0.1}, "control_period = -0.1"),
    ({"time_limit": math.nan}, "time_limit = nan"),
    ({"render_mode": "ascii"}, "render_mode = 'ascii'"),
    ({"targets": 0}, "targets = 0"),
    ({"target_distance": (3.0, 1.0)}, "target_distance"),
])
def test_bad_arguments_are_named(fmu_path, kwargs, words):
    with pytest.raises(ValueError) as err:
        make(fmu_path, **kwargs)
    assert words in str(err.value)


def test_parameters_reach_the_fmu(fmu_path):
    env = make(fmu_path, parameters=["servo_voltage=7.4"], random_start=False).unwrapped
    assert env.start_states == 1
    assert env._fish.get(["servo_voltage"])[0] == 7.4
    env.reset(seed=0)
    env.step(np.zeros(2, dtype=np.float32))
    assert env._fish.get(["servo_voltage"])[0] == 7.4
    env.close()


def test_control_period_is_an_argument(fmu_path):
    env = make(fmu_path, "FishHeading-v0", control_period=0.05, time_limit=0.2).unwrapped
    assert env.metadata["render_fps"] == 20.0 and env.max_steps == 4
    env.reset(seed=0)
    n = 0
    while True:
        _, _, term, trunc, info = env.step(np.zeros(2, dtype=np.float32))
        n += 1
        if term or trunc:
            break
    assert n == 4 and info["time"] == pytest.approx(0.2)
    env.close()


# ---- vector environments ----------------------------------------------------------

@pytest.mark.parametrize("mode", ["sync", "async", "vector_entry_point"])
def test_vector_envs_equal_single_ones(fmu_path, env, mode):
    # vector_entry_point: fishtools.gym.vector's, 3 environments in blocks
    # of 2 and 1 on the 2 CPUs (python/tests/test_gym_vector.py compares it
    # with SyncVectorEnv in every autoreset mode).
    n, steps, seeds = 3, 12, [31, 32, 33]
    venv = gymnasium.make_vec("FishWaypoint-v0", num_envs=n, vectorization_mode=mode,
                              fmu=str(fmu_path))
    acts = np.stack([actions(steps, seed=40 + i) for i in range(n)], axis=1)  # (steps, n, 2)
    obs, _ = venv.reset(seed=seeds)
    together = [obs]
    for a in acts:
        obs, *_ = venv.step(a)
        together.append(obs)
    venv.close()
    together = np.array(together)  # (steps + 1, n, obs)
    for i in range(n):
        alone, _ = rollout(env, seeds[i], acts[:, i])
        assert alone.tobytes() == np.ascontiguousarray(together[:, i]).tobytes()


# ---- policies ----------------------------------------------------------------------

def test_autopilot_reaches_the_targets(fmu_path):
    # The autopilot's law met every target in 59 of 60 episodes (seeds 1000
    # to 1059, measured); its miss is a target inside its turning circle,
    # which it orbits. Here 6 other seeds: at least 4.
    env = make(fmu_path).unwrapped
    pilot = AutopilotPolicy(env)
    results = [run_episode(env, pilot, seed=s) for s in range(6)]
    assert sum(r["success"] for r in results) >= 4, results
    for r in results:
        # Gains.tbf_max caps tbf at 1.3 Hz: a mean power between the steady
        # 1.6 W at 1 Hz and 2.7 W at 1.5 Hz (2.3 W at most in those 60).
        assert r["energy"] < 3.0 * r["time"]
    env.close()


def test_autopilot_holds_heading_and_speed(fmu_path):
    env = make(fmu_path, "FishHeading-v0").unwrapped
    pilot = AutopilotPolicy(env)
    straight = MLPPolicy.for_env(env)  # zero parameters: 2.5 Hz, no offset
    results = [run_episode(env, pilot, seed=s) for s in range(2)]
    # On course (15 degrees, 25 % of the speed) for 0.22 to 0.82 of the
    # steps of seeds 1000 to 1039 (measured; median 0.52): a turn of up to
    # 180 degrees at about 0.15 rad/s takes up to 20 s of a 10 to 20 s
    # segment. Here 2 other seeds: above 0.1, and a better return than
    # swimming straight on.
    for s, r in enumerate(results):
        assert r["on_course_share"] > 0.1, results
        assert r["return"] > run_episode(env, straight, seed=s)["return"]
    env.close()


def test_linear_policy_round_trips_through_its_file(env, tmp_path):
    names = [n for n in env.observation_names if not n.startswith(("theta", "dtheta"))]
    policy = MLPPolicy.for_env(env, inputs=names)
    assert policy.size == 2 * (len(names) + 1)
    policy.set_params(np.random.default_rng(0).normal(size=policy.size))
    obs, _ = env.reset(seed=0)
    path = policy.save(tmp_path / "p.npz", env="FishWaypoint-v0")
    loaded, meta = MLPPolicy.load(path)
    assert meta == {"env": "FishWaypoint-v0"}
    assert loaded(obs).tobytes() == policy(obs).tobytes()
    assert env.action_space.contains(policy(obs))
    hidden = MLPPolicy.for_env(env, hidden=4)
    assert hidden.size == 4 * (11 + 1) + 2 * (4 + 1)
    with pytest.raises(ValueError, match="parameters for a policy of"):
        policy.set_params(np.zeros(3))
    with pytest.raises(ValueError, match="not observations"):
        MLPPolicy.for_env(env, inputs=["compass"])
