"""The Gymnasium environment `cosim/Highway-v0`: random actions, then two environments at once.

python examples/highway_env.py
"""

from __future__ import annotations

import gymnasium as gym

import cosim  # noqa: F401 - registers cosim/Highway-v0


def make() -> gym.Env:
    return gym.make(
        "cosim/Highway-v0",
        config="experiments/quickstart.yaml",
        laps=0.05,
        agents={"count": 4},
        perception={"kind": "oracle"},
        env={"indicators": "paper5", "camera": {"width_px": 140, "height_px": 105}},
    )


if __name__ == "__main__":
    env = make()
    obs, info = env.reset(seed=0)
    total = 0.0
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        if terminated or truncated:
            print("episode:", info["end_reason"], info["metrics"]["host_distance_m"], "m")
            obs, info = env.reset()
    env.close()
    print(f"100 random steps, reward {total:.2f}")
    # libsumo runs one simulation per process: a vector of them runs one process each.
    envs = gym.vector.AsyncVectorEnv([make, make])
    obs, info = envs.reset(seed=[0, 1])
    obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
    print("two environments:", obs["camera"].shape, reward)
    envs.close()
