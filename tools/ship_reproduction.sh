#!/usr/bin/env bash
# Ships a finished `forage reproduce` study as the repository's evolved
# library: STUDY/library/ becomes params/evolved/ (the five evolved CPFA sets,
# ADMA, the calibrated ADMA and ADMA_paper fitted to the paper's Figure 2), the
# evolutions' histories params/evolved/history/, the ADMAs calibrated and
# fitted on the published sets params/ADMA_calibrated.yaml and
# params/ADMA_paper.yaml (beside adma.yaml, which keeps the paper's
# thresholds), and STUDY/report.md docs/reproduction.md with its pictures in
# docs/reproduction/. The ADMA sensitivity study's page, docs/adma-study.md,
# is tools/ship_adma_study.sh's: this script links to it and leaves it alone.
# A section of the docs/reproduction.md being replaced that is written by hand
# between the two "kept" comment lines below stays in the new page, before its
# "## Cost" (its pictures live outside docs/reproduction/, which is replaced).
#
#   bash tools/ship_reproduction.sh STUDY [--repository DIR] [--any-scale]
#
# The study must be finished (its report.md written) and, unless --any-scale,
# at paper scale. Everything is assembled beside the repository first and put
# in place only when complete, so a refused or failed run changes nothing.
set -euo pipefail

usage="usage: bash tools/ship_reproduction.sh STUDY [--repository DIR] [--any-scale]"
fail() { echo "ship_reproduction: $*" >&2; exit 2; }

study="" repository="$(cd "$(dirname "$0")/.." && pwd)" any_scale=0
while (($#)); do
  case $1 in
    --repository) (($# >= 2)) || fail "--repository needs a directory; $usage"; repository=$2; shift 2 ;;
    --any-scale) any_scale=1; shift ;;
    -h | --help) echo "$usage"; exit 0 ;;
    -*) fail "unknown option $1; $usage" ;;
    *) [[ -z $study ]] || fail "one study only; $usage"; study=$1; shift ;;
  esac
done
[[ -n $study ]] || fail "no study given; $usage"
[[ -f $study/reproduce.yaml ]] || fail "$study: not a study directory (no reproduce.yaml)"
[[ -f $study/report.md ]] || fail "$study: the study is not finished (no report.md; resume it with forage reproduce --out $study)"
[[ -d $repository/params && -d $repository/docs ]] || fail "$repository: not the forage repository (no params/ and docs/)"
scale=$(sed -n 's/^scale: //p' "$study/reproduce.yaml")
[[ $scale == paper || $any_scale == 1 ]] || fail "$study: a study at $scale scale (ship a paper-scale one, or say --any-scale)"

# Hand-written sections of the page being replaced, each from its begin line to its end line.
kept_begin='<!-- kept by tools/ship_reproduction.sh'
kept_end='<!-- end of the section kept by tools/ship_reproduction.sh'
kept_sections() {
  [[ -f $1 ]] || return 0
  awk -v begin="$kept_begin" -v end="$kept_end" '
    index($0, begin) == 1 { if (inside) { problem = 1; exit } inside = 1 }
    inside { print }
    index($0, end) == 1 { if (!inside) { problem = 1; exit } inside = 0; print "" }
    END { exit problem || inside }' "$1"
}
kept=$(kept_sections "$repository/docs/reproduction.md") || fail "$repository/docs/reproduction.md:" \
  "a kept section opens with a line starting '$kept_begin' and closes with one starting '$kept_end', unnested"

distributions=(uniform clustered powerlaw jumble mystery)
staging=$(mktemp -d "$repository/.ship_reproduction.XXXXXX")
trap 'rm -rf "$staging"' EXIT
mkdir -p "$staging/evolved/history" "$staging/pictures"

