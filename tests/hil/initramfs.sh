#!/usr/bin/env bash
# Builds the guest's initramfs: static busybox, the CAN modules, iproute2's ip, can-utils, the
# binaries under test with every library ldd lists, and the scenario files.
#   initramfs.sh OUT.gz KERNEL_DIR INIT_SCRIPT BIN... -- DATA_FILE...
# Binaries go to /bin, data files to /data.
set -euo pipefail
out=$1 kdir=$2 init=$3
shift 3
bins=() data=()
while [[ $# -gt 0 && "$1" != "--" ]]; do bins+=("$1"); shift; done
[[ $# -gt 0 ]] && shift
data=("$@")

root=$(mktemp -d "${TMPDIR:-/tmp}/edrf-initramfs.XXXXXX")
trap 'rm -rf "$root"' EXIT
mkdir -p "$root"/{bin,sbin,dev,proc,sys,tmp,data,lib/modules}

busybox=$(command -v busybox)
# A dynamically linked busybox would need its libraries too; Debian's busybox-static is not.
if ldd "$busybox" >/dev/null 2>&1; then
    echo "initramfs.sh: $busybox is not static (install busybox-static)" >&2; exit 1
fi
cp "$busybox" "$root/bin/busybox"
for applet in sh ash mount insmod sleep cat poweroff echo kill mkdir ls grep gzip base64 \
              sed awk wc date cp mv rm head tail tr seq printf test usleep dmesg sync ps; do
    ln -s busybox "$root/bin/$applet"
done

add_with_libs() {
    local src=$1 dst=$2
    cp "$src" "$root$dst"
    # `ldd` prints "name => /path (addr)" or "/path (addr)" for the loader.
    { ldd "$src" 2>/dev/null || true; } | awk '{for (i = 1; i <= NF; i++) if ($i ~ /^\//) print $i}' |
        while read -r lib; do
            mkdir -p "$root$(dirname "$lib")"
            [[ -e "$root$lib" ]] || cp -L "$lib" "$root$lib"
        done
}

for tool in ip candump canplayer cansend; do
    path=$(command -v "$tool") || { echo "initramfs.sh: $tool not installed" >&2; exit 1; }
    add_with_libs "$path" "/bin/$tool"
done
for b in "${bins[@]}"; do add_with_libs "$b" "/bin/$(basename "$b")"; done
for m in can-dev can can-raw vcan; do cp "$kdir/modules/$m.ko" "$root/lib/modules/"; done
for d in "${data[@]}"; do cp "$d" "$root/data/"; done
cp "$init" "$root/init"
chmod +x "$root/init"

( cd "$root" && find . | cpio -o -H newc --quiet | gzip -1 ) > "$out"
