"""Steps per second of ``SSLFreeKick-v0`` with a random agent, and what costs what.

``python -m fkmujoco.envs.speed [STEPS]`` prints the JSON of :func:`measure_ssl_speed`;
``python -m fkmujoco.envs.speed STEPS --vector N`` that of :func:`measure_vector_speed`.
The breakdown wraps the step's parts in timers (a fraction of a microsecond each):
the simulator's frame (firmware, the 9 physics substeps, the snapshot), the
defense's roles, the defenders' motion controller, the referee, the observation,
and the agent's own ``action_space.sample()``; "rest" is the step's remaining
Python (the action's checks, the radio packet, the shaping). Times are the
process's CPU time (the single-core speed, whatever else the machine runs), and the
wall time beside it.
"""

from __future__ import annotations

import argparse
import json
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from typing import Any


def _clock() -> float:
    """This process's CPU seconds: on a shared machine the wall clock also counts the
    time other processes held the core, the CPU clock only this env's."""
    return time.process_time()


def _timed(total: dict[str, float], key: str, fn: Callable) -> Callable:
    def wrapper(*args: Any, **kw: Any) -> Any:
        t0 = _clock()
        try:
            return fn(*args, **kw)
        finally:
            total[key] += _clock() - t0

    return wrapper


def measure_ssl_speed(
    steps: int = 3000, seed: int = 0, defense: str = "combined", breakdown: bool = True
) -> dict:
    """Random-agent steps of one env on this process's core (resets not counted)."""
    import gymnasium as gym

    import fkmujoco.envs  # noqa: F401
    import fkmujoco.game.episode as episode
    from fkmujoco.envs import SSL_ID

    env = gym.make(SSL_ID, defense=defense).unwrapped
    env.reset(seed=seed)
    env.action_space.seed(seed)
    for _ in range(60):  # warm: every kernel compiled or loaded
        env.step(env.action_space.sample())
    total: dict[str, float] = defaultdict(float)
    original = episode.defense_frame
    if breakdown:
        episode.defense_frame = _timed(total, "defense roles", original)
        env._sim.step = _timed(total, "simulator (physics)", env._sim.step)
        env._motion.command_plan_view = _timed(
            total, "defenders' motion", env._motion.command_plan_view
        )
        env._observe = _timed(total, "observation", env._observe)
    episodes, ended = 0, []
    sample = env.action_space.sample
    t_step = t_sample = t_reset = 0.0
    try:
        env.reset(seed=seed + 1)
        if breakdown:
            env._monitor.update = _timed(total, "referee", env._monitor.update)
        t_all, wall0 = _clock(), time.perf_counter()
        for _ in range(steps):
            t0 = _clock()
            a = sample()
            t1 = _clock()
            _, _, term, trunc, info = env.step(a)
            t2 = _clock()
            t_sample += t1 - t0
            t_step += t2 - t1
            if term or trunc:
                episodes += 1
                ended.append(info["outcome"])
                env.reset()
                if breakdown:
                    env._monitor.update = _timed(total, "referee", env._monitor.update)
                t_reset += _clock() - t2
        cpu, wall = _clock() - t_all, time.perf_counter() - wall0
    finally:
        episode.defense_frame = original
    parts = {k: v / steps * 1e6 for k, v in total.items()}
    parts["rest of step"] = t_step / steps * 1e6 - sum(parts.values())
    parts["agent (action_space.sample)"] = t_sample / steps * 1e6
    return {
        "steps": steps,
        "defense": defense,
        "steps_per_second": steps / t_step,
        "steps_per_second_with_agent_and_resets": steps / cpu,
        "wall_steps_per_second_with_agent_and_resets": steps / wall,
        "episodes_ended": episodes,
        "outcomes": {k: ended.count(k) for k in sorted(set(ended))},
        "reset_ms": t_reset / max(episodes, 1) * 1e3,
        "us_per_step": {k: round(v, 1) for k, v in parts.items()},
        "breakdown": breakdown,
    }


def measure_vector_speed(
    steps: int = 3000, num_envs: int = 2, seed: int = 0, defense: str = "combined"
) -> dict:
    """Random-agent env steps of a synchronous vector of ``num_envs`` environments
    (``gymnasium.make_vec``, autoreset included), ``steps`` in all, on this process's core."""
    import gymnasium as gym

    import fkmujoco.envs  # noqa: F401
    from fkmujoco.envs import SSL_ID

    envs = gym.make_vec(SSL_ID, num_envs=num_envs, vectorization_mode="sync", defense=defense)
    envs.reset(seed=seed)
    envs.action_space.seed(seed)
    for _ in range(60):  # warm, as above
        envs.step(envs.action_space.sample())
    calls = max(1, steps // num_envs)
    t0, wall0 = _clock(), time.perf_counter()
    for _ in range(calls):
        envs.step(envs.action_space.sample())
    cpu, wall = _clock() - t0, time.perf_counter() - wall0
    envs.close()
    return {
        "steps": calls * num_envs,
        "num_envs": num_envs,
        "defense": defense,
        "steps_per_second_with_agent_and_resets": calls * num_envs / cpu,
        "wall_steps_per_second_with_agent_and_resets": calls * num_envs / wall,
    }


def _steps(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} must be >= 1")
    return n


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m fkmujoco.envs.speed [STEPS] [--vector N]``: the speed without the
    timers, then with the breakdown (the timers cost a little), each as JSON; with
    ``--vector N``, that of a synchronous vector of N environments."""
    p = argparse.ArgumentParser(
        prog="python -m fkmujoco.envs.speed", description=__doc__.splitlines()[0]
    )
    p.add_argument("steps", metavar="STEPS", nargs="?", type=_steps, default=3000,
                   help="random-agent steps per measurement (default 3000)")  # fmt: skip
    p.add_argument("--vector", metavar="N", type=_steps, default=None,
                   help="measure a synchronous vector of N envs (gymnasium.make_vec)")  # fmt: skip
    a = p.parse_args(argv)
    if a.vector is not None:
        print(json.dumps(measure_vector_speed(a.steps, a.vector), indent=2))
        return 0
    print(json.dumps(measure_ssl_speed(a.steps, breakdown=False), indent=2))
    print(json.dumps(measure_ssl_speed(a.steps), indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
