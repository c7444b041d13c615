#!/usr/bin/env bash
# Installs the Debian 12 packages Synergos needs, by group, idempotently and non-interactively.
#
#   deploy/install-deps.sh [build] [test] [deploy]     (no argument: build and test)
#
# Only packages that are missing are installed; `apt-get update` runs only when something is missing.
set -euo pipefail

build_pkgs=(
  build-essential cmake ninja-build pkg-config ccache git
  libeigen3-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libfcl-dev liboctomap-dev libccd-dev
  liburdfdom-dev liburdfdom-headers-dev
  libspdlog-dev libfmt-dev libssl-dev
  libnlopt-cxx-dev
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libcli11-dev nlohmann-json3-dev libtinyxml2-dev libassimp-dev libyaml-dev
)
test_pkgs=(
  libgtest-dev libgmock-dev libbenchmark-dev
  liburdfdom-tools ompl-demos
  python3-grpcio python3-numpy python3-matplotlib python3-yaml
  openssl
)
deploy_pkgs=(
  podman buildah runc catatonit debootstrap nginx openssl
)

groups=("$@")
[ ${#groups[@]} -eq 0 ] && groups=(build test)

wanted=()
for g in "${groups[@]}"; do
  case "$g" in
    build) wanted+=("${build_pkgs[@]}") ;;
    test) wanted+=("${build_pkgs[@]}" "${test_pkgs[@]}") ;;
    deploy) wanted+=("${deploy_pkgs[@]}") ;;
    *) echo "install-deps: unknown group '$g' (expected build, test or deploy)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# de-duplicate
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages of groups (${groups[*]}) are installed"
  exit 0
fi
mapfile -t missing < <(printf '%s\n' "${missing[@]}" | sort -u)
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
