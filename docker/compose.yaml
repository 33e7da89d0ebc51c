# One quadgrasp service: `docker compose -f docker/compose.yaml up --build` (from the
# repository root or from docker/), then `curl http://127.0.0.1:8080/healthz`.
#
# Several replicas behind nginx, sharing meshes through Redis (the `replicas` profile):
#   docker compose -f docker/compose.yaml --profile replicas up --build --scale replica=3 nginx
# then `curl -i http://127.0.0.1:8081/healthz` (X-Quadgrasp-Replica names the replica that
# answered). Naming `nginx` starts it and what it depends on, not the single service above
# (services without a profile always start otherwise). After `--scale replica=N` on a running
# stack, `docker compose -f docker/compose.yaml exec nginx nginx -s reload`: nginx resolves
# `replica` only when it (re)loads its configuration (nginx.conf says why).
services:
  quadgrasp:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: quadgrasp:latest
    ports:
      # Published on the host's loopback only; use "8080:8080" (and an API key) to serve
      # other machines.
      - "127.0.0.1:8080:8080"
    environment:
      QUADGRASP_WORKERS: "2"
      # QUADGRASP_API_KEY_FILE: /run/secrets/quadgrasp_api_key
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
      interval: 10s
      timeout: 3s
      start_period: 10s
      retries: 3
    # Longer than the server's drain (--grace-seconds 40) so SIGTERM can finish requests.
    stop_grace_period: 45s
    restart: unless-stopped

  redis:
    profiles: ["replicas"]
    image: redis:7-bookworm
    # A cache, not a database: every entry can be sent again by the client (a mesh by its
    # content), so no snapshots or AOF, and LRU eviction at the memory bound instead of
    # refusing writes. Not published and without a password: only this project's network
    # reaches it (add --requirepass and QUADGRASP_STORE_PASSWORD_FILE before exposing it).
    command: ["redis-server", "--maxmemory", "1gb", "--maxmemory-policy", "allkeys-lru",
              "--save", "", "--appendonly", "no"]
    healthcheck:
      # redis-cli exits 0 on an error reply (e.g. LOADING) too: require the PONG.
      test: ["CMD-SHELL", "redis-cli ping | grep -q PONG"]
      interval: 5s
      timeout: 3s
      retries: 5
    restart: unless-stopped

  replica:
    profiles: ["replicas"]
    # The same image as `quadgrasp` (the second build is a layer-cache hit).
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: quadgrasp:latest
    # Three by default; `--scale replica=N` overrides it. No container_name and no published
    # port, or a second replica could not start: nginx is the way in.
    deploy:
      replicas: 3
    environment:
      QUADGRASP_WORKERS: "2"
      QUADGRASP_LISTEN: 0.0.0.0:8080
      QUADGRASP_STORE: redis://redis:6379/0
      # QUADGRASP_REPLICA_NAME is left to its default, the host name: each container's is
      # its own short id, so X-Quadgrasp-Replica tells the replicas apart.
      # QUADGRASP_API_KEY_FILE: /run/secrets/quadgrasp_api_key
    depends_on:
      # Not required (a replica without its store says "degraded" and answers requests that
      # carry their mesh), but spares the first requests a cold store.
      redis:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
      interval: 10s
      timeout: 3s
      start_period: 10s
      retries: 3
    # Longer than the server's drain (--grace-seconds 40) so SIGTERM can finish requests.
    stop_grace_period: 45s
    restart: unless-stopped

  nginx:
    profiles: ["replicas"]
    image: nginx:1.22
    ports:
      # Loopback only, like the single service; 8081 so that both can run side by side.
      - "127.0.0.1:8081:8080"
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    depends_on:
      # nginx refuses to start when `replica` does not resolve, and resolves it once: wait
      # until the replicas exist and answer.
      replica:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
      interval: 10s
      timeout: 3s
      retries: 3
    restart: unless-stopped
