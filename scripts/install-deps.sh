#!/usr/bin/env bash
# Installs everything softfinger needs to build, test and plot, from Debian packages only.
# Run as root on a fresh Debian 12 machine. Used by the README and by .ci/run.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  libbullet-dev liburdfdom-dev liburdfdom-tools libtinyxml2-dev libtinyxml-dev
  libassimp-dev libbullet-extras-dev libyaml-cpp-dev
  gnuplot-nox
  slurm-wlm munge   # the Slurm test starts its own munged, slurmctld and slurmd
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
