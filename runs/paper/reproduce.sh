#!/usr/bin/env bash
# The whole study behind docs/reports/reproduction.md. Every step is resumable: run the
# script again after an interruption and it continues where it stopped.
#   bash runs/paper/reproduce.sh            (45-55 min on this 2-core machine on 2026-12-13, at the sizes set in the configs)
set -euo pipefail
cd "$(dirname "$0")/../.."
F=.venv/bin/fkmujoco
t0=$(date +%s)
for d in time angle combined none; do
  $F truth --config runs/paper/truth-$d.toml --no-progress
done
for d in time angle combined; do
  $F learn --config runs/paper/learn-$d.toml > /dev/null
done
# the shot-blocking variants: known opponents of the controls' library learner
# (library-loo-variants; runs/variants/README.md), about 75 min more
for d in time angle combined; do
  $F truth --config runs/variants/truth-$d-shotblock.toml --no-progress
done
.venv/bin/python -m studies.reproduce --started "$t0"
