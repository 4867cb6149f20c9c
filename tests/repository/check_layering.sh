#!/bin/bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# The parts of the source depend on each other in one direction: a part includes headers of the
# parts before it in ORDER only (doc/design.md, "Map of the source"), so that the subsystems stay
# separable. Usage: check_layering.sh SOURCE_DIRECTORY
set -u
cd "$1" || exit 2
order="core boundary particles io sph pressure rheology thermal simulation"
status=0
rank_of() { # PART -> position in the order (empty if not a part)
  local i=0
  for p in $order; do
    [ "$p" = "$1" ] && echo $i && return
    i=$((i + 1))
  done
}
for part in $order; do
  mine=$(rank_of "$part")
  for file in $(find include/veisph/"$part" source/"$part" -type f \( -name '*.h' -o -name '*.cc' \) | sort); do
    for used in $(grep -oE '#include <veisph/[a-z_]+/' "$file" | sed 's|#include <veisph/||; s|/$||' | sort -u); do
      theirs=$(rank_of "$used")
      if [ -z "$theirs" ]; then
        echo "FAILED: $file includes <veisph/$used/...>, which is not a part ($order)"
        status=1
      elif [ "$theirs" -gt "$mine" ]; then
        echo "FAILED: $file ($part) includes <veisph/$used/...>, a part after it in: $order"
        status=1
      fi
    done
  done
done
[ $status -eq 0 ] && echo "every part includes only the parts before it: $order"
exit $status
