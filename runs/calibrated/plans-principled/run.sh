#!/usr/bin/env bash
# The principled plan set's truth maps with the calibrated pass score, at the study's size
# and seeds (3 x 5760 kicks; resumable). Run from the repository root:
#   bash runs/calibrated/plans-principled/run.sh
set -euo pipefail
for d in time angle combined; do
  .venv/bin/fkmujoco truth --config runs/calibrated/plans-principled/truth-$d.toml --no-progress
done
