#!/usr/bin/env bash
# Prints every performance figure of the project, one `name: value unit` line each; when
# $PYTHON (default python3) can import torch, also the PyTorch reference of the same updates
# (scripts/pytorch_update.py) and one `ratio.pytorch.<algo>.b<batch>.t<threads>: R` line per
# update, R = PyTorch's time / ours (> 1: ours is faster), and `ratio.pytorch.native.…` for the
# native kernel's updates where the CPU runs it (AVX-512F). Arguments filter the figures.
# BENCH_PROFILE=dev measures with the dev profile's build (no release build needed; the
# project's crate at opt-level 2 instead of 3). The evaluation bench and `scripts/sweep_ratio.sh`
# run with no filter or with the filter `eval` or `sweep`.
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${BENCH_PROFILE:-bench}
python=${PYTHON:-python3}
out=$(mktemp)
trap 'rm -f "$out"' EXIT

cargo bench --profile "$profile" --bench sim -- "$@" | tee -a "$out"
cargo bench --profile "$profile" --bench update -- "$@" | tee -a "$out"
if [ $# -eq 0 ] || [[ " $* " == *" eval "* ]]; then
    cargo bench --profile "$profile" --bench eval | tee -a "$out"
fi
if [ $# -eq 0 ] || [[ " $* " == *" sweep "* ]]; then
    if [ "$profile" = dev ]; then repro=target/debug/repro; else repro=target/release/repro; fi
    cargo build --profile "${profile/bench/release}" --bin repro 2>/dev/null
    REPRO=$repro scripts/sweep_ratio.sh
fi
if "$python" -c 'import torch' 2>/dev/null; then
    "$python" scripts/pytorch_update.py "$@" | tee -a "$out"
    awk -F': ' '
        $1 ~ /^update\.pytorch\./ { split($2, v, " "); torch[substr($1, 16)] = v[1]; next }
        $1 ~ /^update\.native\./ { split($2, v, " "); native[substr($1, 15)] = v[1]; next }
        $1 ~ /^update\./ { split($2, v, " "); ours[substr($1, 8)] = v[1] }
        END {
            for (k in torch) if (k in ours) printf "ratio.pytorch.%s: %.2f\n", k, torch[k] / ours[k]
            for (k in torch) if (k in native) printf "ratio.pytorch.native.%s: %.2f\n", k, torch[k] / native[k]
        }
    ' "$out" | sort
else
    echo "(no PyTorch reference: $python cannot import torch)"
fi
