"""Per plan and defense, over the 32 grid spots: the share of spots where the receiver
the kicker picks is unmarked before the kick and in flight
(:func:`fkmujoco.game.static_decisions.flight_marking`; no physics).

    python -m studies.receiver_marking [PLANS]

prints one Markdown row per plan of PLANS (a plan file; default: the package's draft
set), as runs/plans-principled/README.md tabulates them.
"""

import argparse
from collections.abc import Iterator, Sequence

from fkmujoco.game.plans import load_plans
from fkmujoco.game.static_decisions import flight_marking
from fkmujoco.geometry import forward_left_grid
from studies._cli import run_study, study_parser

DEFENSES = ("time", "angle", "combined")


def marking_rows(plans_file: str | None = None) -> Iterator[str]:
    """One row a plan: ``| id name | time B / F | angle B / F | combined B / F |``, B the
    share of spots whose receiver is unmarked before the kick, F in flight."""
    plans = load_plans(plans_file)
    spots = forward_left_grid()
    for p in plans:
        cells = []
        for m in DEFENSES:
            r = [flight_marking(m, p, s) for s in spots]
            before = sum(not x["marked_before"] for x in r if x["receiver"] is not None) / len(r)
            flight = sum(not x["marked_in_flight"] for x in r if x["receiver"] is not None) / len(r)
            cells.append(f"{m} {before:.2f} / {flight:.2f}")
        yield f"| {p.id} {p.name} | " + " | ".join(cells) + " |"


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.receiver_marking", __doc__)
    p.add_argument("plans", metavar="PLANS", nargs="?", help="a plan file (default: the draft set)")
    return p


def _run(a: argparse.Namespace) -> None:
    for row in marking_rows(a.plans):
        print(row, flush=True)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.receiver_marking [PLANS]``."""
    return run_study(build_parser(), _run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
