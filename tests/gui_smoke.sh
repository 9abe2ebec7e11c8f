#!/usr/bin/env bash
# The GUI under Xvfb (issue #5): without a display it says so and exits 2; with one it opens the
# default scene, runs frames, saves screenshots, and gui_screenshot_check checks them.
set -euo pipefail
aq="$1" check="$2" out="$3"
mkdir -p "$out"
rm -f "$out"/early.png "$out"/late.png

set +e
msg=$(env -u DISPLAY "$aq" gui 2>&1)
code=$?
set -e
echo "no display: exit $code: $msg"
[ "$code" -eq 2 ] || { echo "FAIL: expected exit 2 without a display"; exit 1; }
grep -q "aquaform demo" <<<"$msg" || { echo "FAIL: the message should point to aquaform demo"; exit 1; }

run_gui() { timeout 300 xvfb-run -a -s "-screen 0 1280x800x24" "$aq" gui "$@"; }

# A scene that parses but does not build (its source lies outside the domain): the screenshot run
# must end with exit 2 and say why, not wait for a simulation that never comes.
cat > "$out/no_liquid.json" <<'JSON'
{ "dim": 2, "grid": { "res": [32, 32] }, "source": { "sphere": { "center": [5, 5], "radius": 0.1 } } }
JSON
set +e
msg=$(run_gui "$out/no_liquid.json" --screenshot "$out/never.png" --frames 2 2>&1)
code=$?
set -e
echo "scene that does not build: exit $code: $msg"
[ "$code" -eq 2 ] || { echo "FAIL: expected exit 2 for a scene that does not build"; exit 1; }
grep -q "source" <<<"$msg" || { echo "FAIL: the message should name the source"; exit 1; }
[ ! -e "$out/never.png" ] || { echo "FAIL: no screenshot should be written"; exit 1; }

run_gui --screenshot "$out/early.png" --frames 1
run_gui --screenshot "$out/late.png" --frames 12
"$check" "$out/early.png" "$out/late.png"

# --overlays and --tab: a word that is neither says which ones are, exit 2, before a window opens.
for bad in "--overlays target,vortex" "--tab Physics"; do
  set +e
  msg=$(run_gui $bad --screenshot "$out/never.png" --frames 1 2>&1)
  code=$?
  set -e
  echo "gui $bad: exit $code: $msg"
  [ "$code" -eq 2 ] || { echo "FAIL: expected exit 2 for $bad"; exit 1; }
  grep -q "expected one of\|unknown overlay" <<<"$msg" || { echo "FAIL: the message should list what is accepted"; exit 1; }
done
[ ! -e "$out/never.png" ] || { echo "FAIL: no screenshot should be written"; exit 1; }

# Other overlays and another tab change the picture: the same frames with arrows, the pressure and
# the Sketch tab are not the default screenshot.
rm -f "$out/overlays.png"
run_gui --screenshot "$out/overlays.png" --frames 12 --overlays arrows,pressure --tab Sketch
[ -s "$out/overlays.png" ] || { echo "FAIL: no screenshot with --overlays and --tab"; exit 1; }
if cmp -s "$out/late.png" "$out/overlays.png"; then echo "FAIL: --overlays and --tab changed nothing"; exit 1; fi
echo "gui: --overlays arrows,pressure --tab Sketch gives a different picture"


# 3D: a mesh target scene, two cameras; the liquid and the cow both visible and shaded, and the
# views differ. A bad --camera is bad input.
scene3d="$(dirname "$0")/../scenes/spot_3d.json"
rm -f "$out/spot_a.png" "$out/spot_b.png"
run_gui "$scene3d" --screenshot "$out/spot_a.png" --frames 6 --overlays target --camera 35,22
run_gui "$scene3d" --screenshot "$out/spot_b.png" --frames 6 --overlays target --camera 200,30
"$check" --3d "$out/spot_a.png" "$out/spot_b.png"
set +e
msg=$(run_gui "$scene3d" --camera 10,120 --screenshot "$out/never.png" --frames 1 2>&1)
code=$?
set -e
echo "gui --camera 10,120: exit $code: $msg"
[ "$code" -eq 2 ] || { echo "FAIL: expected exit 2 for a bad --camera"; exit 1; }
grep -q "AZ,EL" <<<"$msg" || { echo "FAIL: the message should say what --camera takes"; exit 1; }
echo "gui_smoke: passed"
