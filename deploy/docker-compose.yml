# A site deployment (docs/deploy.md): one-shot credentials and calibration steps, the mapper, the
# inventory service with its HTTP API, and N robot agents (simulated robots here; on real robots
# the agent runs on the robot with its reader as the source). Secured with DDS Security.
#
#   docker compose -f deploy/docker-compose.yml build
#   docker compose -f deploy/docker-compose.yml up --scale agent=5
#   curl http://127.0.0.1:8080/v1/tags/EPC          # the inventory API (docs/http-api.md)
#   docker compose -f deploy/docker-compose.yml run --rm operator tagfleet status
#
# Insecure, for development only (every process warns): add -f deploy/docker-compose.insecure.yml.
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
#
# Credentials (docs/deploy.md, "Credentials"; docs/security.md, "Deploying keys"): the
# `credentials` service (root, one-shot) keeps the fleet CA in `fleet-ca`, which no other service
# mounts, and installs each service's identity into a volume of its own and each robot id's
# r1..rTAGFLEET_MAX_ROBOTS into `robot-credentials`/rN, owned by that robot's uid. Every agent
# replica mounts `robot-credentials`, claims an id, drops to that id's uid and runs with that
# id's identity: the agent process can read its own robot's key only. Rotate or revoke with
# `docker compose run --rm credentials --rotate r2` (or `--revoke r2`), then restart the
# processes concerned.

x-tagfleet: &tagfleet
  image: tagfleet:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  environment: &env
    CYCLONEDDS_URI: file:///opt/tagfleet/deploy/cyclonedds/lan.xml
    TAGFLEET_DDS_INTERFACE: eth0
    TAGFLEET_HTTP_PORT: "9100"
    # Robot ids r1..rN: the credentials issued, and the ids agent replicas may claim.
    TAGFLEET_MAX_ROBOTS: "16"
  networks: [fleet]
  # A process cannot gain privileges after its entrypoint dropped them (setuid binaries).
  security_opt: ["no-new-privileges:true"]

services:
  credentials:
    <<: *tagfleet
    user: root
    entrypoint: ["/opt/tagfleet/deploy/docker/provision-credentials.sh"]
    command: []
    volumes:
      - fleet-ca:/srv/tagfleet/pki
      - mapper-identity:/srv/tagfleet/credentials/mapper
      - inventory-identity:/srv/tagfleet/credentials/inventory
      - operator-identity:/srv/tagfleet/credentials/operator
      - robot-credentials:/srv/tagfleet/credentials/robots
    healthcheck:
      disable: true
    restart: "no"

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
    entrypoint: ["/opt/tagfleet/deploy/docker/service-entrypoint.sh"]
    environment:
      <<: *env
      TAGFLEET_DDS_IDENTITY: /srv/tagfleet/credentials/mapper
    command: ["tagfleet-mapper", "--data", "/var/lib/tagfleet/data",
              "--calibration", "/etc/tagfleet/calibration.pb", "--http-listen", "0.0.0.0:9100"]
    volumes:
      - mapper-data:/var/lib/tagfleet
      - calibration:/etc/tagfleet:ro
      - mapper-identity:/srv/tagfleet/credentials/mapper:ro
    depends_on:
      calibration:
        condition: service_completed_successfully
      credentials:
        condition: service_completed_successfully
    # SIGTERM lets the mapper sync its log and write estimated.csv before it exits.
    stop_signal: SIGTERM
    stop_grace_period: 60s
    restart: on-failure

  inventory:
    <<: *tagfleet
    entrypoint: ["/opt/tagfleet/deploy/docker/service-entrypoint.sh"]
    environment:
      <<: *env
      TAGFLEET_DDS_IDENTITY: /srv/tagfleet/credentials/inventory
    command: ["tagfleet-inventory", "--http-listen", "0.0.0.0:9100"]
    volumes:
      - inventory-identity:/srv/tagfleet/credentials/inventory:ro
    ports:
      - "127.0.0.1:8080:9100"
    depends_on:
      mapper:
        condition: service_started
      credentials:
        condition: service_completed_successfully
    restart: on-failure

  # Operator tools with the operator's identity, started only by hand (profile `tools`):
  #   docker compose -f deploy/docker-compose.yml run --rm operator tagfleet status
  #   docker compose -f deploy/docker-compose.yml run --rm operator tagfleet query tag EPC
  operator:
    <<: *tagfleet
    profiles: [tools]
    entrypoint: ["/opt/tagfleet/deploy/docker/service-entrypoint.sh"]
    environment:
      <<: *env
      TAGFLEET_DDS_IDENTITY: /srv/tagfleet/credentials/operator
    command: ["tagfleet", "status"]
    volumes:
      - operator-identity:/srv/tagfleet/credentials/operator:ro
    depends_on:
      credentials:
        condition: service_completed_successfully
    healthcheck:
      disable: true
    restart: "no"

  agent:
    <<: *tagfleet
    # Each replica claims its own robot id (r1, r2, ...) and keeps it across restarts
    # (deploy/docker/agent-entrypoint.sh); its spool is per robot id in the `robots` volume, its
    # identity that id's in `robot-credentials`. The entrypoint starts as root to claim the id
    # and runs the agent as that robot's uid, which alone can read that robot's key.
    user: root
    entrypoint: ["/opt/tagfleet/deploy/docker/agent-entrypoint.sh"]
    command: ["--source", "sim:warehouse:1", "--rate", "1", "--http-listen", "0.0.0.0:9100"]
    volumes:
      - agent-claims:/var/lib/tagfleet/claims
      - robots:/var/lib/tagfleet/robots
      - robot-credentials:/srv/tagfleet/credentials/robots:ro
    depends_on:
      mapper:
        condition: service_started
      credentials:
        condition: service_completed_successfully
    deploy:
      replicas: 3
    # A simulated or replayed robot exits 0 once everything is acknowledged: not restarted then.
    restart: on-failure

volumes:
  fleet-ca:
  mapper-identity:
  inventory-identity:
  operator-identity:
  robot-credentials:
  calibration:
  mapper-data:
  agent-claims:
  robots:

networks:
  fleet:
    driver: bridge
