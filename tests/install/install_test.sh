#!/usr/bin/env bash
# The installed package, moved: installs the build into a temporary prefix, renames the prefix,
# then (1) checks that its CMake files name no path of the build or of the first prefix, (2) builds
# and runs a consumer project with find_package(meshfit) against it, (3) starts its `meshfit view`
# and fetches the page and two of its scripts over HTTP, which must be the installed copies (the
# installed index.html is marked first, so a tool serving the source tree's page fails), (4) when
# PYTHON is given, imports the installed Python module from PYTHON_DIR (relative to the prefix) and
# fits a mesh with it.
# Usage: install_test.sh BUILD_DIR CONSUMER_SOURCE_DIR CMAKE GENERATOR CXX_COMPILER [CXX_FLAGS [LINK_FLAGS [PYTHON PYTHON_DIR]]]
# (the flags the consumer is compiled and linked with)
set -euo pipefail
build_dir=$1 consumer_src=$2 cmake=$3 generator=$4 cxx=$5 cxx_flags=${6:-} link_flags=${7:-} python=${8:-} python_dir=${9:-}

fail() { echo "install test: $*" >&2; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/meshfit-install-test.XXXXXX")
server=
cleanup() {
  if [ -n "$server" ]; then kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

"$cmake" --install "$build_dir" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log" >&2; fail "cmake --install failed"; }
mv "$tmp/prefix" "$tmp/moved"
prefix=$tmp/moved
for f in bin/meshfit share/meshfit/web/index.html; do
  [ -f "$prefix/$f" ] || fail "$f is not installed"
done
config_dir=$(dirname "$(find "$prefix" -name meshfitConfig.cmake | head -n 1)")
[ -f "$config_dir/meshfitConfig.cmake" ] || fail "no meshfitConfig.cmake installed"
build_abs=$(cd "$build_dir" && pwd -P)
if grep -rlF -e "$build_abs" -e "$tmp/prefix" "$config_dir"; then fail "the installed CMake files above name the build or install folder"; fi

# (2) A consumer of the moved package.
"$cmake" -S "$consumer_src" -B "$tmp/consumer" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" >"$tmp/consumer.log" 2>&1 &&
  "$cmake" --build "$tmp/consumer" >>"$tmp/consumer.log" 2>&1 ||
  { cat "$tmp/consumer.log" >&2; fail "the consumer project does not build against the moved prefix"; }
out=$("$tmp/consumer/consumer" "$tmp/sphere.off") || fail "the consumer failed: $out"
echo "consumer: $out"
[[ $out =~ ^patches\ ([0-9]+),\ control\ points\ ([0-9]+),\ max\ deviation\ ([0-9.e+-]+)\ of\ the\ diagonal$ ]] ||
  fail "unexpected consumer output: $out"
# A sphere's quad layout has several patches; the library's default n is 8; a fit of a sphere that
# fine deviates by far less than 1 % of the diagonal.
patches=${BASH_REMATCH[1]} control_points=${BASH_REMATCH[2]} deviation=${BASH_REMATCH[3]}
[ "$patches" -ge 2 ] || fail "the consumer's layout has $patches patches"
[ "$control_points" -eq 8 ] || fail "the consumer fitted $control_points control points, not the default 8"
awk -v d="$deviation" 'BEGIN { exit !(d > 0 && d < 0.01) }' || fail "the consumer's fit deviates by $deviation of the diagonal"

# (3) The moved tool serves the moved page.
web=$prefix/share/meshfit/web
marker="installed page $RANDOM$RANDOM"
echo "<!-- $marker -->" >>"$web/index.html"
"$prefix/bin/meshfit" view "$tmp/sphere.off" --port 0 --open-timeout 60 >"$tmp/view.out" 2>"$tmp/view.err" &
server=$!
port=
for _ in $(seq 1 600); do
  if [[ $(cat "$tmp/view.out") =~ serving\ http://127\.0\.0\.1:([0-9]+)/ ]]; then port=${BASH_REMATCH[1]}; break; fi
  kill -0 "$server" 2>/dev/null || break
  sleep 0.1
done
[ -n "$port" ] || fail "meshfit view did not start serving: $(cat "$tmp/view.err")"

# GET ROUTE FILE: the response's status must be 200 and its body FILE's bytes.
get() {
  local route=$1 expected=$2 response=$tmp/response
  exec 3<>"/dev/tcp/127.0.0.1/$port"
  printf 'GET %s HTTP/1.1\r\nHost: 127.0.0.1:%s\r\nConnection: close\r\n\r\n' "$route" "$port" >&3
  cat <&3 >"$response"
  exec 3<&-
  local status length
  read -r status <"$response" || true
  [[ $status =~ ^HTTP/1\.[01]\ 200\  ]] || fail "GET $route: $status"
  length=$(sed -n '/^\r\{0,1\}$/q; s/^[Cc]ontent-[Ll]ength: *\([0-9]*\).*$/\1/p' "$response")
  [ -n "$length" ] || fail "GET $route: no Content-Length"
  tail -c "$length" "$response" | cmp -s - "$expected" || fail "GET $route: the body is not $expected"
}
get / "$web/index.html"  # with the marker: the source tree's page would not match
get /main.js "$web/src/main.js"
get /vendor/three.module.js "$web/node_modules/three/build/three.module.js"

kill -TERM "$server"
status=0
wait "$server" || status=$?
server=
[ "$status" -eq 0 ] || fail "meshfit view exited with $status on SIGTERM: $(cat "$tmp/view.err")"

# (4) The moved Python module, imported from the prefix (not the build tree) and fitting a sphere.
python_note=
if [ -n "$python" ]; then
  module_dir=$prefix/$python_dir
  compgen -G "$module_dir/meshfit*.so" >/dev/null || fail "no Python module installed in $python_dir"
  out=$(cd "$tmp" && PYTHONPATH="$module_dir" "$python" -c '
import os, sys, meshfit
assert os.path.dirname(os.path.realpath(meshfit.__file__)) == os.path.realpath(sys.argv[1]), meshfit.__file__
net = meshfit.fit(meshfit.read_mesh("shape:icosphere"), control_points=5, corrections=2)
print(net.patches, net.control_points.shape[1], net.report["deviation"]["max_relative"])
' "$module_dir" 2>&1) || fail "the installed Python module: $out"
  read -r py_patches py_n py_deviation <<<"$out"
  [ "$py_patches" -ge 2 ] && [ "$py_n" -eq 5 ] || fail "the installed Python module fitted: $out"
  awk -v d="$py_deviation" 'BEGIN { exit !(d > 0 && d < 0.01) }' || fail "the installed Python module's fit deviates by $py_deviation"
  python_note=", the installed Python module fitted $py_patches patches"
fi
echo "install test: ok (consumer built, moved meshfit view served the installed page on port $port$python_note)"
