#!/usr/bin/env bash
# Make `import sandglass` work for this machine's python3: install the module built in
# build/release (cmake --install: PREFIX/bin/sandglass and the package in Debian's
# /usr/local/lib/python3.X/dist-packages, which /usr/bin/python3 reads). Where another python3
# comes first on PATH (pyenv, say) and has the same version, a sandglass.pth in its site
# directory points it at the package too (NumPy for arrays is Debian's, for /usr/bin/python3).
# Usage: scripts/install-python.sh [PREFIX]   (default /usr/local; run as root for it)
set -euo pipefail
cd "$(dirname "$0")/.."
prefix="${1:-/usr/local}"
[ -d build/release/python/sandglass ] || { echo "install-python: build/release/python missing: build first" >&2; exit 1; }
cmake --install build/release --prefix "$prefix" >/dev/null
pkg="$(ls -d "$prefix"/lib/python3*/*-packages/sandglass | head -1)"
site="$(dirname "$pkg")"
echo "install-python: sandglass package in $pkg, engine in $prefix/bin/sandglass"
if command -v python3 >/dev/null && ! python3 -c "import sandglass" 2>/dev/null; then
  ver() { "$1" -c 'import sys; print("%d.%d" % sys.version_info[:2])'; }
  if [ "$(ver python3)" = "$(ver /usr/bin/python3)" ]; then
    own="$(python3 -c 'import site; print(site.getsitepackages()[0])')"
    echo "$site/sandglass/.." > "$own/sandglass.pth"
    echo "install-python: $(command -v python3) reads it through $own/sandglass.pth"
  else
    echo "install-python: $(command -v python3) is Python $(ver python3); the module is for" \
         "$(ver /usr/bin/python3): use /usr/bin/python3" >&2
  fi
fi
