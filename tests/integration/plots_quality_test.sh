#!/usr/bin/env bash
# scripts/plots/coco_plots.py quality draws Fig. 5 from a quality_curve.csv (a small synthetic
# one here): PNG, SVG and PDF are written and non-empty, and the crossover printed is the one
# worked out by hand (MCQA: +20 s at gain share 0.2, -10 s at 0.5 -> 0.2 + 0.3 * 20 / 30 = 0.40).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
PY="$ROOT/.venv/bin/python"
"$PY" -c "import matplotlib" 2>/dev/null || { echo "FAIL: matplotlib missing in $ROOT/.venv (scripts/setup.sh installs it)"; exit 1; }
T="$(mktemp -d)"; trap 'rm -rf "$T"' EXIT
cat >"$T/q.csv" <<'CSV'
prior,kind,quality,surface_gain_share,room_gain_share,method,calibrated,shrink,n,successes,fallbacks,time_vs_baseline_mean_s,time_vs_baseline_ci_s,replans_vs_baseline_mean,replans_vs_baseline_ci,time_reduction_vs_baseline,layout
standin_q0.00,standin,0,0.2,0.0,mcqa,0,,50,50,0,20,15,1,1,-0.05,6r12s
standin_q0.50,standin,0.5,0.5,0.2,mcqa,0,,50,50,0,-10,12,-1,1,0.03,6r12s
standin_q1.00,standin,1,0.9,0.5,mcqa,0,,50,50,0,-100,30,-4,1,0.4,6r12s
standin_q0.00,standin,0,0.2,0.0,mcqa,1,1,50,50,0,0,0,0,0,0,6r12s
standin_q1.00,standin,1,0.9,0.5,mcqa,1,0,50,50,0,-120,30,-5,1,0.45,6r12s
gemma,local,,0.17,0.06,mcqa,0,,50,50,0,40,20,2,1,-0.1,6r12s
gemma,local,,0.17,0.06,mcqa,1,1,50,50,0,0,0,0,0,0,6r12s
standin_q1.00,standin,1,0.9,0.5,mcqa_comodel,0,,50,50,0,-90,30,-4,1,0.38,6r12s
CSV
out="$("$PY" "$ROOT/scripts/plots/coco_plots.py" quality "$T/q.csv" --out "$T/fig5" 2>"$T/err")" || { cat "$T/err"; echo "FAIL: coco_plots quality"; exit 1; }
for ext in png svg pdf; do [[ -s "$T/fig5.$ext" ]] || { echo "FAIL: fig5.$ext missing or empty"; exit 1; }; done
echo "$out"
grep -qx "crossover MCQA (uncalibrated): surface gain share 0.40" <<<"$out" || { echo "FAIL: crossover line"; exit 1; }
echo "PASS: Fig. 5 written as PNG/SVG/PDF, crossover 0.40"
