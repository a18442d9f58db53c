#!/usr/bin/env bash
# The command-line convention of the services, the agent and the CLI (common/cli.h, docs/fleet.md
# "Exit codes"): 0 success and --help, 1 runtime failure (a missing input file included), 2 bad
# usage (no arguments where some are required, an unknown flag, an invalid value, an unknown
# --log-level, which names the accepted ones); --log-level takes any case. Every refusal here
# comes before any DDS entity exists, so the test sends no DDS traffic and takes about a second.
set -euo pipefail

FLEET_NAME=service_cli
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet-agent tagfleet-mapper tagfleet-inventory tagfleet \
  tagfleet-stream-robot-example
WORK=$FLEET_WORK
CHECKS=0

# expect WANT PATTERN BIN ARGS...: BIN ARGS exits WANT and its output (stdout and stderr) matches
# PATTERN (a grep -E regex; "" for any). A program that would start its work instead is stopped
# after 20 s (exit 124), which fails the check.
expect() {
  local want=$1 pattern=$2 bin=$3 rc=0
  shift 3
  local log="$WORK/check$CHECKS.log"
  CHECKS=$((CHECKS + 1))
  timeout 20 "$FLEET_BIN/$bin" "$@" >"$log" 2>&1 </dev/null || rc=$?
  [ "$rc" -eq "$want" ] || fleet_fail "$bin $*: exit $rc, want $want: $(tail -3 "$log")"
  if [ -n "$pattern" ]; then
    grep -Eq -- "$pattern" "$log" || fleet_fail "$bin $*: no \"$pattern\" in: $(tail -3 "$log")"
  fi
}

levels="trace, debug, info, warn, error, off"
agent_args=(--robot r1 --source sim:corridor)
mapper_args=(--data "$WORK/mapper-data")

# No arguments: the agent needs --robot and --source, the mapper --data. (The inventory has no
# required option: without arguments it starts serving.)
expect 2 "--robot is required" tagfleet-agent
expect 2 "--data is required" tagfleet-mapper
expect 2 "A subcommand is required" tagfleet

# An unknown flag (CLI11 reports missing required options first, so they are given).
expect 2 "not expected: --bogus" tagfleet-agent "${agent_args[@]}" --bogus
expect 2 "not expected: --bogus" tagfleet-mapper "${mapper_args[@]}" --bogus
expect 2 "not expected: --bogus" tagfleet-inventory --bogus
expect 2 "not expected: --bogus" tagfleet simulate --scenario corridor --out "$WORK/sim" --bogus

# Invalid values: not a number, out of range.
expect 2 "--rate" tagfleet-agent "${agent_args[@]}" --rate abc
expect 2 "--window" tagfleet-agent "${agent_args[@]}" --window 0
expect 2 "--max-reads-per-antenna" tagfleet-mapper "${mapper_args[@]}" --max-reads-per-antenna 0
expect 2 "--cell-size-m" tagfleet-inventory --cell-size-m abc
expect 2 "unknown scenario" tagfleet-agent --robot r1 --source sim:nowhere
expect 2 "--http-listen: .*listen address" tagfleet-mapper "${mapper_args[@]}" --http-listen 8080
expect 2 "--http-port-file needs --http-listen" tagfleet-mapper "${mapper_args[@]}" \
  --http-port-file "$WORK/port"

# An unknown --log-level is a usage error naming the accepted levels, not silence.
expect 2 "\"verbose\" is not a log level; use one of $levels" tagfleet-agent "${agent_args[@]}" \
  --log-level verbose
expect 2 "\"verbose\" is not a log level; use one of $levels" tagfleet-mapper "${mapper_args[@]}" \
  --log-level verbose
expect 2 "\"verbose\" is not a log level; use one of $levels" tagfleet-inventory \
  --log-level verbose
expect 2 "\"verbose\" is not a log level; use one of $levels" tagfleet --log-level verbose \
  simulate --help

