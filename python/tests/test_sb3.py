"""``repro_gym.sb3.ReproSB3VecEnv`` (issue 48, item 2): SB3's VecEnv over the batched simulator.
Skipped where stable-baselines3 is not installed (CI installs no torch)."""

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

import repro_gym  # noqa: E402
from repro_gym.sb3 import ReproSB3VecEnv  # noqa: E402


def test_worlds_play_the_seeds_training_episodes_and_restart_in_the_same_step():
    n = 4
    env = ReproSB3VecEnv("tracking", n, world="reference")
    env.seed(3)
    obs = env.reset()
    single = repro_gym.ReproEnv("tracking", world="reference")
    for i in range(n):
        first, _ = single.reset(seed=3, options={"episode": i})
        np.testing.assert_array_equal(obs[i], first)
    # The same actions in world 0 and in the single env's episode 0, to its end.
    single.reset(seed=3, options={"episode": 0})
    rng = np.random.default_rng(0)
    for _ in range(1000):
        actions = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        obs, rewards, dones, infos = env.step(actions)
        last, reward, terminated, truncated, info = single.step(actions[0])
        assert rewards[0] == np.float32(reward)
        assert infos[0]["collided"] == info["collided"]
        if dones[0]:
            assert terminated or truncated
            np.testing.assert_array_equal(infos[0]["terminal_observation"], last)
            assert infos[0]["TimeLimit.truncated"] == (truncated and not terminated)
            assert infos[0]["episode"]["l"] == info["steps"]
            # World 0 goes on at its next episode, 0 + n, at once.
            first, _ = single.reset(seed=3, options={"episode": n})
            np.testing.assert_array_equal(obs[0], first)
            break
    else:
        pytest.fail("world 0's episode did not end in 1,000 steps")


def test_td3_learns_on_it():
    env = ReproSB3VecEnv("tracking", 8, world="reference")
    model = sb3.TD3("MlpPolicy", env, learning_starts=200, batch_size=64, seed=0, device="cpu",
                    policy_kwargs={"net_arch": [16, 16]})
    model.learn(total_timesteps=2000)
    # 250 steps of 8 worlds: 2,000 transitions in its replay, one row of 8 a step.
    assert model.num_timesteps == 2000
    assert model.replay_buffer.size() == 250 and model.replay_buffer.n_envs == 8
