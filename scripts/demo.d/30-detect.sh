#!/usr/bin/env bash
# Demo step: find the stents in the phantom's fluoroscopy (issue #6's image processing) and
# draw the detections over the view. Arguments: EVARDEPLOY OUTDIR. Uses the case written by
# 20-phantom.sh; stents that cannot be separated are listed as "not observed" with a reason.
set -uo pipefail
EVARDEPLOY=${1:?usage: 30-detect.sh EVARDEPLOY OUTDIR}
OUT=${2:?usage: 30-detect.sh EVARDEPLOY OUTDIR}
CASE="$OUT/phantom-bifurcated-20"
if [ ! -f "$CASE/case.json" ]; then
  echo "detect: no phantom case in $CASE (see 20-phantom.sh above)"
  exit 0
fi
echo "evardeploy detect $CASE/case.json -o $OUT/detect"
if "$EVARDEPLOY" detect "$CASE/case.json" -o "$OUT/detect" 2>"$OUT/detect.log"; then
  echo "per-stent status and reasons in $OUT/detect.log; drawing in $OUT/detect/detections_view0.png"
else
  cat "$OUT/detect.log"
  echo "detect: failed (see the error above)"
fi
