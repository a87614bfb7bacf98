#!/usr/bin/env bash
# Makes the missing runs of a manifest with GNU parallel, one self-contained `repro train`
# command per run, each writing only its own run directory:
#   scripts/plan_parallel.sh experiments/table6.yaml smoke [jobs]
# Across hosts, give parallel `--sshloginfile` and copy the run directories back into
# results/PROFILE/runs/ afterwards; `repro plan` then lists them as done.
set -euo pipefail
cd "$(dirname "$0")/.."
manifest=$1 profile=${2:-reference} jobs=${3:-2}
command -v parallel >/dev/null || { echo "GNU parallel is not installed (apt-get install parallel)" >&2; exit 1; }
cargo build --release --quiet
export PATH="$PWD/target/release:$PATH"
target/release/repro plan "$manifest" --profile "$profile" --commands | parallel --jobs "$jobs" --halt now,fail=1
target/release/repro plan "$manifest" --profile "$profile"
