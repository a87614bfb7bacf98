#!/usr/bin/env bash
# Tracking runs of the optional profiles that study one axis of the reference (issue 22's width
# ladder, issue 34's step budget), trained with snapshots that are evaluated on the learning
# study's 1,000 episodes (evaluation seed 0) as soon as each is written, so that a run still
# training already answers part of its question. Each lane's run is exactly a run of a manifest
# profile (experiments/table6.yaml: the same training spec, so the same run name); a stopped
# lane resumes from its checkpoint and skips what is measured.
#
#   scripts/lanes.sh LANE...      LANE = profile:algorithm:seed, e.g. long-literal:ddpg3c:0
#   scripts/lanes.sh --adopt      copy the finished runs into results/<profile>/runs/
#
# Profiles (the settings below are experiments/profiles/profiles.yaml's own; adoption checks the spec):
#   wide128, wide400   the reference with 128-128 and 400-300 networks, 400k steps
#   long-reference     the reference, 3.2 M steps (the paper's budget, Table 5)
#   long-literal       the literal reading (SPEC's world, d in r_pro in metres, γ 0.99), 3.2 M
#   long-b1024         long-reference at the paper's batch 1024
# and the arms of issue 46's study (docs/LEARNING.md, "What the UAV sees"), which are not
# profiles: their rows go to the study, never into a store (--adopt skips them). Each is the
# reference's DDPG-3C tracking but for one reading, 800k steps, a snapshot every 80k:
#   s46-axis           d_obs per axis (--obstacle-reading per_axis)
#   s46-discs          d_obs of the discs only (--obstacle-reading discs)
#   s46-ou             Ornstein-Uhlenbeck exploration, theta 0.15, sigma 0.2 (DDPG's)
#   s46-r50, s46-r100  d_target normalized by 50 m, 100 m (d_obs by 50 m, as the reference)
#   s46-b1024          Table 2's batch 1024
# Lanes run one after another, each on THREADS threads (default 1; the bytes are the same on
# one or two); run the script twice for two lanes side by side. Snapshot rows go to
# work/lanes/study-rows.csv, in the learning study's format (results/study/study.csv); then
# `repro run experiments/table5.yaml experiments/table6.yaml experiments/fig8.yaml --profile P --adopt`
# evaluates and locks an adopted profile once all of its runs are there.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${REPRO:-target/release/repro}
out=work/lanes
mkdir -p "$out"
# Training resumes with the binary it started with (a copy kept beside the runs), so that a
# rebuild while a run trains changes none of its bytes; snapshots are evaluated with `bin`.
trainer_bin=$out/repro-train
# Only a binary that runs as repro is kept (a bad REPRO was copied and kept for every later
# lane; issue 47), and the copy lands whole or not at all.
if [ ! -x "$trainer_bin" ]; then
  "$bin" --version 2>/dev/null | grep -q '^repro ' || { echo "REPRO=$bin: not a repro binary" >&2; exit 2; }
  cp "$bin" "$trainer_bin.tmp" && mv "$trainer_bin.tmp" "$trainer_bin"
fi
csv=$out/study-rows.csv
[ -f "$csv" ] || echo "variant,task,algorithm,hidden,seed,flags,steps,collision_rate,tracking_success,reached_any,reached_safely,found,coverage,mean_return" > "$csv"
reference_world=(--proximity-unit 200 --target-offset-range 25 --obstacle-offset-range 50)

# A profile's settings: hidden, steps, batch, snapshots, the world and γ flags, and the
# learning study's name of the setting (the variant's stem).
profile_settings() {
  local every=40000 count=9
  world=("${reference_world[@]}") gamma=(--gamma 0.95) batch=256 hidden=64,64 steps=400000
  explore=() adoptable=1
  case $1 in
    wide128) hidden=128,128 stem=u200-r25-o50-g0.95-h128x128 ;;
    wide400) hidden=400,300 stem=u200-r25-o50-g0.95-h400x300 ;;
    long-reference) steps=3200000 stem=u200-r25-o50-g0.95-3200k ;;
    long-b1024) steps=3200000 batch=1024 stem=u200-r25-o50-g0.95-bs1024-3200k ;;
    long-literal) steps=3200000 world=() gamma=() stem=literal-3200k ;;
    s46-axis) world+=(--obstacle-reading per_axis) stem=u200-r25-o50-g0.95-axis ;;
    s46-discs) world+=(--obstacle-reading discs) stem=u200-r25-o50-g0.95-discs ;;
    s46-ou) explore=(--exploration ou --exploration-sigma 0.2) stem=u200-r25-o50-g0.95-ou ;;
    s46-r50) world=(--proximity-unit 200 --target-offset-range 50 --obstacle-offset-range 50) stem=u200-r50-o50-g0.95 ;;
    s46-r100) world=(--proximity-unit 200 --target-offset-range 100 --obstacle-offset-range 50) stem=u200-r100-o50-g0.95 ;;
    s46-b1024) batch=1024 stem=u200-r25-o50-g0.95-bs1024 ;;
    *) echo "unknown profile: $1 (wide128, wide400, long-reference, long-literal, long-b1024, s46-*)" >&2; exit 2 ;;
  esac
  [ "$steps" -gt 400000 ] && every=400000 count=7
  if [[ $1 == s46-* ]]; then
    steps=800000 every=80000 count=9 adoptable=0 stem=$stem-800k
  fi
  snaps=$(seq -s, "$every" "$every" $((every * count)))
}

