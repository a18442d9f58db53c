# A site deployment: mapper, inventory service and three robot agents (simulated robots here;
# on real robots the agent runs on the robot with its reader as the source). NOT exercised by
# CI (no Docker daemon in the CI sandbox); deploy/netns/fleet-netns.sh runs the same set as
# separate hosts in network namespaces, and tests/fleet_netns_test.sh does so in CI.
#
#   docker compose -f deploy/docker-compose.yml build
#   docker compose -f deploy/docker-compose.yml up
#
# Networking: a user-defined bridge network with multicast discovery on the containers' eth0
# (lan.xml). Cyclone DDS discovery works inside one compose network; for robots on a real
# network use network_mode: host on each node and set TAGFLEET_DDS_INTERFACE.
# Calibration: put a file produced by `tagfleet calibrate` at deploy/calibration.pb (mounted
# read-only into the mapper).

x-tagfleet: &tagfleet
  image: tagfleet:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  environment:
    CYCLONEDDS_URI: file:///opt/tagfleet/deploy/cyclonedds/lan.xml
    TAGFLEET_DDS_INTERFACE: eth0
  networks: [fleet]
  restart: unless-stopped

services:
  mapper:
    <<: *tagfleet
    command: ["tagfleet-mapper", "--data", "/var/lib/tagfleet/data",
              "--calibration", "/etc/tagfleet/calibration.pb"]
    volumes:
      - mapper-data:/var/lib/tagfleet
      - ./calibration.pb:/etc/tagfleet/calibration.pb:ro
    # SIGTERM lets the mapper sync its log and write estimated.csv before it exits.
    stop_signal: SIGTERM
    stop_grace_period: 30s

  # The inventory service (services/inventory) is coming: it subscribes to the tag map and
  # answers "where is tag X" / "which tags are near P". Replicas scale reads.
  inventory:
    <<: *tagfleet
    command: ["tagfleet-inventory"]
    depends_on: [mapper]
    profiles: ["inventory"]  # enable with --profile inventory once the service exists

  agent-r1:
    <<: *tagfleet
    command: ["tagfleet-agent", "--robot", "r1", "--source", "sim:warehouse:1", "--rate", "1"]
    depends_on: [mapper]
    # A replay agent exits 0 when everything is acknowledged; a simulated one too. Do not
    # restart it then.
    restart: on-failure
  agent-r2:
    <<: *tagfleet
    command: ["tagfleet-agent", "--robot", "r2", "--source", "sim:warehouse:1", "--rate", "1"]
    depends_on: [mapper]
    restart: on-failure
  agent-r3:
    <<: *tagfleet
    command: ["tagfleet-agent", "--robot", "r3", "--source", "sim:warehouse:1", "--rate", "1"]
    depends_on: [mapper]
    restart: on-failure

volumes:
  mapper-data:

networks:
  fleet:
    driver: bridge
