#!/usr/bin/env bash
# Keeps docker/ honest where no container engine runs (issue 6):
#  - scripts/install-deps.sh parses (bash -n) and knows its runtime list;
#  - docker/Dockerfile installs through that script in both stages, and .ci/run reaches
#    it through scripts/test.sh;
#  - the runtime list is exactly right for the binaries: every shared library they
#    need directly (readelf NEEDED) belongs to a runtime package or to one of its
#    dependencies, and every lib* package on the list provides one of those libraries;
#  - Dockerfile and compose.yaml have what the issue asks (non-root, EXPOSE 8080,
#    HEALTHCHECK on /healthz, listening on 0.0.0.0, the same binaries side by side).
#
#   tests/docker_test.sh SOURCE_DIR BIN_DIR
set -uo pipefail
src=$1
bin=$2
failed=0
fail() {
  echo "FAIL: $*"
  failed=1
}
has() {  # has FILE REGEX WHAT
  grep -Eq "$2" "$1" || fail "$1: $3 (no line matching /$2/)"
}

# A sanitizer build's binaries need the sanitizer runtimes, which no image ships.
if readelf -d "$bin/quadgrasp" 2> /dev/null | grep -Eq 'lib(asan|tsan|ubsan)'; then
  echo "docker_test: a sanitizer build (scripts/sanitize.sh); skipped"
  exit 77
fi

deps=$src/scripts/install-deps.sh
dockerfile=$src/docker/Dockerfile
compose=$src/docker/compose.yaml

bash -n "$deps" || fail "$deps does not parse"
bash -n "$src/scripts/test.sh" || fail "scripts/test.sh does not parse"
bash -n "$src/.ci/run" || fail ".ci/run does not parse"
has "$src/.ci/run" 'scripts/test\.sh' ".ci/run must run scripts/test.sh"
has "$src/scripts/test.sh" '^bash scripts/install-deps\.sh$' "scripts/test.sh must install through install-deps.sh"

# Both stages through the same script.
has "$dockerfile" '^FROM debian:bookworm(-slim)? AS build' "the build stage must be Debian 12"
has "$dockerfile" '^FROM debian:bookworm(-slim)? AS runtime' "the runtime stage must be Debian 12"
has "$dockerfile" '^RUN bash scripts/install-deps\.sh build$' "the build stage must run scripts/install-deps.sh build"
has "$dockerfile" '^RUN bash scripts/install-deps\.sh runtime' "the runtime stage must run scripts/install-deps.sh runtime"
[ "$(grep -c '^COPY scripts/install-deps\.sh scripts/install-deps\.sh$' "$dockerfile")" -eq 2 ] ||
  fail "$dockerfile: each stage must COPY scripts/install-deps.sh"
