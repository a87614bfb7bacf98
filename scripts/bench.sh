#!/usr/bin/env bash
# Prints every performance figure of the project, one `name: value unit` line each.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench --bench sim "$@"
cargo bench --bench update "$@"
