# quadgrasp as a container: `docker compose -f docker/compose.yaml up --build`, or
#   docker build -f docker/Dockerfile -t quadgrasp . && docker run --rm -p 127.0.0.1:8080:8080 quadgrasp
# (from the repository root). Both stages install through scripts/install-deps.sh, the
# script the README and .ci/run use: the build stage its build list (no test tools), the runtime stage
# its runtime list (the shared libraries the binaries need; tests/docker_test.sh checks
# the list against the binaries' NEEDED entries).

FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh build
COPY . .
RUN bash scripts/configure.sh build \
      -DQUADGRASP_BUILD_TESTS=OFF -DQUADGRASP_BUILD_BENCHMARKS=OFF -DQUADGRASP_BUILD_CLIENTS=OFF \
 && cmake --build build -j "$(nproc)" --target quadgrasp quadgrasp-import

FROM debian:bookworm-slim AS runtime
WORKDIR /opt/quadgrasp
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh runtime \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --no-create-home --shell /usr/sbin/nologin quadgrasp
# Side by side: quadgrasp starts the import worker found beside its own executable.
COPY --from=build /src/build/bin/quadgrasp /src/build/bin/quadgrasp-import /usr/local/bin/
COPY clients/meshes/ /opt/quadgrasp/meshes/
USER quadgrasp
EXPOSE 8080
# Inside the container the service must listen on all interfaces; publish the port on
# the host's loopback (compose.yaml does) unless it should be reachable from outside,
# and then give it --api-key-file.
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
# SIGTERM drains requests in flight (up to --grace-seconds, 40 by default): give
# `docker stop` at least that long (compose.yaml: stop_grace_period).
STOPSIGNAL SIGTERM
CMD ["quadgrasp", "serve", "--listen", "0.0.0.0:8080"]
