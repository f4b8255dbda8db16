#!/bin/bash
# Tables of the same spec built by this code and by the baseline; one localizer code scores both.
cd /work/wt/speed
SH=".venv/bin/simplehands"
BASE="env PYTHONPATH=/work/baseline-6544049/src .venv/bin/python -c 'import sys; sys.argv[0]=\"simplehands\"; from simplehands.cli.main import main; main()'"
ARGS="--scene bin --objects cylinder:10 --design bin --friction 0.1 --shake --sweep --quiet"
D=/tmp/speedwork/loc
set -x
$SH table build $ARGS --samples 240 --seed 11 --out $D/ours_train --workers 2
$SH table build $ARGS --samples 120 --seed 12 --out $D/ours_test --workers 2
eval $BASE table build $ARGS --samples 240 --seed 11 --out $D/base_train --workers 2
eval $BASE table build $ARGS --samples 120 --seed 12 --out $D/base_test --workers 2
$SH localize eval --train $D/ours_train --test $D/ours_test --json > $D/eval_ours.json
$SH localize eval --train $D/base_train --test $D/base_test --json > $D/eval_base.json
echo DONE
