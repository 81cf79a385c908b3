#!/usr/bin/env bash
# Runs the README's two set-up commands in a fresh Debian 12 root that has only g++, cmake and git
# (no recommended packages, so not even make), as a new machine would. Needs root and debootstrap.
#   bash scripts/check-fresh-debian.sh [ROOT_DIR]      (default /tmp/gaitopt-fresh-root)
# The root is made once with debootstrap and reused; each run clones this repository's HEAD into it
# afresh. The log of each command is left in ROOT_DIR/root/*.log.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
root=${1:-/tmp/gaitopt-fresh-root}
if [ ! -x "$root/usr/bin/cmake" ]; then
  command -v debootstrap > /dev/null || { echo "check-fresh-debian: needs debootstrap (apt-get install debootstrap)" >&2; exit 2; }
  debootstrap --variant=minbase --include=g++,cmake,git bookworm "$root"
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"
mountpoint -q "$root/proc" || mount -t proc proc "$root/proc"
trap 'umount "$root/proc" 2> /dev/null || true' EXIT
rm -rf "$root/root/gaitopt"
git clone -q "$repo" "$root/root/gaitopt"
for command in "scripts/run.sh" "scripts/test.sh"; do
  log="$root/root/$(basename "$command" .sh).log"
  echo "check-fresh-debian: bash $command (log: $log)"
  if ! chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin \
       bash -c "cd /root/gaitopt && bash $command" > "$log" 2>&1; then
    tail -n 30 "$log"
    echo "check-fresh-debian: FAILED: bash $command" >&2
    exit 1
  fi
  tail -n 3 "$log"
done
echo "check-fresh-debian: both README commands pass in $root"
