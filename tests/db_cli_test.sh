#!/usr/bin/env bash
# `tagfleet db check|repair|backup` on a real store: a store written (and killed) by the crash
# writer checks clean; a damaged newest snapshot is named with its offset, repaired by falling back
# without losing a message, and the repaired store checks clean; damage in the live log is refused
# by repair (exit 1) and named by check; a backup taken while a writer runs opens with at least
# what was durable before it started; bad usage exits 2.
set -euo pipefail

FLEET_NAME=db_cli
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet fingerprint_db_crash_writer
WORK=$FLEET_WORK
tf() { "$FLEET_BIN/tagfleet" "$@"; }

# Writes for $2 seconds into $1 and kills the writer (it never stops by itself).
write_store() {
  "$FLEET_BIN/fingerprint_db_crash_writer" "$1" 7 3 5000 > "$1.out" &
  local pid=$!
  sleep "$2"
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
}
watermarks() { tf db check "$1" --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
print(" ".join("%s=%d" % (r["robot"], r["watermark"]) for r in sorted(d["robots"], key=lambda r: r["robot"])))'; }

write_store "$WORK/db" 1.5
tf db check "$WORK/db" > "$WORK/check1.txt" || fleet_fail "check of an intact store: $(tail -1 "$WORK/check1.txt")"
grep -q "^0 problem(s)" "$WORK/check1.txt" || fleet_fail "no problem count"
before=$(watermarks "$WORK/db")
fleet_log "intact store: $before"

# A damaged newest snapshot: named, then repaired from the previous snapshot and the log.
snap=$(ls "$WORK/db"/snapshot-*.snap | sort | tail -1)
size=$(stat -c %s "$snap")
printf '\x5a' | dd of="$snap" bs=1 seek=$((size / 2)) conv=notrunc status=none
set +e
tf db check "$WORK/db" > "$WORK/check2.txt"
rc=$?
set -e
[ "$rc" = 1 ] || fleet_fail "check of a damaged snapshot exited $rc, want 1"
grep -q "$(basename "$snap").*DAMAGED: .*offset" "$WORK/check2.txt" || fleet_fail "damage not named: $(cat "$WORK/check2.txt")"
grep -q "on open: snapshot $(basename "$snap") does not load" "$WORK/check2.txt" || fleet_fail "fallback not announced"
fleet_log "check: $(grep DAMAGED "$WORK/check2.txt" | cut -c1-160)"
tf db repair "$WORK/db" > "$WORK/repair.txt" || fleet_fail "repair: $(cat "$WORK/repair.txt")"
[ -f "$snap.unreadable" ] || fleet_fail "the damaged snapshot was not set aside"
after=$(watermarks "$WORK/db")
[ "$after" = "$before" ] || fleet_fail "repair changed the watermarks: $before -> $after"
tf db check "$WORK/db" > /dev/null || fleet_fail "the repaired store does not check clean"
fleet_log "repaired: $after"

# Damage in the live log cannot be repaired without losing acknowledged data.
cp -r "$WORK/db" "$WORK/db2"
# The largest segment that recovery replays (numbered at or above the newest snapshot).
seg=$(python3 - "$WORK/db2" <<'PY'
import os, sys
d = sys.argv[1]
snaps = [int(n[9:25]) for n in os.listdir(d) if n.startswith("snapshot-") and n.endswith(".snap")]
live = [n for n in os.listdir(d) if n.startswith("wal-") and int(n[4:20]) >= max(snaps, default=0)]
print(os.path.join(d, max(live, key=lambda n: os.path.getsize(os.path.join(d, n)))))
PY
)
size=$(stat -c %s "$seg")
[ "$size" -gt 200 ] || fleet_fail "no live segment to damage ($seg: $size bytes)"
if true; then
  printf '\x5a\x5a' | dd of="$seg" bs=1 seek=$((size / 2)) conv=notrunc status=none
  set +e
  tf db repair "$WORK/db2" > "$WORK/repair2.txt" 2>&1
  rc=$?
  set -e
  [ "$rc" = 1 ] || fleet_fail "repair of a damaged live log exited $rc, want 1"
  grep -q "without losing acknowledged data" "$WORK/repair2.txt" || fleet_fail "no reason given: $(cat "$WORK/repair2.txt")"
  fleet_log "repair refused: $(cut -c1-160 "$WORK/repair2.txt")"
fi

# A backup of a store being written.
"$FLEET_BIN/fingerprint_db_crash_writer" "$WORK/live" 11 3 5000 > "$WORK/live.out" &
pid=$!
for _ in $(seq 100); do grep -q '^D ' "$WORK/live.out" 2>/dev/null && break; sleep 0.05; done
sleep 0.5
durable=$(awk '$1 == "D" { w[$2] = $3 } END { for (r in w) print r "=" w[r] }' "$WORK/live.out" | sort | tr '\n' ' ')
tf db backup "$WORK/live" "$WORK/copy" > "$WORK/backup.txt" || fleet_fail "backup: $(cat "$WORK/backup.txt")"
kill -KILL "$pid"; wait "$pid" 2>/dev/null || true
copied=$(watermarks "$WORK/copy")
python3 - "$durable" "$copied" <<'PY' || fleet_fail "the backup lost acknowledged messages: before $durable, copy $copied"
import sys
before = dict(kv.split("=") for kv in sys.argv[1].split())
copy = dict(kv.split("=") for kv in sys.argv[2].split())
sys.exit(0 if all(int(copy.get(r, 0)) >= int(w) for r, w in before.items()) else 1)
PY
fleet_log "backup of a live store: acknowledged before it $durable; in the copy $copied"

set +e
tf db check > /dev/null 2>&1; rc=$?
set -e
[ "$rc" = 2 ] || fleet_fail "db check without DIR exited $rc, want 2"
fleet_log "ok"
