# docker compose -f docker/compose.yaml up --build      (or docker-compose, v1)
# palletd on localhost:50051 with its state (the job store) in a named volume.
# Verified (2026-12-13) with docker-compose 1.29.2 on dockerd 20.10.24: up,
# healthy, a STABLE plan from palletctl on the host (see docker/Dockerfile).
services:
  palletd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: palletplan:latest
    # palletd listens on PALLETD_LISTEN (default 0.0.0.0:50051) and the
    # image's HEALTHCHECK probes that port; extra palletd flags go in
    # `command:`, e.g. command: ["--workers", "4"].
    ports:
      - "127.0.0.1:${PALLETD_PORT:-50051}:50051"   # host port: PALLETD_PORT
    volumes:
      - palletd-state:/var/lib/palletd
      # server.pem (naming localhost), server.key, ca.pem, clients.json: the
      # image's default command serves TLS with bearer tokens from here.
      - ./secrets:/run/secrets/palletd:ro
    # SIGTERM: palletd reports NOT_SERVING, refuses queued calls, lets running
    # calls and jobs finish within one grace (--grace-ms, 5 s), exits.
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped
    # The image's HEALTHCHECK (palletctl health every 10 s) applies.
volumes:
  palletd-state:
