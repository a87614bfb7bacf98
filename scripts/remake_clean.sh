#!/usr/bin/env bash
# A committed profile made again from nothing by a binary built from a clean, committed tree,
# so that its runs' provenance names a commit a reader can check out and rebuild. The remade
# store must lock the committed bytes exactly (`repro compare-lock`: "lock the same bytes", on
# the kernel the runs recorded); only then is each run's provenance.yaml, which the lock leaves
# out (it holds the wall time), copied over the committed one. Nothing else in results/ changes.
# Only the runs whose provenance names a dirty commit are trained again: the clean ones are put in
# the remade store as they are, and `repro run --adopt` adopts them as it adopts a cluster's runs
# (their spec checked, their actor re-evaluated against their metrics).
#
#   scripts/remake_clean.sh PROFILE [JOBS]      e.g. scripts/remake_clean.sh literal
#
# The remade store is work/remake/ (ignored): a stopped remake resumes its runs from their
# checkpoints when started again with the same commit checked out.
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:?usage: scripts/remake_clean.sh PROFILE [JOBS]}
jobs=${2:-2}
[[ $profile =~ ^[a-z0-9_]+$ ]] || { echo "bad profile name: $profile" >&2; exit 2; }
[[ $jobs =~ ^[0-9]+$ ]] || { echo "bad job count: $jobs" >&2; exit 2; }
committed=results/$profile
[ -f "$committed/repro.lock" ] || { echo "no committed profile: $committed/repro.lock" >&2; exit 2; }
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then
    echo "the tree has uncommitted changes: commit them first (the point is a clean binary)" >&2
    exit 2
fi
cargo build --release
bin=target/release/repro
out=work/remake
# The committed runs made from a clean tree are seeded into the remade store; the dirty ones
# are listed, to be remade.
mkdir -p "$out/$profile/runs"
dirty=()
for run in "$committed"/runs/*/; do
    name=$(basename "$run")
    if grep -q -- "-dirty" "$run/provenance.yaml"; then
        dirty+=("$name")
    elif [ ! -e "$out/$profile/runs/$name" ]; then
        cp -R "$run" "$out/$profile/runs/$name"
    fi
done
echo "${#dirty[@]} runs of $committed name a dirty commit: they are remade" >&2
# The manifests the committed lock names (`experiments/<file>.yaml:` keys of its `manifests:`).
mapfile -t manifests < <(sed -n 's/^  \(experiments\/[A-Za-z0-9_.-]*\.yaml\):$/\1/p' "$committed/repro.lock")
[ ${#manifests[@]} -gt 0 ] || { echo "$committed/repro.lock names no manifest" >&2; exit 1; }
"$bin" run "${manifests[@]}" --profile "$profile" --results "$out" --jobs "$jobs" --yes --adopt
"$bin" compare-lock "$committed" "$out/$profile" 2> "$out/compare.txt" || { cat "$out/compare.txt" >&2; exit 1; }
cat "$out/compare.txt" >&2
grep -q "lock the same bytes" "$out/compare.txt" ||
    { echo "not the same bytes on this kernel: provenance left as it is" >&2; exit 1; }
for run in "$out/$profile"/runs/*/; do
    name=$(basename "$run")
    grep -q -- "-dirty" "$run/provenance.yaml" &&
        { echo "$name: the remade run names a dirty commit" >&2; exit 1; }
    [ -d "$committed/runs/$name" ] || { echo "$name: not a committed run" >&2; exit 1; }
done
for name in "${dirty[@]}"; do
    cp "$out/$profile/runs/$name/provenance.yaml" "$committed/runs/$name/provenance.yaml"
done
echo "copied the clean provenance of ${#dirty[@]} runs into $committed" >&2
