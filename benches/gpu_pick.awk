# The fastest binary of a gpu_profile.sh run: per scene, each binary's mean GPU frame (KEY=build:
# its fused build) over its rounds relative to REF's; the smallest sum wins (a scene a binary
# missed costs 100).
/^## / { b = $2; sc = $3 " " $4; next }
KEY != "build" && /^ *GPU frame/ {
    for (i = 1; i <= NF; i++) if ($i == "ms") { v = $(i - 1) + 0; break }
    add(v)
}
KEY == "build" && /^GPU: build/ { add($3 + 0) }
KEY == "build" && /^build \(one fused pass/ { add($7 + 0) }
function add(v) { sum[b, sc] += v; n[b, sc]++; bins[b] = 1; scs[sc] = 1 }
END {
    for (b in bins) {
        r = 0
        for (s in scs) r += (n[b, s] && n[REF, s]) ? (sum[b, s] / n[b, s]) / (sum[REF, s] / n[REF, s]) : 100
        printf "%.4f %s\n", r, b
    }
}
