# cgpip's container image: islands or the server, from Debian 12 packages only.
#
#   podman build --format docker -t cgpip .        (or: docker build -t cgpip .)
#   podman run --rm --network host cgpip island --threads 4 --domain 7
#   podman run --rm --network host -v cgpip-data:/var/lib/cgpip cgpip server --db /var/lib/cgpip/jobs.db
#
# The build stage installs scripts/deps/build.txt, the same list scripts/install-deps.sh installs, and builds
# the cgpip binary alone; the final stage holds scripts/deps/runtime.txt and that binary, and runs as an
# unprivileged user. BASE may name a local copy of Debian 12 where the registry is out of reach.
ARG BASE=docker.io/library/debian:12

FROM ${BASE} AS build
COPY scripts/deps/build.txt /tmp/deps/build.txt
RUN apt-get update -qq \
 && sed 's/#.*//' /tmp/deps/build.txt | xargs env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DCGPIP_BUILD_TESTS=OFF -DCGPIP_BUILD_BENCH=OFF \
 && cmake --build /build -j "$(nproc)" --target cgpip \
 && strip /build/cli/cgpip

FROM ${BASE}
COPY scripts/deps/runtime.txt /tmp/deps/runtime.txt
RUN apt-get update -qq \
 && sed 's/#.*//' /tmp/deps/runtime.txt | xargs env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/deps \
 && useradd --system --uid 10001 --home-dir /var/lib/cgpip --create-home --shell /usr/sbin/nologin cgpip
COPY --from=build /build/cli/cgpip /usr/local/bin/cgpip
USER cgpip
WORKDIR /var/lib/cgpip
VOLUME /var/lib/cgpip
# Healthy while a server answers on the domain: the server's own container, or an island's server.
ENV CGPIP_DOMAIN=0
HEALTHCHECK --interval=30s --timeout=15s --start-period=20s --retries=3 \
  CMD cgpip status --domain "$CGPIP_DOMAIN" --timeout 10 > /dev/null || exit 1
ENTRYPOINT ["cgpip"]
CMD ["--help"]
