# The ldy image for cluster jobs (docs/cluster.md): Debian 12, the packages of
# scripts/install-deps.sh, ldy built for any x86-64 node (no -march=native,
# so one image runs on every node and every shard is rendered by the same
# code). Build from the repository root:
#
#   docker build -f scripts/cluster/Dockerfile -t REGISTRY/ldy:TAG .
FROM debian:bookworm
COPY . /opt/ldy
WORKDIR /opt/ldy
RUN bash scripts/install-deps.sh \
 && cmake -S . -B build -DLDY_NATIVE=OFF -DLDY_BUILD_TESTS=OFF -DLDY_BUILD_BENCHMARKS=OFF \
 && cmake --build build -j"$(nproc)" \
 && ln -s /opt/ldy/build/tools/ldy /usr/local/bin/ldy \
 && rm -rf /var/lib/apt/lists/* .deps
ENV LDY=/usr/local/bin/ldy
ENTRYPOINT []
CMD ["ldy", "--help"]
