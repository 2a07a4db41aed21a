#!/usr/bin/env bash
# scripts/deps.sh - install the Debian packages the project needs, only those that are missing.
#
#   scripts/deps.sh          install what is missing (needs root or sudo; runs apt-get update once)
#   scripts/deps.sh --check  exit 1 and list what is missing, install nothing
#
# The list is the project's one source of truth for system dependencies; .ci/run and the
# Makefile both call this script.
set -euo pipefail

PACKAGES=(
  build-essential pkg-config            # host C/C++ toolchain
  libeigen3-dev                         # reference linear algebra in tests and benchmarks
  libode-dev                            # host simulator physics
  liblcm-dev liblcm-bin                 # LCM transport, lcm-gen, lcm-logger
  libsodium-dev                         # HMAC-SHA256 of the safety inputs (lcmtypes/hrc_auth.c)
  libfcl-dev libccd-dev                 # hostsim's ground truth (FCL on libccd); make bench compares against FCL
  libcmocka-dev                         # unit-test framework
  liburdfdom-dev                        # URDF parsing (hostsim, URDF test)
  libcjson-dev                          # JSON for fwcli and scenario files (not a hand parser)
  gcc-arm-none-eabi libnewlib-arm-none-eabi  # Cortex-M cross toolchain and its C library
  python3 python3-venv                  # Python tools (venv + pinned PyPI requirements)
  cppcheck                              # make lint
  qemu-system-arm                       # golden vectors on an emulated Cortex-M7 (MPS2-AN500)
  valgrind                              # make bench: instruction counts per tick (callgrind)
  chromium                              # headless browser: tools/viz screenshots, the scene.html test
  clang libclang-rt-14-dev              # make fuzz / make test: libFuzzer harnesses (-fsanitize=fuzzer)
  spin                                  # make verify: model checking of the supervisor (assurance/spin)
  frama-c-base                          # make verify: EVA runtime-error analysis (assurance/eva)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

if [[ "${1:-}" == "--check" ]]; then
  echo "missing Debian packages: ${missing[*]}" >&2
  exit 1
fi

echo "deps: installing ${missing[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "deps: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
