#!/usr/bin/env bash
# One ARGoS run of a CPFA or DDSA cell with the crowd tracer (docs/fidelity.md, "Where
# the crowd diverges"): a line per robot per tick for the first SECONDS.
#
#   tools/argos/trace.sh --forage build/tools/forage --work ~/argos-work --out trace.csv \
#       [--strategy CPFA_u] [--distribution uniform] [--seed 1] [--seconds 600] [--set key=value ...]
#       [--resources LAYOUT.csv] [--layout-out LAYOUT.csv]
#
# Needs tools/argos/build.sh ... --trace first. The experiment is forage's own
# (forage argos-xml) with the loop functions swapped for the tracer, which
# runs the plugin's (CPFA-ARGoS's or DDSA-ARGoS's) unchanged. --resources lays
# the resources of a forage trial (tools/argos/forage_trace.py --resources-out)
# instead of the plugin's own; --layout-out writes the layout the run started from.
set -euo pipefail
forage="" work="$HOME/argos-work" out="" strategy=CPFA_u distribution=uniform seed=1 seconds=600 resources="" layout_out=""
sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --forage) forage=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --strategy) strategy=$2; shift 2 ;;
    --distribution) distribution=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --resources) resources=$(realpath "$2"); shift 2 ;;
    --layout-out) layout_out=$(realpath -m "$2"); shift 2 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "trace.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$forage" ] && [ -n "$out" ] || { echo "trace.sh: --forage and --out are required" >&2; exit 2; }
[ -z "$resources" ] || [ -f "$resources" ] || { echo "trace.sh: --resources: no file $resources" >&2; exit 2; }
[ -f "$work/env.sh" ] || { echo "trace.sh: $work/env.sh not found: run tools/argos/build.sh first" >&2; exit 2; }
# shellcheck disable=SC1091
source "$work/env.sh"
# The tracer of the strategy's plugin, and the loop functions it replaces.
case "$strategy" in
  ddsa|DDSA) tracer=forage_ddsa_trace library_dir=$FORAGE_ARGOS_DDSA_LIB plugin=DSA ;;
  *) tracer=forage_crowd_trace library_dir=$FORAGE_ARGOS_CPFA_LIB plugin=CPFA ;;
esac
[ -f "$FORAGE_ARGOS_TRACE_LIB/lib$tracer.so" ] ||
  { echo "trace.sh: no lib$tracer.so in $FORAGE_ARGOS_TRACE_LIB: run tools/argos/build.sh with --trace" >&2; exit 2; }
run=$(mktemp -d "${TMPDIR:-/tmp}/forage-trace.XXXXXX")
trap 'rm -rf "$run"' EXIT
"$forage" argos-xml "$strategy" -d "$distribution" --seed "$seed" --library-dir "$library_dir" "${sets[@]}" \
  --set duration="$seconds" --out "$run/experiment.argos" >/dev/null
sed -i -e "s|library=\"[^\"]*lib${plugin}_loop_functions[^\"]*\"|library=\"$FORAGE_ARGOS_TRACE_LIB/lib$tracer.so\"|" \
  -e "s|label=\"${plugin}_loop_functions\"|label=\"${tracer}_loop_functions\"|" "$run/experiment.argos"
grep -q "${tracer}_loop_functions" "$run/experiment.argos" ||
  { echo "trace.sh: the experiment of $strategy has no ${plugin}_loop_functions for the tracer to wrap" >&2; exit 2; }
# The plugin's own clock (DDSA-ARGoS 32 ticks/s, CPFA-ARGoS 16), as the experiment gives it.
rate=$(grep -o 'ticks_per_second="[0-9]*"' "$run/experiment.argos" | grep -o '[0-9][0-9]*')
ticks=$(awk -v s="$seconds" -v r="$rate" 'BEGIN { printf "%d", s * r }')
(cd "$run" && FORAGE_TRACE_RESOURCES="$resources" FORAGE_TRACE_LAYOUT_OUT="$layout_out" FORAGE_TRACE_FILE="$run/trace.csv" FORAGE_TRACE_TICKS="$ticks" argos3 -n -z -c experiment.argos > argos.log 2>&1) ||
  { echo "trace.sh: argos3 failed:" >&2; tail -20 "$run/argos.log" >&2; exit 1; }
if [ -e "$out" ] && [ ! -f "$out" ]; then cat "$run/trace.csv" > "$out"  # e.g. /dev/null: never replace it
else mv "$run/trace.csv" "$out"; fi
echo "trace.sh: wrote $out ($(($(wc -l < "$out") - 1)) robot-ticks)"
