#!/usr/bin/env bash
# Reproduces the paper's results with hexmpc and writes the report: results/paper/README.md (a
# table of the paper's claims beside what hexmpc measured), figures, summaries.
#
#   scripts/reproduce_paper.sh [--quick] [--out DIR] [--hexmpc BIN] [--envelope RESULTS.csv] [--pdf] [--keep-work]
#
# Runs: the seven paper configs (configs/paper/) and the seven recommended configs
# (configs/recommended/), the recommended case 1 with the Euler controller (the singularity claim),
# the NO/FTO experiment (configs/experiment/no.json and fto.json, when present), hexmpc bench and
# hexmpc equilibrium --case 4/6/7; then plots every run (scripts/plot_trace.py), the benchmark
# (scripts/plot_bench.py) and, with --envelope, the envelope sweep (scripts/plot_sweep.py), and
# writes README.md with scripts/paper_report.py.
#
#   (default)  20 s runs as configured; bench with its defaults (3 repeats x 20 s per case and
#              model); OUT = results/paper; traces in out/paper-work (not committed).
#   --quick    for CI: 1 s runs of paper and recommended cases 1 and 4 (and the experiment, 1 s after
#              its failure time, when present), bench of 0.5 s x 1 repeat, equilibrium of case 4;
#              OUT = a new temporary directory unless --out is given. Its verdicts are not a
#              reproduction (the report says so). About a minute on 2 cores.
#   --hexmpc   the binary (default $HEXMPC, else build/hexmpc).
#   --pdf      also write PDF figures (default PNG only, to keep OUT small).
#   --keep-work keep the work directory (traces) in quick mode (default: deleted).
#
# Exit: 0 when everything ran (runs that diverge are results, not errors); 1 when a command failed
# for another reason (bad input, I/O, a missing tool); 77 when python3 with numpy and matplotlib
# is missing (scripts/setup.sh installs them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
quick=0
out=""
bin=${HEXMPC:-$root/build/hexmpc}
envelope=""
formats=png
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --out) out=$2; shift ;;
    --hexmpc) bin=$2; shift ;;
    --envelope) envelope=$2; shift ;;
    --pdf) formats=png,pdf ;;
    --keep-work) keep=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "reproduce_paper.sh: unknown argument $1 (see --help)" >&2; exit 1 ;;
  esac
  shift
done

# A python3 with numpy and matplotlib: $PYTHON, python3 on PATH, or Debian's /usr/bin/python3.
py=""
for p in ${PYTHON:-} python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import numpy, matplotlib' >/dev/null 2>&1; then py=$p; break; fi
done
if [ -z "$py" ]; then
  echo "reproduce_paper.sh: needs python3 with numpy and matplotlib (apt-get install python3-numpy python3-matplotlib; scripts/setup.sh does)" >&2
  exit 77
fi
if [ ! -x "$bin" ]; then
  echo "reproduce_paper.sh: $bin is not an executable hexmpc (build it, or pass --hexmpc BIN)" >&2
  exit 1
fi
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

if [ $quick -eq 1 ]; then
  if [ -z "$out" ]; then out=$(mktemp -d "${TMPDIR:-/tmp}/hexmpc-paper-quick.XXXXXX"); fi
  work=$out/work
else
  out=${out:-$root/results/paper}
  work=$root/out/paper-work
fi
mkdir -p "$out" "$work"
out=$(cd "$out" && pwd)
work=$(cd "$work" && pwd)
rm -rf "$work/runs" "$work/bench" "$work/equilibrium" "$out/figures" "$out/summaries" "$out/bench" "$out/equilibrium"
mkdir -p "$work/runs" "$work/bench" "$work/equilibrium" "$out/figures"
cd "$root"

t0=$(date +%s)
load_start=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)
not_available=()
log() { echo "reproduce_paper: $*"; }

# One run: name, config, extra --set arguments. Exit codes 0 (completed), 3 (diverged/singular) and
# 4 (integrator failed) are results; anything else stops the script.
run() {
  local name=$1 cfg=$2; shift 2
  local s=$SECONDS rc=0
  "$bin" run "$cfg" --out "$work/runs/$name" --quiet "$@" || rc=$?
  case $rc in
    0|3|4) ;;
    *) echo "reproduce_paper.sh: hexmpc run $cfg failed with exit code $rc" >&2; exit 1 ;;
  esac
  log "$name: $("$py" -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["status"], "at t =", d["ended_at"]["t"], "s")' "$work/runs/$name/summary.json") ($((SECONDS - s)) s)"
}

if [ $quick -eq 1 ]; then
  qs=(--set /simulation/duration=1 --set /simulation/recovery/window=0.5)
  cases=(1 4)
