"""``python -m fkmujoco.envs.speed``: the figures docs/gymnasium.md quotes come out whole."""

from fkmujoco.envs.speed import measure_ssl_speed, measure_vector_speed


def test_single_env_speed_and_its_breakdown():
    out = measure_ssl_speed(200)
    assert out["steps"] == 200 and out["steps_per_second"] > 0
    parts = out["us_per_step"]
    assert {"simulator (physics)", "defense roles", "referee", "observation"} <= set(parts)
    assert parts["simulator (physics)"] > 0


def test_vector_speed_counts_every_envs_steps():
    out = measure_vector_speed(100, num_envs=2)
    assert out["steps"] == 100 and out["num_envs"] == 2
    assert out["steps_per_second_with_agent_and_resets"] > 0
