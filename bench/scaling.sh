#!/usr/bin/env bash
# Roadmap build time and memory against the number of milestones N on a scene (default: the
# 2-D narrow passage), on 1 and 2 threads, to show the cost grows like N log N: prints
# N, threads, median build ms, ms / (N log2 N) * 1e6, speed-up over 1 thread, roadmap bytes per
# node, edges, bytes per edge-and-node budget, peak RSS.
#
# Usage: bench/scaling.sh [SCENE=scenes/narrow-passage.toml] [MAX_EXP=6] [REPEAT=3]
# Environment: PRM=path/to/prm uses that binary (default target/release/prm, built first).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"; root="$(dirname "$here")"
scene="${1:-$root/scenes/narrow-passage.toml}"; max_exp="${2:-6}"; repeat="${3:-3}"
prm="${PRM:-$root/target/release/prm}"
[ -z "${PRM:-}" ] && (cd "$root" && cargo build --release -p prm-cli >/dev/null 2>&1)
echo "machine: $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg); scene $scene, k = 10"
printf '%9s %3s %12s %16s %8s %11s %10s %12s %10s\n' N thr "build ms" "ns/(N log2 N)" speedup "bytes/node" edges "B/(200N+16E)" "peak MB"
for e in $(seq 3 "$max_exp"); do
  n=$((10 ** e)); r=$repeat; [ "$e" -ge 6 ] && r=1
  one=""
  for t in 1 2; do
    "$prm" bench "$scene" --samples "$n" --k 10 --threads "$t" --repeat "$r" --no-smooth --json \
      --max-samples $((n * 40)) > /tmp/prm-scaling.json || [ $? -eq 1 ]  # 1: no run found a path
    python3 - "$n" "$t" "$one" /tmp/prm-scaling.json <<'PY'
import json, math, sys
n, t, one, f = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
v = json.load(open(f))
ms = v["timings_ms"]["build"]["median"]
bn = v["roadmap"]["build_nodes"]["median"]; be = v["roadmap"]["build_edges"]["median"]
mem = v["memory"]["roadmap_bytes"]; nodes = v["roadmap"]["nodes"]["median"]; edges = v["roadmap"]["edges"]["median"]
peak = v["memory"]["peak_rss_bytes"]
peak = f"{peak / 1e6:.1f}" if isinstance(peak, int) else "n/a"
speed = f"{float(one) / ms:.2f}" if one else "-"
print(f"{n:>9} {t:>3} {ms:>12.1f} {ms * 1e6 / (n * math.log2(n)):>16.1f} {speed:>8} {mem / nodes:>11.1f} {edges:>10.0f} {mem / (200 * nodes + 16 * edges):>12.2f} {peak:>10}")
open("/tmp/prm-scaling.one", "w").write(str(ms))
PY
    if [ "$t" -eq 1 ]; then one="$(cat /tmp/prm-scaling.one)"; fi
  done
done
