#!/bin/sh
# Pastes the instantiation tokens of the current interfaces into fmi3/src/lib.rs (after an
# interface change: the test `tokens_are_the_hashes_of_the_interfaces` names them).
set -e
cd "$(dirname "$0")/.."
out=$(nice -n 10 cargo test -p fmi3 --lib tokens_are 2>&1 || true)
a=$(echo "$out" | sed -n 's/.*TOKENS Aerostat \({[^}]*}\) AerostatFtc.*/\1/p' | head -1)
f=$(echo "$out" | sed -n 's/.*TOKENS Aerostat {[^}]*} AerostatFtc \({[^}]*}\).*/\1/p' | head -1)
[ -n "$a" ] || { echo "tokens are up to date"; exit 0; }
python3 - "$a" "$f" <<'PY'
import re, sys
p = "fmi3/src/lib.rs"
s = open(p).read()
toks = iter(sys.argv[1:])
s = re.sub(r'const TOKEN: &\'static str = "\{[0-9a-f-]+\}"', lambda m: 'const TOKEN: &\'static str = "%s"' % next(toks), s)
open(p, "w").write(s)
PY
echo "Aerostat $a, AerostatFTC $f"
