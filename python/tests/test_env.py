"""The Gymnasium environments against the repro CLI: the same starts, physics, rewards and ends,
value for value. REPRO names the repro binary (default: the repository's target/debug/repro)."""

import csv
import os
import pathlib
import re
import subprocess

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import repro_gym
from repro_gym import Simulator

ROOT = pathlib.Path(__file__).resolve().parents[2]
REPRO = os.environ.get("REPRO", str(ROOT / "target" / "debug" / "repro"))
# The trace's columns that the simulator's state() gives, in its order.
STATE = ["uav_x", "uav_y", "uav_vx", "uav_vy", "target_x", "target_y", "target_vx", "target_vy"]


@pytest.mark.parametrize("env_id", sorted(repro_gym.TASKS))
def test_gymnasiums_checker_passes(env_id):
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)


def test_spaces_are_spec_2s():
    tracking = gymnasium.make("repro/Tracking-v0")
    assert tracking.observation_space.shape == (10,)
    assert list(tracking.observation_space.low[:4]) == [-1.0] * 4
    assert list(tracking.observation_space.low[4:]) == [0.0] * 6
    assert gymnasium.make("repro/Search-v0").observation_space.shape == (6,)
    names = [c[0] for c in Simulator.observation_components("tracking")]
    assert names == ["p_UAV", "v_UAV", "d_target", "v_target", "d_obs"]
    assert tracking.action_space.low.tolist() == [-1.0, -1.0]


def test_a_seed_gives_the_same_starts_and_episodes_follow_on():
    env = gymnasium.make("repro/Tracking-v0")
    first, info = env.reset(seed=7)
    assert info == {"seed": 7, "episode": 0, "stream": "training"}
    second, info = env.reset()
    assert info["episode"] == 1 and not np.array_equal(first, second)
    again, _ = env.reset(seed=7)
    assert np.array_equal(first, again)
    chosen, info = env.reset(seed=7, options={"episode": 1})
    assert np.array_equal(chosen, second) and info["episode"] == 1


def test_bad_input_is_a_python_error_not_a_crash():
    with pytest.raises(ValueError, match="`mass` is not a world setting"):
        gymnasium.make("repro/Tracking-v0", mass=3.0)
    with pytest.raises(ValueError, match="dt"):
        gymnasium.make("repro/Tracking-v0", dt=-1.0)
    with pytest.raises(ValueError, match="unknown task"):
        Simulator("hover")
    sim = Simulator("tracking")
    with pytest.raises(RuntimeError, match="reset first"):
        sim.step(0.0, 0.0)
    sim.reset(0, 0)
    with pytest.raises(ValueError, match="finite"):
        sim.step(float("nan"), 0.0)
    settings = [s[0] for s in Simulator.world_settings()]
    assert "proximity_unit" in settings and "target_spawn_within" in settings


def world_flags(world):
    """`repro`'s flags for the world settings `world` gives."""
    flags = []
    for s_field, s_flag, _ in Simulator.world_settings():
        if s_field in world:
            flags += [s_flag, repr(float(world[s_field]))]
    return flags


def trace_of(tmp_path, thrusts, start):
    """`repro rollout` of `thrusts` (N, rows repeated) from `start` (its start flags: a seed and
    an episode, or a scenario, with world flags), its trace's rows as floats."""
    policy = tmp_path / "thrusts.csv"
    with policy.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["force_x", "force_y"])
        w.writerows(thrusts.tolist())
    trace = tmp_path / "trace.csv"
    subprocess.run(
        [REPRO, "rollout", *start, "--policy", str(policy), "--trace", str(trace)],
        check=True, capture_output=True,
    )
    with trace.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def assert_follows_the_trace(sim, thrusts, rows):
    """`sim`, just reset, stepped with `thrusts` goes through `rows` value for value."""
    assert list(sim.state()) == [rows[0][c] for c in STATE], "the same start"
    for i, row in enumerate(rows[1:]):
        fx, fy = thrusts[i % len(thrusts)]
        _, reward, terminated, truncated, info = sim.step_force(float(fx), float(fy))
        assert list(sim.state()) == [row[c] for c in STATE], f"step {i + 1}"
        assert reward == row["reward"], f"step {i + 1}"
        assert (info.force_x, info.force_y) == (row["force_x"], row["force_y"])
        assert info.coverage == row["coverage"] and info.collided == bool(row["collided"])
        assert (terminated or truncated) == bool(row["done"]), f"step {i + 1}"
    assert terminated or truncated, "the trace ends where the episode ends"


