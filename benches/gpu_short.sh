#!/bin/bash
# A short GPU-machine run for a small device budget (TOTAL seconds in all, default 400), the
# figures the open issues ask for first; benches/gpu_run.sh is the full one. Set up as there
# (.gpu/selvedge = this checkout's release binary, .gl = the Vulkan loader .debs); with a second
# binary at .gpu/selvedge_base (another commit), Newton's 260k two sheets alternate between the
# two, twice each, for a like-for-like A/B in one process's clock regime per run, and so do the
# folded 1M cloth, the 250k pleat (GPU frame, detect end to end, round trips) and the 36k
# timings. Then the bench at 36k and 1M under what is left. Everything into $OUT/results.tgz (ab.txt, clocks.csv,
# bench/report.*). BENCH=0 (or too little time left) skips the bench, after a full gpu_run.sh.
set -u
START=$SECONDS
TOTAL=${TOTAL:-400}
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
R=/tmp/r; mkdir -p $R/bench
nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,power.draw --format=csv -lms 100 \
    > $R/clocks.csv 2>&1 &
C=$!
A=$R/ab.txt
at() { echo "## $1 at $((SECONDS - START)) s" >> $A; }
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > $A
./.gpu/selvedge adapters >> $A 2>&1
./.gpu/selvedge scene newton --triangles 260100 --out /tmp/newton.obj >> $A 2>&1
BINS="selvedge selvedge"
[ -x .gpu/selvedge_base ] && BINS="selvedge_base selvedge selvedge_base selvedge"
./.gpu/selvedge scene folded --triangles 1000000 --out /tmp/folded1m.obj >> $A 2>&1
H=$(grep "folded1m" $A | sed 's/.*median edge //' | awk '{print $1/2}')
./.gpu/selvedge scene pleated --triangles 250000 --out /tmp/pleat250k.obj >> $A 2>&1
HP=$(grep "pleat250k" $A | sed 's/.*median edge //' | awk '{print $1/2}')
for b in $BINS; do
    at "$b newton 260100, h = 0.012"
    timeout 40 ./.gpu/$b contacts /tmp/newton.obj --thickness 0.012 --adapter nvidia 2>&1 \
        | grep -v XDG >> $A
    at "$b folded 1M, h = $H (half the median edge)"
    timeout 60 ./.gpu/$b contacts /tmp/folded1m.obj --thickness $H --adapter nvidia 2>&1 \
        | grep -v XDG >> $A
    at "$b pleated 250k, h = $HP (half the median edge)"
    timeout 60 ./.gpu/$b contacts /tmp/pleat250k.obj --thickness $HP --adapter nvidia 2>&1 \
        | grep -v XDG >> $A
    at "$b timings 36k"
    timeout 40 ./.gpu/$b timings --adapter nvidia >> $A 2>&1
done
LEFT=$((TOTAL - (SECONDS - START) - 15))
if [ "${BENCH:-1}" = 1 ] && [ $LEFT -gt 80 ]; then
    at "bench (budget $((LEFT - 40)) s, timeout $LEFT s)"
    timeout $LEFT ./.gpu/selvedge bench --adapter nvidia --sizes 36000,1000000 \
        --budget-s $((LEFT - 40)) --out $R/bench 2>&1 | tr '\r' '\n' | tail -3 >> $A
fi
at "done"
kill $C
(cd /tmp && tar czf $OUT/results.tgz r)
grep -E "^##|GPU frame|pairs|agree|detect" $A
