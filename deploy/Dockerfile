# tagfleet on Debian 12: one image for the mapper, the inventory service and the agents
# (docs/deploy.md). CI has no Docker daemon; tests/deploy_config_test.sh checks what it can
# without one (the compose file, the entrypoints on the host, the systemd units).
#
#   docker build -f deploy/Dockerfile -t tagfleet .
#   docker run --rm tagfleet tagfleet calibrate --help
#   docker run --rm -v $PWD/site:/site tagfleet \
#     tagfleet calibrate --dataset /site/training --out /site/calibration.pb   # once per site
#   docker run --rm --network host -v tagfleet-data:/var/lib/tagfleet \
#     -v $PWD/site/calibration.pb:/etc/tagfleet/calibration.pb:ro tagfleet              # mapper
#   docker run --rm --network host tagfleet tagfleet-agent --robot r1 --source sim:warehouse:1
#
# Cyclone DDS uses /opt/tagfleet/deploy/cyclonedds/lan.xml by default (set TAGFLEET_DDS_INTERFACE
# to the fleet network's interface); override CYCLONEDDS_URI for anything else.

FROM debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# Dependencies first, so that the layer survives source changes.
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN bash deploy/install-deps.sh --build && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
 && cmake --build build -j "$(nproc)" --target tagfleet tagfleet-mapper tagfleet-inventory \
      tagfleet-agent \
 && install -D -t /opt/tagfleet/bin build/bin/tagfleet build/bin/tagfleet-mapper \
      build/bin/tagfleet-inventory build/bin/tagfleet-agent \
 && strip --strip-debug /opt/tagfleet/bin/*

FROM debian:12 AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# Only the shared libraries the four programs load: no compilers, -dev packages or test tools.
COPY deploy/install-deps.sh /opt/tagfleet/deploy/install-deps.sh
RUN bash /opt/tagfleet/deploy/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/tagfleet/bin /opt/tagfleet/bin
COPY deploy/cyclonedds /opt/tagfleet/deploy/cyclonedds
COPY deploy/docker /opt/tagfleet/deploy/docker
# The compose file's credentials service runs make-credentials.sh, which reads the topic names
# from transport/topics.h next to it (docs/security.md).
COPY deploy/security/make-credentials.sh /opt/tagfleet/deploy/security/make-credentials.sh
COPY transport/topics.h /opt/tagfleet/transport/topics.h
COPY docs /opt/tagfleet/docs
ENV PATH=/opt/tagfleet/bin:$PATH \
    CYCLONEDDS_URI=file:///opt/tagfleet/deploy/cyclonedds/lan.xml \
    TAGFLEET_DDS_INTERFACE=eth0 \
    TAGFLEET_HTTP_PORT=9100
RUN useradd --system --home /var/lib/tagfleet --create-home tagfleet \
 && install -d -o tagfleet -g tagfleet /var/lib/tagfleet/claims \
      /var/lib/tagfleet/robots
# The services run as tagfleet. The compose file's credentials service and the agent entrypoint
# start as root (user: root): the first to give each robot id's key to that robot's own uid, the
# second to claim an id and drop to its uid (deploy/docker/credentials-lib.sh).
USER tagfleet
WORKDIR /var/lib/tagfleet
VOLUME ["/var/lib/tagfleet"]
# Every service of the compose file listens on $TAGFLEET_HTTP_PORT (--http-listen) for
# /readyz; a container without it (a one-off tagfleet command) reports unhealthy, harmlessly.
HEALTHCHECK --interval=10s --timeout=5s --start-period=60s --retries=3 \
  CMD ["/opt/tagfleet/deploy/docker/healthcheck.sh"]
# The mapper. Without a calibration it exits 1 with a message naming the file (and compose's
# restart policy does not loop on it: see docs/deploy.md).
CMD ["tagfleet-mapper", "--data", "/var/lib/tagfleet/data", \
     "--calibration", "/etc/tagfleet/calibration.pb", "--http-listen", "0.0.0.0:9100"]
