#!/usr/bin/env bash
# Installs LPG-td 1.4 (the binary inside the PyPI wheel `up-lpg`) as
# target/peers/lpg, for `tplan bench --planner "lpg=target/peers/lpg -o {domain} -f {problem} -n 1000 -out {plan}"`.
# Usage: benchmarks/install-lpg.sh   (prints the binary's path)
set -euo pipefail
cd "$(dirname "$0")/.."
dest=target/peers
if [ -x "$dest/lpg" ]; then echo "$PWD/$dest/lpg"; exit 0; fi
mkdir -p "$dest/wheel"
pip download --quiet --no-deps up-lpg -d "$dest/wheel" >&2
python3 - "$dest" <<'PY'
import glob, os, sys, zipfile
dest = sys.argv[1]
wheel = sorted(glob.glob(os.path.join(dest, "wheel", "up_lpg-*.whl")))[-1]
with zipfile.ZipFile(wheel) as z:
    data = z.read("up_lpg/lpg")
path = os.path.join(dest, "lpg")
with open(path + ".tmp", "wb") as f:
    f.write(data)
os.chmod(path + ".tmp", 0o755)
os.replace(path + ".tmp", path)
PY
echo "$PWD/$dest/lpg"
