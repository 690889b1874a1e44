#!/usr/bin/env bash
# Side-by-side roadmap construction: prm (`prm bench --json`) against OMPL's PRM
# (bench/ompl/prm_ompl.cpp), on the shipped scenes, same milestones, k and resolution, one
# thread each, run alternately (prm, OMPL, prm, OMPL, ...) so that load changes hit both.
# Prints a table of medians and ratios. Not part of CI.
#
# Usage: bench/compare-ompl.sh [SAMPLES=10000] [K=10] [REPEAT=5] [SCENES...]
# Environment: NO_APT=1 skips the apt-get install; PRM=path/to/prm uses that binary.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
samples="${1:-10000}"; k="${2:-10}"; repeat="${3:-5}"
shift $(( $# < 3 ? $# : 3 )) || true
scenes=("$@")
[ ${#scenes[@]} -eq 0 ] && scenes=(narrow-passage maze arm7 window3d)

if [ -z "${NO_APT:-}" ] && ! [ -f /usr/share/ompl/cmake/omplConfig.cmake ] ; then
  sudo_=""; [ "$(id -u)" -ne 0 ] && sudo_="sudo"
  $sudo_ apt-get update
  $sudo_ env DEBIAN_FRONTEND=noninteractive apt-get install -y libompl-dev cmake g++ \
    libboost-serialization-dev libboost-system-dev libboost-filesystem-dev python3
fi

build="${BUILD_DIR:-$root/target/ompl-bench}"
cmake -S "$here/ompl" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 >/dev/null
ompl="$build/prm_ompl"

prm="${PRM:-$root/target/release/prm}"
if [ -z "${PRM:-}" ]; then
  (cd "$root" && cargo build --release -p prm-cli >/dev/null 2>&1)
fi

tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "settings: $samples milestones, k = $k, $repeat alternating runs per scene, 1 thread each"
for s in "${scenes[@]}"; do
  file="$root/scenes/$s.toml"
  python3 "$here/export-scene.py" "$file" > "$tmp/$s.txt"
  : > "$tmp/$s.prm"; : > "$tmp/$s.ompl"
  for r in $(seq 1 "$repeat"); do
    "$prm" bench "$file" --samples "$samples" --k "$k" --threads 1 --repeat 1 --seed "$r" \
      --no-smooth --json >> "$tmp/$s.prm" || [ $? -eq 1 ]  # 1: no path, the report is whole
    "$ompl" "$tmp/$s.txt" "$samples" "$k" 1 "$r" >> "$tmp/$s.ompl"
  done
done
python3 - "$tmp" "${scenes[@]}" <<'PY'
import json, statistics, sys
tmp, scenes = sys.argv[1], sys.argv[2:]
print(f"{'scene':<16}{'prm build ms':>14}{'OMPL build ms':>15}{'OMPL/prm':>10}"
      f"{'prm edges':>11}{'OMPL edges':>12}{'prm checks':>12}{'OMPL checks':>13}")
for s in scenes:
    prm = [json.loads(l) for l in open(f"{tmp}/{s}.prm") if l.strip()]
    om = [json.loads(l) for l in open(f"{tmp}/{s}.ompl") if l.strip()]
    pb = statistics.median(r["timings_ms"]["build"]["median"] for r in prm)
    ob = statistics.median(r["build_ms"] for r in om)
    pe = statistics.median(r["roadmap"]["build_edges"]["median"] for r in prm)
    oe = statistics.median(r["edges"] for r in om)
    pc = statistics.median(r["collision_checks"]["build"]["median"] for r in prm)
    oc = statistics.median(r["state_checks"] for r in om)
    print(f"{s:<16}{pb:>14.1f}{ob:>15.1f}{ob / pb:>9.1f}x{pe:>11.0f}{oe:>12.0f}{pc:>12.0f}{oc:>13.0f}")
PY
