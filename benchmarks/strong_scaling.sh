#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Strong scaling 1 -> 2 ranks of Taylor-Green on an L x L periodic box (dx = DX),
# alternating 1 and 2 ranks REPS times; prints seconds per step (sum of the
# TimerOutput sections without output, divided by the steps) and the mean
# PPE iterations of every run. Run it on an otherwise idle machine.
#
# Usage: benchmarks/strong_scaling.sh BINARY L DX STEPS jacobi|amg [REPS]
#   e.g. benchmarks/strong_scaling.sh build/veisph 10 0.03125 3 jacobi 3   # N = 102400
#        benchmarks/strong_scaling.sh build/veisph 31 0.03125 2 amg 2      # N = 984064
set -eu
binary=$(realpath "$1")
L=$2 dx=$3 steps=$4 prec=$5 reps=${6:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
out=${VEISPH_SCALING_DIR:-$root/benchmarks/runs/strong_scaling}
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# the shipped case uses CG, which veisph implements with Jacobi only
method=()
[ "$prec" = amg ] && method=(--set "Pressure solver/Method=bicgstab")
for rep in $(seq 1 "$reps"); do
  for np in 1 2; do
    d=$out/L${L}_${prec}_np${np}_r${rep}
    mpirun --oversubscribe -np "$np" "$binary" "$root/prm/taylor_green.prm" \
      --set "Discretisation/Particle spacing=$dx" --set "Geometry/Nodes=0,0 ; $L,0 ; $L,$L ; 0,$L" \
      --set "Time/Maximum steps=$steps" --set "Output/Write particles=false" \
      --set "Output/Reference solution=none" --set "Pressure solver/Preconditioner=$prec" \
      "${method[@]}" --set "Output/Directory=$d" >"$d.log" 2>&1
    /usr/bin/python3 - "$d" <<'PY'
import csv, sys
d = sys.argv[1]
t = sum(float(r["wall_seconds"]) for r in csv.DictReader(open(d + "/timing.csv")) if r["section"] != "output")
s = {r["quantity"]: r["value"] for r in csv.DictReader(open(d + "/run_summary.csv"))}
rows = list(csv.DictReader(open(d + "/statistics.csv")))[1:]
iterations = sum(int(r["ppe_iterations"]) for r in rows) / len(rows)
print(f"{d.split('/')[-1]}  N {s['particles']}  s/step {t / int(s['steps']):.3f}  PPE iterations {iterations:.1f}")
PY
  done
done
