#!/bin/bash
# The design study's three searches, one after another (runs/design/README.md).
# Run from a worktree at the study's commit: nice -n 19 bash runs/design/run-searches.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
for d in time angle combined; do
  echo "== search $d $(date -u +%FT%TZ)"
  .venv/bin/fkmujoco design --config runs/design/search-$d.toml --no-progress
done
echo "== done $(date -u +%FT%TZ)"
