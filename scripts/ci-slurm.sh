#!/usr/bin/env bash
# CI: the Slurm job-array test (tests/batch/test_sweep_slurm.cpp, SweepSlurm.*) for real, on a
# single-node Slurm started on this machine. Usage (after the build; as root, or with sudo):
#
#   bash scripts/ci-slurm.sh [BUILD_DIR]        # relative to the repository; default build
#
# 1. installs slurm-wlm and munge with apt-get, only if missing;
# 2. creates /etc/munge/munge.key if absent and starts munged unless a munged already answers;
# 3. keeps /etc/slurm/slurm.conf when it is a config for this host (SlurmctldHost and NodeName are
#    `hostname -s`), otherwise backs it up (slurm.conf.bak-DATE) and writes a single-node one from
#    `slurmd -C`: no cgroups (proctrack/linuxproc, task/none, jobacct_gather/none), so it runs in
#    containers without a writable cgroup tree;
# 4. starts slurmctld and slurmd (unless they answer already) and waits, at most
#    HEXMPC_SLURM_WAIT seconds (default 60), for the node to be idle, resuming it if it comes up
#    down or drained, then runs a one-line batch job; a kept config that does not get that far
#    (e.g. proctrack/cgroup where cgroups are not mounted) is replaced as in 3 and tried once more;
# 5. runs `ctest -R SweepSlurm` and fails if the test failed, was skipped or was not found;
# 6. stops the daemons it started (also on failure or Ctrl-C), leaving any it found running.
# Idempotent: a second run finds everything in place and does the same again.
set -euo pipefail
cd "$(dirname "$0")/.."

build=${1:-build}
wait_s=${HEXMPC_SLURM_WAIT:-60}
conf=/etc/slurm/slurm.conf
marker="# Written by hexmpc scripts/ci-slurm.sh"
say() { echo "ci-slurm: $*"; }
die() { echo "ci-slurm: error: $*" >&2; exit 1; }
t0=$SECONDS

if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || die "needs root (slurmd runs jobs as their user) and sudo is missing"
  say "not root: re-running under sudo"
  exec sudo -- bash "$PWD/scripts/ci-slurm.sh" "$@"
fi
[ -x "$build/hexmpc_tests" ] || die "$build/hexmpc_tests not found: build first (cmake -S . -B $build && cmake --build $build)"

running() { pgrep -x "$1(-wlm)?" 2>/dev/null | head -n1 || true; }  # the pid of a running daemon, if any

