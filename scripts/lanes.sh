#!/usr/bin/env bash
# Lanes of `repro lane` (docs/CODE_MAP.md), one after another: each the tracking run of
# experiments/table6.yaml under an optional profile that varies one axis of the reference
# (wide128, wide400, long-reference, long-literal, long-b1024), trained with a snapshot every
# tenth of its budget, each measured on the learning study's 1,000 episodes into
# work/lanes/study-rows.csv as it is written, then adopted into results/<profile>/runs/. Run
# it twice for two lanes side by side; a stopped lane resumes from its checkpoint.
#
#   scripts/lanes.sh LANE... [-- ARGS]   LANE = profile:algorithm:seed, e.g. long-literal:ddpg3c:0;
#                                        ARGS go to every `repro lane` (a study's arm: --set …)
#
# Then `repro run experiments/table5.yaml experiments/table6.yaml experiments/fig8.yaml
# --profile P --adopt` evaluates and locks a profile once all of its runs are there.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${REPRO:-target/release/repro}
# Lanes train with the binary they started with (a copy kept beside them), so that a rebuild
# while a run trains changes none of its bytes; only a binary that runs as repro is kept.
trainer=work/lanes/repro-train
if [ ! -x "$trainer" ]; then
  "$bin" --version 2>/dev/null | grep -q '^repro ' || { echo "REPRO=$bin: not a repro binary" >&2; exit 2; }
  mkdir -p work/lanes && cp "$bin" "$trainer.tmp" && mv "$trainer.tmp" "$trainer"
fi
lanes=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do lanes+=("$1"); shift; done
[ "${1:-}" = -- ] && shift
for lane in "${lanes[@]}"; do
  IFS=: read -r profile algorithm seed <<< "$lane"
  adopt=(--adopt)
  [ $# -gt 0 ] && adopt=()
  "$trainer" lane experiments/table6.yaml --profile "$profile" --algorithm "$algorithm" \
    --seed "$seed" --threads "${THREADS:-1}" "${adopt[@]}" "$@"
done