@pytest.mark.parametrize(
    "task,seed,episode,world",
    [
        ("tracking", 0, 3, {"proximity_unit": 200.0, "target_offset_range": 25.0, "obstacle_offset_range": 50.0}),
        ("tracking", 11, 0, {}),
        ("search", 5, 17, {"obstacle_offset_range": 50.0}),
        ("single_stage", 2, 8, {"dt": 0.125, "collision_reward": -1000.0}),
        ("whole_period", 4, 2, {"proximity_unit": 200.0, "target_offset_range": 25.0, "obstacle_offset_range": 50.0}),
    ],
)
def test_a_trajectory_is_repro_rollouts_value_for_value(tmp_path, task, seed, episode, world):
    thrusts = np.random.default_rng(seed * 1000 + episode).uniform(-500, 500, size=(64, 2))
    start = ["--task", task, "--seed", str(seed), "--episode", str(episode), *world_flags(world)]
    rows = trace_of(tmp_path, thrusts, start)
    sim = Simulator(task, **world)
    sim.reset(seed, episode, "evaluation")
    assert_follows_the_trace(sim, thrusts, rows)


def committed_actor(profile, run_prefix):
    runs = sorted((ROOT / "results" / profile / "runs").glob(run_prefix + "-*"))
    return runs[0] / "actor.safetensors"


@pytest.mark.parametrize(
    "profile,prefix,extra",
    [("reference", "tracking-ddpg3c-s0", {"proximity_unit": 200.0}), ("smoke", "search-td3-s0", {})],
)
def test_an_actor_evaluated_from_python_gives_repro_evaluates_metrics(tmp_path, profile, prefix, extra):
    path = committed_actor(profile, prefix)
    actor = repro_gym.Actor(str(path))
    world = {**actor.world, **extra}
    episodes = 25
    out = tmp_path / "metrics.yaml"
    subprocess.run(
        [REPRO, "evaluate", "--task", actor.task, "--policy", str(path), "--episodes", str(episodes),
         "--seed", "0", "--out", str(out), *world_flags(extra)],
        check=True, capture_output=True,
    )
    text = out.read_text()
    # metrics.yaml's top-level numbers, and the count of its collisions block.
    made = dict(re.findall(r"^(\w+): ([-0-9.e]+)$", text, re.M))
    made_collisions = int(re.search(r"^collisions:\n  count: (\d+)$", text, re.M).group(1))
    env = repro_gym.ReproEnv(actor.task, **world)
    collisions, returns, steps = 0, [], []
    for e in range(episodes):
        obs, _ = env.reset(seed=0, options={"episode": e, "stream": "evaluation"})
        total, done = 0.0, False
        while not done:
            action = actor.act(obs[None, :])[0]
            obs, reward, terminated, truncated, info = env.step(action)
            total += reward
            done = terminated or truncated
        collisions += info["collided"]
        returns.append(total)
        steps.append(info["steps"])
    assert collisions == made_collisions, text
    assert float(made["mean_return"]) == pytest.approx(sum(returns) / episodes, rel=1e-12), text
    assert float(made["mean_steps"]) == pytest.approx(sum(steps) / episodes, rel=1e-12), text
    # repro_gym.evaluate: the whole metrics file, by repro's own rules and sums.
    metrics = repro_gym.evaluate(env, lambda o: actor.act(o[None, :])[0], episodes)
    for block in ("collisions", "tracking_success", "found", "reached_safely", "reached_any"):
        count = int(re.search(rf"^{block}:\n  count: (\d+)$", text, re.M).group(1))
        assert metrics[block]["count"] == count and metrics[block]["of"] == episodes, block
    for key in ("mean_return", "mean_steps", "coverage"):
        assert metrics[key] == float(made[key]), key
    # Batched over the vector env (issue 48): the same metrics, whole, for any world count
    # (7 worlds: episodes end out of order and a world runs out before the others).
    for worlds in (1, 7, 64):
        vec = repro_gym.ReproVectorEnv(actor.task, worlds, **world)
        assert repro_gym.evaluate(vec, actor.act, episodes) == metrics, worlds
    with pytest.raises(ValueError, match=r"act: finite actions of shape \(7, 2\)"):
        repro_gym.evaluate(repro_gym.ReproVectorEnv(actor.task, 7, **world), lambda o: np.zeros((1, 2)), episodes)
    with pytest.raises(RuntimeError, match="step before reset"):
        vec.step(np.zeros((64, 2), np.float32))


