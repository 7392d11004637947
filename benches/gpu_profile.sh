#!/bin/bash
# A short GPU-machine profile (TOTAL seconds, default 200): `selvedge contacts --profile` on
# the dense scenes the peer issue targets (Newton's 260k two sheets, the 250k pleat) and the
# folded 1M cloth, each pass and each step of the canonical ordering timed in a pass of its
# own, then `selvedge timings` (36k) for detect's phases. Set up as benches/gpu_run.sh says;
# with .gpu/selvedge_base (another commit's binary) each scene alternates between the two, or
# between the binaries BINS names. UNORDERED=1 then times the first binary without the GPU
# ordering (`contacts --unordered`) on Newton's two scenes (260,100 and 921,600 triangles).
# SMALL (e.g. "8060 16000 27120"): folded cloths of those sizes too, each binary in turn (the
# build thresholds' sizes). Everything into $OUT/profile.txt and $OUT/clocks.csv.
set -u
START=$SECONDS
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,power.draw --format=csv -lms 100 \
    > $OUT/clocks.csv 2>&1 &
C=$!
A=$OUT/profile.txt
at() { echo "## $1 at $((SECONDS - START)) s" >> $A; }
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > $A
./.gpu/selvedge adapters >> $A 2>&1
./.gpu/selvedge scene newton --triangles 260100 --out /tmp/newton.obj >> $A 2>&1
./.gpu/selvedge scene folded --triangles 1000000 --out /tmp/folded1m.obj >> $A 2>&1
H=$(grep "folded1m" $A | sed 's/.*median edge //' | awk '{print $1/2}')
./.gpu/selvedge scene pleated --triangles 250000 --out /tmp/pleat250k.obj >> $A 2>&1
HP=$(grep "pleat250k" $A | sed 's/.*median edge //' | awk '{print $1/2}')
for n in ${SMALL:-}; do
    ./.gpu/selvedge scene folded --triangles $n --out /tmp/folded$n.obj >> $A 2>&1
done
# BINS: the binaries under .gpu/ to compare, each list run twice in turn.
if [ -z "${BINS:-}" ]; then
    BINS="selvedge"
    [ -x .gpu/selvedge_base ] && BINS="selvedge_base selvedge"
fi
BINS="$BINS $BINS"
run() { # binary, label, mesh, h
    at "$1 $2, h = $4"
    timeout 60 ./.gpu/$1 --adapter nvidia contacts $3 --thickness $4 --profile 2>&1 \
        | grep -v XDG >> $A
}
for b in $BINS; do
    run $b "newton 260100" /tmp/newton.obj 0.012
    run $b "pleated 250k" /tmp/pleat250k.obj $HP
    run $b "folded 1M" /tmp/folded1m.obj $H
    for n in ${SMALL:-}; do
        HS=$(grep "folded$n.obj" $A | head -1 | sed 's/.*median edge //' | awk '{print $1/2}')
        run $b "folded $n" /tmp/folded$n.obj $HS
    done
    at "$b timings 36k"
    timeout 40 ./.gpu/$b --adapter nvidia timings >> $A 2>&1
    [ $((SECONDS - START)) -gt ${TOTAL:-200} ] && break
done
if [ -n "${UNORDERED:-}" ]; then
    b=${BINS%% *}
    ./.gpu/$b scene newton-copies --triangles 921600 --out /tmp/copies.obj >> $A 2>&1
    for m in newton copies newton copies; do
        at "$b $m --unordered"
        timeout 60 ./.gpu/$b --adapter nvidia contacts /tmp/$m.obj --thickness 0.012 \
            --unordered --profile 2>&1 | grep -v XDG >> $A
    done
fi
at "done"
kill $C
grep -E "^##|GPU frame|profile" $A | cut -c1-400
