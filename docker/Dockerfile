# palletd in a container: Debian bookworm, multi-stage.
#
#   docker build -f docker/Dockerfile -t palletplan .      (from the repo root)
#   docker run --rm -p 50051:50051 palletplan
#
# Both stages install their packages with scripts/install-deps.sh, the script
# the README and CI use, so the image cannot drift from them: the builder
# takes the build list, the runtime stage only the shared libraries
# (`--runtime`). Not tested here: the machine this was written on has no
# Docker engine (see README.md).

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
RUN /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && useradd --system --uid 10001 --user-group --create-home --home-dir /var/lib/palletd palletd
COPY --from=builder /out/palletd /out/palletctl /usr/local/bin/
USER palletd
WORKDIR /var/lib/palletd
# Jobs and other state palletd keeps on disk go here (mount a volume).
VOLUME ["/var/lib/palletd"]
EXPOSE 50051
HEALTHCHECK --interval=30s --timeout=5s --start-period=15s --retries=3 \
  CMD ["palletctl", "health", "--server", "127.0.0.1:50051", "--deadline", "3"]
# Listen on every interface inside the container; publish the port to choose
# who may reach it. Further palletd flags can be appended to `docker run`.
ENTRYPOINT ["palletd"]
CMD ["--listen", "0.0.0.0:50051"]
