#!/bin/bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# The repository stands alone: no tracked file refers to material outside it (a sibling
# "../shared" folder, a "method.md" the repository does not hold), to an absolute path of a
# particular machine (/work/, /root/, /home/, /Users/, /mnt/), or to the work sessions that made
# it ("session 7", "session9": history lives in git).
# Usage: check_standalone.sh SOURCE_DIRECTORY
set -u
cd "$1" || exit 2
self=tests/repository/check_standalone.sh
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  files=$(git ls-files)
else
  files=$(find . -type f -not -path './build*' -not -path './.git/*' | sed 's|^\./||')
fi
status=0
check() { # DESCRIPTION REGEX
  local hits
  hits=$(echo "$files" | grep -v -x -e "$self" | tr '\n' '\0' | xargs -0 grep -H -I -n -E -e "$2" 2> /dev/null)
  if [ -n "$hits" ]; then
    echo "FAILED: $1:"
    echo "$hits" | head -20
    status=1
  else
    echo "$1: none"
  fi
}
check "references to ../shared" '\.\./shared'
if ! echo "$files" | grep -q -E '(^|/)method\.md$'; then
  check "references to method.md (not in the repository)" 'method\.md'
fi
check "absolute machine paths" '(^|[^A-Za-z0-9_.~-])/(work|root|home|Users|mnt)/'
check "work-session history" '[Ss]ession[ _-]?[0-9]'
exit $status
