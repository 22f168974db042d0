#!/usr/bin/env bash
# CTest tutorial/RunFunctions: an Allrun's arguments as parseRunArgs reads them. Each case runs
# in a subshell (parseRunArgs exits on a bad argument); a failed expectation exits 1 naming it.
. "$(dirname "$0")/RunFunctions"
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$( (allrunFlags="-fine"; parseRunArgs -test -parallel 3 -fine
        echo "$testMode $nProcs"; hasRunFlag -fine && echo fine) 2>&1 ) || fail "valid arguments refused: $out"
[ "$out" = "$(printf 'true 3\nfine')" ] || fail "-test -parallel 3 -fine read as: $out"

out=$( (parseRunArgs; echo "$testMode $nProcs"; hasRunFlag -fine && echo fine) 2>&1 )
[ "$out" = "false 1" ] || fail "no arguments read as: $out"

out=$( (allrunFlags="-fine"; parseRunArgs -coarse) 2>&1 ); rc=$?
[ $rc -eq 2 ] || fail "an unknown flag gave rc $rc, not 2"
[[ "$out" == *"usage: Allrun [-test] [-parallel N] [-fine]"* ]] || fail "an unknown flag printed: $out"

out=$( (parseRunArgs -fine) 2>&1 ); rc=$?
[ $rc -eq 2 ] || fail "a flag the Allrun does not list gave rc $rc, not 2"

for bad in "" x 0 -test; do
    out=$( (parseRunArgs -parallel $bad) 2>&1 ); rc=$?
    [ $rc -eq 2 ] || fail "-parallel '$bad' gave rc $rc, not 2"
    [[ "$out" == *"-parallel needs a rank count"* ]] || fail "-parallel '$bad' printed: $out"
done
echo "RunFunctions: all cases passed"