def test_an_actor_refuses_a_state_of_another_width():
    actor = repro_gym.Actor(str(committed_actor("smoke", "tracking-td3-s0")))
    with pytest.raises(ValueError, match=r"states: shape \[n, 10\]"):
        actor.act(np.zeros((3, 6), dtype=np.float32))
    with pytest.raises(FileNotFoundError, match="nowhere/actor.safetensors: .*No such file"):
        repro_gym.Actor(str(ROOT / "nowhere" / "actor.safetensors"))


def test_the_vector_form_runs_each_worlds_episodes_as_the_single_env_does():
    n, seed = 4, 9
    vec = gymnasium.make_vec("repro/Tracking-v0", num_envs=n, vectorization_mode="vector_entry_point")
    assert vec.observation_space.shape == (n, 10) and vec.action_space.shape == (n, 2)
    obs, info = vec.reset(seed=seed)
    assert info["episode"].tolist() == list(range(n))
    rng = np.random.default_rng(1)
    singles = [repro_gym.ReproEnv("tracking") for _ in range(n)]
    expect = [s.reset(seed=seed, options={"episode": i})[0] for i, s in enumerate(singles)]
    assert np.array_equal(obs, np.stack(expect))
    restarts = 0
    for _ in range(700):
        actions = rng.uniform(-1, 1, size=(n, 2)).astype(np.float32)
        obs, rewards, terminated, truncated, info = vec.step(actions)
        for i, single in enumerate(singles):
            if info["restarted"][i]:
                restarts += 1
                o, _ = single.reset(seed=seed, options={"episode": int(info["episode"][i])})
                assert info["episode"][i] % n == i
                assert rewards[i] == 0.0 and not terminated[i] and not truncated[i]
            else:
                o, r, te, tr, _ = single.step(actions[i])
                assert (r, te, tr) == (rewards[i], terminated[i], truncated[i])
            assert np.array_equal(o, obs[i])
    assert restarts > 0, "some world ended and restarted"


SCENARIO = """task: tracking
max_steps: 120
uav: {position: [300, 420], velocity: [4, -2]}
target: {position: [360, 400], heading: 2.1, speed: 30}
obstacles: [[150, 150], [600, 650]]
"""


def test_a_scenario_start_is_repro_rollouts(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO)
    thrusts = np.random.default_rng(3).uniform(-300, 300, size=(16, 2))
    rows = trace_of(tmp_path, thrusts, ["--scenario", str(scenario)])
    env = repro_gym.ReproEnv("tracking")
    obs, info = env.reset(options={"scenario": scenario})
    assert info["scenario"] == str(scenario)
    assert_follows_the_trace(env.sim, thrusts, rows)
    assert env.sim.max_steps == 120
    with pytest.raises(ValueError, match="a tracking scenario, and this is a search environment"):
        repro_gym.ReproEnv("search").reset(options={"scenario": scenario})
    inside = tmp_path / "inside.yaml"
    inside.write_text(SCENARIO.replace("[300, 420]", "[150, 150]"))
    with pytest.raises(ValueError, match="uav.position"):
        env.reset(options={"scenario": inside})


