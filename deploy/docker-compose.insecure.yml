# Development only: the compose deployment WITHOUT DDS Security (docs/deploy.md, "Insecure
# development variant"). An override of docker-compose.yml:
#
#   docker compose -f deploy/docker-compose.yml -f deploy/docker-compose.insecure.yml up
#
# TAGFLEET_INSECURE=1 makes the credentials service issue nothing and the entrypoints run every
# program without an identity. Each of them prints a banner saying so, and each DDS participant
# logs "DDS Security is off". Any process that reaches the fleet network can then join, read
# everything and publish as any robot or service. Secured and insecure participants do not talk
# to each other, so run all services of one fleet in the same mode.

x-insecure: &insecure
  environment:
    TAGFLEET_INSECURE: "1"

services:
  credentials: *insecure
  mapper: *insecure
  inventory: *insecure
  operator: *insecure
  agent: *insecure
