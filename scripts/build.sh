#!/usr/bin/env bash
# Configures (once) and builds PeriDeal in build/ (Release). Used by run.sh and test.sh.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
bash "$top/scripts/install-dependencies.sh"
build="$top/build"
# Configure every time: cheap once cached, and it picks up new tests.
cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" -- --no-print-directory "$@"
