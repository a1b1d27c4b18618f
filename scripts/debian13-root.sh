#!/usr/bin/env bash
# Makes (once) and caches a Debian 13 (trixie) root filesystem with Blender 4.3 and the build
# tools, so the add-on is built and tested against Blender 4.3, Python 3.13, NumPy 2 and Embree 4.
#
# Usage (as root; needs debootstrap, installed with apt-get when missing):
#   scripts/debian13-root.sh                       print the root's path, creating it if needed
#   scripts/debian13-root.sh ensure                create or update the root, print nothing
#   scripts/debian13-root.sh run SRC CMD [ARG...]  run CMD with its arguments inside the root
#   scripts/debian13-root.sh status                say whether the root is ready (exit 1 if not)
#
# `run` bind-mounts the directory SRC (use - for none) at /src and runs CMD there, in private
# mount and PID namespaces: /proc, /dev and /sys are mounted, /tmp is a fresh tmpfs, HOME is
# /tmp/home and the environment is rebuilt from scratch (PATH, HOME, LANG, plus CI, TERM,
# http(s)_proxy/no_proxy, CMAKE_BUILD_PARALLEL_LEVEL, CTEST_* and CORRODE_* when set). The
# arguments reach CMD unchanged, so spaces and quotes need no escaping; for shell syntax pass
# `bash -c 'SCRIPT' bash ARG...` or a script file under /src. Mounts and any processes CMD
# leaves behind disappear when it exits. CMD's exit status is returned.
#
# The root is cached: a stamp file inside it records the package list, and an existing root
# whose stamp differs is updated in place with apt-get instead of being made again. A lock file
# beside the root lets several runs share it while creation or update is exclusive.
#
# Environment:
#   CORRODE_DEBIAN13_ROOT     where the root lives (default /var/cache/corrode/debian13-root)
#   CORRODE_DEBIAN_MIRROR     Debian mirror (default http://deb.debian.org/debian)
#   CORRODE_ROOT_VERBOSE=1    stream debootstrap/apt output instead of only logging it
set -euo pipefail

