#!/bin/bash
# The GPU-machine run (see ../shared/GPU.md). Here: cargo build --release; mkdir -p .gpu;
# cp target/release/selvedge .gpu/; cp the real frames (*.ply from ../shared/data/external)
# into .gpu/; then run this script there with .gl and .gpu carried. Results land in $OUT:
# frames/{gpu.txt,clocks.csv,default_job.txt,soak.txt} and bench/{report.md,report.json,
# scaling.svg,speed_accuracy.svg} (eight files: what comes back from the machine at most).
#
# Everything ends within TOTAL seconds (default 520, inside a 600 s call): the bench gets what
# the default job leaves, minus the soak's share, as its own --budget-s (it then skips the
# sections and sizes left, with a note in the report) and, LAST_ITEM later, a hard timeout.
# The SM clock is logged every 100 ms in the background for the whole run (it only reads:
# never change clocks), so each figure can be matched with the clock regime it ran in.
set -u
START=$SECONDS
TOTAL=${TOTAL:-520}
SOAK_S=20
LAST_ITEM=${LAST_ITEM:-70}   # the longest single bench item (the 4M scaling row) and the report
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
B=./.gpu/selvedge
mkdir -p $OUT/frames $OUT/bench
nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,power.draw --format=csv -lms 100 \
    > $OUT/frames/clocks.csv 2>&1 &
CLOCKS=$!
mark() { echo "# $1 at $((SECONDS - START)) s" >> $OUT/frames/gpu.txt; }
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > $OUT/frames/gpu.txt
$B adapters >> $OUT/frames/gpu.txt 2>&1
mark "default job starts"
# The main job (the drape scene, 36k triangles: step times, contacts, penetrations), then the
# detector's per-stage timings on the 36k folded cloth (GPU vs CPU), into one file.
# JOB=0 skips it (a call short of device time: the bench first).
if [ "${JOB:-1}" = 1 ]; then
    timeout 60 $B --adapter nvidia > $OUT/frames/default_job.txt 2>&1
    timeout 40 $B timings --adapter nvidia >> $OUT/frames/default_job.txt 2>&1
fi
mark "bench starts"
LEFT=$((TOTAL - (SECONDS - START) - SOAK_S))
BUDGET=$((LEFT - LAST_ITEM))
echo "# bench budget ${BUDGET} s, timeout ${LEFT} s" >> $OUT/frames/gpu.txt
# BENCH_ARGS (e.g. "--sizes 2048,36156,1000000 --runs 10") for a short call; the whole suite
# no longer fits one 600 s call: "--sections paper,peers,scaling" in one, "--sections real,speed"
# (with JOB=0) in the next.
timeout $LEFT $B bench --adapter nvidia --data .gpu --budget-s $BUDGET ${BENCH_ARGS:-} \
    --out $OUT/bench 2>&1 \
    | tr '\r' '\n' | tail -3
mark "soak starts"
timeout $SOAK_S $B soak --adapter nvidia --frames 10000 --triangles 4000 > $OUT/frames/soak.txt 2>&1
mark "done"
kill $CLOCKS 2>/dev/null; wait $CLOCKS 2>/dev/null
ls -la $OUT/bench $OUT/frames
