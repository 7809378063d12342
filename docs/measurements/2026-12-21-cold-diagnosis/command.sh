#!/bin/bash
cd /tmp/cold
export PYTHONPATH=/tmp/cold/workflow
start=$(date +%s)
/usr/bin/time -v /work/main/.venv/bin/python -c "import sys; from demcal.cli import main; sys.exit(main(sys.argv[1:]))" diagnose --recordings /tmp/coldrun/recordings --out /tmp/coldrun/diagnosis --config config/config.yaml --profile tiny --levels docs/measurements/2026-12-16-locate/levels.json --seeds 3 --cache /tmp/coldrun/cache --jobs 2 > /tmp/coldrun/log.txt 2> /tmp/coldrun/err.txt
echo "rc=$? wall=$(( $(date +%s) - start ))" > /tmp/coldrun/done.txt
