#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The repository stands alone: no tracked file may name a path outside it (the old sibling
# data folder). Recorded test data lives in tests/data; tests/data/README.md only cites where it
# came from. Usage: self_contained_test.sh SOURCE_DIR
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"

# Built from pieces so this script does not match itself.
up="../"; name="shared"
patterns=(-e "${up}${name}" -e "${name}/data")
exclude='^tests/data/README\.md$'

if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -d '' files < <(git ls-files -z)
else
  # A tarball without .git: every file except build output.
  mapfile -d '' files < <(find . -type f -not -path './.git/*' -not -path './build/*' \
    -not -path './out/*' -not -path './o/*' -not -path '*/node_modules/*' -printf '%P\0')
fi

bad=0
for f in "${files[@]}"; do
  [[ "$f" =~ $exclude ]] && continue
  [[ -f "$f" ]] || continue
  if hits=$(grep -I -n -F "${patterns[@]}" -- "$f"); then
    while IFS= read -r line; do echo "$f:$line"; done <<<"$hits"
    bad=1
  fi
done
if (( bad )); then
  echo "FAIL: the files above name a path outside the repository; copy the data into tests/data" >&2
  exit 1
fi
echo "OK: ${#files[@]} files checked, none reads outside the repository"
