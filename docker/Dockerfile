# palletd in a container: Debian bookworm, multi-stage.
#
#   docker build -f docker/Dockerfile -t palletplan .      (from the repo root)
#   docker run --rm -p 127.0.0.1:50051:50051 -v "$PWD/secrets:/run/secrets/palletd:ro" palletplan
#   docker run --rm --network host -e PALLETD_LISTEN=127.0.0.1:50061 palletplan --no-jobs
#
# Secure by default: palletd listens on every interface of the container, so
# it serves TLS (server.pem, server.key) with bearer tokens (clients.json,
# docs/FORMATS.md) from /run/secrets/palletd; the HEALTHCHECK trusts ca.pem
# there and checks the certificate for "localhost". Flags given to `docker
# run` replace that default (the CMD): plaintext needs an explicit
# --insecure off loopback.
#
# Both stages install their packages with scripts/install-deps.sh, the script
# the README and CI use, so the image cannot drift from them: the builder
# takes the build list, the runtime stage only the shared libraries
# (`--runtime`).
#
# Verified (2026-12-13) on Debian 12 with dockerd 20.10.24+dfsg1 (Debian's
# docker.io, BuildKit, overlay2 storage): the image builds (also through
# docker-compose 1.29.2, default bridge network reaching the Debian mirror),
# palletd runs as uid 10001 and PID 1, the HEALTHCHECK turns healthy, palletctl
# on the host gets a STABLE plan through the published port and with
# --network host, the job store survives a new container on the same volume,
# and `docker stop` ends it with exit 0. On that machine Docker Hub is
# unreachable, so debian:bookworm and debian:bookworm-slim were debootstrapped
# (minbase) and `docker import`ed: a workaround of that machine only, the
# Dockerfile expects the official images. scripts/docker-check.sh repeats the
# check; the figures are in docs/BENCHMARKS.md ("Container").

# ---- builder: build dependencies, then palletd and palletctl only ----------
FROM debian:bookworm AS builder
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN rm -rf build \
 && BUILD_DIR=/src/build CMAKE_ARGS="-DPALLETPLAN_BUILD_TESTS=OFF" \
    scripts/build.sh --target palletd palletctl \
 && install -D -m 0755 build/server/palletd /out/palletd \
 && install -D -m 0755 build/clients/palletctl /out/palletctl \
 && strip /out/palletd /out/palletctl

# ---- runtime: shared libraries only, palletd as a non-root user ------------
FROM debian:bookworm-slim AS runtime
COPY scripts/install-deps.sh /tmp/install-deps.sh
# apt-get clean: the image must not keep the downloaded .debs (about 90 MB)
# even on a base without the official images' docker-clean apt hook.
RUN /tmp/install-deps.sh --runtime && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && useradd --system --uid 10001 --user-group --create-home --home-dir /var/lib/palletd palletd
COPY --from=builder /out/palletd /out/palletctl /usr/local/bin/
USER palletd
WORKDIR /var/lib/palletd
# Jobs and other state palletd keeps on disk go here (mount a volume).
VOLUME ["/var/lib/palletd"]
EXPOSE 50051
# The listen address is PALLETD_LISTEN so that the HEALTHCHECK asks the port
# palletd really listens on (127.0.0.1:<its port>). Change it with
# `-e PALLETD_LISTEN=...` (e.g. with --network host), not with a --listen
# argument: palletd refuses --listen given twice.
ENV PALLETD_LISTEN=0.0.0.0:50051
# TLS material and the clients file (mount a directory here, read-only).
ENV PALLETD_SECRETS=/run/secrets/palletd
# The first probe runs one interval after the start: 10 s keeps the time to
# "healthy" short; a probe is one palletctl call, over TLS when palletd serves
# it (ca.pem present), else plaintext (a palletd started with --insecure or on
# loopback). Health needs no token.
HEALTHCHECK --interval=10s --timeout=5s --start-period=15s --retries=3 \
  CMD if [ -f "$PALLETD_SECRETS/ca.pem" ]; then \
        palletctl health --server "127.0.0.1:${PALLETD_LISTEN##*:}" --deadline 3 \
          --tls-ca "$PALLETD_SECRETS/ca.pem" --tls-server-name localhost; \
      else palletctl health --server "127.0.0.1:${PALLETD_LISTEN##*:}" --deadline 3; fi
# Listen on every interface inside the container; publish the port to choose
# who may reach it. palletd is PID 1 (exec), so SIGTERM reaches it: health goes
# NOT_SERVING, running calls finish within --grace-ms. Further palletd flags
# can be appended to `docker run` (they are the CMD).
ENTRYPOINT ["/bin/sh", "-c", "exec palletd --listen \"$PALLETD_LISTEN\" \"$@\"", "palletd"]
CMD ["--tls-cert", "/run/secrets/palletd/server.pem", "--tls-key", "/run/secrets/palletd/server.key", \
     "--clients-file", "/run/secrets/palletd/clients.json"]
