#!/usr/bin/env bash
# Builds docker/Dockerfile and runs the image for real on a machine that cannot pull base
# images (issue 15), with Debian's podman, debootstrap and runc:
#   1. the base: `debootstrap --variant=minbase bookworm` from the machine's Debian mirror,
#      imported as debian:bookworm and tagged debian:bookworm-slim too (the two FROM lines);
#      kept for the next run;
#   2. the image: podman build --pull=never --isolation=chroot --format docker (podman's
#      default OCI format drops HEALTHCHECK);
#   3. a container: runc and cgroupfs (crun refuses this kind of machine's hybrid cgroups
#      and raised rlimits), the port on the host's loopback; the time until /healthz answers;
#   4. clients/curl/smoke.sh against it, then the image's HEALTHCHECK, then `podman stop`
#      (SIGTERM: the server drains and must exit 0);
#   5. cleanup of the container (the image and base stay; --clean removes them too).
# Prints the image size and the start time. Run as root (podman and debootstrap here);
# installs podman, debootstrap and runc when missing.
#   docker/build-local.sh [--clean] [PORT]          (default port 18080)
set -euo pipefail
cd "$(dirname "$0")/.."
clean=0
if [ "${1:-}" = "--clean" ]; then clean=1; shift; fi
port=${1:-18080}
name=quadgrasp-local-$$
image=localhost/quadgrasp:local
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
missing=()
for p in podman debootstrap runc; do dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q 'install ok installed' || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
podman=($sudo podman --runtime runc --cgroup-manager cgroupfs)
t0=$(date +%s)

# 1. The base image, from the mirror apt uses.
if ! "${podman[@]}" image exists debian:bookworm; then
  mirror=$(sed -n 's/^URIs: *\(http[^ ]*debian\)$/\1/p' /etc/apt/sources.list.d/debian.sources 2> /dev/null | head -1)
  mirror=${mirror:-http://deb.debian.org/debian}
  root=$(mktemp -d)
  echo "build-local: debootstrap bookworm from $mirror"
  $sudo debootstrap --variant=minbase bookworm "$root" "$mirror" > /tmp/quadgrasp-debootstrap.log 2>&1 ||
    { tail -20 /tmp/quadgrasp-debootstrap.log; exit 1; }
  $sudo tar -C "$root" -c . | "${podman[@]}" import - debian:bookworm > /dev/null
  $sudo rm -rf "$root"
fi
"${podman[@]}" tag debian:bookworm debian:bookworm-slim
t1=$(date +%s)

# 2. The image, from the checkout's files as git sees them (tracked, and new ones not
# ignored): never the build directories beside them.
context=$(mktemp -d)
git ls-files -co --exclude-standard -z | tar --null -T - -c | tar -x -C "$context"
echo "build-local: podman build (base ready after $((t1 - t0)) s)"
"${podman[@]}" build --pull=never --isolation=chroot --format docker -f docker/Dockerfile -t "$image" \
  "$context" > /tmp/quadgrasp-podman-build.log 2>&1 || { tail -30 /tmp/quadgrasp-podman-build.log; exit 1; }
rm -rf "$context"
t2=$(date +%s)
size=$("${podman[@]}" image inspect --format '{{.Size}}' "$image")
echo "build-local: image $image, $((size / 1000000)) MB, built in $((t2 - t1)) s"

# 3. A container, and the time until it answers.
cleanup() { "${podman[@]}" rm -f "$name" > /dev/null 2>&1 || true; }
trap cleanup EXIT
start_ns=$(date +%s%N)
"${podman[@]}" run -d --name "$name" --ulimit nofile=4096:4096 --ulimit nproc=4096:4096 \
  -p "127.0.0.1:$port:8080" "$image" > /dev/null
for _ in $(seq 600); do
  curl -fsS "http://127.0.0.1:$port/healthz" > /dev/null 2>&1 && break
  sleep 0.05
done
curl -fsS "http://127.0.0.1:$port/healthz" > /dev/null || { "${podman[@]}" logs "$name" | tail -20; exit 1; }
echo "build-local: container up, /healthz answered $((($(date +%s%N) - start_ns) / 1000000)) ms after podman run"

# 4. The smoke test, the HEALTHCHECK, a clean stop.
bash clients/curl/smoke.sh "http://127.0.0.1:$port" | tail -3
"${podman[@]}" healthcheck run "$name" && echo "build-local: HEALTHCHECK passes"
stop_ns=$(date +%s%N)
"${podman[@]}" stop -t 45 "$name" > /dev/null
code=$("${podman[@]}" inspect --format '{{.State.ExitCode}}' "$name")
echo "build-local: stopped in $((($(date +%s%N) - stop_ns) / 1000000)) ms, exit code $code"
"${podman[@]}" logs "$name" 2>&1 | tail -2
[ "$code" = 0 ] || { echo "build-local: the server did not exit 0 on SIGTERM"; exit 1; }
if [ $clean = 1 ]; then "${podman[@]}" rmi -f "$image" debian:bookworm debian:bookworm-slim > /dev/null; fi
echo "build-local: passed"
