#!/bin/sh
# LCM 1.3.1's generated C++ decoders resize a dynamic array to the count read from the
# wire before checking the buffer: a negative count throws std::length_error and a huge one
# allocates gigabytes (found by tests/fuzz/fuzz_lcm_decode). Every element encodes to at
# least one byte, so a count larger than the bytes left is malformed: insert that check.
# Likewise a string's length field counts its terminating NUL, so it is at least 1; a 0 or
# negative length made the decoder call assign() with (size_t)-1.
set -e
for f in "$@"; do
  sed -i -E \
    -e 's/if\((__[A-Za-z0-9_]+_len__|__elem_len) > maxlen - pos\) return -1;/if(\1 < 1 || \1 > maxlen - pos) return -1;/' \
    -e 's/^([[:space:]]*)this->([A-Za-z0-9_]+)\.resize\(this->([A-Za-z0-9_]+)\);/\1if (this->\3 < 0 || this->\3 > maxlen - pos) return -1;\n\1this->\2.resize(this->\3);/' "$f"
done
