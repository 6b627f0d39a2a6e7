#!/usr/bin/env bash
# Every C++ source and header of the tree follows .clang-format.
# Usage: format_check.sh SOURCE_DIR. Exit 77 (skipped) without clang-format.
set -euo pipefail
cd "$1"
command -v clang-format >/dev/null || { echo "clang-format not found: skipped"; exit 77; }
if [ -d .git ] || git rev-parse --git-dir >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' | grep -v '^tests/bad-scenes/')
else
  mapfile -t files < <(find engine ui sweep scenes bench tests fuzz \( -name '*.cpp' -o -name '*.hpp' \) \
                         -not -path 'tests/bad-scenes/*' 2>/dev/null)
fi
[ ${#files[@]} -gt 50 ] || { echo "only ${#files[@]} C++ files found under $1" >&2; exit 1; }
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "not formatted as .clang-format says (clang-format -i FILE):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "${#files[@]} files follow .clang-format"
