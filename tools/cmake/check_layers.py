#!/usr/bin/env python3
"""What each layer of the tree may include, checked on every `#include "..."` line.

    python3 tools/cmake/check_layers.py [ROOT]      # exit 1 and one line per violation

The rules (docs/architecture.md, "What may include what"):
  firmware/* (but image)  -> firmware/* (not firmware/image), hal/<name>.hpp (the interfaces at
                             hal's top level); angle includes: the C++ library and Eigen, no OS
  firmware/image          -> firmware/*, hal/*
  hal/board               -> nothing of firmware/
  hal/*                   -> not firmware/app, not firmware/image, not tools/, not sitl/
  sitl                    -> sitl/*, firmware/can, hal/<name>.hpp
  tools/lib               -> anything but a program's folder (tools/<program>/)
  tools/<program>         -> tools/lib, its own folder, firmware/, hal/, sitl/
tests/ may include anything.
"""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')
SOURCES = ("*.hpp", "*.cpp", "*.h")
HAL_INTERFACE = re.compile(r"^hal/[^/]+\.hpp$")
# A program's own folder: tools/<program>/ (not the libraries, scripts or data beside them).
PROGRAM_HEADER = re.compile(r"^tools/(?!lib/|scripts/|cmake/|scenarios/|plot/|results/|uml/|slurm/)([^/]+)/")
# Angle includes that would tie firmware/ to an OS or a host library.
FIRMWARE_FORBIDDEN_SYSTEM = re.compile(
    r"^(sys/|unistd\.h|pthread\.h|fcntl\.h|linux/|net/|iostream|fstream|sstream|thread|mutex|"
    r"condition_variable|future|chrono|filesystem|CLI/|nlohmann/|gtest/)")


def allowed(src, kind, inc):
    """None when src may include inc, else the rule it breaks."""
    if kind == "<":
        if src.startswith("firmware/") and FIRMWARE_FORBIDDEN_SYSTEM.match(inc):
            return "firmware/ includes no OS or host-library header"
        return None
    if src.startswith("firmware/image/"):
        if inc.startswith(("firmware/", "hal/")):
            return None
        return "firmware/image includes only firmware/ and hal/"
    if src.startswith("firmware/"):
        if inc.startswith("firmware/image/"):
            return "firmware/ does not include the images' composition roots (firmware/image)"
        if inc.startswith("firmware/") or HAL_INTERFACE.match(inc):
            return None
        return "firmware/ includes only firmware/ and the HAL interfaces (hal/*.hpp)"
    if src.startswith("hal/board/") and inc.startswith("firmware/"):
        return "hal/board includes nothing of firmware/"
    if src.startswith("hal/"):
        if inc.startswith(("firmware/app/", "firmware/image/", "tools/", "sitl/")):
            return "hal/ does not include firmware/app, firmware/image, tools/ or sitl/"
        return None
    if src.startswith("sitl/"):
        if inc.startswith(("sitl/", "firmware/can/")) or HAL_INTERFACE.match(inc):
            return None
        return "sitl/ includes only sitl/, firmware/can (the wire contract) and hal/*.hpp"
    if src.startswith("tools/lib/"):
        if PROGRAM_HEADER.match(inc):
            return "tools/lib does not include a program's folder (tools/<program>/)"
        return None
    m = PROGRAM_HEADER.match(src)
    if m:
        own = m.group(1)
        p = PROGRAM_HEADER.match(inc)
        if p and p.group(1) != own:
            return "a program includes tools/lib and its own folder, not another program's"
        if inc.startswith(("firmware/", "hal/", "sitl/", "tools/lib/")) or p:
            return None
        return "a program includes only tools/lib, its own folder, firmware/, hal/ and sitl/"
    return None


def violations(root):
    root = pathlib.Path(root)
    found = []
    for top in ("firmware", "hal", "sitl", "tools"):
        for pattern in SOURCES:
            for path in sorted((root / top).rglob(pattern)):
                src = path.relative_to(root).as_posix()
                for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    why = allowed(src, m.group(1), m.group(2))
                    if why:
                        found.append(f"{src}:{n}: includes {m.group(2)}: {why}")
    return found


def main(argv):
    root = argv[1] if len(argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
    found = violations(root)
    for v in found:
        print(v)
    if found:
        print(f"check_layers: {len(found)} include(s) against the layering")
        return 1
    print("check_layers: every include of firmware/, hal/, sitl/ and tools/ follows the layering")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
