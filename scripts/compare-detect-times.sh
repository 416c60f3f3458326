#!/usr/bin/env bash
# Wall time of `isosym detect` (defaults) for two binaries on the 5k TOSCA and FAUST shapes,
# run alternately (A, B, A, B, ...) so that the machine's drift hits both alike. Prints each
# shape's median wall time per binary and the ratio B / A, then the median ratio.
# Usage: scripts/compare-detect-times.sh BIN_A BIN_B [RUNS=3] [SHARED=../shared]
set -euo pipefail
a=${1:?usage: $0 BIN_A BIN_B [RUNS] [SHARED]}
b=${2:?usage: $0 BIN_A BIN_B [RUNS] [SHARED]}
runs=${3:-3}
shared=${4:-$(dirname "$0")/../../shared}
tosca="$shared/data/tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k"
faust="$shared/data/faust_r_bcicp/Dataset/FAUST/vtx_5k"
if [[ ! -d $tosca ]]; then
  echo "compare-detect-times: $tosca not found" >&2
  exit 2
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
wall() {  # binary mesh -> seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$1" detect "$2" --out "$out/r" --quiet >/dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}'
}
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
printf '%-14s %8s %8s %7s\n' shape A_s B_s B/A
ratios=()
for mesh in "$tosca"/*.off "$faust"/*.off; do
  [[ -f $mesh ]] || continue
  ta=() tb=()
  for ((r = 0; r < runs; ++r)); do
    ta+=("$(wall "$a" "$mesh")")
    tb+=("$(wall "$b" "$mesh")")
  done
  ma=$(printf '%s\n' "${ta[@]}" | median)
  mb=$(printf '%s\n' "${tb[@]}" | median)
  ratio=$(awk -v a="$ma" -v b="$mb" 'BEGIN {print b / a}')
  ratios+=("$ratio")
  printf '%-14s %8.2f %8.2f %7.3f\n' "$(basename "$mesh" .off)" "$ma" "$mb" "$ratio"
done
printf 'median ratio B/A over %d shapes: %.3f\n' "${#ratios[@]}" "$(printf '%s\n' "${ratios[@]}" | median)"
