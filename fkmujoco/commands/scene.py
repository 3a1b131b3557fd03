"""``fkmujoco scene --out FILE.xml``: the composed scene as plain MJCF."""

from __future__ import annotations

import argparse

from fkmujoco.constants import FIELDS
from fkmujoco.errors import UserError
from fkmujoco.files import check_output_file, write_atomic


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "scene",
        help="write the composed MuJoCo scene (field, goals, ball, 6 + 6 robots) as MJCF",
        description="Write the composed scene as one self-contained MJCF file that "
        "mujoco.MjModel.from_xml_path loads and MuJoCo's viewer opens "
        "(python -m mujoco.viewer --mjcf FILE.xml).",
    )
    p.add_argument("--out", required=True, metavar="FILE.xml", help="where to write the MJCF")
    p.add_argument("--force", action="store_true", help="replace the --out file if it exists")
    p.add_argument(
        "--field",
        default="2015",
        help=f"field geometry: {', '.join(FIELDS)} (default 2015, the paper's)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.physics.scene import SceneOptions, scene_xml

    if args.field not in FIELDS:
        raise UserError(f"unknown field {args.field!r} (choose from {', '.join(FIELDS)})")
    out = check_output_file(args.out, "--out", force=args.force)
    write_atomic(out, scene_xml(SceneOptions(field=FIELDS[args.field])))
    print(f"wrote {out}")
    return 0
