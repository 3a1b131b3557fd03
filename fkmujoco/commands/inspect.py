"""``fkmujoco inspect FILE.rrd``: what a recording holds, without a viewer."""

from __future__ import annotations

import argparse
import json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "inspect",
        help="print what a Rerun recording (.rrd) holds",
        description="Print what an fkmujoco Rerun recording holds: episode or experiment, "
        "plan, defense, ball, outcome, duration and entities. Open it in the viewer with "
        "`rerun FILE.rrd`.",
    )
    p.add_argument("file", metavar="FILE", help="a .rrd written by kick/truth/learn --record")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


def _fmt_ball(ball) -> str:
    try:
        return f"({float(ball[0]):.2f}, {float(ball[1]):.2f})"
    except (TypeError, ValueError, IndexError):
        return "?"


def _episode_lines(doc: dict) -> list[str]:
    info = doc.get("info", {})
    reward = info.get("reward")
    lines = [
        f"plan:      {info.get('plan', '?')}",
        f"defense:   {info.get('defense', '?')}",
        f"ball:      {_fmt_ball(info.get('ball'))}",
        f"outcome:   {info.get('outcome', '?')}"
        + (f" (reward {reward:g})" if reward is not None else ""),
    ]
    if info.get("finished") is False:  # an SSLFreeKick-v0 episode cut short (TimeLimit)
        lines[-1] = "outcome:   none: the episode was cut short before the referee decided"
    if info.get("receiver") is not None:
        lines.append(f"receiver:  {info['receiver']}")
    if info.get("kick_time") is not None:
        lines.append(f"kick at:   {float(info['kick_time']):.2f} s")
    if info.get("seed") is not None:
        lines.append(f"seed:      {info['seed']}")
    events = doc.get("events", [])
    if events:
        kinds = ", ".join(f"{e['kind']}@{e['t']:.2f}" for e in events)
        lines.append(f"events:    {kinds}")
    if info.get("synthetic"):
        lines.append("note:      synthetic episode (not simulated)")
    return lines


def _experiment_lines(doc: dict) -> list[str]:
    info, summary = doc.get("info", {}), doc.get("summary", {})
    lines = [
        f"policy:    {info.get('policy', '?')}",
        f"defense:   {info.get('defense', '?')}",
        f"plans:     {', '.join(info.get('plans', []))}",
        f"grid:      {len(info.get('grid_x', []))} x {len(info.get('grid_y', []))}",
        f"runs:      {summary.get('runs', '?')}, kicks: {summary.get('kicks', '?')}",
    ]
    if summary.get("mean_reward") is not None:
        lines.append(f"reward:    {summary['mean_reward']:.3f} mean")
    for policy, c in (summary.get("regret_curves") or {}).items():
        if c.get("final_mean") is not None:
            lines.append(
                f"regret:    {policy} {c['final_mean']:.3f} +- {c['final_ci95']:.3f} "
                f"after {c['kicks']} kicks"
            )
    return lines


def _environment_lines(env: dict | None) -> list[str]:
    """What wrote the file (its ``environment`` recording property)."""
    if not env:
        return ["written by: (not recorded)"]
    packages = ", ".join(f"{k} {v}" for k, v in (env.get("packages") or {}).items())
    return [
        f"python:    {env.get('python', '?')}",
        f"packages:  {packages}",
        f"cpu:       {env.get('cpu', '?')}",
        f"commit:    {env.get('commit', '?')}",
    ]


def run(args: argparse.Namespace) -> int:
    from fkmujoco.recording.reader import read_recording

    rec = read_recording(args.file)
    if args.json:
        print(json.dumps(rec.summary(), indent=2))
        return 0
    lines = [f"file:      {rec.path}", f"kind:      {rec.kind}"]
    if rec.kind == "episode":
        lines += _episode_lines(rec.document)
    elif rec.kind == "experiment":
        lines += _experiment_lines(rec.document)
    if rec.duration is not None:
        lines.append(f"duration:  {rec.duration:.2f} s sim time")
    if rec.frames is not None:
        lines.append(f"frames:    {rec.frames}")
    if rec.kicks is not None:
        lines.append(f"kick axis: {rec.kicks} steps")
    lines += _environment_lines(rec.environment)
    lines.append(f"timelines: {', '.join(rec.timelines) or '(static only)'}")
    lines.append(f"entities:  {len(rec.entities)}")
    lines += [f"  {e}" for e in rec.entities]
    print("\n".join(lines))
    return 0