# Any case is accepted; --help exits 0 and shows the levels.
expect 0 "trace[|]debug[|]info[|]warn[|]error[|]off" tagfleet-agent --log-level INFO --help
expect 0 "trace[|]debug[|]info[|]warn[|]error[|]off" tagfleet-mapper --log-level INFO --help
expect 0 "trace[|]debug[|]info[|]warn[|]error[|]off" tagfleet-inventory --log-level INFO --help
expect 0 "trace[|]debug[|]info[|]warn[|]error[|]off" tagfleet --log-level INFO --help
expect 0 "" tagfleet-agent --log-level Debug --help
expect 0 "tagfleet 0.1.0" tagfleet --version

# A missing input file is a runtime failure (1); so is a calibration that cannot be read. Options
# that do not fit the data directory (a new one needs --calibration) are bad usage (2). All of
# these are found before the first DDS entity is created.
expect 1 "no-such-dataset" tagfleet-agent --robot r1 --source "replay:$WORK/no-such-dataset" \
  --log-level WARN
expect 2 "--calibration is required" tagfleet-mapper "${mapper_args[@]}" --log-level ERROR
expect 1 "no-such.tfcal" tagfleet-mapper --data "$WORK/mapper-data2" \
  --calibration "$WORK/no-such.tfcal"

# Live sources (docs/live-robots.md): antennas are required, flags that belong to them are refused
# elsewhere, a bad endpoint is bad usage; a missing antenna file or a damaged spool is a runtime
# failure that names the file.
expect 2 "exactly one of --antennas and --antennas-file" tagfleet-agent --robot r1 --source stdin:
expect 2 "not a number in 0..65535" tagfleet-agent --robot r1 --source tcp:127.0.0.1:70000 \
  --antennas left,right
expect 2 "for live sources" tagfleet-agent "${agent_args[@]}" --antennas left,right
expect 2 "--spool-dir with --no-spool" tagfleet-agent --robot r1 --source stdin: --antennas left \
  --no-spool --spool-dir "$WORK/spool"
expect 1 "no-such-antennas.csv" tagfleet-agent --robot r1 --source stdin: \
  --antennas-file "$WORK/no-such-antennas.csv"
mkdir -p "$WORK/bad-spool"
printf 'not a spool segment at all' >"$WORK/bad-spool/spool-00000000000000000001.log"
expect 1 "spool-00000000000000000001.log: offset 0" tagfleet-agent --robot r1 --source stdin: \
  --antennas left --spool-dir "$WORK/bad-spool"
expect 0 "--dataset" tagfleet-stream-robot-example --help
expect 2 "--dataset is required" tagfleet-stream-robot-example

# --config FILE (common/cli.h): the example files of deploy/examples/ parse for their programs (a
# check after parsing fails, or the service runs), and an unknown key is bad usage naming it.
ex=$FLEET_SRC/deploy/examples
expect 2 "--domain must lie" tagfleet-mapper --config "$ex/tagfleet-mapper.toml" --domain 999
expect 1 "/etc/tagfleet/antennas.csv" tagfleet-agent --config "$ex/tagfleet-agent.toml"
rc=0
fleet_claim_domain
timeout -s TERM 3 "$FLEET_BIN/tagfleet-inventory" --config "$ex/tagfleet-inventory.toml" \
  --domain "$FLEET_DOMAIN" >"$WORK/inventory-config.log" 2>&1 || rc=$?
grep -q "answering on partition" "$WORK/inventory-config.log" ||
  fleet_fail "tagfleet-inventory --config $ex/tagfleet-inventory.toml did not start: $(tail -3 "$WORK/inventory-config.log")"
CHECKS=$((CHECKS + 1))
printf 'dta = "/x"\n' >"$WORK/typo.toml"
expect 2 "dta" tagfleet-mapper --config "$WORK/typo.toml"
expect 2 "dta" tagfleet-inventory --config "$WORK/typo.toml"
expect 2 "dta" tagfleet-agent --config "$WORK/typo.toml"

fleet_log "PASS ($CHECKS checks)"
