#!/usr/bin/env bash
# The peer runs of experiments/peers/sb3.yaml (issue 50), one after another on one core, seed by
# seed (every learner at the first seed, then the next), each by python/peers/sb3_peers.py (which
# resumes from its checkpoint). A run another lane is training (its lock held) or that is
# trained is skipped, so running this twice gives two lanes. Then `repro peers` evaluates,
# adopts and locks what is trained.
#
#   PY=work/sb3/bin/python scripts/peers.sh          every run of the manifest
#   PY=work/sb3/bin/python scripts/peers.sh 0 1 2    the runs of these seeds
set -euo pipefail
cd "$(dirname "$0")/.."
py=${PY:-work/sb3/bin/python}
manifest=experiments/peers/sb3.yaml
store=$(basename "$manifest" .yaml)
read -r learners seeds < <("$py" -c '
import sys, yaml
m = yaml.safe_load(open(sys.argv[1]))
print(",".join(m["learners"]), ",".join(map(str, m["seeds"])))' "$manifest")
[ $# -gt 0 ] && seeds=$(IFS=,; echo "$*")
out=work/peers/$store
mkdir -p "$out"
for seed in ${seeds//,/ }; do
    for learner in ${learners//,/ }; do
        run=$learner-s$seed
        [ -f "$out/$run/made.yaml" ] && continue
        # Another lane holds it: leave it to that lane.
        flock -n "$out/$run.lock" "$py" python/peers/sb3_peers.py --learner "$learner" --seed "$seed" \
            >> "$out/$run.log" 2>&1 || { [ -f "$out/$run/made.yaml" ] || echo "$run: not trained here (another lane, or it failed: $out/$run.log)"; }
    done
done
