#!/bin/sh
# Checks that the C and C++ files a change touches are formatted as .clang-format says.
#   tools/check-format.sh [BASE]   files changed since BASE (default HEAD~1 when it exists,
#                                  else every tracked file), checked in the working tree
# Exit 1 and clang-format's complaints when one is not; `clang-format -i FILE` fixes it.
set -eu
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null 2>&1 || {
    echo "check-format: clang-format is not on PATH; install Debian's clang-format" >&2
    exit 2
}
pattern='\.(c|h|cpp|hpp|cc|hh)$'
if [ $# -gt 0 ]; then
    base=$1
    git rev-parse --verify --quiet "$base^{commit}" >/dev/null || {
        echo "check-format: '$base' is not a commit; give a branch, tag or hash to compare with" >&2
        exit 2
    }
elif git rev-parse --verify --quiet 'HEAD~1^{commit}' >/dev/null; then
    base=HEAD~1
else
    base=
fi
if [ -n "$base" ]; then
    files=$(git diff --name-only --diff-filter=ACMR "$base" -- | grep -E "$pattern" || true)
    what="changed since $base"
else
    files=$(git ls-files | grep -E "$pattern" || true)
    what="tracked"
fi
# Third-party and generated sources keep their own style.
files=$(printf '%s\n' $files | grep -vE '^(tests/data|build[^/]*)/' || true)
if [ -z "$files" ]; then
    echo "check-format: no C or C++ file $what"
    exit 0
fi
# shellcheck disable=SC2086 # one argument per file; paths have no spaces
if clang-format --dry-run -Werror $files; then
    echo "check-format: $(printf '%s\n' $files | wc -l) C/C++ files $what are formatted"
else
    echo "check-format: the files above are not formatted as .clang-format says; run clang-format -i on them" >&2
    exit 1
fi
