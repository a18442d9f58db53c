# tagfleet on Debian 12: one image for the mapper, the inventory service and the agents.
# NOT exercised by CI (no Docker daemon in the CI sandbox): written against deploy/install-deps.sh
# and scripts/build.sh, which CI does run.
#
#   docker build -f deploy/Dockerfile -t tagfleet .
#   docker run --rm --network host -v tagfleet-data:/var/lib/tagfleet tagfleet          # mapper
#   docker run --rm --network host tagfleet tagfleet-agent --robot r1 --source sim:warehouse:1
#
# Cyclone DDS uses /opt/tagfleet/deploy/cyclonedds/lan.xml by default (set TAGFLEET_DDS_INTERFACE
# to the fleet network's interface); override CYCLONEDDS_URI for anything else.

FROM debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# Dependencies first, so that the layer survives source changes.
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN bash deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN rm -rf build* \
 && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
 && cmake --build build -j "$(nproc)" \
 && mkdir -p /opt/tagfleet/bin \
 && find build/bin -maxdepth 1 -type f -perm -u+x \( -name 'tagfleet' -o -name 'tagfleet-*' \) \
      ! -name '*_test' -exec cp {} /opt/tagfleet/bin/ \;

FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive
# The run-time needs the same shared libraries (Cyclone, Ceres, protobuf, ...); install-deps.sh
# is the one list of them, so the runtime image uses it too rather than a second, drifting list.
COPY deploy/install-deps.sh /opt/tagfleet/deploy/install-deps.sh
RUN bash /opt/tagfleet/deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/tagfleet/bin /opt/tagfleet/bin
COPY deploy/cyclonedds /opt/tagfleet/deploy/cyclonedds
ENV PATH=/opt/tagfleet/bin:$PATH \
    CYCLONEDDS_URI=file:///opt/tagfleet/deploy/cyclonedds/lan.xml \
    TAGFLEET_DDS_INTERFACE=eth0
RUN useradd --system --home /var/lib/tagfleet --create-home tagfleet
USER tagfleet
WORKDIR /var/lib/tagfleet
VOLUME ["/var/lib/tagfleet"]
# The mapper: durable store in /var/lib/tagfleet/data, calibration mounted or baked in.
CMD ["tagfleet-mapper", "--data", "/var/lib/tagfleet/data", "--calibration", "/etc/tagfleet/calibration.pb"]
