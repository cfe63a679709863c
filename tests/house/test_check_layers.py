#!/usr/bin/env python3
"""The layering check can fail: fake trees in a temporary directory, each with one include a
rule forbids, must be refused (and name the file); a tree that follows the rules passes."""
import pathlib
import subprocess
import sys
import tempfile

CHECK = pathlib.Path(__file__).resolve().parents[2] / "tools" / "cmake" / "check_layers.py"

CLEAN = {
    "firmware/app/task.hpp": '#include "firmware/can/codec.hpp"\n#include "hal/can_port.hpp"\n#include <Eigen/Core>\n#include <array>\n',
    "firmware/image/flight_image.cpp": '#include "firmware/app/task.hpp"\n#include "hal/board/mps2/board.hpp"\n',
    "hal/board/mps2/board.cpp": '#include "hal/board/mps2/board.hpp"\n#include "hal/slcan/slcan_port.hpp"\n',
    "hal/slcan/slcan_port.hpp": '#include "hal/can_port.hpp"\n',
    "sitl/plant_node.cpp": '#include "firmware/can/sensor_frames.hpp"\n#include "hal/clock.hpp"\n#include "sitl/plant.hpp"\n',
    "tools/sim/main.cpp": '#include "firmware/app/task.hpp"\n#include "sitl/plant.hpp"\n#include <CLI/CLI.hpp>\n'
                          '#include "tools/sim/options.hpp"\n#include "tools/lib/runner/summary.hpp"\n',
    "tools/lib/runner/summary.cpp": '#include "tools/lib/runner/summary.hpp"\n#include "sitl/plant.hpp"\n',
}

# Each: the file to add and the include it must not have.
VIOLATIONS = {
    "firmware/control/law.cpp": '#include "sitl/plant.hpp"\n',
    "firmware/nn/net.hpp": '#include "tools/lib/io/csv_log.hpp"\n',
    "firmware/can/codec.cpp": '#include "hal/mem/memory_bus.hpp"\n',
    "firmware/safety/guard.cpp": '#include "firmware/image/image_config.hpp"\n',
    "firmware/math/log.cpp": '#include <iostream>\n',
    "firmware/app/io.cpp": '#include <sys/socket.h>\n',
    "firmware/image/wcet_image.cpp": '#include "tools/lib/timing/stream.hpp"\n',
    "hal/board/mps2/uart.cpp": '#include "firmware/can/codec.hpp"\n',
    "hal/mem/bus.cpp": '#include "firmware/app/task.hpp"\n',
    "hal/socketcan/port.cpp": '#include "tools/lib/canproc/bus_setup.hpp"\n',
    "sitl/dynamics.cpp": '#include "firmware/control/mixer.hpp"\n',
    "sitl/sensors.cpp": '#include "hal/mem/sim_clock.hpp"\n',
    "tools/lib/runner/rig.cpp": '#include "tools/sim/options.hpp"\n',
    "tools/replay/main.cpp": '#include "tools/sim/options.hpp"\n',
    "tools/pil/main.cpp": '#include "tests/tools/temp_path.hpp"\n',
}


def write(root, files):
    for rel, text in files.items():
        p = pathlib.Path(root) / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


def run(root):
    return subprocess.run([sys.executable, str(CHECK), str(root)], capture_output=True, text=True)


def main():
    failures = []
    with tempfile.TemporaryDirectory() as d:
        write(d, CLEAN)
        r = run(d)
        if r.returncode != 0:
            failures.append(f"clean tree refused:\n{r.stdout}")
    for rel, text in VIOLATIONS.items():
        with tempfile.TemporaryDirectory() as d:
            write(d, CLEAN)
            write(d, {rel: text})
            r = run(d)
            if r.returncode != 1 or f"{rel}:1:" not in r.stdout:
                failures.append(f"{rel} ({text.strip()}) not refused: rc {r.returncode}\n{r.stdout}")
    for f in failures:
        print("FAIL:", f)
    print(f"test_check_layers: {len(VIOLATIONS) - len(failures)}/{len(VIOLATIONS)} violating trees "
          f"refused, clean tree {'passed' if not any('clean' in f for f in failures) else 'REFUSED'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
