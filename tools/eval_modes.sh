#!/usr/bin/env bash
# The headline table: every planner mode on the three paper worlds, N jittered episodes each,
# the full stack (FastSLAM with 30 particles, the planner on the SLAM pose).
#   bash tools/eval_modes.sh [EPISODES] [OUT_DIR]      (default 100, runs/eval)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-100}
OUT=${2:-runs/eval}
mkdir -p "$OUT"
echo "| world | mode | episodes | success | collision | timeout | SPL | time s | path m | ATE m |" > "$OUT/table.md"
echo "|---|---|---|---|---|---|---|---|---|---|" >> "$OUT/table.md"
for w in two_static four_static dynamic; do
  for m in hybrid d3qn classical; do
    build/activeslam_eval --world $w --mode $m --episodes "$N" --seed 1 --out "$OUT/$w-$m" 2>/dev/null \
      | tail -n 1 >> "$OUT/table.md"
  done
done
cat "$OUT/table.md"