ROOT=${CORRODE_DEBIAN13_ROOT:-/var/cache/corrode/debian13-root}
ROOT=${ROOT%/}
MIRROR=${CORRODE_DEBIAN_MIRROR:-http://deb.debian.org/debian}
SUITE=trixie
LOCK="$ROOT.lock"
LOG="$ROOT.log"
STAMP_NAME=.corrode-root-stamp

# Everything needed to configure, build and test the project inside the root.
PACKAGES=(
  cmake make g++ g++-14 pkgconf
  pybind11-dev python3-dev python3-numpy python3-pytest
  libembree-dev libopenmesh-dev libopenexr-dev libtbb-dev libgtest-dev libpng-dev zlib1g-dev libisal-dev
  nlohmann-json3-dev
  blender xvfb xauth
  zip unzip ca-certificates
)
# Bump the first field to force an update of existing roots after changing the setup steps.
STAMP_CONTENT="v2 $SUITE ${PACKAGES[*]}"

say() { printf 'debian13-root: %s\n' "$*" >&2; }
die() { say "error: $*"; exit 1; }

# Some CI runners start jobs with stdin closed; give children a valid one.
{ true <&0; } 2>/dev/null || exec </dev/null

require_root_user() {
  [ "$(id -u)" -eq 0 ] || die "must run as root (debootstrap, unshare and chroot need it); try sudo"
}

root_is_ready() {
  [ -f "$ROOT/$STAMP_NAME" ] && [ "$(cat "$ROOT/$STAMP_NAME")" = "$STAMP_CONTENT" ]
}

root_is_usable() {  # a complete root that only needs its packages brought up to date
  [ -x "$ROOT/usr/bin/apt-get" ] && [ -f "$ROOT/etc/debian_version" ] &&
    { [ -f "$ROOT/$STAMP_NAME" ] || [ -f "$ROOT/.corrode-ready-v1" ]; }
}

# Runs a logged setup step: quiet by default (full output in $LOG), streamed when verbose.
logged() {
  if [ "${CORRODE_ROOT_VERBOSE:-}" = 1 ]; then
    "$@" </dev/null >&2
  else
    "$@" </dev/null >>"$LOG" 2>&1 || {
      local rc=$?
      say "step failed ($rc): $*"
      say "last lines of $LOG:"
      tail -n 40 "$LOG" >&2
      return "$rc"
    }
  fi
}

ensure_host_tools() {
  local missing=()
  command -v debootstrap >/dev/null || missing+=(debootstrap)
  [ -e /usr/share/keyrings/debian-archive-keyring.gpg ] || missing+=(debian-archive-keyring)
  if [ ${#missing[@]} -gt 0 ]; then
    command -v apt-get >/dev/null || die "need ${missing[*]} (no apt-get on this host)"
    say "installing ${missing[*]} on the host"
    logged env DEBIAN_FRONTEND=noninteractive apt-get update -q
    logged env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      -o Dpkg::Use-Pty=0 "${missing[@]}"
  fi
  check_host_mounts
}

check_host_mounts() {
  local tool
  for tool in unshare chroot mount mountpoint flock; do
    command -v "$tool" >/dev/null || die "$tool is missing on the host (util-linux/coreutils)"
  done
  # unshare makes every mount private so nothing leaks back to the host; that needs / to be a
  # mount point, which it is on a machine or in a container but not inside a plain chroot.
  mountpoint -q / ||
    die "/ is not a mount point (inside a chroot?): bind-mount the chroot onto itself first"
}

# Files that make apt inside the root non-interactive, lean and unable to start services.
configure_root() {
  local dir=$1
  ln -sfn ../proc/self/mounts "$dir/etc/mtab"
  mkdir -p "$dir/src" "$dir/etc/apt/apt.conf.d" "$dir/etc/dpkg/dpkg.cfg.d" "$dir/usr/sbin"
  printf '#!/bin/sh\nexit 101\n' >"$dir/usr/sbin/policy-rc.d"
  chmod 755 "$dir/usr/sbin/policy-rc.d"
  cat >"$dir/etc/apt/apt.conf.d/90corrode" <<'EOF'
APT::Install-Recommends "false";
APT::Install-Suggests "false";
Acquire::Retries "5";
Dpkg::Use-Pty "false";
quiet "1";
EOF
  cat >"$dir/etc/dpkg/dpkg.cfg.d/90corrode-nodoc" <<'EOF'
path-exclude=/usr/share/doc/*
path-include=/usr/share/doc/*/copyright
path-exclude=/usr/share/man/*
path-exclude=/usr/share/info/*
EOF
}

install_packages() {
  local dir=$1
  # resolv.conf may be a symlink on the host (systemd-resolved): copy its content.
  cp -L /etc/resolv.conf "$dir/etc/resolv.conf" 2>/dev/null || true
  logged in_root "$dir" - apt-get update
  logged in_root "$dir" - apt-get install -y "${PACKAGES[@]}"
  logged in_root "$dir" - apt-get clean
  rm -rf "$dir"/var/lib/apt/lists/*_Packages "$dir"/var/lib/apt/lists/*_Translation-* 2>/dev/null || true
  printf '%s\n' "$STAMP_CONTENT" >"$dir/$STAMP_NAME"
}

create_root() {
  local tmp="$ROOT.partial"
  ensure_host_tools
  mkdir -p "$(dirname "$ROOT")"
  rm -rf --one-file-system "$tmp"
  : >"$LOG"
  say "creating $ROOT (debootstrap $SUITE from $MIRROR; log $LOG)"
  local start=$SECONDS
  if ! logged debootstrap --variant=minbase "$SUITE" "$tmp" "$MIRROR"; then
    say "debootstrap failed, retrying once"
    rm -rf --one-file-system "$tmp"
    logged debootstrap --variant=minbase "$SUITE" "$tmp" "$MIRROR"
  fi
  configure_root "$tmp"
  say "installing ${#PACKAGES[@]} packages and their dependencies"
  install_packages "$tmp"
  if [ -e "$ROOT" ]; then rm -rf --one-file-system "$ROOT"; fi
  mv "$tmp" "$ROOT"
  say "root ready in $((SECONDS - start)) s: $(du -sh "$ROOT" 2>/dev/null | cut -f1)"
}

update_root() {
  say "updating packages in $ROOT (log $LOG)"
  local start=$SECONDS
  : >"$LOG"
  configure_root "$ROOT"
  install_packages "$ROOT"
  rm -f "$ROOT/.corrode-ready-v1"
  say "root updated in $((SECONDS - start)) s"
}

# Takes the lock (fd 9) shared, or exclusively while the root is made or updated.
ensure_root() {
  mkdir -p "$(dirname "$ROOT")" 2>/dev/null || true
  if ! { exec 9>>"$LOCK"; } 2>/dev/null; then
    root_is_ready && return 0  # the lock is not writable, but there is nothing to create
    require_root_user
    die "cannot open the lock file $LOCK"
  fi
  flock -s 9
  root_is_ready && return 0
  require_root_user
  flock -x 9
  if ! root_is_ready; then
    if root_is_usable; then update_root; else create_root; fi
  fi
  flock -s 9
}

# Builds the allowed environment for the command inside the root.
root_env() {
  local var
  ROOT_ENV=(PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8
            LC_ALL=C.UTF-8 HOME=/tmp/home USER=root LOGNAME=root SHELL=/bin/bash
            DEBIAN_FRONTEND=noninteractive)
  for var in CI TERM http_proxy https_proxy no_proxy HTTP_PROXY HTTPS_PROXY NO_PROXY \
             CMAKE_BUILD_PARALLEL_LEVEL SOURCE_DATE_EPOCH $(compgen -e | grep -E '^(CTEST_|CORRODE_)' || true); do
    [ -n "${!var+x}" ] && ROOT_ENV+=("$var=${!var}")
  done
  return 0
}

# Runs in the new namespaces (as PID 1 of the PID namespace):
#   root_inner ROOT SRC NENV ENV... CMD [ARG...]
root_inner() {
  set -eu
  local root=$1 src=$2 nenv=$3
  shift 3
  local envs=("${@:1:nenv}")
  shift "$nenv"
  mount -t proc -o nosuid,nodev,noexec proc "$root/proc"
  mount --rbind /dev "$root/dev"
  mount -t sysfs -o ro,nosuid,nodev,noexec sysfs "$root/sys" 2>/dev/null ||
    mount --rbind /sys "$root/sys" 2>/dev/null || true
  mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs "$root/tmp"
  mkdir -p "$root/tmp/home"
  local dir=/
  if [ "$src" != - ]; then
    mount --bind "$src" "$root/src"
    dir=/src
  fi
  # Not exec: this shell stays PID 1 and reaps orphans; its exit ends every leftover process.
  local rc=0
  chroot "$root" /usr/bin/env -i -C "$dir" "${envs[@]}" "$@" || rc=$?
  return "$rc"
}

# in_root DIR SRC CMD [ARG...]: runs CMD inside the root filesystem DIR.
in_root() {
  local dir=$1 src=$2
  shift 2
  [ $# -gt 0 ] || die "no command given"
  root_env
  # The inner shell gets its code as one constant string and everything else as arguments.
  # unshare runs in the background (stdin kept) so that a TERM/INT/HUP sent to this script
  # alone still ends the command: unshare blocks SIGINT/SIGTERM, so it is killed, and
  # --kill-child then kills the namespace's first process, which ends the whole PID namespace.
  # (The subshell restores SIGINT/SIGQUIT, which bash ignores in background commands.)
  (
    trap - INT QUIT
    exec unshare --mount --propagation private --pid --fork --kill-child -- \
      bash -c "$(declare -f root_inner); root_inner \"\$@\"" root_inner \
      "$dir" "$src" "${#ROOT_ENV[@]}" "${ROOT_ENV[@]}" "$@" 9>&-
  ) <&0 &
  local pid=$! rc=0 signal_rc=""
  # shellcheck disable=SC2064  # expand $pid now
  trap "signal_rc=143; kill -KILL $pid 2>/dev/null" TERM
  # shellcheck disable=SC2064
  trap "signal_rc=130; kill -KILL $pid 2>/dev/null" INT
  # shellcheck disable=SC2064
  trap "signal_rc=129; kill -KILL $pid 2>/dev/null" HUP
  wait "$pid" 2>/dev/null || rc=$?
  while kill -0 "$pid" 2>/dev/null; do  # interrupted by a signal: wait for the real exit
    wait "$pid" 2>/dev/null || rc=$?
  done
  trap - TERM INT HUP
  if [ -n "$signal_rc" ]; then
    say "interrupted: stopped the command and everything it started"
    rc=$signal_rc
  fi
  return "$rc"
}

cmd_run() {
  [ $# -ge 2 ] || die "usage: $0 run SRC CMD [ARG...]"
  local src=$1
  shift
  if [ "$src" != - ]; then
    [ -d "$src" ] || die "source directory $src does not exist"
    src=$(readlink -f "$src")
  fi
  require_root_user
  check_host_mounts
  ensure_root
  [ -d "$ROOT/src" ] || mkdir -p "$ROOT/src"
  local rc=0
  in_root "$ROOT" "$src" "$@" || rc=$?
  return "$rc"
}

case "${1:-path}" in
  path) ensure_root; echo "$ROOT" ;;
  ensure) ensure_root ;;
  status)
    if root_is_ready; then echo "ready: $ROOT"; else echo "missing or outdated: $ROOT"; exit 1; fi ;;
  run) shift; cmd_run "$@" ;;
  -h|--help|help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0" ;;
  *) die "unknown command '$1' (try --help)" ;;
esac
