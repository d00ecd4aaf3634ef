#!/usr/bin/env bash
# Set up if needed, then the main job: a short real comparison on LASA (time vs arc length, GMR and DBA on four
# shapes) as a Hydra sweep, and its Markdown report. Each call writes a new folder under multirun/.
# Exit code: lfd's (0 all groups succeeded, 1 some failed, 2 config or input error, 130/143 interrupted); the report
# is written whenever the sweep ran, also when some groups failed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
out="multirun/quick-$(date +%Y%m%d-%H%M%S)"
export HF_HUB_OFFLINE=1 MPLBACKEND=Agg
status=0
.venv/bin/lfd -m experiment=quick "hydra.sweep.dir=$out" || status=$?
if [ "$status" -eq 0 ] || [ "$status" -eq 1 ]; then
    .venv/bin/lfd-report "$out" || [ "$?" -eq 1 ]  # 1: written, but partial (it says what is missing)
    echo "lfd: report in $out/report.md"
fi
exit "$status"
