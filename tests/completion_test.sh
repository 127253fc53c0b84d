#!/usr/bin/env bash
# The bash completion (tools/completion/terramarch.bash) against the binary it completes:
# the commands, the --method values that `terramarch --help` lists, the AOVs, and
# scene files by extension.
#   tests/completion_test.sh TERRAMARCH_BINARY SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
shopt -s extglob
# shellcheck source=/dev/null
. "$src/tools/completion/terramarch.bash"
complete_words() {  # the words of a command line, the last one being completed
  COMP_WORDS=("$bin" "$@")
  COMP_CWORD=$(($# ))
  _terramarch
  printf '%s\n' "${COMPREPLY[@]}"
}
[[ $(complete_words re) == render ]] || { echo "FAIL: 're' does not complete to render"; exit 1; }
[[ $(complete_words co) == convert ]] || { echo "FAIL: 'co' does not complete to convert"; exit 1; }
methods=$(complete_words render --method "" | sort | tr '\n' ' ')
for m in cone maxmip relaxed relaxed_binary pom linear; do
  [[ " $methods" == *" $m "* ]] || { echo "FAIL: --method lacks $m: $methods"; exit 1; }
done
[[ $(complete_words render --method rel | sort | tr '\n' ' ') == "relaxed relaxed_binary " ]] ||
  { echo "FAIL: --method rel"; exit 1; }
[[ $(complete_words render --aov al) == albedo ]] || { echo "FAIL: --aov al"; exit 1; }
[[ $(complete_words render --me) == --method ]] || { echo "FAIL: --me"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
touch "$dir/a.json" "$dir/b.txt" "$dir/c.hgt"
found=$(complete_words render "$dir/" | sort | tr '\n' ' ')
[[ $found == "$dir/a.json $dir/c.hgt " ]] || { echo "FAIL: scene files: $found"; exit 1; }
echo "PASS: commands, options, methods from --help, AOVs and scene files complete"
