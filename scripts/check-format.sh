#!/usr/bin/env bash
# Checks that every tracked C++ source (*.cpp, *.h) is formatted as
# .clang-format says: clang-format --dry-run --Werror, which names each file
# and line that differs. Fix with `clang-format -i FILE`.
#
# Exits 77 (CTest's "skipped") when clang-format or git is missing, except
# where COTRANSPORT_REQUIRE_ALL_TESTS is set (as .ci/run sets it): then 1.
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/skip-test.sh

command -v clang-format >/dev/null 2>&1 || skip "no clang-format installed (Debian package clang-format)"
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || skip "not a git checkout: no list of tracked files"

git ls-files -z -- '*.cpp' '*.h' | xargs -0 clang-format --dry-run --Werror
echo "clang-format: $(git ls-files -- '*.cpp' '*.h' | wc -l) files formatted as .clang-format says"
