# Several tpps replicas behind nginx on one host (Docker Compose v2). From the repo root:
#   docker compose -f docker/compose.yaml up --build -d
#   curl -s --json @examples/tetrahedron.json http://127.0.0.1:8080/v1/render -o out.png
# Why replicas: each tpps process has one render thread, and llvmpipe already spreads one
# draw over every core the process gets, so more throughput means more processes, each
# pinned to its share of the cores (LP_NUM_THREADS = cpus). See README.md, "Running at scale".
name: tpps

x-replica-cpus: &cpus "2"

services:
  tpps:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: tpps:latest
    command: ["serve", "--host", "0.0.0.0", "--port", "8080", "--queue", "8",
              "--deadline-ms", "10000", "--max-body", "1048576", "--threads", "32"]
    environment:
      LP_NUM_THREADS: *cpus
      TPPS_GL_BACKEND: auto
    deploy:
      replicas: 4
      resources:
        limits:
          cpus: *cpus
          memory: 2g
      restart_policy:
        condition: on-failure
    stop_grace_period: 70s        # > --max-deadline-ms: SIGTERM drains accepted requests
    healthcheck:
      # No curl in the runtime image: bash's /dev/tcp speaks enough HTTP for /readyz.
      test: ["CMD", "bash", "-c",
             "exec 3<>/dev/tcp/127.0.0.1/8080 && printf 'GET /readyz HTTP/1.0\\r\\n\\r\\n' >&3 && head -n 1 <&3 | grep -q ' 200 '"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 20s
    expose:
      - "8080"

  nginx:
    image: nginx:stable-bookworm
    depends_on:
      tpps:
        condition: service_healthy
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "8080:8080"
    restart: unless-stopped
