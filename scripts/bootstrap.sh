#!/usr/bin/env bash
# Installs everything fixel needs: Debian packages (apt-get when root, otherwise prints
# the exact sudo line and stops) and the Python venv .venv/ with the host tools.
# Idempotent: a stamp keyed on the inputs makes a second run cost nothing.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
venv=.venv
stamp="$venv/.fixel-bootstrap"
key=$(cat scripts/bootstrap.sh scripts/apt-packages.txt host_tools/pyproject.toml | sha256sum | cut -c1-16)

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$key" ] && [ "${1:-}" != "--force" ]; then
  exit 0
fi
# A tree whose .venv links to another tree's (the docs test's scratch copy) must not rebuild
# it from here: the venv's editable install would then point into this tree.
if [ -L "$venv" ]; then
  echo "error: bootstrap: $venv links to $(readlink -f "$venv"): run scripts/bootstrap.sh in the tree it belongs to" >&2
  exit 1
fi

mapfile -t pkgs < <(grep -vE '^\s*(#|$)' scripts/apt-packages.txt)
missing=()
for p in "${pkgs[@]}"; do
  st=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$st" = "install ok installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    echo "bootstrap: installing Debian packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null
  else
    echo "bootstrap: missing Debian packages. Run this, then try again:" >&2
    echo "  sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
fi

if [ ! -x "$venv/bin/python" ]; then
  echo "bootstrap: creating Python venv $venv"
  python3 -m venv "$venv"
fi
echo "bootstrap: installing host tools into $venv"
"$venv/bin/python" -m pip install -q --upgrade pip >/dev/null 2>&1 || true
"$venv/bin/python" -m pip install -q -e "host_tools[test]"
echo "$key" > "$stamp"
echo "bootstrap: done ($venv/bin/fixel --help)"
