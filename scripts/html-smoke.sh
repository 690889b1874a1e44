#!/usr/bin/env bash
# Smoke test of the HTML animation in a real headless browser (Debian's chromium).
#
# usage: scripts/html-smoke.sh [PAGE.html ...]
#
# Without arguments it writes the example pages with the unit test
# `render::html::tests::write_example` (into target/html-smoke/) and checks those. For each page:
#   1. the DOM after 2 s of virtual time with `#autoplay` reports data-prm-ready="1",
#      data-prm-time > 0 and no data-prm-error (the player ran and the robot moved);
#   2. a screenshot of the page as opened and one after 2 s of `#autoplay` are not blank
#      (scripts/png_check.py) and differ from each other.
# Screenshots are kept in target/html-smoke/shots/ for people to look at.
# Exit 0 on success, 1 on failure; prints "skipped: no chromium" and exits 0 without a browser.
set -euo pipefail

script_dir="${BASH_SOURCE[0]%/*}"
[[ "$script_dir" == "${BASH_SOURCE[0]}" ]] && script_dir=.
root="$(cd "$script_dir/.." && pwd)"
cd "$root"

browser=""
for candidate in chromium chromium-browser google-chrome; do
  if command -v "$candidate" >/dev/null 2>&1; then
    browser="$candidate"
    break
  fi
done
if [[ -z "$browser" ]]; then
  echo "skipped: no chromium"
  exit 0
fi

target="${CARGO_TARGET_DIR:-$root/target}"
if [[ $# -gt 0 ]]; then
  pages=("$@")
else
  cargo test --locked -q -p prm-cli --bin prm render::html::tests::write_example -- --exact
  pages=("$target/html-smoke/example.html" "$target/html-smoke/point.html")
fi
shots="$target/html-smoke/shots"
mkdir -p "$shots"

profiles=()
cleanup() {
  for p in "${profiles[@]}"; do rm -rf "$p"; done
}
trap cleanup EXIT

# run_browser ARGS... : one headless run with a fresh profile and no network services.
run_browser() {
  local profile
  profile="$(mktemp -d)"
  profiles+=("$profile")
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --disable-extensions --hide-scrollbars --user-data-dir="$profile" \
    --virtual-time-budget=2000 --window-size=1200,800 "$@" 2>/dev/null
}

passed=0
failed=0
for page in "${pages[@]}"; do
  if [[ ! -f "$page" ]]; then
    echo "FAIL $page: no such file"
    failed=$((failed + 1))
    continue
  fi
  url="file://$(realpath "$page")"
  name="$(basename "$page" .html)"
  ok=1

  body="$(run_browser --dump-dom "$url#autoplay" | grep -o '<body[^>]*>' | head -n 1 || true)"
  echo "$name: $body"
  if [[ "$body" != *'data-prm-ready="1"'* ]]; then
    echo "FAIL $name: the player did not start"
    ok=0
  fi
  if [[ "$body" == *'data-prm-error'* ]]; then
    echo "FAIL $name: script error reported"
    ok=0
  fi
  time="$(sed -n 's/.*data-prm-time="\([0-9.]*\)".*/\1/p' <<<"$body")"
  if ! python3 -c 'import sys; sys.exit(0 if float(sys.argv[1] or 0) > 0 else 1)' "${time:-0}"; then
    echo "FAIL $name: the animation did not advance (time ${time:-none})"
    ok=0
  fi

  rm -f "$shots/$name.png" "$shots/$name-autoplay.png"
  run_browser --screenshot="$shots/$name.png" "$url" >/dev/null || true
  run_browser --screenshot="$shots/$name-autoplay.png" "$url#autoplay" >/dev/null || true
  if [[ ! -s "$shots/$name.png" || ! -s "$shots/$name-autoplay.png" ]]; then
    echo "FAIL $name: no screenshot written"
    ok=0
  elif ! python3 "$root/scripts/png_check.py" "$shots/$name.png" "$shots/$name-autoplay.png"; then
    echo "FAIL $name: screenshot check"
    ok=0
  fi

  if [[ $ok -eq 1 ]]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
  fi
done

echo "html-smoke: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
