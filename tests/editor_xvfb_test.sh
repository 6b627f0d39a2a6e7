#!/usr/bin/env bash
# Drives `formsim edit` in a virtual X server: drags an obstacle,
# adds a circle (c), deletes one with Delete and one with a right-click,
# saves (s), checks the saved file, takes a screenshot and checks the window
# was drawn, then makes one more edit and quits (q), which must autosave.
#
# usage: editor_xvfb_test.sh FORMSIM [SCREENSHOT_OUT.png]
# Exit 0 pass, 1 fail, 77 skip (no Xvfb / xdotool / imagemagick).
# Every wait is bounded; the whole test takes a few seconds.
set -u

FORMSIM=${1:?usage: editor_xvfb_test.sh FORMSIM [SCREENSHOT_OUT.png]}
SHOT_OUT=${2:-}

skip() { echo "SKIP: $*"; exit 77; }
fail() {
  echo "FAIL: $*"
  if [ -n "${WORK:-}" ] && [ -f "$WORK/editor.err" ]; then
    echo "--- editor stderr"; cat "$WORK/editor.err"
  fi
  exit 1
}

for tool in Xvfb xdotool import convert; do
  command -v "$tool" >/dev/null 2>&1 || skip "$tool not installed"
done
[ -x "$FORMSIM" ] || fail "no formsim binary at $FORMSIM"

WORK=$(mktemp -d "${TMPDIR:-/tmp}/formsim-xvfb.XXXXXX") || fail "mktemp"
XVFB_PID=""
EDITOR_PID=""
cleanup() {
  [ -n "$EDITOR_PID" ] && kill "$EDITOR_PID" 2>/dev/null
  if [ -n "$XVFB_PID" ]; then
    # A server that does not leave on TERM within 5 s is killed: the test
    # ends either way, rather than at ctest's timeout.
    kill "$XVFB_PID" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$XVFB_PID" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$XVFB_PID" 2>/dev/null
    wait "$XVFB_PID" 2>/dev/null
  fi
  rm -rf "$WORK"
}

# Every call to the X server is bounded, so a stuck one fails the test in
# seconds instead of hanging it.
xdo() { timeout 10 xdotool "$@"; }
trap cleanup EXIT

# wait_for SECONDS COMMAND...: polls every 0.1 s.
wait_for() {
  local limit=$(( $1 * 10 )); shift
  local i=0
  while [ $i -lt $limit ]; do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.1
    i=$((i + 1))
  done
  return 1
}

# --- the scene: a copy the test may overwrite. Bounds [0 0 300 220] in a
# 1280x720 window: the editor fits the bounds into 1280x656 less a 16 px
# margin, centred, so scale = min(1248/300, 624/220) px per unit and the
# scene centre (150, 110) is at pixel (640, 360).
SCENE="$WORK/scene.yaml"
cat >"$SCENE" <<'EOF'
version: 1
name: xvfb-editor-test
time: {dt: 0.01, duration: 60, seed: 1}
bounds: [0, 0, 300, 220]
formation:
  spacing: 20
  epsilon: 3
  offset: 1
  agent_radius: 1.8
  max_speed: 10
  max_turn_rate_deg: 300
  gains: {k1: 1, k2: 1}
  settle_time: 5
agents:
  - {id: A1, role: leader, pose: [22.3, 110, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 120, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 100, 0]}
leader:
  speed: 5
  goal: [280, 110]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
obstacles:
  - circle: {center: [100, 170], radius: 8}
  - box: {center: [150, 50], size: [16, 16], angle_deg: 0}
  - circle: {center: [200, 110], radius: 8}
EOF
"$FORMSIM" check "$SCENE" >/dev/null || fail "the test scene itself is invalid"

px() {  # world x y -> "px py" in window pixels
  awk -v x="$1" -v y="$2" 'BEGIN {
    s = 1248 / 300; if (624 / 220 < s) s = 624 / 220;
    printf "%d %d", 640 + (x - 150) * s + 0.5, 360 - (y - 110) * s + 0.5 }'
}

# --- the X server: -displayfd picks a free display number.
# -noreset: an X server resets when its last client leaves, and refuses
# connections meanwhile; the editor probes the display (opens, closes) just
# before its window connects.
Xvfb -displayfd 3 -screen 0 1600x1000x24 -nolisten tcp -noreset 3>"$WORK/display" \
  >"$WORK/xvfb.log" 2>&1 &
XVFB_PID=$!
wait_for 10 test -s "$WORK/display" || skip "Xvfb did not start: $(cat "$WORK/xvfb.log")"
export DISPLAY=":$(head -1 "$WORK/display")"
export QT_X11_NO_MITSHM=1
export XDG_RUNTIME_DIR="$WORK"
unset WAYLAND_DISPLAY
echo "Xvfb on $DISPLAY"

timeout 60 "$FORMSIM" edit "$SCENE" >"$WORK/editor.out" 2>"$WORK/editor.err" &
EDITOR_PID=$!

find_window() { xdo search --name '^formsim' 2>/dev/null | head -1; }
# The id is kept from the search that found it: a second search on a loaded
# host can time out and leave it empty.
WIN=""
for _ in $(seq 200); do
    WIN=$(find_window)
    [ -n "$WIN" ] && break
    sleep 0.1
