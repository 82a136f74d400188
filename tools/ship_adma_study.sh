#!/usr/bin/env bash
# Ships finished `forage adma-study` studies as docs/adma-study.md, the page
# "Does ADMA's flexibility hold?": each study's report.md (its verdict, table,
# calibrations and provenance) with its pictures in docs/adma-study/. The
# study may have been run in parts, one directory per library; give them all.
# docs/reproduction.md (tools/ship_reproduction.sh) links to this page and
# never overwrites it.
#
#   bash tools/ship_adma_study.sh STUDY [STUDY ...] [--repository DIR]
#
# Every study must be finished (its report.md written) and no two may hold
# the same library. Everything is assembled beside the repository first and
# put in place only when complete, so a refused or failed run changes nothing.
set -euo pipefail

usage="usage: bash tools/ship_adma_study.sh STUDY [STUDY ...] [--repository DIR]"
fail() { echo "ship_adma_study: $*" >&2; exit 2; }

studies=() repository="$(cd "$(dirname "$0")/.." && pwd)"
while (($#)); do
  case $1 in
    --repository) (($# >= 2)) || fail "--repository needs a directory; $usage"; repository=$2; shift 2 ;;
    -h | --help) echo "$usage"; exit 0 ;;
    -*) fail "unknown option $1; $usage" ;;
    *) studies+=("${1%/}"); shift ;;
  esac
done
((${#studies[@]})) || fail "no study given; $usage"
[[ -d $repository/docs ]] || fail "$repository: not the forage repository (no docs/)"
declare -A library_of=()
for study in "${studies[@]}"; do
  [[ -f $study/study.yaml ]] || fail "$study: not an ADMA study directory (no study.yaml)"
  [[ -f $study/report.md ]] ||
    fail "$study: the study is not finished (no report.md; continue it with the forage adma-study command in $study/study.yaml's directory)"
  libraries=$(sed -n 's/^library_\([a-z]*\): .*/\1/p' "$study/study.yaml")
  [[ -n $libraries ]] || fail "$study/study.yaml: no library_NAME line (expected the study's settings)"
  for library in $libraries; do
    [[ -z ${library_of[$library]:-} ]] || fail "$study and ${library_of[$library]}: both hold the $library library"
    library_of[$library]=$study
  done
done

staging=$(mktemp -d "$repository/.ship_adma_study.XXXXXX")
trap 'rm -rf "$staging"' EXIT
mkdir -p "$staging/pictures"

sed_literal() { printf '%s' "$1" | sed -e 's/[]\\|&.*^$[]/\\&/g'; }
{
  echo "# Does ADMA's flexibility hold? (the ADMA sensitivity study)"
  echo
  echo "The report of \`forage adma-study\` (issue 30): every reading of the ADMA paper"
  echo "(\`docs/model.md\` section 6, \"Readings\") calibrated by both objectives, then compared"
  echo "with the five CPFA sets and DDSA on all five distributions. Shipped from its run"
  echo "director$( ((${#studies[@]} > 1)) && echo ies || echo y) by \`tools/ship_adma_study.sh\`; \`STUDY\` stands for a study's run"
  echo "directory, and paths in backquotes are inside it. Each part's command (below) makes it again."
  echo "The study that made the evolved library is [reproduction.md](reproduction.md)."
  for study in "${studies[@]}"; do
    echo
    echo "## Part: the $(sed -n 's/^library_\([a-z]*\): .*/\1/p' "$study/study.yaml" | paste -sd, - | sed 's/,/ and /g') librar$( (($(grep -c '^library_' "$study/study.yaml") > 1)) && echo ies || echo y)"
    # The report's own title goes; its sections become this part's subsections, its pictures docs/adma-study/'s.
    sed -e '1d' -e 's/^## /### /' -e 's@](\(ratio_to_best_[a-z]*_[a-z]*\)\.png)@](adma-study/\1.png)@' "$study/report.md"
    for picture in "$study"/ratio_to_best_*.png; do
      [[ -f $picture ]] && cp "$picture" "$staging/pictures/"
    done
  done
} > "$staging/adma-study.md"
# A link the rewriting does not know would point into a study, which a clone has not.
if grep -o '](\([^)]*\))' "$staging/adma-study.md" | grep -v '^](adma-study/\|^](reproduction\.md)\|^](#\|^](https\?:' > "$staging/unknown"; then
  fail "a study's report.md links what this script does not ship: $(tr '\n' ' ' < "$staging/unknown")"
fi
while read -r picture; do
  [[ -f $staging/pictures/${picture#adma-study/} ]] || fail "the report shows $picture, which no study holds"
done < <(grep -o '](adma-study/[^)]*)' "$staging/adma-study.md" | sed 's/^](\(.*\))$/\1/')

# A shipped page must not name the machine it was made on: each study's
# directory becomes STUDY, and the params/ directory its forage read params/.
rewrites=()
for study in "${studies[@]}"; do
  paths=("$(cd "$study" && pwd -P)" "$(cd "$study" && pwd -L)")
  [[ $study == /* ]] && paths+=("$study")
  for path in "${paths[@]}"; do rewrites+=(-e "s|$(sed_literal "$path")|STUDY|g"); done
done
rewrites+=(-e 's|/[^ "`]*/params/|params/|g')
sed -i "${rewrites[@]}" "$staging/adma-study.md"

rm -rf "$repository/docs/adma-study"
mv "$staging/pictures" "$repository/docs/adma-study"
mv "$staging/adma-study.md" "$repository/docs/adma-study.md"
echo "shipped ${studies[*]}: docs/adma-study.md, docs/adma-study/"
