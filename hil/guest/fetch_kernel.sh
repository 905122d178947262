#!/usr/bin/env bash
# Fetches Debian's generic amd64 kernel package into a cache and unpacks it
# there; installs nothing into /boot.  Prints the unpacked root on stdout.
#
#   hil/guest/fetch_kernel.sh CACHE_DIR
#
# The package is the one linux-image-amd64 currently depends on (apt-cache),
# or WTIM_HIL_KERNEL_PACKAGE (e.g. linux-image-6.1.0-58-amd64).  The generic
# flavour is required: linux-image-cloud-amd64 is built without CAN.
# A package already unpacked in the cache is reused; without apt's lists
# the newest unpacked kernel in the cache is, and with neither (a fresh
# machine, as root) `apt-get update` runs once.
set -euo pipefail
cache=${1:?usage: fetch_kernel.sh CACHE_DIR}
mkdir -p "$cache"

newest_cached() {
  local d
  d=$(ls -d "$cache"/linux-image-*-amd64 2>/dev/null | sort -V | tail -n 1)
  [[ -n "$d" && -f "$d/.unpacked" ]] && echo "$d"
}

choose_package() {
  if [[ -n "${WTIM_HIL_KERNEL_PACKAGE:-}" ]]; then
    echo "$WTIM_HIL_KERNEL_PACKAGE"
    return
  fi
  apt-cache depends linux-image-amd64 2>/dev/null |
    awk '$1 == "Depends:" && $2 ~ /^linux-image-[0-9.]+-[0-9]+-amd64$/ { print $2; exit }'
}

pkg=$(choose_package)
if [[ -z "$pkg" && -z "$(newest_cached)" && "$(id -u)" == 0 ]]; then
  # A fresh machine may have no package lists yet (apt-cache needs them).
  echo "fetch_kernel: apt-cache knows no linux-image-amd64; apt-get update" >&2
  apt-get update -qq >&2 || true
  pkg=$(choose_package)
fi
if [[ -z "$pkg" ]]; then
  if dir=$(newest_cached); then
    echo "fetch_kernel: apt-cache names no linux-image-amd64 kernel; reusing $dir" >&2
    echo "$dir"
    exit 0
  fi
  echo "fetch_kernel: apt-cache knows no linux-image-amd64 (run apt-get update), and $cache has no kernel" >&2
  exit 1
fi
case "$pkg" in
  *-cloud-amd64 | *-rt-amd64) echo "fetch_kernel: $pkg is not the generic flavour (cloud has no CAN)" >&2; exit 1 ;;
esac

dir="$cache/$pkg"
if [[ -f "$dir/.unpacked" ]]; then
  echo "$dir"
  exit 0
fi

# One fetch at a time per cache: ctest may start several HIL tests at once.
exec 9>"$cache/.fetch.lock"
flock 9
if [[ ! -f "$dir/.unpacked" ]]; then
  work=$(mktemp -d "$cache/.fetch.XXXXXX")
  trap 'rm -rf "$work"' EXIT
  echo "fetch_kernel: apt-get download $pkg into $cache" >&2
  # apt's _apt user cannot write a root-owned cache; the download is then
  # done as root, which apt warns about on stderr.  The warning is expected.
  (cd "$work" && apt-get download -q "$pkg" 2>&1 | grep -v 'unsandboxed' >&2) || true
  deb=$(ls "$work"/"$pkg"_*.deb 2>/dev/null | head -n 1)
  [[ -n "$deb" ]] || { echo "fetch_kernel: apt-get download $pkg fetched nothing" >&2; exit 1; }
  dpkg-deb -x "$deb" "$work/root"
  ls "$work"/root/boot/vmlinuz-* >/dev/null
  rm -rf "$dir"
  mkdir -p "$dir"
  mv "$work/root"/* "$dir"/
  # the .deb itself is not kept: the unpacked tree is the cache
  touch "$dir/.unpacked"
  # Older kernels (Debian moved on) are 470 MB each: keep only this one.
  for old in "$cache"/linux-image-*-amd64; do
    if [[ "$old" != "$dir" && -d "$old" ]]; then
      rm -rf "$old"
      echo "fetch_kernel: removed the older $old" >&2
    fi
  done
fi
echo "$dir"
