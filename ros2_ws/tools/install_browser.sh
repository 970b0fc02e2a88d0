#!/usr/bin/env bash
# Install the headless browser of the gait picker's browser test: Debian's chromium and
# chromium-driver, pinned to the version the test was written against. Called by setup.sh.
# Does nothing when both are on PATH, or with FLEXGAIT_NO_APT=1. Without apt or root (or
# password-less sudo), or when the archive cannot deliver, it says so and exits 0: the browser
# test then skips, naming the reason. If the pinned version is gone from the archive (Debian
# replaces it with each security update), the archive's current one is installed instead.
set -uo pipefail
CHROMIUM_VERSION="${FLEXGAIT_CHROMIUM_VERSION:-156.0.8078.159-1~deb12u1}"
say() { printf '[setup] %s\n' "$*"; }

if command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; then
  exit 0
fi
if [[ "${FLEXGAIT_NO_APT:-0}" == 1 ]]; then
  say "chromium/chromedriver missing and FLEXGAIT_NO_APT=1: the browser test will skip"; exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
  say "chromium/chromedriver missing and no apt-get here: install them yourself for the browser test"; exit 0
fi
if [[ $(id -u) == 0 ]]; then SUDO=(); elif sudo -n true 2>/dev/null; then SUDO=(sudo -n); else
  say "chromium/chromedriver missing; to run the browser test: sudo apt-get install -y chromium chromium-driver"
  exit 0
fi
apt_install() { DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y --no-install-recommends "$@" >/dev/null; }
say "installing chromium and chromium-driver $CHROMIUM_VERSION (Debian packages, for the browser test)"
if apt_install "chromium=$CHROMIUM_VERSION" "chromium-driver=$CHROMIUM_VERSION" \
   || { "${SUDO[@]}" apt-get update -qq >/dev/null && apt_install "chromium=$CHROMIUM_VERSION" "chromium-driver=$CHROMIUM_VERSION"; }; then
  exit 0
fi
say "warning: chromium $CHROMIUM_VERSION is not in the archive: installing its current version"
apt_install chromium chromium-driver || say "warning: could not install chromium: the browser test will skip"
exit 0
