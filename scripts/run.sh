#!/usr/bin/env bash
# Set up if needed, then the main job: a short real comparison on LASA (time vs arc length, GMR and DBA on four
# shapes) as a Hydra sweep, and its Markdown report. Each call writes a new folder under multirun/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
out="multirun/quick-$(date +%Y%m%d-%H%M%S)"
export HF_HUB_OFFLINE=1 MPLBACKEND=Agg
.venv/bin/lfd -m experiment=quick "hydra.sweep.dir=$out"
.venv/bin/lfd-report "$out"
echo "lfd: report in $out/report.md"
