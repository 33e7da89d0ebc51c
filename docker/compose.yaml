# One quadgrasp service: `docker compose -f docker/compose.yaml up --build` (from the
# repository root or from docker/), then `curl http://127.0.0.1:8080/healthz`.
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