done
[ -n "$WIN" ] || fail "no window named formsim appeared"
echo "window $WIN: $(xdo getwindowname "$WIN")"
sleep 1  # let it draw its first frames

key() { xdo key --window "$WIN" "$@"; sleep 0.3; }
move() { xdo mousemove --window "$WIN" $(px "$1" "$2"); sleep 0.15; }

# 1. Drag the circle at (100, 170) to (130, 150).
move 100 170
xdo mousedown 1; sleep 0.15
move 110 165
move 120 157
move 130 150
xdo mouseup 1; sleep 0.3
# 2. Add a circle at (220, 180).
move 220 180
key c
# 3. Delete the box at (150, 50) with the Delete key.
move 150 50
key Delete
# 4. Delete the circle at (200, 110) with a right-click.
move 200 110
xdo click 3; sleep 0.3
# 5. Save.
key s
wait_for 10 grep -q "center: \[220" "$SCENE" || fail "s did not save the scene: $(cat "$SCENE")"

# --- the saved file
echo "--- saved obstacles"; sed -n '/^obstacles:/,$p' "$SCENE"
"$FORMSIM" check "$SCENE" || fail "the saved scene does not pass formsim check"
grep -q '^version: 1' "$SCENE" || fail "the saved scene is not version 1"
n=$(grep -c '^  - \(circle\|box\|polygon\):' "$SCENE")
[ "$n" -eq 2 ] || fail "expected 2 obstacles after +1 -2, found $n"
grep -q 'box:' "$SCENE" && fail "the box was not deleted"
grep -q 'center: \[200, 110\]' "$SCENE" && fail "the right-clicked circle was not deleted"
# The dragged circle: within 1.5 units of (130, 150), radius 8 kept.
moved=$(sed -n 's/.*circle: {center: \[\([-0-9.]*\), \([-0-9.]*\)\], radius: 8}.*/\1 \2/p' "$SCENE")
[ -n "$moved" ] || fail "the dragged circle (radius 8) is missing"
awk -v p="$moved" 'BEGIN { split(p, a, " "); dx = a[1] - 130; dy = a[2] - 150;
  exit !(dx * dx + dy * dy < 1.5 * 1.5) }' || fail "the circle was dragged to ($moved), not (130, 150)"
added=$(sed -n 's/.*circle: {center: \[\([-0-9.]*\), \([-0-9.]*\)\], radius: 5}.*/\1 \2/p' "$SCENE")
awk -v p="$added" 'BEGIN { split(p, a, " "); dx = a[1] - 220; dy = a[2] - 180;
  exit !(dx * dx + dy * dy < 1.5 * 1.5) }' || fail "the added circle is at ($added), not (220, 180)"

# --- the screenshot: the window was drawn, not blank.
timeout 20 import -window "$WIN" "$WORK/shot.png" || fail "import could not grab the window"
size=$(identify -format '%wx%h' "$WORK/shot.png")
[ "$size" = "1280x720" ] || fail "screenshot is $size, expected 1280x720"
colours=$(convert "$WORK/shot.png" -format '%k' info:)
echo "screenshot $size, $colours distinct colours"
[ "$colours" -ge 50 ] || fail "the window looks blank ($colours colours)"
bg=$(sed -n 's/^ *background: *"#\([0-9A-Fa-f]\{6\}\)".*/\1/p' \
  "$(dirname "$0")/../assets/theme.yaml" 2>/dev/null | head -1)
bg=${bg:-F7F6F2}
convert "$WORK/shot.png" -format %c histogram:info:- | grep -qi "#$bg" ||
  fail "the theme background #$bg is not in the window"
[ -n "$SHOT_OUT" ] && cp "$WORK/shot.png" "$SHOT_OUT"

# --- one more edit, then quit: it must go to scene.autosave.yaml.
move 60 40
key b
key q
editor_gone() { ! kill -0 "$EDITOR_PID" 2>/dev/null; }
wait_for 15 editor_gone || fail "q did not quit the editor"
wait "$EDITOR_PID"; rc=$?
EDITOR_PID=""
[ "$rc" -eq 0 ] || fail "formsim edit exited with $rc"
AUTO="$WORK/scene.autosave.yaml"
[ -f "$AUTO" ] || fail "quitting with unsaved edits did not write $AUTO"
grep -q "unsaved edits saved to .*scene.autosave.yaml" "$WORK/editor.err" ||
  fail "the autosave was not reported on stderr"
"$FORMSIM" check "$AUTO" >/dev/null || fail "the autosave does not pass formsim check"
grep -q 'box:' "$AUTO" || fail "the autosave lacks the box added after saving"
grep -q 'box:' "$SCENE" && fail "the box added after saving leaked into the saved scene"

# --- no display: exit 1 with "no display", no crash.
out=$(DISPLAY= WAYLAND_DISPLAY= "$FORMSIM" edit "$SCENE" 2>&1); rc=$?
[ "$rc" -eq 1 ] || fail "edit without a display exited $rc"
echo "$out" | grep -q "no display" || fail "edit without a display said: $out"

echo "PASS"
exit 0
