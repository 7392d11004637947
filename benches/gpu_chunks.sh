#!/bin/bash
# A/B of the chunked readback on the GPU machine (set up as benches/gpu_short.sh): for each
# Config::readback_chunk in CHUNKS (bytes), `selvedge contacts` on Newton's 260k sheets, the
# folded 1M cloth and the 250k pleat, each timing detect_into with that chunk interleaved
# with one submission (same process, same calls). Into $OUT/results.tgz (chunks.txt,
# clocks.csv).
set -u
START=$SECONDS
CHUNKS=${CHUNKS:-"8388608 33554432 67108864 134217728"}
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
R=/tmp/r; mkdir -p $R
nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,power.draw --format=csv -lms 100 \
    > $R/clocks.csv 2>&1 &
C=$!
A=$R/chunks.txt
at() { echo "## $1 at $((SECONDS - START)) s" >> $A; }
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > $A
B=./.gpu/selvedge
$B adapters >> $A 2>&1
$B scene newton --triangles 260100 --out /tmp/newton.obj >> $A 2>&1
$B scene folded --triangles 1000000 --out /tmp/folded1m.obj >> $A 2>&1
H=$(grep "folded1m" $A | sed 's/.*median edge //' | awk '{print $1/2}')
$B scene pleated --triangles 250000 --out /tmp/pleat250k.obj >> $A 2>&1
HP=$(grep "pleat250k" $A | sed 's/.*median edge //' | awk '{print $1/2}')
for c in $CHUNKS; do
    for s in "newton.obj 0.012" "folded1m.obj $H" "pleat250k.obj $HP"; do
        set -- $s
        at "readback_chunk $c: $1, h = $2"
        timeout 40 $B contacts /tmp/$1 --thickness $2 --adapter nvidia --readback-chunk $c 2>&1 \
            | grep -v XDG | grep "detect_into" >> $A
    done
done
at "done"
kill $C
(cd /tmp && tar czf $OUT/results.tgz r)
grep -E "^##|detect_into" $A | sed 's/detect() (new lists).*//'
