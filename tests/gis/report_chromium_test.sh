#!/usr/bin/env bash
# CI test: headless Chromium renders the --report page of a plan: the screenshot is not blank and
# the rendered DOM's route table has one row per standpoint. Skips (77) when chromium is missing.
#   report_chromium_test.sh SCANPLAN_BINARY SOURCE_DIR [SCREENSHOT.png]
set -euo pipefail
cli="${1:?usage: report_chromium_test.sh SCANPLAN_BINARY SOURCE_DIR [SCREENSHOT.png]}"
src="${2:?usage: report_chromium_test.sh SCANPLAN_BINARY SOURCE_DIR [SCREENSHOT.png]}"
browser="$(command -v chromium || command -v chromium-browser || true)"
[ -n "$browser" ] || { echo "SKIP: no chromium (Debian chromium; scripts/install-deps.sh)"; exit 77; }
command -v python3 >/dev/null || { echo "FAIL: python3 is needed to read the screenshot"; exit 1; }
work="$(mktemp -d "${TMPDIR:-/tmp}/scanplan-report.XXXXXX")"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$cli" plan "$src/tests/gis/small_office_rd.geojson" --method twostep --time-limit 120 --quiet --json \
  --report "$work/plan.html" > "$work/summary.json"
standpoints=$(sed -n 's/.*"standpoints":\([0-9]*\).*/\1/p' "$work/summary.json")
[ -n "$standpoints" ] && [ "$standpoints" -gt 0 ] || fail "no standpoints in the summary"

run_browser() { # no network: every host resolves to nothing
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$work/profile" \
    --host-resolver-rules="MAP * ~NOTFOUND" "$@" "file://$work/plan.html" 2> "$work/browser.log"
}
run_browser --window-size=1200,1800 --screenshot="$work/report.png" > /dev/null || { tail -5 "$work/browser.log"; fail "chromium failed"; }
[ -s "$work/report.png" ] || fail "chromium wrote no screenshot"
python3 "$src/tests/gis/png_not_blank.py" "$work/report.png"
run_browser --dump-dom > "$work/dom.html" || fail "chromium --dump-dom failed"
rows=$(grep -o '<tr class="standpoint">' "$work/dom.html" | wc -l)
[ "$rows" = "$standpoints" ] || fail "the rendered route table has $rows rows, the plan $standpoints standpoints"
[ -z "${3:-}" ] || cp "$work/report.png" "$3"
echo "report test passed: $standpoints route rows rendered"
