#!/usr/bin/env bash
# The nightly requirement review of the current design files (examples/nightly/README.md):
# run the campaign, keep the last N output folders as history, render the report against last
# night (--baseline) with the trend over the kept nights (--history), publish report.html,
# report.pdf and junit.xml, and exit non-zero only when the review cannot be trusted to pass:
#
#   0  every required criterion passed (advisory criteria may fail: they never fail the job)
#   1  a required criterion failed
#   2  invalid input (campaign, vessel file, options): nothing ran, the history is untouched
#   3  a case diverged, exceeded its budget or could not run (its required criteria are unjudged)
#   4  an output could not be written (results, report, PDF, publish folder)
#
# When several apply, the first of 2, 4, 3, 1 is the exit code (as for subsim itself).
#
# Usage: nightly.sh [--campaign FILE] [--vessel FILE|DIR] [--dir DIR] [--keep N]
#                   [--publish DIR] [--pdf auto|yes|no] [--jobs N]
# Every option has an environment variable (NIGHTLY_CAMPAIGN, NIGHTLY_VESSEL, NIGHTLY_DIR,
# NIGHTLY_KEEP, NIGHTLY_PUBLISH, NIGHTLY_PDF, NIGHTLY_JOBS); SUBSIM names the subsim binary
# (default: subsim on PATH, else target/release/subsim).
set -euo pipefail

die() { # code message
    echo "nightly: error: $2" >&2
    exit "$1"
}

usage() { # exit code: 0 for --help (to stdout), 2 for a bad argument (to stderr)
    if [ "$1" = 0 ]; then
        sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
    else
        sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2
    fi
    exit "$1"
}

CAMPAIGN=${NIGHTLY_CAMPAIGN:-campaigns/nightly.yaml}
VESSEL=${NIGHTLY_VESSEL:-}
DIR=${NIGHTLY_DIR:-nightly}
KEEP=${NIGHTLY_KEEP:-7}
PUBLISH=${NIGHTLY_PUBLISH:-}
PDF=${NIGHTLY_PDF:-auto}
JOBS=${NIGHTLY_JOBS:-}

while [ $# -gt 0 ]; do
    case "$1" in
        --campaign) CAMPAIGN=${2:?--campaign needs a file}; shift 2 ;;
        --vessel) VESSEL=${2:?--vessel needs a file or folder}; shift 2 ;;
        --dir) DIR=${2:?--dir needs a folder}; shift 2 ;;
        --keep) KEEP=${2:?--keep needs a number}; shift 2 ;;
        --publish) PUBLISH=${2:?--publish needs a folder}; shift 2 ;;
        --pdf) PDF=${2:?--pdf needs auto, yes or no}; shift 2 ;;
        --jobs) JOBS=${2:?--jobs needs a number}; shift 2 ;;
        -h | --help) usage 0 ;;
        *) echo "nightly: unknown argument \`$1\`" >&2; usage 2 ;;
    esac
done

if [ -z "${SUBSIM:-}" ]; then
    if command -v subsim >/dev/null 2>&1; then SUBSIM=subsim; else SUBSIM=target/release/subsim; fi
fi
[ -x "$SUBSIM" ] || command -v "$SUBSIM" >/dev/null 2>&1 \
    || die 2 "no subsim binary at \`$SUBSIM\` (set SUBSIM, or cargo build --release)"
case "$KEEP" in '' | *[!0-9]* | 0) die 2 "--keep: expected a whole number >= 1, found \`$KEEP\`" ;; esac
case "$PDF" in auto | yes | no) ;; *) die 2 "--pdf: expected auto, yes or no, found \`$PDF\`" ;; esac
[ -f "$CAMPAIGN" ] || die 2 "campaign \`$CAMPAIGN\` is not a file"

abs() { # an absolute path of an existing file or folder
    if [ -d "$1" ]; then (cd "$1" && pwd); else echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; fi
}

mkdir -p "$DIR/history" || die 4 "cannot create \`$DIR/history\`"
DIR=$(abs "$DIR")
HISTORY=$DIR/history
PUBLISH=${PUBLISH:-$DIR/publish}
CAMPAIGN=$(abs "$CAMPAIGN")

