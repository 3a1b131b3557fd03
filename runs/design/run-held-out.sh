#!/bin/bash
# The design study after its searches (runs/design/README.md): the held-out verdicts and
# cross table, then the plan set's truth maps at full size (960 kicks per plan and
# defense, the 32-spot grid, seed 0). A hand-drawn plan of the set is not replayed: its
# committed kicks (runs/paper/truth-D, runs/plans-principled/truth-D; same game, grid and
# seed, each row with its own seed) are taken over into the new table first, and
# `truth` plays only the designed plans' kicks.
# Run from a worktree at the study's commit: nice -n 19 bash runs/design/run-held-out.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
echo "== held-out $(date -u +%FT%TZ)"
.venv/bin/fkmujoco held-out --config runs/design/held-out.toml --no-progress
for d in time angle combined; do
  out=runs/design/truth-$d
  echo "== truth $d $(date -u +%FT%TZ)"
  # At commit 2f79559 a Python snippet here copied fk4's rows from the two sources and
  # truth.json's seed_plan_index was written by hand; `--take-over` does the same with
  # its checks (tests/test_truth_compose.py composes these folders again from the
  # committed sources and gets the same rows and record). The sources were played on
  # a Xeon under MuJoCo 4.1.0: elsewhere --allow-mixed admits them, and each row taken
  # over then records their versions.
  # The study ran the equivalent flags: --defense "$d" --plans
  # runs/design/held-out/plan-set.toml --kicks-per-plan 960 --grid 0.5 --seed 0 --out
  # "$out" (tests/test_experiments_config.py holds the config to the committed truth.json).
  .venv/bin/fkmujoco truth --config "runs/design/truth-$d.toml" --no-progress \
    --take-over "runs/paper/truth-$d" --take-over "runs/plans-principled/truth-$d"
done
echo "== done $(date -u +%FT%TZ)"
