#!/usr/bin/env bash
# Installs, only when missing, what magsheet needs: Debian's SUNDIALS, HDF5, pkg-config,
# libclang (bindgen), fonts for plots, and a Python venv with the validation requirements.
set -euo pipefail
cd "$(dirname "$0")/.."
need=()
for p in libsundials-dev libhdf5-dev pkg-config libclang-dev fonts-dejavu-core; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
python3 -c "import venv, ensurepip" 2>/dev/null || need+=(python3-venv)
if [ ${#need[@]} -gt 0 ]; then
  echo "setup: installing ${need[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${need[@]}" >/dev/null
fi
if [ -f validation/requirements.txt ]; then
  venv=validation/.venv
  stamp="$venv/.requirements.sha"
  want=$(sha256sum validation/requirements.txt | cut -d' ' -f1)
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
    echo "setup: creating $venv" >&2
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q --upgrade pip
    "$venv/bin/pip" install -q -r validation/requirements.txt
    echo "$want" > "$stamp"
  fi
fi
