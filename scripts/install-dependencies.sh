#!/usr/bin/env bash
# Installs the Debian packages PeriDeal needs, only those that are missing.
# Idempotent: a second run installs nothing and says so.
set -euo pipefail

packages=(
  cmake g++ make git perl
  libdeal.ii-dev      # deal.II 9.4 with MPI, p4est, Trilinos, HDF5, TBB
  libeigen3-dev       # small dense algebra (polar decomposition, eigenvalues)
  numdiff             # numeric comparison of test output
  openmpi-bin         # mpirun for the MPI tests
  python3 python3-matplotlib python3-numpy python3-h5py  # plots in scripts/
  clang-format        # source formatting check
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-dependencies: all ${#packages[@]} packages already installed, nothing to do."
  exit 0
fi

echo "install-dependencies: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
# The package lists may be missing on a fresh machine or stale; refresh once.
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-dependencies: done."
