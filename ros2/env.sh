#!/usr/bin/env bash
# Builds (once, cached) the ROS 2 Python environment the tests use to talk to
# the Rust actor with rclpy: a Python 3.11 venv of the PyPI ROS 2 wheels
# (ros2/requirements.txt) plus a colcon build of ros2/rae_interfaces and
# ros2/test/nav2_msgs. See ros2/README-env.md.
#
# Usage: ros2/env.sh [--print-env]
#   stdout, last line: the path of activate.sh (source it with `.`);
#   with --print-env: instead, the variables activate.sh sets, as KEY=VALUE
#   lines (for callers that set a child's environment directly).
#   stderr: what it does and how long each stage took.
# Env: CARGO_TARGET_DIR (cache under it, else <repo>/target),
#   ROS2_ENV_PYTHON (interpreter, default python3.11),
#   ROS2_ENV_LOCK_TIMEOUT (seconds to wait for a concurrent build, default 1200).
set -euo pipefail

print_env=0
case "${1-}" in
  "") ;;
  --print-env) print_env=1 ;;
  -h | --help) sed -n '2,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "usage: ros2/env.sh [--print-env]" >&2; exit 2 ;;
esac

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
repo=$(dirname "$here")
pkgs=(rae_interfaces test/nav2_msgs)
stage=setup

log() { printf 'ros2/env.sh: %s\n' "$*" >&2; }
die() { log "FAILED in stage '$stage': $*"; exit 1; }

# The hash covers everything that decides what gets built.
hash=$(
  cd "$here" &&
    { printf '%s\n' requirements.txt env.sh; LC_ALL=C find "${pkgs[@]}" -type f | LC_ALL=C sort; } |
    xargs -d '\n' sha256sum -- | sha256sum | cut -c1-16
) || die "cannot hash the inputs under $here"
[ "${#hash}" -eq 16 ] || die "cannot hash the inputs under $here"

tgt=${CARGO_TARGET_DIR:-$repo/target}
case $tgt in /*) ;; *) tgt=$PWD/$tgt ;; esac
root=$tgt/ros2-env
cache=$root/$hash
act=$cache/activate.sh
env_vars=(VIRTUAL_ENV PATH AMENT_PREFIX_PATH CMAKE_PREFIX_PATH PYTHONPATH LD_LIBRARY_PATH
  RMW_IMPLEMENTATION _ROS_WHEELS_BOOTSTRAP_COMPLETE)

emit() {
  if [ "$print_env" -eq 1 ]; then
    # shellcheck disable=SC1090
    (. "$act" && for v in "${env_vars[@]}"; do printf '%s=%s\n' "$v" "${!v-}"; done)
  else
    printf '%s\n' "$act"
  fi
}

[ -f "$cache/ready" ] && { emit; exit 0; }

# One builder per hash: others wait here, then find `ready`.
stage=lock
mkdir -p "$root" || die "cannot create $root"
exec 9>"$root/$hash.lock"
lock_timeout=${ROS2_ENV_LOCK_TIMEOUT:-1200}
flock -w "$lock_timeout" 9 || die "another env.sh has held $root/$hash.lock for over ${lock_timeout}s"
[ -f "$cache/ready" ] && { emit; exit 0; }
# Left by a build that died: never used (no `ready`), so safe to drop.
rm -rf -- "$cache" "$root/$hash".tmp.*

stage=python
py=${ROS2_ENV_PYTHON:-python3.11}
command -v "$py" >/dev/null 2>&1 || die "no '$py' on PATH (the wheels are cp311; set ROS2_ENV_PYTHON)"
pyver=$("$py" -c 'import sys; print("%d.%d" % sys.version_info[:2])') || die "'$py' does not run"
[ "$pyver" = 3.11 ] || die "'$py' is Python $pyver; the wheels need 3.11 (set ROS2_ENV_PYTHON)"

tmp=$root/$hash.tmp.$$
mkdir -p "$tmp/logs"
venv=$tmp/venv
t_all=$EPOCHREALTIME
log "building the ROS 2 env $hash in $tmp (logs in $tmp/logs)"

elapsed() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'; }

# run NAME FUNC: runs FUNC in a subshell with -e, its output to logs/NAME.log.
run() {
  stage=$1
  local t0=$EPOCHREALTIME rc lf=$tmp/logs/$1.log
  set +e
  (set -e; "$2") >"$lf" 2>&1
  rc=$?
  set -e
  if [ "$rc" -ne 0 ]; then
    [ -f "$lf" ] || lf=$cache/logs/$1.log # the rename stage moved it
    tail -n 40 "$lf" | sed 's/^/  | /' >&2
    die "exit $rc (full log: $lf)"
  fi
  log "stage $1: $(elapsed "$t0") s"
}

do_venv() { "$py" -m venv "$venv"; }
run venv do_venv

do_pip() {
  PIP_DISABLE_PIP_VERSION_CHECK=1 "$venv/bin/python" -m pip install --no-input -q \
    -r "$here/requirements.txt"
  # Quirk: ament_package (pure Python) must be importable by CMake's Python.
  # The pinned ros-ament-package wheel provides it (Debian's package is not needed).
  "$venv/bin/python" -c 'import ament_package, catkin_pkg, numpy, rclpy'
}
run pip do_pip

# Quirk: the wheels' CMake exports name the build machine's paths
# /opt/python/cp311-cp311/{include/python3.11, lib/python3.11/site-packages/numpy}.
opt=/opt/python/cp311-cp311
opt_inc=$opt/include/python3.11
opt_np=$opt/lib/python3.11/site-packages/numpy
stage="opt-symlinks"
py_inc=$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["include"])') ||
  die "the venv's Python cannot name its include folder"
np_dir=$venv/lib/python3.11/site-packages/numpy
# link PATH TARGET CHECKFILE: creates PATH -> TARGET unless PATH already works;
# a dangling symlink (its venv was deleted) counts as absent.
link() {
  if [ -e "$1/$3" ]; then echo "kept $1 -> $(readlink -f "$1")"; return 0; fi
  if [ -L "$1" ]; then rm -f -- "$1"; elif [ -e "$1" ]; then
    echo "$1 exists but has no $3; fix or remove it"; return 1
  fi
  mkdir -p "$(dirname "$1")"
  ln -s "$2" "$1" 2>/dev/null || [ -e "$1/$3" ] # a concurrent build may have won
  echo "linked $1 -> $2"
}
do_opt() {
  [ -f "$py_inc/Python.h" ] || { echo "no Python.h in $py_inc (Python dev headers)"; return 1; }
  if ! mkdir -p "$opt" 2>/dev/null || [ ! -w "$opt" ]; then
    echo "/opt is not writable: create $opt_inc -> $py_inc and"
    echo "$opt_np -> a Python 3.11 venv's numpy (as root), then rerun"
    return 1
  fi
  link "$opt_inc" "$py_inc" Python.h
  link "$opt_np" "$np_dir" _core/include/numpy/arrayobject.h
}
run opt-symlinks do_opt

do_colcon() {
  cd "$tmp"
  env -u PYTHONPATH -u PYTHONHOME VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" \
    AMENT_PREFIX_PATH="$venv" CMAKE_PREFIX_PATH="$venv" COLCON_HOME="$tmp/colcon-home" \
    "$venv/bin/colcon" --log-base "$tmp/log" build \
    --base-paths "${pkgs[@]/#/$here/}" \
    --build-base "$tmp/build" --install-base "$tmp/install" --merge-install \
    --event-handlers console_direct- desktop_notification- \
    --cmake-args -DBUILD_TESTING=OFF -Wno-deprecated -DPython3_EXECUTABLE="$venv/bin/python3"
}
run colcon do_colcon

do_activate() {
  local v=$cache/venv i=$cache/install libs d
  libs="$i/lib:$v/lib"
  for d in "$venv"/lib/python3.11/site-packages/ros_*.libs; do
    [ -d "$d" ] && libs="$libs:$v/lib/python3.11/site-packages/${d##*/}"
  done
  q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
  cat >"$tmp/activate.sh" <<EOF
