#!/bin/bash
# One GPU-machine call for a scarce device: an A/B of binaries (benches/gpu_profile.sh over
# BINS, the binaries under .gpu/ by name, `selvedge` among them; unset, gpu_profile.sh's
# default), the fastest by benches/gpu_pick.awk (PICK_BY=build: by the build) becomes
# .gpu/selvedge, then the bench's SECTIONS (default paper,peers,scaling) at SIZES (default 36k
# and 1M) with it, all within DEADLINE seconds (default 480). Set up as benches/gpu_run.sh says.
# Into $OUT: ab/profile.txt (with the pick and each binary's md5), ab/clocks.csv, frames/,
# bench/. Commit the winner's source: the report is of the binary the pick names. KEEP=1: the
# report is of .gpu/selvedge whatever the pick (the A/B then only measures the others against it).
set -u
T0=$SECONDS
BINS="${BINS:-}" TOTAL=${AB_S:-70} bash benches/gpu_profile.sh > /dev/null 2>&1
mkdir -p $OUT/ab && mv $OUT/profile.txt $OUT/clocks.csv $OUT/ab/
awk -v REF=selvedge -v KEY=${PICK_BY:-frame} -f benches/gpu_pick.awk $OUT/ab/profile.txt | sort -n > /tmp/pick.txt
BEST=$(head -1 /tmp/pick.txt | awk '{print $2}')
{ echo "## pick (sum of per-scene ratios to selvedge):"; cat /tmp/pick.txt; echo "## best: $BEST"; } >> $OUT/ab/profile.txt
md5sum .gpu/selvedge* >> $OUT/ab/profile.txt
[ -z "${KEEP:-}" ] && [ -n "$BEST" ] && [ "$BEST" != selvedge ] && cp .gpu/$BEST .gpu/selvedge
REPORT_S=$((${DEADLINE:-480} - (SECONDS - T0)))
echo "## report budget $REPORT_S s, binary $(md5sum < .gpu/selvedge)" >> $OUT/ab/profile.txt
JOB=0 TOTAL=$REPORT_S LAST_ITEM=45 \
    BENCH_ARGS="--sections ${SECTIONS:-paper,peers,scaling} --sizes ${SIZES:-36000,1000000}" \
    bash benches/gpu_run.sh 2>&1 | tail -3
grep -E "^##|GPU frame" $OUT/ab/profile.txt | cut -c1-160
