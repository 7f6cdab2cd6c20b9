"""python -m fishtools.train: a seconds-long run of the learner's plumbing
(CMA-ES over worker processes, the validation and held-out evaluations,
the files it writes, --evaluate). The full training is a documented
command (docs/guide/gym.md), not a test."""

import csv
import json

import numpy as np
import pytest
from PIL import Image

pytest.importorskip("cma")

from fishtools import train as train_cli  # noqa: E402  (python -m fishtools.train)
from fishtools.gym.policies import MLPPolicy  # noqa: E402
from fishtools.gym.train import EVAL_SEED0, VALID_SEED0  # noqa: E402

GENERATIONS, POPSIZE, EPISODES = 3, 4, 2


@pytest.fixture(scope="module")
def trained(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("train")
    code = train_cli.main([
        "--out", str(out), "--fmu", str(fmu_path), "--generations", str(GENERATIONS),
        "--popsize", str(POPSIZE), "--episodes", str(EPISODES), "--workers", "2",
        "--train-time-limit", "2", "--time-limit", "3", "--validation-episodes", "2",
        "--eval-episodes", "3", "--quiet"])
    assert code == 0
    return out


def test_writes_the_policy_curve_and_summary(trained):
    for name in ("policy.npz", "curve.csv", "curve.png", "summary.json"):
        assert (trained / name).is_file(), name
    with Image.open(trained / "curve.png") as im:
        assert im.format == "PNG" and im.size == (560, 400)  # 7 x 5 in at 80 dpi


def test_the_counts_add_up(trained):
    s = json.loads((trained / "summary.json").read_text())
    rows = list(csv.DictReader(open(trained / "curve.csv")))
    assert s["generations"] == len(rows) == GENERATIONS
    assert s["popsize"] == POPSIZE and s["workers"] == 2
    # Each generation: POPSIZE candidates and the mean on EPISODES episodes
    # of at most 2 s (20 steps).
    per_gen = (POPSIZE + 1) * EPISODES
    assert int(rows[-1]["env_steps"]) == s["train_env_steps"] <= GENERATIONS * per_gen * 20
    assert s["train_env_steps"] >= GENERATIONS * per_gen  # at least one step each
    steps = [int(r["env_steps"]) for r in rows]
    assert steps == sorted(steps)
    # Validation in generation 1 and every second one, on the environment
    # itself (3 s: at most 30 steps an episode).
    validated = [r for r in rows if r["validation_return"] != ""]
    assert [int(r["generation"]) for r in validated] == [1, 2]
    assert 0 < s["validation_env_steps"] <= 2 * 2 * 30
    assert s["validation_seeds"] == [VALID_SEED0, VALID_SEED0 + 1]
    assert s["eval_seeds"] == [EVAL_SEED0, EVAL_SEED0 + 2]
    for who in ("learned", "autopilot"):
        assert s[who]["episodes"] == 3 and 0.0 <= s[who]["success_rate"] <= 1.0
    assert s["train_env_kwargs"]["time_limit"] == 2.0 and s["env_kwargs"]["time_limit"] == 3.0


def test_the_policy_file_is_the_linear_policy_it_reports(trained):
    s = json.loads((trained / "summary.json").read_text())
    policy, meta = MLPPolicy.load(trained / "policy.npz")
    assert meta["env"] == "FishWaypoint-v0" and meta["generations"] == GENERATIONS
    assert policy.hidden == 0 and policy.size == s["policy"]["parameters"] == 2 * (7 + 1)
    assert np.all(np.isfinite(policy.params)) and np.any(policy.params != 0.0)


def test_evaluate_replays_it_with_rendering(trained, fmu_path, capsys):
    code = train_cli.main(["--evaluate", str(trained / "policy.npz"), "--gif", "--replays", "1",
                           "--gif-every", "10", "--out", str(trained), "--fmu", str(fmu_path)])
    assert code == 0
    printed = capsys.readouterr().out
    line = next(x for x in printed.splitlines() if x.startswith(f"seed {EVAL_SEED0}: trained"))
    assert "autopilot" in line
    # The trained episode's length, as printed: its reset's frame and one
    # per step, of which one in 10 goes into the GIF.
    seconds = float(line.split("|")[0].split(",")[2].split()[0])
    steps = round(seconds / 0.1)
    with Image.open(trained / "evaluate.gif") as im:
        assert im.format == "GIF" and im.size == (480, 360)
        assert im.n_frames == len(range(0, steps + 1, 10))


def test_bad_arguments_are_named(capsys, tmp_path):
    with pytest.raises(SystemExit):
        train_cli.main(["--episodes", "0"])
    assert "--episodes must be at least 1" in capsys.readouterr().err
    assert train_cli.main(["--env", "CartPole-v1", "--generations", "1",
                           "--out", str(tmp_path)]) == 2
    assert "--env 'CartPole-v1'" in capsys.readouterr().err
