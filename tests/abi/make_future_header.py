#!/usr/bin/env python3
"""Writes a "future" copy of steadyhand.h: every growable boundary struct (one whose first
field is struct_size) gets two fields appended, as the next release might. The ABI test
builds a library and a caller from it (tests/abi/CMakeLists.txt).

    make_future_header.py IN_HEADER OUT_HEADER
"""
import re
import sys


def grow(text):
    pattern = re.compile(r"(typedef struct (sh_\w+) \{\n\s*uint32_t struct_size;.*?\n)(\} \2;)", re.S)
    grown = []

    def add(m):
        grown.append(m.group(2))
        return (m.group(1) + "  uint32_t future_u32;  /**< appended by the ABI test */\n"
                "  float future_f32;     /**< appended by the ABI test */\n" + m.group(3))

    out = pattern.sub(add, text)
    return out, grown


def main():
    src, dst = sys.argv[1], sys.argv[2]
    with open(src, encoding="utf-8") as f:
        text = f.read()
    out, grown = grow(text)
    if len(grown) < 15:
        sys.exit("make_future_header: expected 15 growable structs, found %d: %s" % (len(grown), grown))
    out = out.replace("#define STEADYHAND_H\n", "#define STEADYHAND_H\n#define SH_ABI_FUTURE 1\n", 1)
    with open(dst, "w", encoding="utf-8") as f:
        f.write(out)
    print("make_future_header: grew " + ", ".join(grown))


if __name__ == "__main__":
    main()
