#!/usr/bin/env bash
# Installs every build, test and analysis dependency of Tailor from Debian
# packages. Idempotent: apt-get skips what is already installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format clang libclang-rt-14-dev
  libeigen3-dev libtbb-dev libceres-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libssl-dev libpng-dev zlib1g-dev
  libopenmpi-dev openmpi-bin
  python3 python3-h5py python3-numpy python3-matplotlib
  chromium
  libcgal-demo
)
# libcgal-demo: CGAL's sample meshes (data.tar.gz), among them cheese.off
# (genus 133), which the high-genus regression test decomposes.
# The viewer's bundle and headless renderer need Node.js and npm (their npm
# packages install from apps/viewer/package-lock.json at build time). A
# machine that already has them (e.g. from another Debian source) keeps its own.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${packages[@]}"
echo "install-deps: all Tailor dependencies are installed"
