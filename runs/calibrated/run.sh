#!/usr/bin/env bash
# The draft set's truth maps with the calibrated pass score, at the study's size and seeds
# (4 x 5760 kicks; resumable). First the randomized sample and the fit that make the score:
#   python -m studies.pass_calibration run runs/calibrated/sample --workers 2
#   python -m studies.pass_calibration fit runs/calibrated/sample
# Run from the repository root: bash runs/calibrated/run.sh
set -euo pipefail
for d in time angle combined none; do
  .venv/bin/fkmujoco truth --config runs/calibrated/truth-$d.toml --no-progress
done
