#!/usr/bin/env bash
# Builds the HIL guest's initramfs: busybox (static), the kernel modules of
# CAN, vcan, 9p over virtio and overlayfs, with the dependencies they declare,
# and hil/guest/init.sh as /init.  Prints the path of the .cpio.gz.
#
#   hil/guest/build_initramfs.sh KERNEL_ROOT OUT_DIR
#
# KERNEL_ROOT is what fetch_kernel.sh unpacked.  The image is named after the
# kernel and a hash of its inputs, so that it is rebuilt only when one changes.
# Neither kmod nor cpio is needed: busybox does depmod and cpio.
set -euo pipefail
kroot=${1:?usage: build_initramfs.sh KERNEL_ROOT OUT_DIR}
out=${2:?usage: build_initramfs.sh KERNEL_ROOT OUT_DIR}
here=$(cd "$(dirname "$0")" && pwd)
busybox=${WTIM_HIL_BUSYBOX:-/bin/busybox}

# What the guest loads; the rest of the list follows from their depends=.
readonly ROOT_MODULES=(vcan vxcan can-raw can-bcm can-gw can-isotp virtio_pci 9pnet_virtio 9p overlay)

[[ -x "$busybox" ]] || { echo "build_initramfs: no $busybox (apt-get install busybox-static)" >&2; exit 1; }
# A dynamic busybox would need the host's libc inside the initramfs; ldd
# succeeds only on a dynamic executable.
if ldd "$busybox" >/dev/null 2>&1; then
  echo "build_initramfs: $busybox is not static (apt-get install busybox-static)" >&2
  exit 1
fi
kver=$(ls "$kroot/lib/modules" | head -n 1)
[[ -n "$kver" && -d "$kroot/lib/modules/$kver/kernel" ]] || { echo "build_initramfs: no modules under $kroot/lib/modules" >&2; exit 1; }

hash=$(cat "$here/init.sh" "$0" "$busybox" | sha256sum | cut -c1-12)
image="$out/initrd-$kver-$hash.cpio.gz"
if [[ -f "$image" ]]; then
  echo "$image"
  exit 0
fi
mkdir -p "$out"

# Module name -> file; names use '-' and '_' interchangeably.
declare -A file_of=()
while IFS= read -r f; do
  name=$(basename "$f" .ko)
  file_of[${name//-/_}]=$f
done < <(cd "$kroot/lib/modules/$kver" && find kernel -name '*.ko')

declare -A wanted=()
add_module() {
  local key=${1//-/_}
  [[ -n "${wanted[$key]:-}" ]] && return
  local f=${file_of[$key]:-}
  [[ -n "$f" ]] || { echo "build_initramfs: module $1 is not in $kver" >&2; exit 1; }
  wanted[$key]=$f
  local deps
  deps=$(tr '\0' '\n' <"$kroot/lib/modules/$kver/$f" | sed -n 's/^depends=//p' | head -n 1)
  local d
  for d in ${deps//,/ }; do add_module "$d"; done
}
for m in "${ROOT_MODULES[@]}"; do add_module "$m"; done

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage"/{bin,dev,proc,sys,tmp,host,results,newroot,lib/modules/"$kver"}
cp "$busybox" "$stage/bin/busybox"
install -m 0755 "$here/init.sh" "$stage/init"
for f in "${wanted[@]}"; do
  mkdir -p "$stage/lib/modules/$kver/$(dirname "$f")"
  cp "$kroot/lib/modules/$kver/$f" "$stage/lib/modules/$kver/$f"
done
"$busybox" depmod -b "$stage" "$kver"
echo "build_initramfs: ${#wanted[@]} modules for $kver: ${!wanted[*]}" >&2

tmp_image=$(mktemp "$out/.initrd.XXXXXX")
(cd "$stage" && find . | "$busybox" cpio -o -H newc 2>/dev/null | gzip -1 >"$tmp_image")
mv "$tmp_image" "$image"
echo "$image"
