# docker compose -f docker/compose.yaml up --build
# palletd on localhost:50051 with its state in a named volume. Not tested
# here (no Docker engine on the development machine; see README.md).
services:
  palletd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: palletplan:latest
    command: ["--listen", "0.0.0.0:50051"]
    ports:
      - "127.0.0.1:50051:50051"
    volumes:
      - palletd-state:/var/lib/palletd
    # SIGTERM: palletd reports NOT_SERVING, lets running calls finish, exits.
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped
    healthcheck:
      test: ["CMD", "palletctl", "health", "--server", "127.0.0.1:50051", "--deadline", "3"]
      interval: 30s
      timeout: 5s
      start_period: 15s
      retries: 3
volumes:
  palletd-state:
