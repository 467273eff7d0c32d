#!/usr/bin/env bash
# Fails if any file under strategies/ includes Simbody or contact/ headers:
# a controller sees only what a real controller sees (design.md sec. 2).
set -u
root=${1:-.}
bad=$(grep -rnE '#\s*include\s*[<"](Simbody|SimTK|simbody/|simmath|SimTKcommon|contact/|model/simbody_plant)' \
      "$root/strategies" 2>/dev/null)
if [ -n "$bad" ]; then
  echo "strategies/ must not include Simbody or contact/ headers:" >&2
  echo "$bad" >&2
  exit 1
fi
n=$(find "$root/strategies" -type f \( -name '*.h' -o -name '*.cpp' \) | wc -l)
echo "layering: $n files under strategies/ checked, none includes Simbody or contact/"
