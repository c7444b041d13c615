#!/usr/bin/env bash
# Builds the Synergos container image, idempotently, saying what it does:
#
#   deploy/build-image.sh [--build-dir DIR] [--tag NAME] [--refresh-base] [--quiet]
#
# 1. The base image localhost/synergos-base:<key>: `debootstrap --variant=minbase bookworm` with the
#    runtime libraries of the host-built binaries (found with ldd and dpkg) and nginx, then
#    `podman import`. <key> is a hash of that package list, so the base is made once and reused until
#    the list changes (--refresh-base makes it again, e.g. for Debian point-release updates).
# 2. The image (default localhost/synergos:latest) from deploy/Containerfile over that base, with
#    the binaries synergosd, synergos and synergos-controller-sim of DIR/bin (default build/bin;
#    built first when missing), robots/ and deploy/container/. Podman's layer cache makes an
#    unchanged rebuild take seconds.
#
# Podman is run with deploy/podman/containers.conf (runtime runc, no default ulimits) through
# CONTAINERS_CONF unless that variable is already set. Needs root (debootstrap) and the deploy group
# of deploy/install-deps.sh. Timing and the reasons for copying host binaries: docs/deploy.md.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

build_dir=build
tag=localhost/synergos:latest
refresh_base=0
quiet=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --tag) tag=$2; shift 2 ;;
    --refresh-base) refresh_base=1; shift ;;
    --quiet) quiet=1; shift ;;
    -h | --help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "build-image: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
say() { echo "build-image: $*"; }
export CONTAINERS_CONF=${CONTAINERS_CONF:-$root/deploy/podman/containers.conf}

for tool in podman debootstrap dpkg-query ldd; do
  if ! command -v "$tool" >/dev/null; then
    echo "build-image: '$tool' is missing; run: bash deploy/install-deps.sh deploy" >&2
    exit 3
  fi
done

# --- the binaries -----------------------------------------------------------------------------
binaries=(synergosd synergos synergos-controller-sim)
for b in "${binaries[@]}"; do
  if [ ! -x "$build_dir/bin/$b" ]; then
    say "building ${binaries[*]} in $build_dir (not built yet)"
    [ -f "$build_dir/CMakeCache.txt" ] || cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build_dir" -j2 --target "${binaries[@]}"
    break
  fi
done

# --- the base image ---------------------------------------------------------------------------
# Runtime packages: the Debian packages holding the shared libraries the binaries load.
libs=$(for b in "${binaries[@]}"; do ldd "$build_dir/bin/$b"; done | awk '/=> \//{print $3}' | sort -u)
patterns=()
for lib in $libs; do patterns+=("*/$(basename "$(readlink -f "$lib")")"); done
# One dpkg query for all of them ("package[, package]: path" lines); i386 and cross copies ignored.
owners=$(dpkg-query -S "${patterns[@]}" 2>/dev/null | grep -v -- '-i386\|-cross\|lib32\|libx32' || true)
packages=()
# awk reads all its input (the first match printed, no early exit): an exit before printf has
# written everything kills printf with SIGPIPE, which pipefail and set -e turn into exit 141.
for pattern in "${patterns[@]}"; do
  file=${pattern#\*/}
  owner=$(printf '%s\n' "$owners" | awk -v f="/$file" 'index($0, f) && substr($0, length($0) - length(f) + 1) == f && !n++ {print}' |
    cut -d: -f1 | cut -d, -f1)
  if [ -z "$owner" ]; then
    echo "build-image: no Debian package holds $file (a library built by hand cannot go into the image)" >&2
    exit 3
  fi
  packages+=("$owner")
done
packages+=(nginx)  # the gRPC proxy in front of replicas (docs/deploy.md)
mapfile -t packages < <(printf '%s\n' "${packages[@]}" | sort -u)
key=$(printf 'bookworm minbase v1\n%s\n' "${packages[@]}" | sha256sum | cut -c1-16)
base=localhost/synergos-base:$key

if [ "$refresh_base" = 1 ] || ! podman image exists "$base"; then
  say "making the base image $base: debootstrap --variant=minbase bookworm with ${#packages[@]} runtime packages"
  [ "$(id -u)" -eq 0 ] || { echo "build-image: debootstrap needs root" >&2; exit 3; }
  work=$(mktemp -d /var/tmp/synergos-base.XXXXXX)
  trap 'rm -rf "$work"' EXIT
  start=$(date +%s)
  include=$(IFS=,; echo "${packages[*]}")
  if ! debootstrap --variant=minbase --include="$include" bookworm "$work/root" >"$work/debootstrap.log" 2>&1; then
    tail -n 30 "$work/debootstrap.log" >&2
    echo "build-image: debootstrap failed (log above)" >&2
    exit 1
  fi
  # Smaller and reproducible-ish: no package caches, lists or logs in the image.
  rm -rf "$work/root/var/cache/apt/archives/"*.deb "$work/root/var/lib/apt/lists/"* "$work/root/var/log/"* \
    "$work/root/usr/share/doc/"* "$work/root/usr/share/man/"* "$work/root/usr/share/locale/"*
  tar -C "$work/root" -c . | podman import --quiet --message "synergos base: bookworm minbase + runtime packages" \
    --change 'CMD ["/bin/bash"]' - "$base" >/dev/null
  podman tag "$base" localhost/synergos-base:latest
  rm -rf "$work"
  trap - EXIT
  say "base image made in $(( $(date +%s) - start )) s"
else
  say "reusing the base image $base (same package list)"
fi

# --- the image --------------------------------------------------------------------------------
context=$(mktemp -d /var/tmp/synergos-context.XXXXXX)
trap 'rm -rf "$context"' EXIT
mkdir -p "$context/bin" "$context/robots" "$context/container"
for b in "${binaries[@]}"; do
  # Stripped copies; a rebuild with the same code gives the same bytes, so the layer cache holds.
  strip --strip-unneeded -o "$context/bin/$b" "$build_dir/bin/$b" 2>/dev/null || cp "$build_dir/bin/$b" "$context/bin/$b"
done
cp -r robots/madar "$context/robots/madar"
cp deploy/container/* "$context/container/"
cp deploy/Containerfile "$context/Containerfile"
# Equal inputs give equal layers: fixed times, so the layer cache does not depend on when files were copied.
find "$context" -exec touch -h -d '2000-01-01 00:00:00' {} +

say "building $tag from deploy/Containerfile over $base"
start=$(date +%s)
quiet_flag=()
[ "$quiet" = 1 ] && quiet_flag=(--quiet)
podman build "${quiet_flag[@]}" --format docker --network=none --layers --build-arg "BASE=$base" \
  --label "org.opencontainers.image.title=synergos" --tag "$tag" -f "$context/Containerfile" "$context" >"$context/build.log" 2>&1 || {
  cat "$context/build.log" >&2
  echo "build-image: podman build failed" >&2
  exit 1
}
[ "$quiet" = 1 ] || grep -E '^(STEP|COMMIT|-->)' "$context/build.log" | sed 's/^/  /'
# Earlier builds of the image left untagged: removed (only this image's, by its label).
podman image prune -f --filter "label=org.opencontainers.image.title=synergos" >/dev/null 2>&1 || true
say "image $tag ready ($(podman image inspect --format '{{.Size}}' "$tag" | awk '{printf "%.0f MB", $1/1e6}'), built in $(( $(date +%s) - start )) s)"
