#!/usr/bin/env bash
# Installs the build into a scratch prefix, then configures, builds and runs a project outside the
# tree that finds esmservo with find_package and calls esm::servo_step. Also checks that an
# installed binary finds its scene beside itself, not in the source tree.
set -euo pipefail
build="$1"
source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$source_dir/consumer" -B "$scratch/consumer" -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/consumer" >/dev/null
"$scratch/consumer/consumer"
test -f "$scratch/prefix/share/esmservo/scenes/default.yaml"
sim_output="$("$scratch/prefix/bin/esm-sim" --duration 0.05 --lcm-url memq:// 2>&1)"
[[ "$sim_output" == *"camera at"* ]] || { echo "installed esm-sim failed: $sim_output"; exit 1; }
echo "install test: find_package(esmservo) consumer ran; installed esm-sim found its scene"
