#!/usr/bin/env bash
# Runs the README's two commands as a new user would: each on its own minimal Debian 12 root
# (debootstrap --variant=minbase from the Debian mirror this machine's apt sources name, with git
# and ca-certificates added, nothing else), the repository cloned into it, as root in a chroot.
# Reports each command's exit status and wall time; exits 1 when either command failed.
#
# Usage (as root): scripts/check-fresh-debian.sh [REPOSITORY]   (default: this checkout's HEAD)
#   WORK=/var/tmp/kirchhoff-fresh   where the roots are made (about 6 GB each once built)
#   ONLY=main|tests                 run one of the two commands only
#   KEEP=1                          keep the roots afterwards (for a look inside)
# The commands are read from the README: the first ```sh block is the main job, the second the
# test command, exactly as a user copies them.
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir=$PWD
repository=${1:-$source_dir}
work=${WORK:-/var/tmp/kirchhoff-fresh}
only=${ONLY:-}
[ "$(id -u)" -eq 0 ] || { echo "check-fresh-debian: run as root (debootstrap, chroot)" >&2; exit 2; }
command -v debootstrap >/dev/null || { apt-get update -qq; apt-get install -y -qq debootstrap; }

# The mirror of this machine's apt sources (deb822 .sources or one-line sources.list).
mirror=$(grep -hsE '^(URIs:|deb )' /etc/apt/sources.list.d/debian.sources /etc/apt/sources.list \
           | grep -v security | sed -E 's/^URIs: *//; s/^deb (\[[^]]*\] )?//' | awk '{print $1}' | head -n 1 || true)
mirror=${mirror:-http://deb.debian.org/debian}

readme_command() {  # readme_command N: the N-th ```sh block of the README (one command line)
  awk -v want="$1" '/^```sh$/ {n++; inside = (n == want); next} /^```/ {inside = 0} inside' \
    "$source_dir/README.md"
}

pristine=$work/pristine
mkdir -p "$work"
if [ ! -x "$pristine/usr/bin/git" ]; then
  rm -rf "$pristine"
  started=$(date +%s)
  echo "== debootstrap bookworm minbase from $mirror"
  debootstrap --variant=minbase --include=git,ca-certificates bookworm "$pristine" "$mirror" \
    > "$work/debootstrap.log" 2>&1 || { tail -n 30 "$work/debootstrap.log"; exit 1; }
  echo "-- root made in $(( $(date +%s) - started )) s"
fi

mounted=()
unmount_all() {
  local i
  for (( i=${#mounted[@]}-1; i>=0; i-- )); do umount -l "${mounted[$i]}" 2>/dev/null || true; done
  mounted=()
}
trap unmount_all EXIT

run_in_fresh_root() {  # run_in_fresh_root NAME COMMAND: prints "NAME: exit S after T s"
  local name=$1 command=$2 root=$work/$1 status started seconds
  rm -rf "$root"
  cp -a "$pristine" "$root"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  for fs in proc sys dev dev/pts; do
    mount --bind "/$fs" "$root/$fs"
    mounted+=("$root/$fs")
  done
  git clone --quiet --no-local "$repository" "$root/root/kirchhoff"
  echo "== $name on a fresh root ($(git -C "$root/root/kirchhoff" log --oneline -1)): $command"
  started=$(date +%s)
  set +e
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    LANG=C.UTF-8 /bin/bash -c "cd /root/kirchhoff && $command" > "$work/$name.log" 2>&1
  status=$?
  set -e
  seconds=$(( $(date +%s) - started ))
  [ "$status" -eq 0 ] || tail -n 40 "$work/$name.log"
  unmount_all
  [ -n "${KEEP:-}" ] || rm -rf "$root"
  echo "$name: exit $status after $seconds s (log: $work/$name.log)"
  return "$status"
}

failed=0
if [ -z "$only" ] || [ "$only" = main ]; then
  run_in_fresh_root main "$(readme_command 1)" || failed=1
fi
if [ -z "$only" ] || [ "$only" = tests ]; then
  run_in_fresh_root tests "$(readme_command 2)" || failed=1
fi
exit "$failed"
