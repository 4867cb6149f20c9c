#!/bin/bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# The repository stands alone: no tracked file refers to material outside it (a folder beside
# the repository, a method description the repository does not hold), to an absolute path of a
# particular machine (a home, work or mount directory), or to the numbered rounds of work that
# made it (history lives in git). The patterns are assembled from pieces below, so that this
# file does not match them itself.
# Usage: check_standalone.sh SOURCE_DIRECTORY
set -u
cd "$1" || exit 2
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  files=$(git ls-files)
else
  files=$(find . -type f -not -path './build*' -not -path './.git/*' | sed 's|^\./||')
fi
status=0
check() { # DESCRIPTION REGEX
  local hits
  hits=$(echo "$files" | tr '\n' '\0' | xargs -0 grep -H -I -n -E -e "$2" 2> /dev/null)
  if [ -n "$hits" ]; then
    echo "FAILED: $1:"
    echo "$hits" | head -20
    status=1
  else
    echo "$1: none"
  fi
}
sibling='\.\./'"sha""red"
check "references to a sibling folder" "$sibling"
method='meth''od\.md'
if ! echo "$files" | grep -q -E "(^|/)$method\$"; then
  check "references to a method description the repository does not hold" "$method"
fi
paths='(^|[^A-Za-z0-9_.~-])/(wo''rk|ro''ot|ho''me|Us''ers|mn''t)/'
check "absolute machine paths" "$paths"
rounds='[Ss]''ess''ion[ _-]?[0-9]'
check "work-round history" "$rounds"
exit $status
