#!/bin/sh
# One image-difference test: renders a scene with `gabortrace render` and compares the
# beauty (R, G, B, A) with a reference EXR using idiff. Exit 0 pass (or idiff's warning),
# 1 fail (the difference image is kept beside the render), 77 skip (a required file is
# absent). With GABORTRACE_UPDATE_REFERENCES=1 the render becomes the new reference.
#
# usage: image_diff.sh NAME EXE IDIFF OIIOTOOL REFERENCE OUTDIR REQUIRES \
#            FAIL FAILPERCENT HARDFAIL WARN -- render arguments...
set -u
name=$1 exe=$2 idiff=$3 oiiotool=$4 reference=$5 outdir=$6 requires=$7
fail=$8 failpercent=$9
shift 9
hardfail=$1 warn=$2
shift 2
[ "${1:-}" = "--" ] && shift

if [ -n "$requires" ] && [ ! -e "$requires" ]; then
    echo "$name: skipped, $requires is absent"
    exit 77
fi
mkdir -p "$outdir" || exit 1
render="$outdir/$name.exr"
beauty="$outdir/$name.beauty.exr"
diff="$outdir/$name.diff.exr"
rm -f "$render" "$beauty" "$diff"

"$exe" render "$@" --quiet --half -o "$render" || { echo "$name: render failed"; exit 1; }
# Beauty only, with a fixed header, so an unchanged image gives a byte-identical reference.
"$oiiotool" "$render" --ch R,G,B,A -d half --eraseattrib ".*" --nosoftwareattrib \
    --attrib DateTime "2000:01:01 00:00:00" -o "$beauty" || { echo "$name: cannot extract beauty"; exit 1; }

if [ "${GABORTRACE_UPDATE_REFERENCES:-0}" = "1" ]; then
    mkdir -p "$(dirname "$reference")" && cp "$beauty" "$reference" || exit 1
    echo "$name: reference updated: $reference"
    exit 0
fi
if [ ! -f "$reference" ]; then
    echo "$name: no reference $reference (run with GABORTRACE_UPDATE_REFERENCES=1 to create it)"
    exit 1
fi

"$idiff" -warn "$warn" -fail "$fail" -failpercent "$failpercent" -hardfail "$hardfail" \
    -abs -o "$diff" "$reference" "$beauty"
status=$?
case $status in
    0|1)
        rm -f "$diff"
        exit 0 ;;
    *)
        echo "$name: idiff status $status; render $render, difference image $diff"
        exit 1 ;;
esac
