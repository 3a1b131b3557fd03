#!/usr/bin/env bash
# The principled plan set's truth maps at the study's size (3 x 5760 kicks; resumable).
# Run from the repository root: bash runs/plans-principled/run.sh
set -euo pipefail
for d in time angle combined; do
  .venv/bin/fkmujoco truth --config runs/plans-principled/truth-$d.toml --no-progress
done
