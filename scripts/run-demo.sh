#!/usr/bin/env bash
# The main job: builds HAMMER if needed and runs the Nao Macarena example on
# the recording shipped in the repository. Extra arguments go to the example
# (e.g. --threads 2, or another recording; --imitate out/nao_trajectory.csv
# writes the Nao joint trajectory of the decisions, docs/execution.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/scripts/deps.sh"
hammer_ensure_packages "${HAMMER_BUILD_PACKAGES[@]}"

build="$root/build"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target hammer_nao_macarena -j"$(nproc)"

mkdir -p "$root/out"
if [ $# -eq 0 ]; then
  set -- "$root/examples/data/macarena_synthetic.csv" --svg "$root/out/macarena_nao.svg"
fi
exec "$build/hammer_nao_macarena" "$@"
