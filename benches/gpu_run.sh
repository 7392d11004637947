#!/bin/bash
# The GPU-machine run (see ../shared/GPU.md). Here: cargo build --release; mkdir -p .gpu;
# cp target/release/selvedge .gpu/; cp the real frames (*.ply from ../shared/data/external)
# into .gpu/; then run this script there with .gl and .gpu carried. Results land in $OUT.
set -u
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
B=./.gpu/selvedge
mkdir -p $OUT/frames
nvidia-smi --query-gpu=name,driver_version --format=csv > $OUT/frames/gpu.txt; $B adapters >> $OUT/frames/gpu.txt 2>&1
timeout 60 $B --adapter nvidia > $OUT/frames/default_job.txt 2>&1
timeout ${BENCH_TIMEOUT:-380} $B bench --adapter nvidia --data .gpu --out $OUT/bench 2>&1 | tail -3
timeout 30 $B soak --adapter nvidia --frames 10000 --triangles 4000 > $OUT/frames/soak.txt 2>&1
ls -la $OUT/bench $OUT/frames
