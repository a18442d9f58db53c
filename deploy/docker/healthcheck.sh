#!/usr/bin/env bash
# HEALTHCHECK of the tagfleet image: GET http://127.0.0.1:$TAGFLEET_HTTP_PORT/readyz (the node's
# --http-listen; docs/metrics.md) with bash's /dev/tcp, so that the runtime image needs no curl.
# Healthy when the node answers 200 (state RUNNING).
set -euo pipefail
port=${TAGFLEET_HTTP_PORT:-9100}
exec 3<>"/dev/tcp/127.0.0.1/$port"
printf 'GET /readyz HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n' >&3
read -r -t 5 status_line <&3
[[ $status_line == HTTP/1.?" 200"* ]]
