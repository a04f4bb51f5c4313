#!/usr/bin/env bash
# catches_a_wrong_golden.sh TOOL REPLAY GOLDENS OUT: the frame check can fail. Copies a replay's
# goldens, paints a red block into one, and expects `TOOL check` to exit 1 with that marker's
# row FAIL, every other row passing, and an HTML report holding the rendered, golden and diff
# images of the failing frame.
set -u
tool=$1 replay=$2 goldens=$3 out=$4
rm -rf "$out" && mkdir -p "$out/goldens"
cp "$goldens"/* "$out/goldens/"
victim=$(ls "$out/goldens"/*.png | head -1)
key=$(basename "$victim" .png)
oiiotool "$victim" --fill:color=1,0,0,1 40x30+100+50 -o "$victim" || { echo "FAIL: oiiotool"; exit 1; }
"$tool" check "$replay" --goldens "$out/goldens" --report "$out/report" > "$out/log" 2>&1
rc=$?
cat "$out/log"
if [ $rc -ne 1 ]; then echo "FAIL: exit code $rc, expected 1"; exit 1; fi
fails=$(grep -c " FAIL " "$out/log")
if [ "$fails" -ne 1 ]; then echo "FAIL: $fails failing rows, expected 1"; exit 1; fi
if ! grep -Eq "^[0-9]+ +${key#*_} .* FAIL " "$out/log"; then echo "FAIL: the failing row is not $key"; exit 1; fi
for f in index.html "$key.rendered.png" "$key.golden.png" "$key.diff.png"; do
  if [ ! -s "$out/report/$f" ]; then echo "FAIL: the report lacks $f"; exit 1; fi
done
if ! grep -q "$key.diff.png" "$out/report/index.html"; then echo "FAIL: index.html does not show the diff"; exit 1; fi
echo "PASS: $key caught, report in $out/report/index.html"