cp "$study"/library/*.yaml "$staging/evolved/"
for name in CPFA_u CPFA_c CPFA_p CPFA_j CPFA_m ADMA ADMA_calibrated ADMA_paper; do
  [[ -f $staging/evolved/$name.yaml ]] || fail "$study/library/$name.yaml: missing"
done
for distribution in "${distributions[@]}"; do
  cp "$study/evolve/$distribution/history.csv" "$staging/evolved/history/$distribution.csv"
  cp "$study/evolve/$distribution/fitness.png" "$staging/pictures/fitness_$distribution.png"
  for library in evolved published; do
    cp "$study/compare/$library/boxplot_$distribution.png" "$staging/pictures/${library}_boxplot_$distribution.png"
  done
done

# The published calibrations name the published sets by their path from the
# study; shipped beside them, they name them as adma.yaml does.
beside_published_sets() {
  [[ -f $1 ]] || fail "$1: missing"
  sed -e 's|^uniform_strategy: .*|uniform_strategy: "CPFA_u.yaml"  # relative to this file|' \
    -e 's|^clustered_strategy: .*|clustered_strategy: "CPFA_c.yaml"|' "$1"
}
beside_published_sets "$study/calibrate/published/ADMA_calibrated.yaml" > "$staging/ADMA_calibrated.yaml"
beside_published_sets "$study/calibrate/paper-published/ADMA_paper.yaml" > "$staging/ADMA_paper.yaml"

{
  sed -n 1p "$study/report.md"
  echo
  echo "The report of the study that made the evolved strategy library, \`params/evolved/\`,"
  echo "shipped from its run directory by \`tools/ship_reproduction.sh\`. It was made by"
  echo "\`forage reproduce --scale $scale\` (its scenario and seed below); the builds that ran it"
  echo "are in [Sessions](#sessions), and paths in backquotes are inside the study's run directory."
  echo "Here, the five evolved sets and the calibrated ADMA are \`params/evolved/\` (names"
  echo "\`evolved/CPFA_u\`, ..., \`evolved/ADMA_calibrated\`), the histories"
  echo "\`params/evolved/history/\`, and ADMA calibrated on the published sets"
  echo "\`params/ADMA_calibrated.yaml\`; ADMA fitted to the paper's Figure 2 is \`params/ADMA_paper.yaml\` and"
  echo "\`params/evolved/ADMA_paper.yaml\`. Run it again with \`forage reproduce --out DIR --scale $scale\`."
  echo "Whether ADMA's flexibility holds under other readings of the paper is the sensitivity study,"
  echo "[adma-study.md](adma-study.md) (\`forage adma-study\`, shipped by \`tools/ship_adma_study.sh\`)."
  sed -e '1d' \
    -e 's@](evolve/\([a-z]*\)/fitness\.png)@](reproduction/fitness_\1.png)@' \
    -e 's@](compare/\(evolved\|published\)/boxplot_\([a-z]*\)\.png)@](reproduction/\1_boxplot_\2.png)@' \
    "$study/report.md"
} > "$staging/reproduction.md"
# A link the rewriting does not know would point into the study, which a clone has not.
if grep -o '](\([^)]*\))' "$staging/reproduction.md" | grep -v '^](reproduction/\|^](adma-study\.md)\|^](#\|^](https\?:' > "$staging/unknown"; then
  fail "$study/report.md: links this script does not ship: $(tr '\n' ' ' < "$staging/unknown")"
fi
if [[ -n $kept ]]; then
  printf '%s\n\n' "$kept" > "$staging/kept"
  awk -v kept="$staging/kept" '
    function put() { while ((getline line < kept) > 0) print line; done = 1 }
    /^## Cost$/ && !done { put() }
    { print }
    END { if (!done) { print ""; put() } }' "$staging/reproduction.md" > "$staging/with_kept"
  mv "$staging/with_kept" "$staging/reproduction.md"
fi

# A shipped file must not name the machine it was made on: the study's own
# directory becomes STUDY, and the params/ directory the study's forage read
# (wherever it was installed) params/. Hashes and figures stay as they were.
sed_literal() { printf '%s' "$1" | sed -e 's/[]\\|&.*^$[]/\\&/g'; }
study_paths=("$(cd "$study" && pwd -P)" "$(cd "$study" && pwd -L)")
[[ $study == /* ]] && study_paths+=("${study%/}")
rewrites=()
for path in "${study_paths[@]}"; do rewrites+=(-e "s|$(sed_literal "$path")|STUDY|g"); done
rewrites+=(-e 's|/[^ "]*/params/|params/|g')
while IFS= read -r -d '' file; do sed -i "${rewrites[@]}" "$file"; done \
  < <(find "$staging" \( -name '*.yaml' -o -name '*.csv' \) -print0)

rm -rf "$repository/params/evolved" "$repository/docs/reproduction"
mv "$staging/evolved" "$repository/params/evolved"
mv "$staging/pictures" "$repository/docs/reproduction"
mv "$staging/ADMA_calibrated.yaml" "$repository/params/ADMA_calibrated.yaml"
mv "$staging/ADMA_paper.yaml" "$repository/params/ADMA_paper.yaml"
mv "$staging/reproduction.md" "$repository/docs/reproduction.md"
echo "shipped $study ($scale scale): params/evolved/, params/ADMA_calibrated.yaml, params/ADMA_paper.yaml," \
  "docs/reproduction.md, docs/reproduction/"
