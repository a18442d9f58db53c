# A site deployment (docs/deploy.md): a one-shot calibration step, the mapper, the inventory
# service with its HTTP API, and N robot agents (simulated robots here; on real robots the agent
# runs on the robot with its reader as the source).
#
#   docker compose -f deploy/docker-compose.yml build
#   docker compose -f deploy/docker-compose.yml up --scale agent=5
#   curl http://127.0.0.1:8080/v1/tags/EPC          # the inventory API (docs/http-api.md)
#
# CI has no Docker daemon: tests/deploy_config_test.sh parses this file, checks every command
# against the programs' --help and runs the entrypoints on the host.
#
# Networking: a user-defined bridge network with multicast discovery on the containers' eth0
# (lan.xml). For robots on a real network use network_mode: host and set TAGFLEET_DDS_INTERFACE.
#
# Calibration: the `calibration` service writes /etc/tagfleet/calibration.pb into the
# `calibration` volume once, from a simulated training drive, unless a file is already there.
# A real site copies the file of its own calibration drive into that volume instead
# (docs/deploy.md, "Calibration"); the mapper starts only after this step succeeded.

x-tagfleet: &tagfleet
  image: tagfleet:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  environment: &env
    CYCLONEDDS_URI: file:///opt/tagfleet/deploy/cyclonedds/lan.xml
    TAGFLEET_DDS_INTERFACE: eth0
    TAGFLEET_HTTP_PORT: "9100"
  networks: [fleet]

services:
  calibration:
    <<: *tagfleet
    command:
      - bash
      - -c
      - >-
        test -s /etc/tagfleet/calibration.pb && exit 0;
        tagfleet simulate --scenario corridor --seed 7 --length 400 --out /tmp/training &&
        tagfleet calibrate --dataset /tmp/training --measure single --theta-d 1
        --out /etc/tagfleet/calibration.pb.partial &&
        mv /etc/tagfleet/calibration.pb.partial /etc/tagfleet/calibration.pb
    volumes:
      - calibration:/etc/tagfleet
    healthcheck:
      disable: true
    restart: "no"

  mapper:
    <<: *tagfleet
    command: ["tagfleet-mapper", "--data", "/var/lib/tagfleet/data",
              "--calibration", "/etc/tagfleet/calibration.pb", "--http-listen", "0.0.0.0:9100"]
    volumes:
      - mapper-data:/var/lib/tagfleet
      - calibration:/etc/tagfleet:ro
    depends_on:
      calibration:
        condition: service_completed_successfully
    # SIGTERM lets the mapper sync its log and write estimated.csv before it exits.
    stop_signal: SIGTERM
    stop_grace_period: 60s
    restart: on-failure

  inventory:
    <<: *tagfleet
    command: ["tagfleet-inventory", "--http-listen", "0.0.0.0:9100"]
    ports:
      - "127.0.0.1:8080:9100"
    depends_on: [mapper]
    restart: on-failure

  agent:
    <<: *tagfleet
    # Each replica claims its own robot id (r1, r2, ...) and keeps it across restarts
    # (deploy/docker/agent-entrypoint.sh); its spool is per robot id in the `robots` volume.
    entrypoint: ["/opt/tagfleet/deploy/docker/agent-entrypoint.sh"]
    command: ["--source", "sim:warehouse:1", "--rate", "1", "--http-listen", "0.0.0.0:9100"]
    volumes:
      - agent-claims:/var/lib/tagfleet/claims
      - robots:/var/lib/tagfleet/robots
    depends_on: [mapper]
    deploy:
      replicas: 3
    # A simulated or replayed robot exits 0 once everything is acknowledged: not restarted then.
    restart: on-failure

volumes:
  calibration:
  mapper-data:
  agent-claims:
  robots:

networks:
  fleet:
    driver: bridge
