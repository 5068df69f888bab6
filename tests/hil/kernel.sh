#!/usr/bin/env bash
# Fetches the Debian kernel (vmlinuz + the four CAN modules) into $1 without installing it, and
# prints the directory holding `vmlinuz` and `modules/`. Cached: a second call downloads nothing.
# The kernel package is fetched at test time so no binary is ever committed.
set -euo pipefail
cache=$1
mkdir -p "$cache"

pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
if [[ -z "$pkg" ]]; then
    # A fresh machine has no package lists yet.
    apt-get update -qq >&2
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
fi
[[ -n "$pkg" ]] || { echo "kernel.sh: no versioned linux-image package behind linux-image-amd64" >&2; exit 1; }

out="$cache/$pkg"
if [[ -f "$out/vmlinuz" && -f "$out/modules/vcan.ko" ]]; then
    echo "$out"
    exit 0
fi

rm -rf "$out.tmp"
mkdir -p "$out.tmp"
( cd "$out.tmp" && apt-get download "$pkg" >&2 )
deb=$(ls "$out.tmp"/*.deb)
dpkg-deb -x "$deb" "$out.tmp/root"
mkdir -p "$out.tmp/modules"
cp "$out.tmp"/root/boot/vmlinuz-* "$out.tmp/vmlinuz"
kmod=$(echo "$out.tmp"/root/lib/modules/*/kernel)
for m in drivers/net/can/dev/can-dev.ko net/can/can.ko net/can/can-raw.ko drivers/net/can/vcan.ko; do
    src="$kmod/$m"
    # Some kernels ship modules compressed; busybox insmod needs them plain.
    if [[ -f "$src" ]]; then cp "$src" "$out.tmp/modules/"
    elif [[ -f "$src.xz" ]]; then xz -dc "$src.xz" > "$out.tmp/modules/$(basename "$m")"
    elif [[ -f "$src.zst" ]]; then zstd -dqc "$src.zst" > "$out.tmp/modules/$(basename "$m")"
    else echo "kernel.sh: $m missing from $pkg" >&2; exit 1
    fi
done
rm -rf "$out.tmp/root" "$deb"
rm -rf "$out"
mv "$out.tmp" "$out"
echo "$out"
