#!/bin/bash
# The design study after its searches (runs/design/README.md): the held-out verdicts and
# cross table, then the plan set's truth maps at full size (960 kicks per plan and
# defense, the 32-spot grid, seed 0). A hand-drawn plan of the set is not replayed: its
# committed kicks (runs/paper/truth-D, runs/plans-principled/truth-D; same game, grid and
# seed, each row with its own seed) are copied into the new table first, and `truth`
# resumes from them, playing only the designed plans' kicks.
# Run from a worktree at the study's commit: nice -n 19 bash runs/design/run-held-out.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
echo "== held-out $(date -u +%FT%TZ)"
.venv/bin/fkmujoco held-out --config runs/design/held-out.toml --no-progress
for d in time angle combined; do
  out=runs/design/truth-$d
  echo "== truth $d $(date -u +%FT%TZ)"
  if [ ! -e "$out/kicks.csv" ]; then
    mkdir -p "$out"
    .venv/bin/python - "$d" "$out" <<'PY'
import csv, sys
from fkmujoco.experiments.truth import KICK_FIELDS, kick_table
from fkmujoco.game.plans import load_plans
d, out = sys.argv[1], sys.argv[2]
ids = [p.id for p in load_plans("runs/design/held-out/plan-set.toml")]
rows = []
for src in (f"runs/paper/truth-{d}/kicks.csv", f"runs/plans-principled/truth-{d}/kicks.csv"):
    rows += [r for r in kick_table(src).read() if r["plan"] in ids]
t = kick_table(f"{out}/kicks.csv")
t.open(rows)
t.close()
print(f"reused {len(rows)} committed kicks of {sorted({r['plan'] for r in rows})} against {d}")
PY
  fi
  # the study ran the equivalent flags: --defense "$d" --plans runs/design/held-out/plan-set.toml
  # --kicks-per-plan 960 --grid 0.5 --seed 0 --out "$out" (tests/test_experiments_config.py
  # holds the config to the committed truth.json)
  .venv/bin/fkmujoco truth --config "runs/design/truth-$d.toml" --no-progress
done
echo "== done $(date -u +%FT%TZ)"
