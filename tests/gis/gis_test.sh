#!/usr/bin/env bash
# CI test: GIS tools read what `scanplan plan` writes: GDAL's ogrinfo finds the scene's SRS in the
# plan and its extent within the scene's, the GPX passes GDAL's GPX driver, the HTML report is self-contained.
#   gis_test.sh SCANPLAN_BINARY SOURCE_DIR
set -euo pipefail
cli="${1:?usage: gis_test.sh SCANPLAN_BINARY SOURCE_DIR}"
src="${2:?usage: gis_test.sh SCANPLAN_BINARY SOURCE_DIR}"
command -v ogrinfo >/dev/null || { echo "FAIL: ogrinfo not found (Debian gdal-bin; scripts/install-deps.sh)"; exit 1; }
work="$(mktemp -d "${TMPDIR:-/tmp}/scanplan-gis.XXXXXX")"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A projected scene (the small office moved to Delft, EPSG:28992 named by its crs member).
scene="$src/tests/gis/small_office_rd.geojson"
"$cli" plan "$scene" --method twostep --time-limit 120 --quiet -o "$work/plan.geojson" --gpx "$work/route.gpx" \
  --report "$work/plan.html" > "$work/out.txt"

# The layer SRS WKT block of ogrinfo's summary, and the layer extent "minx miny maxx maxy".
srs() { ogrinfo -ro -so -al "$1" | sed -n '/^Layer SRS WKT:/,/^Data axis to CRS axis mapping/p' | grep -v '^Data axis'; }
extent() { ogrinfo -ro -so -al "$1" | sed -n 's/^Extent: (\([^,]*\), \([^)]*\)) - (\([^,]*\), \([^)]*\))$/\1 \2 \3 \4/p' | head -n 1; }

srs "$scene" > "$work/scene.srs"
srs "$work/plan.geojson" > "$work/plan.srs"
grep -q 'ID\["EPSG",28992\]\]$' "$work/scene.srs" || fail "ogrinfo does not read the scene as EPSG:28992"
diff "$work/scene.srs" "$work/plan.srs" > /dev/null || { diff "$work/scene.srs" "$work/plan.srs" | head -20; fail "the plan's SRS is not the scene's"; }
read -r sx0 sy0 sx1 sy1 <<< "$(extent "$scene")"
read -r px0 py0 px1 py1 <<< "$(extent "$work/plan.geojson")"
[ -n "${px1:-}" ] || fail "ogrinfo gives no extent for the plan"
awk -v a="$sx0" -v b="$sy0" -v c="$sx1" -v d="$sy1" -v p="$px0" -v q="$py0" -v r="$px1" -v s="$py1" \
  'BEGIN { e = 1e-6; exit !(p >= a - e && q >= b - e && r <= c + e && s <= d + e && p < r && q < s) }' ||
  fail "plan extent ($px0 $py0 - $px1 $py1) is not within the scene's ($sx0 $sy0 - $sx1 $sy1)"

# The GPX: GDAL's GPX driver reads it; one waypoint per standpoint, all near Delft (lon 4.3-4.5, lat 51.9-52.1).
standpoints=$(grep -o '"role":"standpoint"' "$work/plan.geojson" | wc -l)
[ "$standpoints" -gt 0 ] || fail "the plan has no standpoints"
ogrinfo -ro "$work/route.gpx" > "$work/gpx.txt" || fail "GDAL's GPX driver rejects route.gpx"
grep -q 'waypoints (Point)' "$work/gpx.txt" || fail "route.gpx has no waypoints layer"
grep -q 'tracks (Multi Line String)' "$work/gpx.txt" || fail "route.gpx has no tracks layer"
count=$(ogrinfo -ro -so "$work/route.gpx" waypoints | sed -n 's/^Feature Count: //p')
[ "$count" = "$standpoints" ] || fail "route.gpx has $count waypoints, the plan $standpoints standpoints"
read -r wx0 wy0 wx1 wy1 <<< "$(ogrinfo -ro -so "$work/route.gpx" waypoints | sed -n 's/^Extent: (\([^,]*\), \([^)]*\)) - (\([^,]*\), \([^)]*\))$/\1 \2 \3 \4/p')"
awk -v a="$wx0" -v b="$wy0" -v c="$wx1" -v d="$wy1" 'BEGIN { exit !(a > 4.3 && c < 4.5 && b > 51.9 && d < 52.1) }' ||
  fail "route.gpx waypoints ($wx0 $wy0 - $wx1 $wy1) are not in Delft"
# The first waypoint is the first standpoint moved by GDAL's own transform (gdaltransform, EPSG:28992 -> CRS84).
first=$(grep -o '"coordinates":\[[-0-9.e+]*,[-0-9.e+]*\]' "$work/plan.geojson" | head -n 1 | sed 's/.*\[\(.*\),\(.*\)\]/\1 \2/')
read -r glon glat _ <<< "$(echo "$first" | gdaltransform -s_srs EPSG:28992 -t_srs OGC:CRS84)"
wpt=$(grep -o '<wpt lat="[^"]*" lon="[^"]*"' "$work/route.gpx" | head -n 1 | sed 's/<wpt lat="\([^"]*\)" lon="\([^"]*\)"/\2 \1/')
read -r wlon wlat <<< "$wpt"
awk -v a="$glon" -v b="$glat" -v c="$wlon" -v d="$wlat" 'BEGIN { exit !((a - c) ^ 2 < 1e-14 && (b - d) ^ 2 < 1e-14) }' ||
  fail "first waypoint ($wlon $wlat) is not GDAL's transform of the first standpoint ($first -> $glon $glat)"
tracks=$(ogrinfo -ro -so "$work/route.gpx" tracks | sed -n 's/^Feature Count: //p')
[ "$tracks" = 1 ] || fail "route.gpx has $tracks tracks, not 1"

# The HTML report: self-contained (no http(s) reference), one route row per standpoint.
if grep -Eqi 'https?://' "$work/plan.html"; then grep -Eoi '.{30}https?://.{30}' "$work/plan.html" | head -3; fail "plan.html refers to the network"; fi
rows=$(grep -o '<tr class="standpoint">' "$work/plan.html" | wc -l)
[ "$rows" = "$standpoints" ] || fail "plan.html has $rows route rows, the plan $standpoints standpoints"
grep -q '<svg' "$work/plan.html" || fail "plan.html has no inline SVG"

# A scene in an unnamed local frame: the plan says so, and --gpx refuses (bad input, exit 2).
"$cli" plan "$src/examples/scenes/small_office.geojson" --method twostep --time-limit 120 --quiet -o "$work/local.geojson" > /dev/null
grep -q '"crs_units":"metres"' "$work/local.geojson" || fail "the local-frame plan lacks \"crs_units\": \"metres\""
if grep -q '"crs":' "$work/local.geojson"; then fail "the local-frame plan names a CRS"; fi
set +e
"$cli" plan "$src/examples/scenes/small_office.geojson" --quiet --gpx "$work/local.gpx" > /dev/null 2> "$work/err.txt"
rc=$?
set -e
[ "$rc" = 2 ] || fail "--gpx on a local-frame scene exits $rc, not 2"
grep -q -- "--gpx needs the scene's CRS" "$work/err.txt" || fail "--gpx on a local-frame scene: no clear error ($(cat "$work/err.txt"))"
[ ! -e "$work/local.gpx" ] || fail "--gpx wrote a file for a local-frame scene"
echo "gis test passed: $standpoints standpoints, plan extent $px0 $py0 - $px1 $py1 within the scene's"
