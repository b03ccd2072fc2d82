#!/bin/sh
# Packages the Blender add-on as dist/deformseg-blender-addon.zip (or into the folder given),
# installable from Blender's Preferences > Add-ons > Install from Disk, enabled as
# `deformseg_addon`. The add-on needs the deformseg Python package in Blender's Python:
#   "<blender>/<version>/python/bin/python3.11" -m pip install ./python
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/dist}
mkdir -p "$out"
python3 - "$root/integrations/blender" "$out/deformseg-blender-addon.zip" <<'PY'
import pathlib, sys, zipfile
source, target = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as archive:
    for path in sorted((source / "deformseg_addon").rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            archive.write(path, path.relative_to(source))
print(target)
PY
