#!/usr/bin/env bash
# The programs that run the FMUs' Windows and aarch64 Linux binaries on this x86_64 Linux
# machine, for tests/fmus/platform_runs.rs: Debian's wine (64-bit, and 32-bit from the i386
# architecture), qemu-user and the aarch64 glibc qemu loads programs with. Installs what is
# missing, as root with apt-get; where it cannot, it fails and prints the command that does.
# Never a silent skip: the test command always runs every platform it can.
set -euo pipefail

install="dpkg --add-architecture i386 && apt-get update && apt-get install -y wine wine64 wine32:i386 qemu-user-static libc6-arm64-cross"

have() {
  command -v wine >/dev/null && command -v qemu-aarch64-static >/dev/null &&
    [[ -e /usr/lib/wine/wine ]] && [[ -e /usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1 ]]
}

if have; then
  echo "platform runners: $(wine --version), $(qemu-aarch64-static --version | head -1)"
  exit 0
fi
if [[ $(id -u) -ne 0 ]] || ! command -v apt-get >/dev/null; then
  echo "platform runners are missing and this is not root with apt-get: run, as root," >&2
  echo "    $install" >&2
  exit 1
fi
echo "platform runners are missing: installing them with apt-get"
if ! { dpkg --add-architecture i386 && apt-get update -qq >/dev/null &&
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wine wine64 wine32:i386 \
    qemu-user-static libc6-arm64-cross >/dev/null; } || ! have; then
  echo "apt-get could not install the platform runners; the command is" >&2
  echo "    $install" >&2
  exit 1
fi
echo "platform runners: $(wine --version), $(qemu-aarch64-static --version | head -1)"
