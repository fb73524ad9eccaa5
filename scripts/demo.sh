#!/usr/bin/env bash
# README command one: install, build, make a small held-out set, train configs/demo.yaml briefly,
# evaluate it against the baselines and print where the report is.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/build.sh sixpack  # the tool only; scripts/test.sh builds the tests
sixpack=build/cli/sixpack
run=${SIXPACK_DEMO_RUN:-demo}
if [ -e "runs/$run/latest" ]; then
  "$sixpack" train --resume "runs/$run"  # finishes an interrupted run; a no-op on a finished one
else
  rm -rf "runs/$run"  # a run killed before its first checkpoint has nothing to resume
  "$sixpack" train configs/demo.yaml "run.name=$run"
fi
"$sixpack" eval configs/eval_demo.yaml "models.mug=runs/$run" "run.name=${run}_eval"
echo "demo report: $root/runs/${run}_eval/report.md"