has "$dockerfile" 'COPY --from=build .*bin/quadgrasp .*bin/quadgrasp-import ' "quadgrasp and quadgrasp-import side by side"
has "$dockerfile" '^USER [a-z0-9]+' "a non-root USER"
grep -Eq '^USER (root|0)$' "$dockerfile" && fail "$dockerfile: USER must not be root"
has "$dockerfile" '^EXPOSE 8080$' "EXPOSE 8080"
has "$dockerfile" '^HEALTHCHECK .*' "a HEALTHCHECK"
has "$dockerfile" 'curl -fsS http://127\.0\.0\.1:8080/healthz' "the HEALTHCHECK must curl /healthz"
has "$dockerfile" '^CMD \["quadgrasp", "serve", "--listen", "0\.0\.0\.0:8080"\]$' "CMD serve on 0.0.0.0:8080"
has "$compose" 'dockerfile: docker/Dockerfile' "compose must build docker/Dockerfile"
has "$compose" '8080:8080' "compose must publish port 8080"
has "$compose" 'healthcheck:' "compose must have a healthcheck"
has "$compose" '/healthz' "compose's healthcheck must use /healthz"
# `docker compose up` (no profile) is one service; the `replicas` profile (issue 14) is
# Redis, the replicas on it, and nginx in front with docker/nginx.conf.
services_in() {  # services_in PROFILE ("" = those without a profile)
  awk -v want="$1" '
    /^  [a-z][a-z0-9_-]*:$/ { if (name != "" && profile == want) print name; name = $1; profile = "" }
    /^    profiles: \["[a-z]+"\]$/ { profile = $2; gsub(/[\["\]]/, "", profile) }
    END { if (name != "" && profile == want) print name }' "$compose" | tr -d ':' | tr '\n' ' '
}
[ "$(services_in '')" = "quadgrasp " ] || fail "$compose: one service without a profile (has: $(services_in ''))"
[ "$(services_in replicas)" = "redis replica nginx " ] ||
  fail "$compose: profile replicas must be redis, replica, nginx (has: $(services_in replicas))"
has "$compose" 'QUADGRASP_STORE: "?redis://redis:6379' "the replicas must share the redis service"
has "$compose" 'maxmemory-policy.*allkeys-lru' "Redis must bound its memory (allkeys-lru)"
has "$compose" '\./nginx\.conf:' "nginx must run docker/nginx.conf"
nginx_conf=$src/docker/nginx.conf
has "$nginx_conf" '^ *least_conn;' "least connections"
has "$nginx_conf" '^ *server replica:8080 max_fails=[0-9]+ fail_timeout=' "passive health checks"
has "$nginx_conf" '^ *proxy_next_upstream .*error.*non_idempotent' "retries of failed requests"
for k8s in quadgrasp.yaml redis.yaml; do
  [ -f "$src/docker/k8s/$k8s" ] || fail "docker/k8s/$k8s is missing"
done
k8s_app=$src/docker/k8s/quadgrasp.yaml
has "$k8s_app" 'readinessProbe:' "a readiness probe"
has "$k8s_app" 'path: /readyz' "readiness on /readyz"
has "$k8s_app" 'livenessProbe:' "a liveness probe"
has "$k8s_app" 'path: /healthz' "liveness on /healthz"
has "$k8s_app" 'requests: .*cpu: "?2"?[,}]' "a request of 2 cores"
if /usr/bin/python3 -c 'import yaml' 2>/dev/null; then
  /usr/bin/python3 -c 'import sys, yaml; [list(yaml.safe_load_all(open(f))) for f in sys.argv[1:]]' \
    "$compose" "$src"/docker/k8s/*.yaml || fail "docker/ YAML does not parse"
fi

# The runtime list, as the script defines it (the array is evaluated on its own).
runtime=$(bash -c "$(sed -n '/^runtime_packages=(/,/^)/p' "$deps")"'; echo "${runtime_packages[@]}"')
[ -n "$runtime" ] || fail "$deps: no runtime_packages list"
for p in curl; do
  [[ " $runtime " == *" $p "* ]] || fail "runtime list: $p is needed by the HEALTHCHECK"
done

if ! command -v dpkg-query >/dev/null || ! command -v apt-cache >/dev/null || ! command -v readelf >/dev/null; then
  echo "no dpkg, apt-cache or readelf: the runtime list is not checked against the binaries"
elif [ ! -x "$bin/quadgrasp" ] || [ ! -x "$bin/quadgrasp-import" ]; then
  fail "$bin/quadgrasp or quadgrasp-import is missing"
else
  # Every package the runtime list brings in (Depends and PreDepends, recursively).
  closure=$(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks --no-replaces \
    --no-enhances $runtime 2>/dev/null | grep -v '^ ' | sed 's/:.*//' | sort -u)
  [ -n "$closure" ] || fail "apt-cache knows none of the runtime packages: $runtime"
  # Each needed library's path as ldd resolves it, and the paths dpkg may know it by
  # (the one its package installed: /lib or /usr/lib, the link or its target); one
  # dpkg-query for all of them (each call reads the whole database: ~0.3 s).
  declare -A lib_path=() owner=()
  needs=()
  for b in "$bin/quadgrasp" "$bin/quadgrasp-import"; do
    for lib in $(readelf -d "$b" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
      path=$(ldd "$b" | awk -v l="$lib" '$1 == l { print $3 }')
      [ -n "$path" ] && [ -e "$path" ] || { fail "$(basename "$b") needs $lib, which is not found"; continue; }
      needs+=("$(basename "$b") $lib")
      lib_path[$lib]=$path
    done
  done
  candidates_of() {  # candidates_of PATH: the paths dpkg may know PATH by, in order
    local path=$1 real
    real=$(readlink -f "$path")
    printf '%s\n' "$path" "$real" "${path#/usr}" "${real#/usr}" "/usr${path#/usr}" "/usr${real#/usr}"
  }
  mapfile -t all_candidates < <(for lib in "${!lib_path[@]}"; do candidates_of "${lib_path[$lib]}"; done | sort -u)
  while IFS= read -r line; do
    owner[${line#*: }]=${line%%:*}
  done < <(dpkg-query -S "${all_candidates[@]}" 2>/dev/null | grep -E '^[^ ,]+: /')
  needed_packages=""
  for need in "${needs[@]}"; do
    b=${need%% *}
    lib=${need#* }
    pkg=""
    while IFS= read -r candidate; do
      pkg=${owner[$candidate]:-}
      [ -n "$pkg" ] && break
    done < <(candidates_of "${lib_path[$lib]}")
    [ -n "$pkg" ] || { fail "no Debian package owns ${lib_path[$lib]} ($lib, needed by $b)"; continue; }
    needed_packages+=" $pkg"
    grep -qx "$pkg" <<<"$closure" ||
      fail "$b needs $lib from $pkg, which the runtime list ($runtime) does not bring in"
  done
  for p in $runtime; do
    case "$p" in
      lib*) [[ " $needed_packages " == *" $p "* ]] ||
        fail "runtime list: $p provides no library the binaries need (needed: $(tr ' ' '\n' <<<"$needed_packages" | sort -u | xargs))" ;;
    esac
  done
  echo "binaries need: $(tr ' ' '\n' <<<"$needed_packages" | sort -u | xargs)"
fi

[ "$failed" -eq 0 ] && echo "docker_test: passed"
exit "$failed"