# --- 1. packages ------------------------------------------------------------------------------
# Daemons running before this script are left alone; any that apt starts (a postinst on a machine
# whose policy-rc.d allows it) count as ours and are stopped at the end.
pre_munged=$(running munged); pre_slurmctld=$(running slurmctld); pre_slurmd=$(running slurmd)
packages=(slurm-wlm slurmctld slurmd slurm-client munge)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then missing+=("$p"); fi
done
if [ ${#missing[@]} -eq 0 ]; then
  say "slurm-wlm and munge are installed"
else
  say "installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
for c in munged munge unmunge slurmctld slurmd sinfo scontrol sbatch ctest; do
  command -v "$c" >/dev/null || die "$c not found on PATH after the install"
done

# --- stopping what we started -------------------------------------------------------------------
# Daemons are run in the foreground (-D / -F) in the background of this shell, so their pids are
# exact; each is stopped by its pid (SIGTERM, then SIGKILL after 30 s).
own_munged="" own_slurmctld="" own_slurmd=""
stop_pid() {  # name pid
  local name=$1 pid=$2 i
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 0
  say "stopping $name (pid $pid)"
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 60; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
  if kill -0 "$pid" 2>/dev/null; then say "$name (pid $pid) ignored SIGTERM: SIGKILL"; kill -KILL "$pid" 2>/dev/null || true; fi
  wait "$pid" 2>/dev/null || true
}
stop_slurm() {
  if [ -n "$own_slurmctld" ] && kill -0 "$own_slurmctld" 2>/dev/null; then
    scancel --name=hexmpc-sweep 2>/dev/null || true  # a timed-out test's array (our controller only)
    scancel --name=hexmpc-smoke 2>/dev/null || true
  fi
  stop_pid slurmd "$own_slurmd"; own_slurmd=""
  stop_pid slurmctld "$own_slurmctld"; own_slurmctld=""
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  stop_slurm
  stop_pid munged "$own_munged"
  if [ "$rc" -ne 0 ] && [ -n "${logdir:-}" ] && [ -d "$logdir" ]; then say "daemon output and the test log are in $logdir"; fi
  say "done in $((SECONDS - t0)) s (exit $rc)"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

logdir=$(mktemp -d "${TMPDIR:-/tmp}/hexmpc-ci-slurm.XXXXXX")
show_log() { if [ -s "$1" ]; then { echo "--- last lines of $1:"; tail -n 25 "$1"; echo "---"; } >&2; fi; }
adopt() {  # name pre-install-pid: a daemon apt started during this script is ours
  local now; now=$(running "$1")
  if [ -n "$now" ] && [ "$now" != "$2" ]; then
    say "$1 (pid $now) was started by the package install: stopped at the end" >&2; echo "$now"
  fi
}

# --- 2. munge ---------------------------------------------------------------------------------
munge_ok() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }
own_munged=$(adopt munged "$pre_munged")
own_slurmctld=$(adopt slurmctld "$pre_slurmctld")
own_slurmd=$(adopt slurmd "$pre_slurmd")
install -d -o munge -g munge -m 0700 /etc/munge /var/log/munge
install -d -o munge -g munge -m 0711 /var/lib/munge
install -d -o munge -g munge -m 0755 /run/munge
if [ ! -s /etc/munge/munge.key ]; then
  say "creating /etc/munge/munge.key"
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key
if munge_ok; then
  say "munged answers"
else
  [ -z "$(running munged)" ] || die "munged (pid $(running munged)) runs but munge -n | unmunge fails; see /var/log/munge/munged.log"
  say "starting munged"
  setpriv --reuid=munge --regid=munge --clear-groups /usr/sbin/munged -F >"$logdir/munged.out" 2>&1 &
  own_munged=$!
  for ((i = 0; i < 20; i++)); do munge_ok && break; kill -0 "$own_munged" 2>/dev/null || break; sleep 0.5; done
  munge_ok || { show_log "$logdir/munged.out"; show_log /var/log/munge/munged.log; die "munged did not start"; }
  say "munged answers (pid $own_munged)"
fi

# --- 3. slurm.conf ----------------------------------------------------------------------------
host=$(hostname -s)
conf_value() { sed -n "s/^[[:space:]]*$1[[:space:]]*=[[:space:]]*\([^[:space:]#]*\).*/\1/Ip" "$conf" | tail -n1; }
conf_is_for_this_host() {
  [ -f "$conf" ] || return 1
  local ctl; ctl=$(conf_value SlurmctldHost); [ -n "$ctl" ] || ctl=$(conf_value ControlMachine)
  [ "${ctl%%(*}" = "$host" ] && grep -Eiq "^[[:space:]]*NodeName=$host([[:space:]]|$)" "$conf"
}
write_conf() {
  local node addr=""
  node=$(slurmd -C 2>/dev/null | grep -m1 '^NodeName=' || true)
  [ -n "$node" ] || node="NodeName=$host CPUs=$(nproc) RealMemory=$(($(awk '/^MemTotal/ {print $2}' /proc/meminfo) / 1024))"
  node="NodeName=$host ${node#NodeName=* }"
  # Use the loopback address when the name does not resolve.
  if ! getent hosts "$host" >/dev/null; then addr=127.0.0.1; fi
  if [ -f "$conf" ]; then
    local bak; bak="$conf.bak-$(date +%Y%m%d-%H%M%S)"
    say "backing up $conf to $bak"; cp -p "$conf" "$bak"
  fi
  mkdir -p "$(dirname "$conf")"
  cat >"$conf" <<CONF
$marker: a single-node Slurm for CI (tests/batch/test_sweep_slurm.cpp).
# No cgroups (proctrack/linuxproc, task/none, jobacct_gather/none) so it runs in containers.
ClusterName=hexmpc
SlurmctldHost=$host${addr:+($addr)}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
$node${addr:+ NodeAddr=$addr} State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  say "wrote $conf for node $host: ${node#NodeName="$host" }"
}
make_dirs() {  # the directories the config names
  local k d
  for k in StateSaveLocation SlurmdSpoolDir; do d=$(conf_value "$k"); [ -z "$d" ] || mkdir -p "$d"; done
  for k in SlurmctldLogFile SlurmdLogFile SlurmctldPidFile SlurmdPidFile; do d=$(conf_value "$k"); [ -z "$d" ] || mkdir -p "$(dirname "$d")"; done
  mkdir -p /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
}

# --- 4. slurmctld, slurmd, an idle node -------------------------------------------------------
ctld_up() { timeout 5 scontrol ping 2>/dev/null | grep -q 'is UP'; }
node_state() { timeout 5 sinfo -h -N -n "$host" -o %T 2>/dev/null | head -n1 || true; }
idle_node() { timeout 5 sinfo -h -t idle,mix -o %n 2>/dev/null | grep -q .; }  # the test's own check
smoke_job() {  # an idle node does not prove that jobs start (e.g. proctrack/cgroup without cgroups)
  local out="$logdir/smoke.out"
  rm -f "$out"
  if timeout "$wait_s" sbatch --wait --quiet --job-name=hexmpc-smoke --time=1 --chdir="$logdir" --output="$out" \
       --wrap='echo hexmpc-smoke-ok' >"$logdir/smoke.sbatch" 2>&1 && grep -q hexmpc-smoke-ok "$out" 2>/dev/null; then
    say "a one-line batch job ran"
    return 0
  fi
  show_log "$logdir/smoke.sbatch"; show_log "$(conf_value SlurmdLogFile)"; show_log "$(conf_value SlurmctldLogFile)"
  say "a one-line batch job did not run (node $host: $(node_state))"
  scancel --name=hexmpc-smoke 2>/dev/null || true
  return 1
}
bring_up() {  # 0 when a node is idle and runs a job; 1 otherwise (with the reason printed)
  make_dirs
  if ctld_up; then
    say "slurmctld answers"
  else
    [ -z "$(running slurmctld)" ] || { say "slurmctld (pid $(running slurmctld)) runs but does not answer scontrol ping"; return 1; }
    say "starting slurmctld"
    slurmctld -D >"$logdir/slurmctld.out" 2>&1 &
    own_slurmctld=$!
    local i
    for ((i = 0; i < 2 * wait_s; i++)); do ctld_up && break; kill -0 "$own_slurmctld" 2>/dev/null || break; sleep 0.5; done
    ctld_up || { show_log "$logdir/slurmctld.out"; show_log "$(conf_value SlurmctldLogFile)"; say "slurmctld did not come up"; return 1; }
  fi
  if [ -n "$(running slurmd)" ]; then
    say "slurmd runs (pid $(running slurmd))"
  else
    say "starting slurmd"
    slurmd -D >"$logdir/slurmd.out" 2>&1 &
    own_slurmd=$!
  fi
  local start=$SECONDS state="" resumed=0
  while ((SECONDS - start < wait_s)); do
    if idle_node; then say "node $host is idle after $((SECONDS - start)) s"; smoke_job; return; fi
    if [ -n "$own_slurmd" ] && ! kill -0 "$own_slurmd" 2>/dev/null; then
      show_log "$logdir/slurmd.out"; show_log "$(conf_value SlurmdLogFile)"; say "slurmd exited"; return 1
    fi
    state=$(node_state)
    case "$state" in
      down* | drain* | fail*)
        if ((resumed < 3)); then
          say "node $host is $state ($(sinfo -h -R -n "$host" -o %E 2>/dev/null)): scontrol update state=resume"
          scontrol update nodename="$host" state=resume 2>&1 || true
          resumed=$((resumed + 1))
        fi ;;
    esac
    sleep 1
  done
  say "no idle node after $wait_s s (node $host: ${state:-not in sinfo}; reason: $(sinfo -h -R -o '%N %E' 2>/dev/null))"
  show_log "$logdir/slurmd.out"; show_log "$(conf_value SlurmdLogFile)"; show_log "$(conf_value SlurmctldLogFile)"
  return 1
}

if ctld_up && idle_node && smoke_job; then
  say "a Slurm controller with an idle node answers already: using it as it is"
else
  kept=0
  if conf_is_for_this_host; then
    kept=1; say "keeping $conf (a config for this host, $host)"
  else
    [ ! -f "$conf" ] || say "$conf is not a config for this host ($host)"
    write_conf
  fi
  if ! bring_up; then
    if [ "$kept" = 1 ] && [ -z "$pre_slurmctld$pre_slurmd" ]; then
      say "the existing $conf does not run a job: replacing it and trying once more"
      stop_slurm
      write_conf
      bring_up || die "Slurm did not come up with the generated $conf (see the logs above)"
    else
      die "Slurm did not come up (see the logs above)"
    fi
  fi
fi
say "cluster up after $((SECONDS - t0)) s:"; sinfo

# --- 5. the test, for real --------------------------------------------------------------------
say "running ctest -R SweepSlurm in $build"
t1=$SECONDS
set +e
ctest --test-dir "$build" -R SweepSlurm --output-on-failure --no-tests=error -V 2>&1 | tee "$logdir/ctest.log"
rc=${PIPESTATUS[0]}
set -e
say "ctest took $((SECONDS - t1)) s"
if [ "$rc" -ne 0 ]; then die "ctest -R SweepSlurm failed (exit $rc)"; fi
if grep -Eq '\*\*\*Skipped|\[  SKIPPED \]' "$logdir/ctest.log"; then die "SweepSlurm was skipped although sinfo showed an idle node"; fi
grep -Eq '\[  PASSED  \] 1 test' "$logdir/ctest.log" || die "SweepSlurm did not report a passed test"
say "SweepSlurm passed on a real Slurm"
rm -rf "$logdir"