# The vessel: the campaign's own `vessel:` unless --vessel names another data file (or a folder
# holding a file of the same name as the campaign's). The campaign is then copied to
# DIR/inputs/ with its top-level `vessel:` and its block-style `file:` paths made absolute, so
# that every path it names still resolves from the copy.
if [ -n "$VESSEL" ]; then
    if [ -d "$VESSEL" ]; then
        own=$(sed -n 's/^vessel:[[:space:]]*//p' "$CAMPAIGN" | sed 's/[[:space:]]#.*$//; s/^["'\'']//; s/["'\'']$//')
        [ -n "$own" ] || die 2 "$CAMPAIGN has no top-level \`vessel:\` line to find in the folder \`$VESSEL\`"
        VESSEL=$VESSEL/$(basename "$own")
    fi
    [ -f "$VESSEL" ] || die 2 "vessel file \`$VESSEL\` is not a file"
    VESSEL=$(abs "$VESSEL")
    mkdir -p "$DIR/inputs" || die 4 "cannot create \`$DIR/inputs\`"
    copy=$DIR/inputs/$(basename "$CAMPAIGN")
    awk -v vessel="$VESSEL" -v base="$(dirname "$CAMPAIGN")" -v sq="'" '
        function quoted(s) { gsub(sq, sq sq, s); return sq s sq }
        /^vessel:/ { print "vessel: " quoted(vessel); found = 1; next }
        match($0, /^[ \t]*(- )?file:[ \t]*/) {
            pre = substr($0, 1, RLENGTH); v = substr($0, RLENGTH + 1)
            sub(/[ \t]+#.*$/, "", v)
            if (v ~ /^".*"$/ || v ~ ("^" sq ".*" sq "$")) v = substr(v, 2, length(v) - 2)
            if (v != "" && v !~ /^\//) { print pre quoted(base "/" v); next }
        }
        { print }
        END { if (!found) exit 3 }' "$CAMPAIGN" >"$copy.tmp" \
        || die 2 "$CAMPAIGN has no top-level \`vessel:\` line to replace"
    mv "$copy.tmp" "$copy"
    CAMPAIGN=$copy
fi

# The kept nights, oldest first: folders named NNNN-<UTC time>, NNNN counting up, so that the
# names sort in run order; only those with a results.json count.
previous() {
    local d
    for d in "$HISTORY"/[0-9][0-9][0-9][0-9]-*/; do
        [ -f "$d/results.json" ] && echo "${d%/}"
    done
    return 0
}
last=$(previous | tail -n 1)
seq=1
if [ -n "$last" ]; then
    n=$(basename "$last")
    seq=$((10#${n%%-*} + 1))
fi
NEW=$HISTORY/$(printf '%04d' "$seq")-$(date -u +%Y%m%dT%H%M%SZ)

# Which code wins of two: the first of 2, 4, 3, 1, else 0.
worst() {
    local c
    for c in 2 4 3 1; do
        if [ "$1" = "$c" ] || [ "$2" = "$c" ]; then echo "$c"; return; fi
    done
    echo 0
}

echo "nightly: $CAMPAIGN -> $NEW" >&2
run_args=(run "$CAMPAIGN" --out "$NEW")
[ -n "$JOBS" ] && run_args+=(--jobs "$JOBS")
set +e
"$SUBSIM" "${run_args[@]}"
run_code=$?
set -e
if [ ! -f "$NEW/results.json" ]; then
    # Nothing to review (invalid input or an output failure): the history stays as it was.
    rm -rf "$NEW"
    [ "$run_code" = 0 ] && run_code=4
    die "$run_code" "subsim run exited $run_code without results; nothing published"
fi

# Keep the newest KEEP nights (this one included).
mapfile -t kept < <(previous)
while [ "${#kept[@]}" -gt "$KEEP" ]; do
    echo "nightly: removing the oldest night ${kept[0]}" >&2
    rm -rf "${kept[0]}"
    kept=("${kept[@]:1}")
done

# Render: last night as the baseline, every kept earlier night (the baseline among them; it
# counts once) as the trend, this night last.
report_args=(report "$NEW")
older=("${kept[@]:0:${#kept[@]}-1}")
if [ "${#older[@]}" -gt 0 ]; then
    report_args+=(--baseline "${older[${#older[@]}-1]}" --history "${older[@]}")
fi
want_pdf=no
case "$PDF" in
    yes) want_pdf=yes ;;
    auto)
        if [ -n "${SUBSIM_CHROMIUM:-}" ] || command -v chromium >/dev/null 2>&1 \
            || command -v chromium-browser >/dev/null 2>&1 || command -v google-chrome >/dev/null 2>&1; then
            want_pdf=yes
        else
            echo "nightly: note: no Chromium found, report.pdf is not printed (--pdf yes makes it an error)" >&2
        fi
        ;;
esac
[ "$want_pdf" = yes ] && report_args+=(--pdf)
set +e
"$SUBSIM" "${report_args[@]}"
report_code=$?
set -e

# Publish: each file copied to a temporary name in the publish folder, then renamed; a PDF of
# an earlier night is removed rather than left beside this night's report.
publish_code=0
publish() { # file
    local name
    name=$(basename "$1")
    cp "$1" "$PUBLISH/.$name.tmp-$$" && mv -f "$PUBLISH/.$name.tmp-$$" "$PUBLISH/$name"
}
if mkdir -p "$PUBLISH"; then
    for f in report.html junit.xml report.pdf; do
        if [ -f "$NEW/$f" ]; then
            publish "$NEW/$f" || publish_code=4
        elif [ "$f" = report.pdf ]; then
            rm -f "$PUBLISH/report.pdf"
        else
            publish_code=4
        fi
    done
    printf '%s\n' "$(basename "$NEW")" >"$PUBLISH/night.txt.tmp-$$" && mv -f "$PUBLISH/night.txt.tmp-$$" "$PUBLISH/night.txt" || publish_code=4
else
    publish_code=4
fi
[ "$publish_code" = 0 ] || echo "nightly: error: cannot publish to $PUBLISH" >&2

code=$(worst "$(worst "$run_code" "$report_code")" "$publish_code")
case "$code" in
    0) what="every required criterion passed" ;;
    1) what="a required criterion failed" ;;
    2) what="invalid input" ;;
    3) what="a case diverged or could not run" ;;
    *) what="an output could not be written" ;;
esac
echo "nightly: $(basename "$NEW"): exit $code ($what); run $run_code, report $report_code; published to $PUBLISH" >&2
exit "$code"
