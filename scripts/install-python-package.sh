#!/usr/bin/env bash
# Installs the Python package `warmstart` from a build directory (default build/) where Debian's
# python3 finds it (/usr/local/lib/python3.X/dist-packages; needs root), then checks that
# `import warmstart` works from another directory and gives the CLI's version. Without root it
# says the one line that makes the build tree's package importable instead.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
cmake --build "$build_dir" -j"$(nproc)" --target warmstart warmstart_python
if [ "$(id -u)" -ne 0 ]; then
  echo "install-python-package: not root; use the build tree's package:" \
       "export PYTHONPATH=$PWD/$build_dir/python" >&2
  exit 0
fi
cmake --install "$build_dir" --component python >/dev/null
version=$(cd / && /usr/bin/python3 -c "import warmstart; print(warmstart.__version__)")
cli_version=$("$build_dir/apps/warmstart" --version)
if [ "warmstart $version" != "$cli_version" ]; then
  echo "install-python-package: the installed package is $version, the CLI $cli_version" >&2
  exit 1
fi
echo "install-python-package: python3 -c 'import warmstart' works from any directory ($version)"
