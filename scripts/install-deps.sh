#!/usr/bin/env bash
# The one list of what quadgrasp needs from Debian 12. Used by the README's two
# commands, .ci/run and docker/Dockerfile. Installs only what is missing.
#   scripts/install-deps.sh          build + test + benchmark dependencies
#   scripts/install-deps.sh build    only what the build needs (docker/Dockerfile's build stage)
#   scripts/install-deps.sh runtime  only the shared libraries the binaries need
set -euo pipefail

build_packages=(
  g++ cmake make ninja-build pkg-config ca-certificates curl python3
  libeigen3-dev libassimp-dev nlohmann-json3-dev libcpp-httplib-dev libfcl-dev
  libssl-dev libqhull-dev libcli11-dev libgtest-dev libbenchmark-dev
  libjs-three libhiredis-dev libseccomp-dev
)
# libhiredis-dev: the client of the optional shared store (Redis, --store).
# libseccomp-dev: the import worker's system call filter.
# libjs-three: three.js r111 for the web viewer, compiled into the binary
# (server/http/viewer_assets.h): Debian's, pinned by the release like every other
# dependency, served from the binary with no network at run time; r111's classic scripts
# (three.min.js, examples/js/controls/OrbitControls.js) need no bundler. The tests: the
# assimp models, the load generator, the formatter, and Chromium driven over its DevTools
# protocol (python3-websocket) for the viewer's browser test; a real Redis and nginx for
# the replicas' test (tests/replicas: started by the test, unprivileged, on loopback;
# Debian starts neither where there is no init system, and the test needs neither running);
# clang with its sanitizer and libFuzzer runtimes for the fuzz targets (tests/fuzz).
test_packages=(
  assimp-testmodels wrk clang-format chromium python3-websocket redis-server nginx python3-yaml
  clang libclang-rt-14-dev patch xz-utils
)
# What docker/Dockerfile's runtime stage needs: the packages of the libraries that
# bin/quadgrasp and bin/quadgrasp-import link (readelf NEEDED; libc6, libstdc++6 and
# libgcc-s1 come with them), and curl for the HEALTHCHECK. tests/docker_test.sh fails
# when this list and the binaries disagree.
runtime_packages=(
  libassimp5 libfcl0.7 libcpp-httplib0.11 libqhull-r8.0 libssl3 libhiredis0.14 libseccomp2
  ca-certificates curl
)

case "${1:-all}" in
  runtime) wanted=("${runtime_packages[@]}") ;;
  build) wanted=("${build_packages[@]}") ;;
  *) wanted=("${build_packages[@]}" "${test_packages[@]}") ;;
esac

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
