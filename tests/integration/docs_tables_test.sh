#!/usr/bin/env bash
# The docs say what their committed data say (issue 32): scripts/docs/gen_docs.py --check
# regenerates every generated table and value of docs/ from docs/data/ and must find no
# difference; then one digit of a generated table is changed in a copy of docs/results.md and
# the same check must fail and name the line.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
GEN=(/usr/bin/python3 "$ROOT/scripts/docs/gen_docs.py" --check)
"${GEN[@]}" > "$TMP/diff" 2> "$TMP/err"
code=$?
[ "$code" = 0 ] || { cat "$TMP/diff" "$TMP/err"; fail "docs differ from docs/data (exit $code): run scripts/docs/gen_docs.py"; }
# A copy of results.md with the first digit inside the first generated table row changed.
/usr/bin/python3 - "$ROOT/docs/results.md" "$TMP/results.md" <<'PY' || fail "no generated table with a digit in docs/results.md"
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"<!-- gen:bench .*?-->\n(.*?)<!-- /gen -->", text, re.S)
assert m, "no gen:bench block"
body_start = m.start(1)
rows = [r for r in re.finditer(r"^\|[^\n]*\d[^\n]*$", m.group(1), re.M) if "---" not in r.group(0)]
assert rows, "no row with a digit"
row = rows[1] if len(rows) > 1 else rows[0]  # a data row, not the header
d = re.search(r"\d", row.group(0))
pos = body_start + row.start() + d.start()
new = text[:pos] + str((int(text[pos]) + 1) % 10) + text[pos + 1:]
open(sys.argv[2], "w").write(new)
print("changed:", new[body_start + row.start(): body_start + row.end()])
PY
"${GEN[@]}" "$TMP/results.md" > "$TMP/diff2" 2> "$TMP/err2"
code=$?
[ "$code" = 1 ] || { cat "$TMP/diff2" "$TMP/err2"; fail "a changed digit was not found (exit $code, want 1)"; }
grep -q '^-|' "$TMP/diff2" || { cat "$TMP/diff2"; fail "the diff does not show the changed row"; }
head -n 8 "$TMP/diff2"
echo PASS
