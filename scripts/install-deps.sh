#!/usr/bin/env bash
# The one list of what quadgrasp needs from Debian 12. Used by the README's two
# commands, .ci/run and docker/Dockerfile. Installs only what is missing.
#   scripts/install-deps.sh          build + test + benchmark dependencies
#   scripts/install-deps.sh runtime  only the shared libraries the binaries need
set -euo pipefail

build_packages=(
  g++ cmake make ninja-build pkg-config ca-certificates curl python3
  libeigen3-dev libassimp-dev nlohmann-json3-dev libcpp-httplib-dev libfcl-dev
  libssl-dev libqhull-dev libcli11-dev libgtest-dev libbenchmark-dev
  assimp-testmodels wrk clang-format
)
# What docker/Dockerfile's runtime stage needs: the packages of the libraries that
# bin/quadgrasp and bin/quadgrasp-import link (readelf NEEDED; libc6, libstdc++6 and
# libgcc-s1 come with them), and curl for the HEALTHCHECK. tests/docker_test.sh fails
# when this list and the binaries disagree.
runtime_packages=(
  libassimp5 libfcl0.7 libcpp-httplib0.11 libqhull-r8.0 libssl3 ca-certificates curl
)

if [ "${1:-build}" = runtime ]; then wanted=("${runtime_packages[@]}"); else wanted=("${build_packages[@]}"); fi

missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && { echo "install-deps: all ${#wanted[@]} packages present"; exit 0; }

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