REFERENCE = {"proximity_unit": 200.0, "target_offset_range": 25.0, "obstacle_offset_range": 50.0}


def test_a_profiles_world_is_taken_by_name():
    worlds = Simulator.profile_worlds()
    assert worlds["reference"] == REFERENCE and worlds["paper"] == {} and worlds["smoke"] == {}
    assert worlds["long-literal"] == {} and worlds["wide400"] == REFERENCE
    # Read as repro reads them: a profile that extends one that extends the reference.
    assert worlds["long-b1024"] == REFERENCE
    by_name = repro_gym.ReproEnv("tracking", world="reference")
    by_hand = repro_gym.ReproEnv("tracking", **REFERENCE)
    actions = np.random.default_rng(5).uniform(-1, 1, size=(40, 2)).astype(np.float32)
    for env in (by_name, by_hand):
        env.reset(seed=3, options={"episode": 1})
    for a in actions:
        (o1, *rest1), (o2, *rest2) = by_name.step(a), by_hand.step(a)
        assert np.array_equal(o1, o2) and rest1 == rest2
        assert by_name.sim.state() == by_hand.sim.state()
        if rest1[1] or rest1[2]:
            break
    # A setting given beside the name is taken over the profile's.
    other = repro_gym.world_kwargs("reference", proximity_unit=100)
    assert other == {**REFERENCE, "proximity_unit": 100.0}
    gymnasium.make("repro/Tracking-v0", world="reference", dt=0.125)
    with pytest.raises(ValueError, match="world='referense': expected a profile's name, one of .*paper, reference, smoke"):
        gymnasium.make("repro/Tracking-v0", world="referense")
    with pytest.raises(ValueError, match="expected a profile's name"):
        repro_gym.ReproEnv("tracking", world={"dt": 0.1})


def test_the_whole_period_observes_both_stages_and_the_switch():
    env = gymnasium.make("repro/WholePeriod-v0", world="reference")
    obs, _ = env.reset(seed=0, options={"episode": 0})
    assert obs["search"].shape == (6,) and obs["tracking"].shape == (10,)
    assert obs["target_sensed"] == 0, "the whole period's target starts beyond the sensor"
    _, reward, *_ = env.step(np.zeros(2, dtype=np.float32))
    assert reward == 0.0 and env.unwrapped.sim.max_steps == 1000
    with pytest.raises(ValueError, match="no vector form"):
        repro_gym.ReproVectorEnv("whole_period")
    search = repro_gym.Actor(str(committed_actor("smoke", "search-td3-s0")))
    with pytest.raises(ValueError, match="a search actor and a tracking actor"):
        repro_gym.TwoStage(search, search)


def test_two_stage_from_python_is_figure_9s_trajectory():
    """Figure 9a from Python: the reference's search and tracking DDPG-3C actors (seed 0) as
    Figure 4's controller, from the figure's fixed start in the reference's world, go through
    the committed trajectory value for value."""
    two_stage = repro_gym.TwoStage(
        repro_gym.Actor(str(committed_actor("reference", "search-ddpg3c-s0"))),
        repro_gym.Actor(str(committed_actor("reference", "tracking-ddpg3c-s0"))),
    )
    env = repro_gym.ReproEnv("whole_period", world="reference")
    obs, _ = env.reset(options={"scenario": ROOT / "experiments" / "scenarios" / "fig9a.yaml"})
    trace = ROOT / "results" / "reference" / "derived" / "figure9" / "fig9a-two_stage-s0.csv"
    with trace.open() as f:
        rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    assert list(env.sim.state()) == [rows[0][c] for c in STATE]
    switched = 0
    for i, row in enumerate(rows[1:]):
        obs, reward, terminated, truncated, info = env.step(two_stage.act(obs))
        assert list(env.sim.state()) == [row[c] for c in STATE], f"step {i + 1}"
        assert info["force"] == (row["force_x"], row["force_y"]), f"step {i + 1}"
        assert info["coverage"] == row["coverage"] and info["collided"] == bool(row["collided"])
        assert obs["target_sensed"] == row["target_sensed"] == info["target_sensed"]
        assert (terminated or truncated) == bool(row["done"]), f"step {i + 1}"
        switched += obs["target_sensed"]
    assert terminated or truncated, "the trajectory ends where the episode ends"
    assert switched > 100, "the tracking actor held the target for part of the period"


