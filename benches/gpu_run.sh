#!/bin/bash
# The GPU-machine run (see ../shared/GPU.md). Here: cargo build --release; mkdir -p .gpu;
# cp target/release/selvedge .gpu/; cp the real frames (*.ply from ../shared/data/external)
# into .gpu/; then run this script there with .gl and .gpu carried. Results land in $OUT.
# On an H200 (2026-12-13) 380 s ended the suite inside its last section (the fast flap);
# 500 s is a guess that still fits a 600 s call.
set -u
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
B=./.gpu/selvedge
mkdir -p $OUT/frames
nvidia-smi --query-gpu=name,driver_version --format=csv > $OUT/frames/gpu.txt; $B adapters >> $OUT/frames/gpu.txt 2>&1
timeout 40 $B --adapter nvidia > $OUT/frames/default_job.txt 2>&1
timeout ${BENCH_TIMEOUT:-500} $B bench --adapter nvidia --data .gpu --out $OUT/bench 2>&1 | tail -3
timeout 20 $B soak --adapter nvidia --frames 10000 --triangles 4000 > $OUT/frames/soak.txt 2>&1
ls -la $OUT/bench $OUT/frames
