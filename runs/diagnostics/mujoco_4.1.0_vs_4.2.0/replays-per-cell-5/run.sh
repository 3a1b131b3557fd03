#!/bin/bash
# From /work/wt-replay (main at 9343a44, MuJoCo 4.2.0 locked), nice 19.
cd /work/wt-replay
for d in time angle combined; do
  nice -n 19 .venv/bin/fkmujoco truth --defense $d --kicks-per-plan 32 --seed 7 --out /work/refstudy42/truth-$d --allow-dirty --no-progress > /work/replay42/ref-$d.log 2>&1
  echo "$(date +%T) ref $d rc=$?" >> /work/replay42/log
done
for d in time angle combined none; do
  s=$(date +%s)
  nice -n 19 .venv/bin/fkmujoco replay runs/paper/truth-$d --per-cell 5 --seed 1 --json --no-progress > /work/replay42/replay-$d.json 2> /work/replay42/replay-$d.err
  echo "$(date +%T) replay $d rc=$? seconds=$(( $(date +%s) - s ))" >> /work/replay42/log
done
