#!/bin/bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Writes doc/parameters.md, the manual of every case-file entry, from the binary's own
# declarations (veisph --print-parameters=markdown). Run it after changing an entry, its default,
# its pattern or its documentation; the test repository/parameters_doc fails until it is run.
# Usage: bash scripts/make_parameter_doc.sh [BINARY]      (default: build/veisph)
set -euo pipefail
cd "$(dirname "$0")/.."
binary="${1:-build/veisph}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
"$binary" --print-parameters=markdown > doc/parameters.md.tmp
mv doc/parameters.md.tmp doc/parameters.md
echo "wrote doc/parameters.md"
