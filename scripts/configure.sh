#!/usr/bin/env bash
# Configures a Release build directory the way the README's commands, .ci/run and the
# container build it:
#   scripts/configure.sh BUILD_DIR [CMAKE_ARGS...]
# Ninja when it is installed (scripts/install-deps.sh installs it; it starts a target's
# objects before the libraries it links are done, so 2 cores stay busy) unless the
# directory was already configured with another generator, and unity builds (CMake's
# UNITY_BUILD: a target's sources compiled a few at a time, headers and templates once
# per batch; about a third less CPU for a whole build). For day-to-day edits, where a
# one-file change should recompile one file, configure without it:
# QUADGRASP_UNITY_BUILD=OFF scripts/configure.sh build
set -euo pipefail
build=${1:?usage: scripts/configure.sh BUILD_DIR [CMAKE_ARGS...]}
shift
generator=()
if command -v ninja >/dev/null && [ ! -f "$build/CMakeCache.txt" ]; then generator=(-G Ninja); fi
exec cmake -S "$(dirname "$0")/.." -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_UNITY_BUILD="${QUADGRASP_UNITY_BUILD:-ON}" "$@"
