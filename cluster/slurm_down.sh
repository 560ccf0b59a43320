#!/usr/bin/env bash
# Stop the daemons cluster/slurm_up.sh started (and only those: the pids it recorded, checked by name).
# Daemons that were already running before slurm_up.sh are left alone. Idempotent.
set -uo pipefail

STATE_DIR=${SLURM_UP_STATE_DIR:-/run/slurm-single-node}
PIDS="$STATE_DIR/pids"

say() { echo "slurm_down: $*" >&2; }
[ -s "$PIDS" ] || { say "nothing recorded in $PIDS: nothing to stop"; exit 0; }
[ "$(id -u)" = 0 ] || { say "must run as root"; exit 1; }

alive() { [ -r "/proc/$2/comm" ] && [ "$(cat "/proc/$2/comm")" = "$1" ]; }

# slurmd first, then slurmctld, then munged: the reverse of the start order
tac "$PIDS" | while read -r name pid; do
  if ! alive "$name" "$pid"; then
    say "$name (pid $pid) no longer runs"
    continue
  fi
  kill -TERM "$pid"
  for _ in $(seq 50); do alive "$name" "$pid" || break; sleep 0.2; done
  if alive "$name" "$pid"; then
    say "$name (pid $pid) ignored SIGTERM for 10 s: SIGKILL"
    kill -KILL "$pid"
  fi
  say "stopped $name (pid $pid)"
done
rm -f "$PIDS"
