#!/usr/bin/env bash
# copvk report in a real browser (docs/report.md): a batch over two generated bundles, eval's
# JSON of it, and its report opened by headless Chromium from disk. The page fetches nothing
# and runs no script, Chromium logs no console message, the screenshot is not blank, and every
# number in its tables is eval.json's (tests/report/check_report.py).
# Usage: test_report.sh COPVK_BINARY. Exits 77 (skipped) without Chromium unless CI=true.
set -uo pipefail
copvk=$1
here=$(dirname "$0")
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  [ "${CI:-}" = true ] && { echo "FAIL: chromium is not installed (CI=true)"; exit 1; }
  echo "SKIPPED: chromium is not installed (apt-get install chromium)"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
"$copvk" synth -o "$dir/set/mug" --seed 4 --category mug --timeline static:8,unstable:6,stable:8 >/dev/null 2>&1 || fail synth
"$copvk" synth -o "$dir/set/bottle" --seed 5 --category bottle --timeline static:6,stable:8 >/dev/null 2>&1 || fail synth
"$copvk" batch "$dir"/set/* -o "$dir/out" --iters 20 --frames 4 --render-size 64 --progress none >/dev/null 2>&1 || fail batch
"$copvk" eval --batch "$dir/out" --json "$dir/eval.json" >/dev/null 2>&1 || fail eval
"$copvk" report --batch "$dir/out" -o "$dir/report.html" >"$dir/r" 2>&1 || fail "report: $(cat "$dir/r")"
grep -q "wrote $dir/report.html (2 runs)" "$dir/r" || fail "report did not say what it wrote: $(cat "$dir/r")"
# Self-contained: nothing to fetch, no script.
grep -qiE '(src|href)="(https?:|//|/)' "$dir/report.html" && fail "the page fetches a resource"
grep -qi '<script' "$dir/report.html" && fail "the page has a script"
grep -q 'data:image/png;base64,' "$dir/report.html" || fail "the page has no overlays"
flags=(--headless=new --no-sandbox --disable-gpu --hide-scrollbars --no-first-run
  --user-data-dir="$dir/profile" --enable-logging=stderr --v=0)
timeout 120 "$browser" "${flags[@]}" --window-size=1300,2400 --screenshot="$dir/shot.png" \
  "file://$dir/report.html" >/dev/null 2>"$dir/chromium_shot.log" || fail "chromium screenshot failed"
timeout 120 "$browser" "${flags[@]}" --dump-dom "file://$dir/report.html" >"$dir/dom.html" \
  2>"$dir/chromium_dom.log" || fail "chromium --dump-dom failed"
cat "$dir/chromium_shot.log" "$dir/chromium_dom.log" >"$dir/chromium.log"
/usr/bin/python3 "$here/check_report.py" "$dir/dom.html" "$dir/eval.json" "$dir/shot.png" \
  "$dir/chromium.log" || fail "the page does not match eval.json"
# A broken output is a clear error, not a page.
mkdir -p "$dir/bad" && cp -r "$dir/out/mug" "$dir/bad/mug" && echo '{"segments": [{"type": 3}]}' >"$dir/bad/mug/segments.json"
"$copvk" report "$dir/bad/mug" -o "$dir/bad.html" >"$dir/b" 2>&1
code=$?
[ "$code" -eq 2 ] && grep -q 'segments.json: $.segments\[0\].type: unexpected type' "$dir/b" ||
  fail "a malformed segments.json: exit $code: $(cat "$dir/b")"
[ -e "$dir/bad.html" ] && fail "a failed report left a page"
if [ "$failures" -ne 0 ]; then
  echo "$failures report check(s) failed"
  exit 1
fi
echo "report: all checks passed"
