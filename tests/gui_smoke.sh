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

xvfb-run -a -s "-screen 0 1280x800x24" "$aq" gui --screenshot "$out/early.png" --frames 1
xvfb-run -a -s "-screen 0 1280x800x24" "$aq" gui --screenshot "$out/late.png" --frames 12
"$check" "$out/early.png" "$out/late.png"
