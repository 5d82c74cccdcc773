# graindemd container image: multi-stage on Debian 12.
#   build:   the -dev packages, compiles graindemd, graindem and graindem-health (no tests)
#   runtime: debian:12-slim with only the shared libraries those three link against, a
#            non-root user (uid 10001), /var/lib/graindemd as a volume, a gRPC health check
# Build from the repository root:  docker build -f deploy/Dockerfile -t graindem:0.1.0 .
# (deploy/build-image.sh does this and documents the steps; docs/operations.md "Container").
# The build context leaves out local build folders: deploy/Dockerfile.dockerignore (BuildKit).
# tests/deploy/check_dockerfile.py checks these package lists against deploy/install-deps.sh and
# against the libraries the built binaries really need.

FROM debian:12 AS build
ARG DEBIAN_FRONTEND=noninteractive
# build-packages:
RUN apt-get update && apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config \
      libeigen3-dev libhdf5-dev \
      libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc \
      libcli11-dev libspdlog-dev libssl-dev \
      libtiff-dev libcpp-httplib-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DGRAINDEM_BUILD_TESTS=OFF -DGRAINDEM_BUILD_BENCH=OFF \
    && cmake --build /build -j "$(nproc)" --target graindemd graindem graindem-health \
    && install -D -m 0755 -t /out/usr/local/bin /build/graindemd /build/graindem /build/graindem-health \
    && install -D -m 0644 -t /out/usr/local/share/graindem/templates /build/share/graindem/templates/*.h5 \
    && install -D -m 0644 deploy/graindemd.conf /out/etc/graindemd/graindemd.conf

FROM debian:12-slim AS runtime
ARG DEBIAN_FRONTEND=noninteractive
# runtime-packages: (the shared libraries of the -dev packages above that the binaries link)
RUN apt-get update && apt-get install -y --no-install-recommends \
      libabsl20220623 libcpp-httplib0.11 libfmt9 libgomp1 \
      libgrpc++1.51 libgrpc29 libhdf5-103-1 libhdf5-cpp-103-1 \
      libprotobuf32 libspdlog1.10 libssl3 libstdc++6 libtiff6 \
    && rm -rf /var/lib/apt/lists/*
RUN groupadd --system --gid 10001 graindem \
    && useradd --system --uid 10001 --gid graindem --home-dir /var/lib/graindemd \
         --no-create-home --shell /usr/sbin/nologin graindem \
    && install -d -o graindem -g graindem -m 0750 /var/lib/graindemd
COPY --from=build /out/ /
USER 10001:10001
VOLUME ["/var/lib/graindemd"]
EXPOSE 50051 9464
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
  CMD ["/usr/local/bin/graindem-health", "--address", "127.0.0.1:50051", "--service", "graindem.v1.Jobs", \
       "--tls-ca", "/etc/graindemd/tls/tls.crt", "--tls-server-name", "graindemd"]
ENTRYPOINT ["/usr/local/bin/graindemd", "--config", "/etc/graindemd/graindemd.conf", \
            "--data-dir", "/var/lib/graindemd"]
# In a container the ports listen on every interface (the config file keeps loopback), so the
# server needs TLS and a token (it refuses to start otherwise): mount the certificate and key at
# /etc/graindemd/tls/tls.crt and tls.key (its names must include "graindemd") and the token at
# /etc/graindemd/token/token, e.g. from deploy/k8s/make-secrets.sh --files DIR:
#   docker run -v DIR/tls:/etc/graindemd/tls:ro -v DIR/token:/etc/graindemd/token:ro graindem:0.1.0
CMD ["--listen", "0.0.0.0:50051", "--metrics-listen", "0.0.0.0:9464", \
     "--tls-cert", "/etc/graindemd/tls/tls.crt", "--tls-key", "/etc/graindemd/tls/tls.key", \
     "--token-file", "/etc/graindemd/token/token"]
