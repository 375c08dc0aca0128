#!/usr/bin/env bash
# tools/cloudfarm on a real Slurm: a one-node cluster (munged, slurmctld, slurmd) started here in
# a scratch folder, a sequence and (once cloudrender has --crop) a tiled frame submitted through
# it, and every frame compared bit for bit with a single-process render; then damage, a
# --resubmit that must submit exactly the indices of the damaged frames, and the same check.
#   slurm_test.sh CLOUDRENDER CLOUDCHECK [CLOUDSTITCH]
# Exit 0 pass, 1 fail, 77 skip (no Slurm or munge that can be installed or started here).
# FARM_TEST_KEEP=1 keeps the scratch folder (its path is printed).
set -euo pipefail

render=$(realpath "$1")
check=$(realpath "$2")
stitch=${3:+$(realpath "$3")}
here=$(cd "$(dirname "$0")" && pwd)
farm="$here/../../tools/cloudfarm"
budget=${FARM_TEST_BUDGET:-100}  # seconds for everything after the install; ctest's TIMEOUT is above it
t0=$EPOCHREALTIME

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
log() { awk -v t0="$t0" -v t="$EPOCHREALTIME" -v m="$*" 'BEGIN { printf "[%5.1f s] %s\n", t - t0, m }'; }

# --- the daemons' packages: Debian 12's own, installed if missing (root or password-less sudo)
packages=(slurmctld slurmd slurm-client munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo -n true 2>/dev/null || skip "Slurm is not installed (${missing[*]}) and this user cannot install it"
    sudo="sudo -n"
  fi
  log "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  timeout 90 $sudo apt-get install -y -qq "${missing[@]}" >/dev/null 2>&1 ||
    { timeout 60 $sudo apt-get update -qq >/dev/null 2>&1 &&
      timeout 90 $sudo apt-get install -y -qq "${missing[@]}" >/dev/null 2>&1; } ||
    skip "apt-get could not install ${missing[*]}"
  t0=$EPOCHREALTIME
fi
for b in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$b" >/dev/null || skip "$b is not on the PATH after installing ${packages[*]}"
done

# --- a scratch cluster, stopped on any exit
work=$(mktemp -d /tmp/clouds-farm-XXXXXX)
pids=()
cleanup() {
  local rc=$?
  set +e
  kill "$watchdog" 2>/dev/null
  wait "$watchdog" 2>/dev/null
  # the jobs first, so that no slurmstepd outlives its slurmd; then the daemons, by their pids
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then
    scancel --full -u "$(id -u)" >/dev/null 2>&1
    for _ in $(seq 1 40); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.25; done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    for f in "$work"/slurmctld.log "$work"/slurmd.log "$work"/munged.log; do
      [ -f "$f" ] && { echo "--- tail of $f"; tail -n 15 "$f"; }
    done
  fi
  if [ -n "${FARM_TEST_KEEP:-}" ]; then echo "kept $work"; else rm -rf "$work"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
# a watchdog: past the budget the script ends itself, through the trap, whatever it waits on
( trap 'kill "$nap" 2>/dev/null; exit 0' TERM
  sleep "$budget" & nap=$!
  wait "$nap"
  echo "FAIL: over the ${budget} s budget" >&2
  kill -TERM $$ 2>/dev/null ) &
watchdog=$!

# `timeout` around each daemon: should this script be killed outright (no trap), they still end
daemon_life=$((budget + 30))

mkdir -p "$work/state" "$work/spool"
mungekey -c -k "$work/munge.key" >/dev/null 2>&1 || dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 2>/dev/null
chmod 600 "$work/munge.key"
timeout "$daemon_life" munged -F --force --key-file="$work/munge.key" --socket="$work/munge.sock" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munged.seed" \
  >"$work/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 50); do [ -S "$work/munge.sock" ] && break; sleep 0.1; done
[ -S "$work/munge.sock" ] || skip "munged did not start: $(tail -n 3 "$work/munged.out")"

# free ports, so that a Slurm already on this machine (or a second run of this test) is left alone
read -r ctld_port slurmd_port < <(python3 - <<'EOF'
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in socks))
EOF
)
# the node as slurmd itself sees it (CPUs, sockets, memory): a node configured larger than the
# machine is drained as soon as it registers
node_hw=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]* //')
user=$(id -un)
cat >"$work/slurm.conf" <<EOF
ClusterName=cloudsfarm
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge.sock
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
# schedule at once: the default batch_sched_delay (3 s) would pace these 0.1 s jobs
SchedulerParameters=batch_sched_delay=0
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=farm0 NodeAddr=127.0.0.1 NodeHostname=$(hostname -s) $node_hw State=UNKNOWN
PartitionName=farm Nodes=farm0 Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
timeout "$daemon_life" slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
timeout "$daemon_life" slurmd -D -f "$SLURM_CONF" -N farm0 >"$work/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 1 100); do
  state=$(sinfo -h -n farm0 -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || skip "the one-node Slurm did not come up (node state '${state:-none}'): $(tail -n 3 "$work/slurmctld.out" "$work/slurmd.out")"
log "Slurm up: slurmctld :$ctld_port, slurmd :$slurmd_port, node farm0 ($node_hw)"

# --- helpers
wait_jobs() {  # until no job is queued or running; then every task of the jobs named must have COMPLETED
  while [ -n "$(squeue -h)" ]; do sleep 0.1; done
  local id bad
  for id in "$@"; do
    bad=$(scontrol show job -o "$id" | grep -v 'JobState=COMPLETED' | grep -o 'JobId=[0-9]*.*JobState=[A-Z_]*' | cut -c1-200 || true)
    [ -z "$bad" ] || fail "tasks of job $id that did not complete: $bad"
  done
}
job_of() { sed -n 's/.*submitted job \([0-9]*\).*/\1/p' <<<"$1"; }
stitch_of() { sed -n 's/.*stitch job \([0-9]*\).*/\1/p' <<<"$1"; }
same() {  # cloudcheck's word for the main RGBA, and every channel's bits (exr_same.py)
  local out
  out=$("$check" "$1" "$2" --no-ensemble -q 2>&1) || fail "cloudcheck $1 $2: $out"
  grep -q identical <<<"$out" || fail "$2 is not $1 bit for bit: $out"
  out=$(python3 "$here/exr_same.py" "$1" "$2" 2>&1) || fail "$2 differs from $1 in some channel: $out"
}
small=(--width 64 --height 36 --steps 32)
cd "$work"

# --- a sequence: 6 frames, 2 per task, at most 2 at once, with previews
"$render" "${small[@]}" -q --range 1-6 -o ref/plate.####.exr --preview ref/plate.####.png >/dev/null
log "reference: 6 frames in one process"
submitted=$("$farm" --cloudrender "$render" --range 1-6 --chunk 2 --throttle 2 --cpus-per-task 1 \
  -o seq/plate.####.exr --preview seq/plate.####.png -- "${small[@]}")
echo "$submitted"
grep -q "array 0-2%2: 3 tasks" <<<"$submitted" || fail "expected a 3-task array throttled to 2: $submitted"
wait_jobs "$(job_of "$submitted")"
log "sequence: 3 array tasks done"
for n in 1 2 3 4 5 6; do
  f=$(printf 'plate.%04d' "$n")
  same "ref/$f.exr" "seq/$f.exr"
  cmp -s "ref/$f.png" "seq/$f.png" || fail "seq/$f.png is not the single-process preview"
done
[ "$(ls seq/farm/plate/logs | wc -l)" -eq 3 ] || fail "expected one log per task: $(ls seq/farm/plate/logs)"
log "sequence: 6 frames and previews identical to the single-process render"

# --- damage, then --resubmit: frame 5 gone (index 2), frame 1 cut short (index 0), a temporary
# a killed task left beside frame 4; frames 3 and 4 (index 1) must stay as they are
rm seq/plate.0005.exr
head -c 9000 ref/plate.0001.exr >seq/plate.0001.exr
echo partial >seq/plate.0004.exr.tmp-99999-00c0ffee00c0ffee
touch -d '2001-01-01' seq/plate.0003.exr seq/plate.0004.exr
again=$("$farm" --cloudrender "$render" --range 1-6 --chunk 2 --throttle 2 --cpus-per-task 1 \
  -o seq/plate.####.exr --preview seq/plate.####.png --resubmit -- "${small[@]}")
echo "$again"
grep -q "array 0,2%2: 2 of 3 tasks" <<<"$again" || fail "--resubmit should submit indices 0 and 2 only: $again"
grep -q "temporary .*plate.0004.exr.tmp-99999-00c0ffee00c0ffee" <<<"$again" || fail "--resubmit did not report the stale temporary"
[ ! -e seq/plate.0004.exr.tmp-99999-00c0ffee00c0ffee ] || fail "the stale temporary is still there"
wait_jobs "$(job_of "$again")"
for n in 1 2 3 4 5 6; do same "ref/$(printf 'plate.%04d' "$n").exr" "seq/$(printf 'plate.%04d' "$n").exr"; done
[ "$(stat -c %Y seq/plate.0003.exr)" = "$(date -d 2001-01-01 +%s)" ] || fail "frame 3 was rendered again"
grep -qh "frame 2 exists, skipped" seq/farm/plate/logs/* || fail "the rerun of index 0 did not skip frame 2"
nothing=$("$farm" --cloudrender "$render" --range 1-6 --chunk 2 -o seq/plate.####.exr --preview seq/plate.####.png \
  --resubmit -- "${small[@]}")
grep -q "nothing to submit" <<<"$nothing" || fail "a complete set resubmitted something: $nothing"
log "resubmit: indices 0,2 only, the stale temporary removed, 6 frames identical again"

# --- a task cancelled in the middle of its frames (as a preempted or timed-out one is: SIGTERM,
# which cloudrender does not catch), then --resubmit: small frames 0.4 s apart on one thread
# (8 jittered frames each), the cancel once the first is there
big=(--width 192 --height 108 --downsample 1 --steps 128 --frames 8)
"$render" "${big[@]}" -q --range 1-6 -o ref/big.####.exr >/dev/null
cancelled=$("$farm" --cloudrender "$render" --range 1-6 --chunk 6 --cpus-per-task 1 -o cancel/big.####.exr -- "${big[@]}")
until [ -e cancel/big.0001.exr ]; do sleep 0.02; done
scancel "$(job_of "$cancelled")"
wait_jobs
state=$(scontrol show job -o "$(job_of "$cancelled")" | grep -o 'JobState=[A-Z]*')
[ "$state" = JobState=CANCELLED ] || fail "the task was not cancelled mid-range ($state)"
[ ! -e cancel/big.0006.exr ] || fail "the task finished all its frames before the cancel"
for f in cancel/big.*.exr; do same "ref/${f#cancel/}" "$f"; done
left=$(ls cancel | grep -c 'tmp-' || true)
again=$("$farm" --cloudrender "$render" --range 1-6 --chunk 6 --cpus-per-task 1 -o cancel/big.####.exr --resubmit \
  -- "${big[@]}")
echo "$again"
grep -q "array 0: 1 of 1 tasks" <<<"$again" || fail "--resubmit should submit the cancelled index: $again"
wait_jobs "$(job_of "$again")"
for n in 1 2 3 4 5 6; do same "ref/$(printf 'big.%04d' "$n").exr" "cancel/$(printf 'big.%04d' "$n").exr"; done
grep -qh "frame 1 exists, skipped" cancel/farm/big/logs/* || fail "the rerun did not skip frame 1"
[ -z "$(ls cancel | grep 'tmp-' || true)" ] || fail "temporaries left: $(ls cancel)"
log "cancel: a task stopped after $(ls cancel/farm/big/logs | head -n 1 | xargs -I{} grep -c '^cloudrender: frame' cancel/farm/big/logs/{}) of 6 frames ($left temporary left), resubmitted, 6 frames identical"

# --- a tiled frame: needs cloudrender --crop and cloudstitch
if "$render" --help 2>&1 | grep -q -- '--crop' && [ -n "$stitch" ] && [ -x "$stitch" ]; then
  tiled=$("$farm" --cloudrender "$render" --cloudstitch "$stitch" --range 2-3 --tiles 2x2 --cpus-per-task 1 \
    -o tiled/plate.####.exr -- "${small[@]}")
  echo "$tiled"
  grep -q "array 0-7: 8 tasks (2 frames x 4 tiles" <<<"$tiled" || fail "expected 8 tile tasks: $tiled"
  grep -q "stitch job [0-9]* after" <<<"$tiled" || fail "no dependent stitch job: $tiled"
  wait_jobs "$(job_of "$tiled")" "$(stitch_of "$tiled")"
  same ref/plate.0002.exr tiled/plate.0002.exr
  same ref/plate.0003.exr tiled/plate.0003.exr
  log "tiles: 2 frames of 2x2 tiles stitched, identical to the single-process render"
  # one tile of frame 3 lost and the stitched frame with it: its index (frame 3 = chunk 1, tile 2 -> 6)
  # and a stitch of frame 3 alone
  rm tiled/tiles/plate.0003.t02.exr tiled/plate.0003.exr
  again=$("$farm" --cloudrender "$render" --cloudstitch "$stitch" --range 2-3 --tiles 2x2 --cpus-per-task 1 \
    -o tiled/plate.####.exr --resubmit -- "${small[@]}")
  echo "$again"
  grep -q "array 6: 1 of 8 tasks" <<<"$again" || fail "--resubmit should submit index 6 only: $again"
  wait_jobs "$(job_of "$again")" "$(stitch_of "$again")"
  same ref/plate.0003.exr tiled/plate.0003.exr
  log "tiles: resubmitted one tile and one stitch, identical again"
else
  log "tiles: not run (this cloudrender has no --crop, or no cloudstitch was given)"
fi
log "PASS"
