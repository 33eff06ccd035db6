#!/usr/bin/env python3
"""What a WASM module's code is made of: the bytes of the functions whose (mangled) names match each pattern.

Reads the module's names section, so give it a module wasm-opt has not stripped yet, e.g. the main module
after splitting, `$CARGO_TARGET_DIR/front/wasm32-unknown-unknown/wasm-release/cablebot_app_split.wasm`:

    python3 benches/web/wasm_functions.py cablebot_app_split.wasm serde 'private.{0,4}de.{0,4}content'

The second pattern is serde's `content` module (`serde::__private::de::content`, mangled `private..de..content`
or `private2de7content`): the buffering that serde's derived `Deserialize` of a tagged enum or a `flatten` uses.
`--list N` also prints the N largest functions of each pattern.
"""

import argparse
import re


def leb128(data, i):
    value = shift = 0
    while True:
        byte = data[i]
        i += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if byte < 0x80:
            return value, i


def functions(path):
    """(size of each defined function's body, {function index: name}, number of imported functions)."""
    data = open(path, "rb").read()
    i, imported, bodies, names = 8, 0, [], {}
    while i < len(data):
        section = data[i]
        size, i = leb128(data, i + 1)
        end = i + size
        if section == 2:  # imports: only the functions count in the index space
            count, j = leb128(data, i)
            for _ in range(count):
                for _ in range(2):  # module and field names
                    length, j = leb128(data, j)
                    j += length
                kind = data[j]
                j += 1
                if kind == 0:
                    _, j = leb128(data, j)
                    imported += 1
                elif kind == 1:  # table: element type, limits
                    flags, j = leb128(data, j + 1)
                    _, j = leb128(data, j)
                    if flags & 1:
                        _, j = leb128(data, j)
                elif kind == 2:  # memory: limits
                    flags, j = leb128(data, j)
                    _, j = leb128(data, j)
                    if flags & 1:
                        _, j = leb128(data, j)
                else:  # global: type, mutability
                    j += 2
        elif section == 10:  # code
            count, j = leb128(data, i)
            for _ in range(count):
                length, j = leb128(data, j)
                bodies.append(length)
                j += length
        elif section == 0:
            length, j = leb128(data, i)
            if data[j:j + length] == b"name":
                j += length
                while j < end:
                    kind = data[j]
                    length, j = leb128(data, j + 1)
                    if kind == 1:  # function names
                        count, k = leb128(data, j)
                        for _ in range(count):
                            index, k = leb128(data, k)
                            name_length, k = leb128(data, k)
                            names[index] = data[k:k + name_length].decode("utf-8", "replace")
                            k += name_length
                    j += length
        i = end
    return bodies, names, imported


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("module")
    parser.add_argument("patterns", nargs="*", default=["serde", r"private.{0,4}de.{0,4}content"])
    parser.add_argument("--list", type=int, default=0)
    args = parser.parse_args()
    bodies, names, imported = functions(args.module)
    total = sum(bodies)
    print(f"{args.module}: {len(bodies)} functions, {total} B of code")
    for pattern in args.patterns:
        rx = re.compile(pattern)
        hits = sorted(
            ((bodies[index - imported], name) for index, name in names.items() if index >= imported and rx.search(name)),
            reverse=True,
        )
        size = sum(s for s, _ in hits)
        print(f"  /{pattern}/: {len(hits)} functions, {size} B ({100 * size / max(total, 1):.1f} %)")
        for s, name in hits[: args.list]:
            print(f"    {s:7d} {name[:160]}")


if __name__ == "__main__":
    main()
