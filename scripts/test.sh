#!/usr/bin/env bash
# Installs what is missing, builds PeriDeal and all tests, runs the whole ctest
# suite (two at a time; MPI tests get the root-permission variables) and exits
# non-zero on any failure. Extra arguments go to ctest (e.g. -R affine).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
bash "$top/scripts/build.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
cd "$top/build"
ctest -j "$(nproc)" --output-on-failure "$@"
