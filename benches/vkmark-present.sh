#!/usr/bin/env bash
# Presented frames/s of ashlar's vkmark scenes against vkmark itself, on one X server (Xvfb),
# same size, same present mode, runs alternating (vkmark, then ashlar, RUNS times), medians.
# ashlar's side is `bench --present`, which also runs each scene offscreen in the same run.
#
#   VKMARK_SRC=/path/to/vkmark benches/vkmark-present.sh [RUNS]
#
# VKMARK_SRC is a vkmark checkout the user has built (vkmark's own README says how) with its
# binary at build/src/vkmark and its models and textures in data/; this script only runs it.
# DURATION (s a scene, default 5), MODE (default mailbox, vkmark's), SIZE (default 800x600,
# vkmark's), ASHLAR (default target/debug/ashlar).
set -euo pipefail
runs=${1:-3}
src=${VKMARK_SRC:?set VKMARK_SRC to a built vkmark checkout}
vkmark="$src/build/src/vkmark"
[ -x "$vkmark" ] || { echo "no $vkmark: VKMARK_SRC must hold a built vkmark" >&2; exit 1; }
ashlar=${ASHLAR:-target/debug/ashlar}
dur=${DURATION:-5}
mode=${MODE:-mailbox}
size=${SIZE:-800x600}
export LP_NUM_THREADS=${LP_NUM_THREADS:-2}
export GLIBC_TUNABLES=${GLIBC_TUNABLES:-glibc.malloc.trim_threshold=268435456:glibc.malloc.top_pad=268435456}
out=$(mktemp -d)
n=250
while [ -e "/tmp/.X$n-lock" ]; do n=$((n + 1)); done
Xvfb ":$n" -screen 0 1920x1080x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; rm -rf "$out"' EXIT
while [ ! -e "/tmp/.X11-unix/X$n" ]; do sleep 0.1; done
export DISPLAY=":$n"
echo "X server :$n, $size, present mode $mode, $dur s a scene, $runs runs, LP_NUM_THREADS=$LP_NUM_THREADS"
for r in $(seq "$runs"); do
  "$vkmark" --winsys-dir "$src/build/src" --winsys xcb --data-dir "$src/data" -s "$size" -p "$mode" \
    -b "shading:shading=phong:duration=$dur" -b "cube:duration=$dur" -b "clear:duration=$dur" \
    | grep 'FPS:' | tee "$out/vkmark-$r.txt"
  "$ashlar" bench vkmark-shading vkmark-cube vkmark-clear --set shading=phong --present \
    --present-mode "$mode" --size "$size" --duration "$dur" --warmup 5 --json "$out/ashlar-$r.json" \
    | tail -n +2
done
python3 - "$out" "$runs" <<'EOF'
import json, re, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
scenes = [("shading", "vkmark-shading"), ("cube", "vkmark-cube"), ("clear", "vkmark-clear")]
vk = {s: [] for s, _ in scenes}
off = {t: [] for _, t in scenes}
pres = {t: [] for _, t in scenes}
for r in range(1, runs + 1):
    for line in open(f"{out}/vkmark-{r}.txt"):
        m = re.match(r"\[(\w+)\].*FPS: (\d+)", line)
        if m:
            vk[m.group(1)].append(float(m.group(2)))
    for e in json.load(open(f"{out}/ashlar-{r}.json"))["results"]:
        off[e["name"]].append(e["offscreen_fps"])
        pres[e["name"]].append(e["presented_fps"])
med = statistics.median
print(f"{'scene':<10} {'vkmark':>9} {'ashlar presented':>17} {'ashlar offscreen':>17} {'presented/vkmark':>17}")
for s, t in scenes:
    v, p, o = med(vk[s]), med(pres[t]), med(off[t])
    print(f"{s:<10} {v:>9.1f} {p:>17.1f} {o:>17.1f} {p / v:>17.3f}")
EOF
