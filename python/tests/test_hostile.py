"""The fourth hostile pass on the Python package (issue 47): every public entry point given bad
arguments raises a Python error of the right class that names the argument, never a
``PanicException``; and what it found silently wrong is right."""

import pathlib

import gymnasium
import numpy as np
import pytest

import repro_gym

ROOT = pathlib.Path(__file__).resolve().parents[2]


def actor(profile, prefix):
    runs = sorted((ROOT / "results" / profile / "runs").glob(prefix + "-*"))
    return repro_gym.Actor(str(runs[0] / "actor.safetensors"))


def test_a_scenario_reset_leaves_the_tasks_own_episodes_as_they_were(tmp_path):
    """Finding 2: after a scenario of 50 steps, a seed's episodes kept ending at 50."""
    env = repro_gym.ReproEnv("tracking")
    before = repro_gym.evaluate(env, lambda o: np.zeros(2, np.float32), 5)
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "task: tracking\nmax_steps: 50\nuav: {position: [300, 420], velocity: [0, 0]}\n"
        "target: {position: [360, 400], heading: 2.1, speed: 30}\nobstacles: []\n"
    )
    env.reset(options={"scenario": scenario})
    after = repro_gym.evaluate(env, lambda o: np.zeros(2, np.float32), 5)
    assert after == before


def test_no_panic_crosses_the_boundary():
    """Finding 4: an empty batch, and a vector step before any reset."""
    tracking = actor("smoke", "tracking-td3-s0")
    assert tracking.act(np.zeros((0, 10), np.float32)).shape == (0, 2)
    vec = repro_gym.ReproVectorEnv("tracking", 4)
    with pytest.raises(RuntimeError, match="reset first"):
        vec.step(np.zeros((4, 2), np.float32))
    made = gymnasium.make_vec("repro/Tracking-v0", num_envs=3, vectorization_mode="vector_entry_point")
    with pytest.raises(RuntimeError, match="reset first"):
        made.step(np.zeros((3, 2), np.float32))


def test_shapes_dtypes_and_numbers_are_checked_by_name():
    """Finding 8 and issue 48's item 5: a transposed batch of actions, a float episode, a
    misspelt option, no episodes, an id's task overridden, a 1-D or float64 state."""
    vec = repro_gym.ReproVectorEnv("tracking", 2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions: shape \[2, 2\]"):
        vec.step(np.zeros((2, 3), np.float32))
    vec4 = repro_gym.ReproVectorEnv("tracking", 4)
    vec4.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions: shape \[4, 2\]"):
        vec4.step(np.zeros((2, 4), np.float32))
    with pytest.raises(ValueError, match="options"):
        vec4.reset(seed=0, options={"episode": 3})
    with pytest.raises(ValueError, match="stream"):
        env_stream = repro_gym.ReproEnv("tracking")
        env_stream.reset(seed=0, options={"stream": "test"})
    env = repro_gym.ReproEnv("tracking")
    with pytest.raises(TypeError, match="whole number"):
        env.reset(seed=0, options={"episode": 1.5})
    with pytest.raises(ValueError, match="epsiode"):
        env.reset(seed=0, options={"epsiode": 1})
    with pytest.raises(ValueError, match="episodes must be >= 0"):
        repro_gym.evaluate(env, lambda o: np.zeros(2, np.float32), -5)
    with pytest.raises(ValueError, match="episodes must be >= 1"):
        repro_gym.evaluate(env, lambda o: np.zeros(2, np.float32), 0)
    # The vector env evaluates a batched policy (issue 48): a single action is refused by shape.
    with pytest.raises(ValueError, match=r"act: finite actions of shape \(3, 2\), float32, got shape \(2,\)"):
        repro_gym.evaluate(vec4, lambda o: np.zeros(2, np.float32), 3)
    with pytest.raises(TypeError, match="env: a ReproEnv"):
        repro_gym.evaluate(object(), lambda o: np.zeros(2, np.float32), 3)
    with pytest.raises(ValueError, match="this id's task is 'tracking'"):
        gymnasium.make("repro/Tracking-v0", task="search")
    assert gymnasium.make("repro/Tracking-v0").unwrapped.task == "tracking"
    assert gymnasium.spec("repro/Tracking-v0").max_episode_steps == 500
    assert gymnasium.spec("repro/SingleStage-v0").max_episode_steps == 1000
    tracking = actor("smoke", "tracking-td3-s0")
    one = tracking.act(np.zeros(10))
    assert one.shape == (2,) and one.dtype == np.float32
    assert np.array_equal(one, tracking.act(np.zeros((1, 10), np.float32))[0])
    with pytest.raises(ValueError, match=r"states: shape \[n, 10\]"):
        tracking.act(np.zeros((2, 2, 10)))
    with pytest.raises(TypeError, match="states: an array of numbers"):
        tracking.act("ten numbers")
    with pytest.raises(FileNotFoundError):
        repro_gym.Actor(str(ROOT / "nowhere.safetensors"))


def test_errors_clip_what_they_echo():
    """Finding 8: a 10 MB name was echoed whole."""
    name = "x" * 10_000_000
    with pytest.raises(ValueError) as e:
        repro_gym.ReproEnv("tracking", world=name)
    assert len(str(e.value)) < 2_000
    with pytest.raises(ValueError) as e:
        repro_gym.Simulator("tracking", **{name: 1.0})
    assert len(str(e.value)) < 2_000


def test_the_d_obs_readings_are_world_settings():
    """Issue 46: a reading by name, refused when it is none."""
    for reading in ("nearest", "per_axis", "discs"):
        env = repro_gym.ReproEnv("tracking", world="reference", obstacle_reading=reading)
        obs, _ = env.reset(seed=0)
        assert obs.shape == (10,)
    corner = [repro_gym.ReproEnv("search", obstacle_reading=r) for r in ("nearest", "per_axis")]
    first = [e.reset(seed=0)[0] for e in corner]
    assert first[0][:4].tolist() == first[1][:4].tolist()
    with pytest.raises(ValueError, match="obstacle_reading"):
        repro_gym.ReproEnv("tracking", obstacle_reading="nearst")
    with pytest.raises(ValueError, match="obstacle_reading"):
        repro_gym.ReproEnv("tracking", obstacle_reading=2.0)