def test_training_episodes_are_not_evaluation_episodes():
    """Issue 48: a default reset(seed=S) plays the trainer's stream of seed S, none of whose
    starts is among the first 10,000 evaluation episodes of S; evaluate plays the evaluation
    stream (its metrics are repro evaluate's, test above)."""
    env = repro_gym.ReproEnv("tracking")
    sim = Simulator("tracking")
    evaluation = {tuple(sim.reset(3, e, "evaluation").tolist()) for e in range(10_000)}
    for e in range(20):
        obs, info = env.reset(seed=3, options={"episode": e})
        assert info["stream"] == "training"
        assert tuple(obs.tolist()) not in evaluation, e
    chosen, _ = env.reset(seed=3, options={"episode": 7, "stream": "evaluation"})
    assert tuple(chosen.tolist()) in evaluation


def test_a_start_is_read_and_set_from_python_values():
    """Issue 48, item 4: an episode's start (obstacles included) read as a scenario dict and
    played again from it, no file; a changed start is validated as a file's would be."""
    env = repro_gym.ReproEnv("tracking", world="reference")
    env.reset(seed=0, options={"episode": 3, "stream": "evaluation"})
    start = repro_gym.scenario_of(env)
    assert len(start["obstacles"]) == 2 and env.sim.obstacle_radius == 50.0
    assert [list(c) for c in env.sim.obstacles()] == start["obstacles"]

    def fly(steps=60):
        states = []
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(np.array([0.3, -0.2], np.float32))
            states.append(env.sim.state())
            if terminated or truncated:
                break
        return np.array(states)

    first = fly()
    obs, info = env.reset(options={"scenario": start})
    assert info["scenario"] is start
    again = fly()
    # The target's velocity goes through (heading, speed) and back: equal to a few ulps.
    np.testing.assert_allclose(again, first, rtol=0, atol=1e-9)
    moved = {**start, "uav": {"position": start["obstacles"][0], "velocity": [0.0, 0.0]}}
    with pytest.raises(ValueError, match="uav.position"):
        env.reset(options={"scenario": moved})
    with pytest.raises(ValueError, match="not a field"):
        env.reset(options={"scenario": {**start, "wind": 3}})
    with pytest.raises(ValueError, match="target.heading: missing"):
        env.reset(options={"scenario": {**start, "target": {"position": [100.0, 100.0]}}})
    # The task's own episodes are as they were after it.
    obs, _ = env.reset(seed=0, options={"episode": 3, "stream": "evaluation"})
    assert repro_gym.scenario_of(env) == start


def test_batched_evaluate_gives_a_committed_runs_metrics_on_its_10000_episodes():
    """Issue 48: ``evaluate`` over the vector env gives the committed metrics.yaml of a reference
    actor, whole, on its 10,000 episodes (the reference's TD3 seed 0; the world its run's spec
    records: the actor's file, and the unit of r_pro)."""
    path = committed_actor("reference", "tracking-td3-s0")
    actor = repro_gym.Actor(str(path))
    text = (path.parent / "metrics.yaml").read_text()
    vec = repro_gym.ReproVectorEnv("tracking", 256, **{**actor.world, "proximity_unit": 200.0})
    metrics = repro_gym.evaluate(vec, actor.act, 10_000)
    for block in ("collisions", "tracking_success", "found", "reached_safely", "reached_any"):
        count = int(re.search(rf"^{block}:\n  count: (\d+)$", text, re.M).group(1))
        assert metrics[block]["count"] == count and metrics[block]["of"] == 10_000, block
    made = dict(re.findall(r"^(\w+): ([-0-9.e]+)$", text, re.M))
    for key in ("mean_return", "mean_steps", "coverage"):
        assert metrics[key] == float(made[key]), key