# A lane's fields are checked before any of them reaches a command: no data is evaluated.
lane_dir() {
  local profile=$1 algorithm=$2 seed=$3
  [[ $profile =~ ^[a-z0-9-]+$ ]] || { echo "bad profile: $profile" >&2; exit 2; }
  [[ $algorithm =~ ^(ddpg|td3|ddpg3c)$ ]] || { echo "bad algorithm: $algorithm" >&2; exit 2; }
  [[ $seed =~ ^[0-9]+$ ]] || { echo "bad seed: $seed" >&2; exit 2; }
  echo "$out/$profile/tracking-$algorithm-s$seed"
}

# Evaluates every snapshot of `dir` not yet measured.
measure() {
  local dir=$1 algorithm=$2 seed=$3 actor at variant flags
  variant=trk-$algorithm-$stem-s$seed
  flags="${world[*]} ${gamma[*]} ${explore[*]}"
  flags=${flags% }
  flags=${flags# }
  # The snapshots, and the final actor as the last point.
  for actor in "$dir"/actor-*.safetensors "$dir"/actor.safetensors; do
    [ -f "$actor" ] || continue
    at=${actor##*/actor-}
    at=${at%.safetensors}
    [ "$actor" = "$dir/actor.safetensors" ] && at=$steps
    [[ $at =~ ^[0-9]+$ ]] || continue
    # The name and the steps compared as text, field by field (a name is never a pattern).
    awk -F, -v name="$variant" -v steps="$at" '$1 == name && $7 == steps { found = 1 } END { exit !found }' "$csv" && continue
    "$bin" evaluate --task tracking --policy "$actor" --episodes 1000 --seed 0 --threads 1 \
      --out "$dir/eval-$at.yaml" "${world[@]}" > /dev/null 2>&1
    python3 - "$dir/eval-$at.yaml" "$variant,tracking,$algorithm,${hidden//,/-},$seed,${flags// /_},$at" >> "$csv" <<'PY'
import sys, yaml
m = yaml.safe_load(open(sys.argv[1]))
rate = lambda k: f"{m[k]['rate']:.4f}" if k in m else ""
print(",".join([sys.argv[2], rate("collisions"), rate("tracking_success"), rate("reached_any"),
                rate("reached_safely"), rate("found"), f"{m['coverage']:.4f}",
                f"{m['mean_return']:.2f}"]))
PY
  done
}

# Each finished run goes into its profile's store under its run name (the sha256 of its
# spec.yaml, as `repro run` names it), without its snapshots and their evaluations.
adopt() {
  local dir profile algorithm seed id dest f
  for dir in "$out"/*/tracking-*; do
    [ -f "$dir/metrics.yaml" ] || continue
    profile=$(basename "$(dirname "$dir")")
    algorithm=$(sed -n 's/^algorithm: //p' "$dir/spec.yaml")
    seed=$(sed -n 's/^seed: //p' "$dir/spec.yaml")
    # The destination is built from these: each is checked, never taken as a path (issue 38).
    profile_settings "$profile"
    [ "$adoptable" = 1 ] || continue
    [[ $algorithm =~ ^(ddpg|td3|ddpg3c)$ ]] || { echo "$dir/spec.yaml: bad algorithm: $algorithm" >&2; exit 2; }
    [[ $seed =~ ^[0-9]+$ ]] || { echo "$dir/spec.yaml: bad seed: $seed" >&2; exit 2; }
    id=$(sha256sum < "$dir/spec.yaml" | cut -c1-12)
    dest=results/$profile/runs/tracking-$algorithm-s$seed-$id
    [ -e "$dest" ] && continue
    local files=(actor.safetensors critics.safetensors episodes.csv q.csv spec.yaml provenance.yaml metrics.yaml)
    # An incomplete run is left where it is: nothing is staged in the store for it (a failed
    # copy left a `.adopting` folder in a committed store; issue 47).
    local missing=()
    for f in "${files[@]}"; do [ -f "$dir/$f" ] || missing+=("$f"); done
    if [ ${#missing[@]} -gt 0 ]; then
      echo "$dir: not finished (no ${missing[*]}): not adopted" >&2
      continue
    fi
    rm -rf "$dest.adopting"
    mkdir -p "$dest.adopting"
    for f in "${files[@]}"; do
      cp "$dir/$f" "$dest.adopting/$f" || { rm -rf "$dest.adopting"; exit 1; }
    done
    mv "$dest.adopting" "$dest"
    echo "adopted $dir as $dest"
  done
}

if [ "${1:-}" = "--adopt" ]; then
  adopt
  exit 0
fi

for lane in "$@"; do
  IFS=: read -r profile algorithm seed <<< "$lane"
  dir=$(lane_dir "$profile" "$algorithm" "$seed")
  profile_settings "$profile"
  mkdir -p "$dir"
  if [ ! -f "$dir/metrics.yaml" ]; then
    "$trainer_bin" train --task tracking --algorithm "$algorithm" --steps "$steps" --batch "$batch" \
      --hidden "$hidden" --seed "$seed" --threads "${THREADS:-1}" --eval-episodes 10000 --eval-seed 0 \
      --snapshots "$snaps" "${gamma[@]}" "${explore[@]}" "${world[@]}" --out "$dir" > "$dir.log" 2>&1 &
    trainer=$!
    # Snapshots measured every minute; a trainer that stops is noticed within 5 s.
    while kill -0 "$trainer" 2> /dev/null; do
      measure "$dir" "$algorithm" "$seed"
      for _ in 1 2 3 4 5 6 7 8 9 10 11 12; do
        kill -0 "$trainer" 2> /dev/null || break
        sleep 5
      done
    done
    wait "$trainer" || { echo "training failed: $dir.log says:" >&2; tail -5 "$dir.log" >&2; exit 1; }
  fi
  measure "$dir" "$algorithm" "$seed"
  echo "done: $dir"
done