# Generated by ros2/env.sh (inputs hash $hash). POSIX sh: . $(q "$act")
# The ROS paths are set outright (no other ROS install mixes in); PATH,
# PYTHONPATH and LD_LIBRARY_PATH are prepended to.
VIRTUAL_ENV=$(q "$v"); export VIRTUAL_ENV
PATH=$(q "$v/bin")\${PATH:+":\$PATH"}; export PATH
AMENT_PREFIX_PATH=$(q "$i:$v"); export AMENT_PREFIX_PATH
CMAKE_PREFIX_PATH=$(q "$i:$v"); export CMAKE_PREFIX_PATH
PYTHONPATH=$(q "$i/lib/python3.11/site-packages")\${PYTHONPATH:+":\$PYTHONPATH"}; export PYTHONPATH
LD_LIBRARY_PATH=$(q "$libs")\${LD_LIBRARY_PATH:+":\$LD_LIBRARY_PATH"}; export LD_LIBRARY_PATH
# The wheels' ros_wheels_bootstrapper re-execs Python to set LD_LIBRARY_PATH
# unless this is set; the line above already covers what it would add.
_ROS_WHEELS_BOOTSTRAP_COMPLETE=1; export _ROS_WHEELS_BOOTSTRAP_COMPLETE
RMW_IMPLEMENTATION=rmw_fastrtps_cpp; export RMW_IMPLEMENTATION
unset PYTHONHOME
EOF
}
run activate do_activate

# Rename into place, then point the paths baked in while building (script
# shebangs, venv activate scripts, colcon's setup files) at the final place.
do_rename() {
  rm -rf -- "$tmp/build" "$tmp/colcon-home"
  mv -T -- "$tmp" "$cache"
  [ "$(readlink "$opt_np")" != "$np_dir" ] || ln -sfn "$cache/venv/lib/python3.11/site-packages/numpy" "$opt_np"
  { grep -rlIF -- "$tmp" "$cache/venv/bin" "$cache/venv/pyvenv.cfg" "$cache/install" || true; } |
    "$cache/venv/bin/python3" -c '
import sys
old, new = sys.argv[1], sys.argv[2]
for p in sys.stdin.read().splitlines():
    with open(p, "rb") as f:
        b = f.read()
    with open(p, "wb") as f:
        f.write(b.replace(old.encode(), new.encode()))
' "$tmp" "$cache"
}
run rename do_rename
tmp=$cache # the logs moved with it

do_verify() {
  # shellcheck disable=SC1090
  . "$act"
  [ "$(command -v python3)" = "$cache/venv/bin/python3" ]
  python3 -c 'import rclpy, rae_interfaces.action, rae_interfaces.msg, rae_interfaces.srv, nav2_msgs.action'
  "$cache/venv/bin/pip" --version
}
run verify do_verify

stage=ready
touch "$cache/ready"
log "ready in $(elapsed "$t_all") s: $act"
emit