else
  qs=()
  cases=(1 2 3 4 5 6 7)
fi

t_runs=$(date +%s)
for k in "${cases[@]}"; do
  run "paper-case$k" "configs/paper/case$k.json" "${qs[@]}"
  run "recommended-case$k" "configs/recommended/case$k.json" "${qs[@]}"
done
run "recommended-case1-euler" "configs/recommended/case1.json" --set /controller/model=euler "${qs[@]}"

experiment=0
if [ -f configs/experiment/no.json ] && [ -f configs/experiment/fto.json ]; then
  experiment=1
  for e in no fto; do
    if [ $quick -eq 1 ]; then
      tf=$("$bin" validate --print "configs/experiment/$e.json" | "$py" -c 'import json,sys; print(json.load(sys.stdin)["failure"].get("time", 0))')
      dur=$("$py" -c "print($tf + 1.0)")
      run "experiment-$e" "configs/experiment/$e.json" --set /simulation/duration="$dur"
    else
      run "experiment-$e" "configs/experiment/$e.json"
    fi
  done
else
  not_available+=("NO/FTO experiment: configs/experiment/no.json and fto.json not available")
  log "NO/FTO experiment: not available (configs/experiment/no.json, fto.json)"
fi
runs_s=$(( $(date +%s) - t_runs ))

for k in 4 6 7; do
  if [ $quick -eq 1 ] && [ $k -ne 4 ]; then continue; fi
  rc=0
  "$bin" equilibrium --case $k --json > "$work/equilibrium/case$k.json" || rc=$?
  if [ $rc -ne 0 ]; then echo "reproduce_paper.sh: hexmpc equilibrium --case $k failed ($rc)" >&2; exit 1; fi
  log "equilibrium case $k: $("$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["message"])' "$work/equilibrium/case$k.json")"
done

t_bench=$(date +%s)
if [ $quick -eq 1 ]; then
  "$bin" bench --duration 0.5 --repeat 1 --warmup 50 --out "$work/bench" > "$work/bench/table.txt"
else
  "$bin" bench --out "$work/bench" > "$work/bench/table.txt"
fi
bench_s=$(( $(date +%s) - t_bench ))
log "bench: $bench_s s"

t_plots=$(date +%s)
for d in "$work"/runs/*/; do
  n=$(basename "$d")
  if [ -f "$d/trace.csv" ]; then
    "$py" scripts/plot_trace.py "$d/trace.csv" --out "$out/figures" --name "$n" --formats "$formats" --quiet
  fi
done
"$py" scripts/plot_bench.py "$work/bench" --out "$out/figures" --formats "$formats" --quiet
if [ -n "$envelope" ]; then
  if [ -f "$envelope" ]; then
    "$py" scripts/plot_sweep.py "$envelope" --out "$out/figures" --name envelope --formats "$formats" --quiet
  else
    not_available+=("envelope sweep: $envelope not found")
  fi
fi
plots_s=$(( $(date +%s) - t_plots ))

elapsed=$(( $(date +%s) - t0 ))
mode=full; [ $quick -eq 1 ] && mode=quick
cmd="scripts/reproduce_paper.sh"; [ $quick -eq 1 ] && cmd="$cmd --quick"
[ -n "$envelope" ] && cmd="$cmd --envelope $envelope"
na_json=$(printf '%s\n' "${not_available[@]+"${not_available[@]}"}" | "$py" -c 'import json,sys; print(json.dumps([l.strip() for l in sys.stdin if l.strip()]))')
cat > "$work/meta.json" <<EOF
{"mode": "$mode", "command": "$cmd", "experiment_available": $([ $experiment -eq 1 ] && echo true || echo false),
 "load_start": "$load_start", "finished": "$(date -u '+%Y-%m-%d %H:%M UTC')",
 "elapsed_s": $elapsed, "runs_s": $runs_s, "bench_s": $bench_s, "plots_s": $plots_s, "not_available": $na_json}
EOF
extra=()
[ $quick -eq 1 ] && extra+=(--quick)
[ -n "$envelope" ] && [ -f "$envelope" ] && extra+=(--envelope "$envelope")
[ $quick -eq 0 ] && [ -f results/bench/bench.json ] && extra+=(--reference-bench results/bench/bench.json)
"$py" scripts/paper_report.py --work "$work" --out "$out" --meta "$work/meta.json" "${extra[@]+"${extra[@]}"}"
cp "$work/meta.json" "$out/reproduce.json"
if [ $quick -eq 1 ] && [ $keep -eq 0 ]; then rm -rf "$work"; fi
log "done in $elapsed s; report: $out/README.md"
