#!/usr/bin/env bash
# Usage: scripts/run.sh [file.prm]   (default prm/default.prm)
# Installs what is missing, builds build/perideal (Release), runs the scene.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
prm="${1:-$top/prm/default.prm}"
bash "$top/scripts/build.sh" perideal
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
exec "$top/build/perideal" "$prm"
