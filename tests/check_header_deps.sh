#!/usr/bin/env bash
# Public headers speak Eigen and our own types: engine headers stay in each module's src/,
# and a module includes only the modules it may depend on (ARCHITECTURE.md).
set -u
cd "$(dirname "$0")/.."
declare -A allowed=(
  [core]="ge/core/"
  [collision]="ge/core/|ge/collision/"
  [grasp]="ge/core/|ge/collision/|ge/grasp/"
  [metrics]="ge/core/|ge/metrics/"
  [store]="ge/core/|ge/store/"
  [sim]="ge/core/|ge/sim/"
  [planning]="ge/core/|ge/collision/|ge/planning/"
  [scene_capture]="ge/core/|ge/collision/|ge/scene_capture/"
  [pipeline]="ge/core/|ge/collision/|ge/grasp/|ge/metrics/|ge/planning/|ge/sim/|ge/store/|ge/pipeline/"
)
status=0
for module in "${!allowed[@]}"; do
  [ -d "$module/include" ] || continue
  while IFS= read -r line; do
    file=${line%%:*}
    include=$(sed -E 's/.*#include [<"]([^>"]+)[>"].*/\1/' <<<"$line")
    case "$include" in
      fcl/*|bullet/*|bt*.h|Bullet*|hacd*|ompl/*|pcl/*|opencv2/*|octomap/*|sqlite3.h|libqhull*|yaml-cpp/*|assimp/*|nanoflann.hpp)
        echo "$file: engine header $include in a public header"; status=1 ;;
      ge/*)
        grep -qE "^(${allowed[$module]})" <<<"$include" ||
          { echo "$file: $module may not include $include"; status=1; } ;;
    esac
  done < <(grep -rn '#include' "$module/include")
done
[ $status -eq 0 ] && echo "header dependencies: ok"
exit $status
