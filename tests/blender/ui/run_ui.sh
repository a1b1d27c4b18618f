#!/usr/bin/env bash
# Interactive-Blender test of the Corrode sidebar tab under Xvfb.
#
#   tests/blender/ui/run_ui.sh BLENDER_BINARY ZIP OUTDIR
#
# Installs ZIP into a temporary user folder (as run.sh does), starts Xvfb on a free display,
# runs real Blender (not -b) with ui_test.py, which opens the Corrode tab, cancels one modal
# compute_fields run with Esc, lets a second one finish, checks the attributes and saves
# OUTDIR/corrode_tab.png (plus corrode_running.png and corrode_preview.png), then runs the
# seawater simulate modally and saves OUTDIR/corrode_seawater.png, then the atmospheric model on a
# bolt over a plate (OUTDIR/corrode_atmospheric.png); then, in a second Blender, ui_preview_test.py
# turns Live Preview on (OUTDIR/corrode_live_preview.png, corrode_live_final.png); ui_undo_test.py
# checks the undo steps; ui_look_test.py draws the Look panel and applies a preset
# (OUTDIR/corrode_look.png); tracebacks from the panels' draw fail it.
# Prints one line per check and "N passed, M failed"; exits 1 on any failure.
# Needs: Xvfb (package xvfb) and an OpenGL 3.3 capable Mesa (llvmpipe is enough).
set -u

if [ $# -ne 3 ]; then
  echo "usage: $0 BLENDER_BINARY ZIP OUTDIR" >&2
  exit 2
fi
BLENDER=$1
ZIP=$(readlink -f "$2")
OUTDIR=$(mkdir -p "$3" && cd "$3" && pwd)
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
TIMEOUT=${CORRODE_UI_TIMEOUT:-1260}

# shellcheck source=../install_addon.sh
. "$HERE/../install_addon.sh"
USERDIR=$(mktemp -d "${TMPDIR:-/tmp}/corrode-blender-ui.XXXXXX")
XVFB_PID=""
cleanup() {
  if [ -n "$XVFB_PID" ]; then kill "$XVFB_PID" 2>/dev/null; wait "$XVFB_PID" 2>/dev/null; fi
  rm -rf "$USERDIR"
}
trap cleanup EXIT
corrode_user_env "$USERDIR"
rm -f "$OUTDIR/ui_result.json" "$OUTDIR/ui_preview_result.json" "$OUTDIR/ui_look_result.json" "$OUTDIR"/corrode_*.png

if ! corrode_install "$BLENDER" "$ZIP" "$OUTDIR/ui_install.log"; then
  echo "FAIL install: could not install and enable $ZIP (see $OUTDIR/ui_install.log)"
  echo "0 passed, 1 failed"
  exit 1
fi

# A display nobody uses. The lock files only show servers sharing this /tmp: one in another
# mount namespace (a chroot with its own /tmp) still holds its abstract socket, so a display
# that looks free may be taken; then Xvfb exits at once and the next one is tried.
display=""
for n in $(seq 90 130); do
  if [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ]; then continue; fi
  Xvfb ":$n" -screen 0 1600x900x24 -nolisten tcp +extension GLX > "$OUTDIR/xvfb.log" 2>&1 &
  XVFB_PID=$!
  for _ in $(seq 50); do
    [ -e "/tmp/.X11-unix/X$n" ] && break
    kill -0 "$XVFB_PID" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$XVFB_PID" 2>/dev/null && [ -e "/tmp/.X11-unix/X$n" ]; then display=$n; break; fi
  wait "$XVFB_PID" 2>/dev/null
  XVFB_PID=""
done
if [ -z "$display" ]; then
  echo "FAIL xvfb: Xvfb did not start on any display 90-130 (see $OUTDIR/xvfb.log)"; echo "0 passed, 1 failed"; exit 1
fi

# --enable-event-simulate lets the script press Ctrl+Tab and Esc (window.event_simulate).
# One Blender per script, each with its own log: ui_test.py (the tab, the runs, the bake), then
# ui_preview_test.py (Live Preview; OUTDIR/ui_preview_test.log), then ui_undo_test.py (one undo step
# per modal run; OUTDIR/ui_undo_test.log), then ui_look_test.py (the Look panel and a preset;
# OUTDIR/ui_look_test.log). CORRODE_UI_SCRIPTS picks others.
passed=0
failed=0
for script in ${CORRODE_UI_SCRIPTS:-ui_test.py ui_preview_test.py ui_undo_test.py ui_look_test.py}; do
  log="$OUTDIR/${script%.py}.log"
  DISPLAY=":$display" timeout "$TIMEOUT" "$BLENDER" --window-geometry 0 0 1600 900 \
    --enable-event-simulate --python-exit-code 1 -P "$HERE/$script" -- --outdir "$OUTDIR" > "$log" 2>&1
  rc=$?

  script_failed=0
  while IFS= read -r line; do
    rest=${line#UI-CHECK }
    echo "$rest"
    case $rest in
      PASS*) passed=$((passed + 1)) ;;
      *) failed=$((failed + 1)); script_failed=$((script_failed + 1)) ;;
    esac
  done < <(grep -E '^UI-CHECK ' "$log")
  # A panel whose draw() raises still shows (half drawn) and the test goes on: count the
  # tracebacks that came from the add-on's panels as a failure of their own.
  panel_errors=$(grep -c 'corrode/ui/[a-z_]*panels.py\|corrode/ui/preview_mode.py' "$log" || true)
  if [ "${panel_errors:-0}" -gt 0 ]; then
    echo "FAIL panels draw without errors ($script): $panel_errors traceback line(s) from ui/*panels.py in $log"
    failed=$((failed + 1))
  else
    echo "PASS panels draw without errors ($script)"
    passed=$((passed + 1))
  fi
  if ! grep -q '^UI-RESULT PASS' "$log" || [ "$rc" -ne 0 ]; then
    if [ "$script_failed" -eq 0 ]; then
      echo "FAIL $script: Blender exited with $rc without a passing result (see $log)"
      tail -n 15 "$log" | sed 's/^/    /'
      failed=$((failed + 1))
    fi
  fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
