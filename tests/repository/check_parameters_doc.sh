#!/bin/bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# doc/parameters.md is what the binary prints with --print-parameters=markdown (regenerate it
# with scripts/make_parameter_doc.sh), and the manual of --print-parameters is itself a case
# file the binary accepts.
# Usage: check_parameters_doc.sh BINARY SOURCE_DIRECTORY
set -u
binary=$1
source_dir=$2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 2
"$binary" --print-parameters=markdown > parameters.md || { echo "FAILED: --print-parameters=markdown"; exit 1; }
if ! diff -u "$source_dir/doc/parameters.md" parameters.md > diff.txt; then
  echo "FAILED: doc/parameters.md differs from --print-parameters=markdown (run scripts/make_parameter_doc.sh):"
  head -40 diff.txt
  exit 1
fi
echo "doc/parameters.md is up to date"
"$binary" --print-parameters > all.prm || { echo "FAILED: --print-parameters"; exit 1; }
grep -q "# Allowed: one of: newtonian, oldroyd b, fene-p, fene-cr, linear ptt," all.prm ||
  { echo "FAILED: --print-parameters does not list the constitutive models"; exit 1; }
if ! "$binary" all.prm --set "Time/Maximum steps=2" --set "Output/Directory=run" --set "Output/Test mode=true" > run.log 2>&1; then
  echo "FAILED: the printed manual is not a case file that runs:"
  tail -20 run.log
  exit 1
fi
echo "--print-parameters lists the allowed values and is a case file that runs"
