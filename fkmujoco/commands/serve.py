"""``fkmujoco serve``: the MuJoCo world as an SSL simulator (docs/ssl.md)."""

from __future__ import annotations

import argparse
import json
import logging
import sys

from fkmujoco.errors import UserError

TIME_MODES = ("realtime", "lockstep", "fast")
REALISM = ("none", "study", "realistic")
"""The profiles' names for --help (a test holds them to fkmujoco.ssl.realism.PROFILES)."""


def _address(text: str) -> tuple[str, int]:
    host, sep, port = text.rpartition(":")
    try:
        number = int(port)
    except ValueError:
        number = -1
    if not sep or not host or not 0 <= number <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not HOST:PORT")
    return host, number


def _port(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = -1
    if not 0 <= n <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number 0-65535")
    return n


def _whole(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "serve",
        help="run the world as an SSL simulator: simulation protocol, vision and referee",
        description="The MuJoCo world behind the SSL simulation protocol (UDP 10300 control, "
        "10301 blue, 10302 yellow), sending SSL-Vision packets (127.0.0.1:10020, or "
        "224.5.23.2:10020 with --multicast) and Referee messages (127.0.0.1:10003, or "
        "224.5.23.1:10003). Either team can be fkmujoco's own AI: --blue DEFENSE, --yellow "
        "PLAN (or 'plans'); with --free-kicks N the referee plays the study's free kicks and "
        "writes kicks.csv (the truth study's table) to --out. See docs/ssl.md.",
    )
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (127.0.0.1)")
    p.add_argument("--control-port", type=_port, default=10300, metavar="PORT")
    p.add_argument("--blue-port", type=_port, default=10301, metavar="PORT")
    p.add_argument("--yellow-port", type=_port, default=10302, metavar="PORT")
    p.add_argument(
        "--vision-address",
        type=_address,
        metavar="HOST:PORT",
        help="where vision goes (127.0.0.1:10020; with --multicast 224.5.23.2:10020)",
    )
    p.add_argument(
        "--referee-address",
        type=_address,
        metavar="HOST:PORT",
        help="where referee messages go (127.0.0.1:10003; with --multicast 224.5.23.1:10003)",
    )
    p.add_argument("--no-referee", action="store_true", help="send no referee messages")
    p.add_argument(
        "--multicast",
        action="store_true",
        help="vision and referee to the league's multicast groups",
    )
    p.add_argument(
        "--multicast-interface",
        metavar="ADDR",
        help="local interface address to multicast from (default: the system's)",
    )
    p.add_argument(
        "--time-mode",
        choices=TIME_MODES,
        default="realtime",
        help="realtime (default), lockstep (one frame per set of commands), fast",
    )
    p.add_argument(
        "--lockstep-timeout",
        type=_number,
        default=1.0,
        metavar="SEC",
        help="lockstep: step without commands after this wait (default 1 s)",
    )
    p.add_argument(
        "--yellow",
        default="network",
        help="network (default), a plan id, or 'plans' (every plan in turn)",
    )
    p.add_argument("--blue", default="network", help="network (default) or a defense name")
    p.add_argument("--field", default="2015", help="2015 (default) or divb")
    p.add_argument("--realism", default="none", help=f"vision realism: {', '.join(REALISM)}")
    p.add_argument("--seed", type=_whole, default=0, help="base seed (default 0)")
    p.add_argument(
        "--free-kicks",
        type=_whole,
        default=0,
        metavar="N",
        help="play N of the study's free kicks, then stop (default 0: free play)",
    )
    p.add_argument(
        "--ball-spots", default="quadrant", help="quadrant (the study's grid, default) or X,Y"
    )
    p.add_argument(
        "--setup-time",
        type=_number,
        metavar="SEC",
        help="STOP before each free kick (default 2 s with a network team, else 0)",
    )
    p.add_argument("--free-kick", choices=("direct", "indirect"), default="direct")
    p.add_argument("--plans", metavar="FILE", help="plan file (default: the built-in six)")
    p.add_argument(
        "--plan-name",
        default="network",
        help="the kick table's plan label for a network attack (default network)",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        help="with --free-kicks: folder for kicks.csv (default runs/serve-Y-B)",
    )
    p.add_argument(
        "--ready-file",
        metavar="FILE",
        help="write the bound ports as JSON here once listening (for scripts)",
    )
    p.add_argument("--frames", type=_whole, metavar="N", help="stop after N frames")
    p.add_argument("--seconds", type=_number, metavar="SEC", help="stop after SEC wall seconds")
    p.add_argument("--quiet", action="store_true", help="log warnings only")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.store import write_config
    from fkmujoco.ssl.server import (
        REFEREE_GROUP,
        REFEREE_PORT,
        VISION_GROUP,
        VISION_PORT,
        Addresses,
        run_server,
    )
    from fkmujoco.ssl.world import WorldConfig

    logging.basicConfig(
        level=logging.WARNING if args.quiet else logging.INFO,
        format="fkmujoco serve: %(message)s",
        stream=sys.stderr,
    )
    config = WorldConfig(
        yellow=args.yellow,
        blue=args.blue,
        field=args.field,
        realism=args.realism,
        seed=args.seed,
        free_kicks=args.free_kicks,
        ball_spots=args.ball_spots,
        setup_time=args.setup_time,
        free_kick=args.free_kick,
        plans_file=args.plans,
        plan_name=args.plan_name,
    )
    config.validate()
    if args.frames is not None and args.frames < 1:
        raise UserError(f"--frames {args.frames} must be >= 1")
    if args.seconds is not None and not args.seconds > 0:
        raise UserError(f"--seconds {args.seconds} must be > 0")
    group = args.multicast
    vision = args.vision_address or ((VISION_GROUP if group else "127.0.0.1"), VISION_PORT)
    referee = args.referee_address or ((REFEREE_GROUP if group else "127.0.0.1"), REFEREE_PORT)
    addresses = Addresses(
        host=args.host,
        control_port=args.control_port,
        blue_port=args.blue_port,
        yellow_port=args.yellow_port,
        vision=vision,
        referee=None if args.no_referee else referee,
        multicast_interface=args.multicast_interface,
    )
    out = None
    if config.free_kicks:
        out = args.out or f"runs/serve-{config.yellow}-{config.blue}"

    def ready(server) -> None:
        ports = server.ports
        info = {
            **ports,
            "host": args.host,
            "vision": list(server.vision_address),
            "referee": None if addresses.referee is None else list(addresses.referee),
        }
        logging.getLogger("fkmujoco.ssl").info(
            "listening on %s: control %d, blue %d, yellow %d; vision to %s:%d; %s time",
            args.host,
            ports["control"],
            ports["blue"],
            ports["yellow"],
            *server.vision_address,
            args.time_mode,
        )
        if args.ready_file:
            from pathlib import Path

            write_config(Path(args.ready_file), info)

    summary = run_server(
        config,
        addresses,
        time_mode=args.time_mode,
        out_dir=out,
        lockstep_timeout=args.lockstep_timeout,
        frames=args.frames,
        seconds=args.seconds,
        ready=ready,
    )
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        rate = summary["sim_seconds"] / max(summary["wall_seconds"], 1e-9)
        print(
            f"served {summary['frames']} frames ({summary['sim_seconds']:.1f} s simulated, "
            f"{rate:.1f}x real time); {summary['free_kicks']} free kicks, "
            f"{summary['goals']} goals" + (f"; wrote {out}/kicks.csv" if out else "")
        )
    return 0
