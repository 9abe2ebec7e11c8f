#!/usr/bin/env bash
# The GUI's frame rate while simulating, the rows of docs/gui.md's table: each row one screenshot
# run under Xvfb (60 frames), nothing else running. Prints the table's rows as Markdown.
set -euo pipefail
cd "$(dirname "$0")/.."
aq=./build/app/aquaform
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
row() {  # label, then the gui arguments
  local label="$1"; shift
  local line
  line=$(xvfb-run -a -s "-screen 0 1280x800x24" "$aq" gui "$@" --screenshot "$out/shot.png" --frames 60 | tail -1)
  # "... N window frames in S s while simulating: F fps (slowest whole second W fps, M ms of work a frame); K steps, T ms a step ..."
  local fps worst work step
  fps=$(sed -E 's/.*simulating: ([0-9.]+) fps.*/\1/' <<<"$line")
  worst=$(sed -E 's/.*slowest whole second ([0-9.]+) fps.*/\1/' <<<"$line")
  work=$(sed -E 's/.*, ([0-9.]+) ms of work a frame.*/\1/' <<<"$line")
  step=$(sed -E 's/.*steps, ([0-9.]+) ms a step.*/\1/' <<<"$line")
  echo "| $label | $fps | $worst | $work | $step |"
}
echo "| scene (grid), overlays, threads | window fps while simulating | slowest whole second | ms of work a window frame | ms a step |"
echo "|---|---|---|---|---|"
row "casa_2d (256²), target, J, 1 thread"
row "casa_2d (256²), target, J, arrows, particles, pressure, 1 thread" --overlays target,J,arrows,particles,pressure
row "casa_2d (256²), target, J, 2 threads" --threads 2
row "star_gravity_2d (128²), target, J, arrows, particles, pressure" scenes/star_gravity_2d.json --overlays target,J,arrows,particles,pressure
row "bubbles_heart_2d (64² two-phase), target, J, target SDF" scenes/bubbles_heart_2d.json --overlays target,J,sdf
row "compare_3d (64³, Spot), target, J, 1 thread" scenes/compare_3d.json
row "compare_3d (64³, Spot), target, J, a pressure slice, particles" scenes/compare_3d.json --overlays target,J,pressure,particles
row "spot_3d (96³), target, J, 1 thread" scenes/spot_3d.json
