#!/bin/sh
# Pastes the instantiation tokens of the current interfaces into fmi3/src/lib.rs after an
# interface change (the test `tokens_are_the_hashes_of_the_interfaces` prints them, in the
# order of the Specs in lib.rs: Aerostat, AerostatController, AerostatFTC).
set -e
cd "$(dirname "$0")/.."
out=$(nice -n 10 cargo test -p fmi3 --lib tokens_are 2>&1 || true)
tokens=$(echo "$out" | sed -n 's/.*TOKENS \(.*\) END.*/\1/p' | head -1)
[ -n "$tokens" ] || { echo "tokens are up to date"; exit 0; }
python3 - $tokens <<'PY'
import re, sys
p = "fmi3/src/lib.rs"
s = open(p).read()
toks = iter(sys.argv[1:])
s = re.sub(r'const TOKEN: &\'static str = "\{[0-9a-f-]+\}"',
           lambda m: 'const TOKEN: &\'static str = "%s"' % next(toks), s)
open(p, "w").write(s)
PY
echo "tokens: $tokens"
