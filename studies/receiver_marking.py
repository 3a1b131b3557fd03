"""Per plan and defense, over the 32 grid spots: the share of spots where the receiver
the kicker picks is unmarked before the kick and in flight (transects.flight_marking)."""

import sys

from fkmujoco.experiments.transects import flight_marking
from fkmujoco.game.plans import load_plans
from fkmujoco.geometry import forward_left_grid

plans = load_plans(sys.argv[1] if len(sys.argv) > 1 else None)
spots = forward_left_grid()
for p in plans:
    cells = []
    for m in ("time", "angle", "combined"):
        r = [flight_marking(m, p, s) for s in spots]
        before = sum(not x["marked_before"] for x in r if x["receiver"] is not None) / len(r)
        flight = sum(not x["marked_in_flight"] for x in r if x["receiver"] is not None) / len(r)
        cells.append(f"{m} {before:.2f} / {flight:.2f}")
    print(f"| {p.id} {p.name} | " + " | ".join(cells) + " |", flush=True)
