"""The generated half of tests/tools/bad_input_test.py: cases built from each program's own
option table (its --help, CLI11's format), so that a flag added to a program is covered by the
next run without anyone listing it here.

For every program and every flag, every kind of bad value that applies to the flag's type:
  unknown flag, missing value, wrong type, NaN, infinities, below and above the range, huge,
  empty, an empty item in a comma-separated list, a name the flag does not know;
for every input file (a flag or positional whose type is FILE and that does not write):
  missing, a directory, /dev/zero, /dev/urandom, /dev/null, /dev/full, a FIFO, empty, truncated,
  binary garbage, deeply nested (arrays, inline tables, dotted keys, table headers), larger
  than its size limit (a sparse file);
for every output (a FILE flag whose help says it writes): in a missing directory, a directory,
  /dev/full, the same file as an input, the same file as another output;
and each program with a failing standard output.

Each case asserts: exit code (docs/cli.md's table), one error line naming the flag or file, no
hang (a time limit), no file left behind, every input unchanged (hashed before and after).
"""

import os
import re
import subprocess

# What each program needs around the case so that the case reaches the check it is about (a
# required argument, an interface that does not exist so that nothing touches a bus, a short
# flight). {flight}, {trace}, {scenario} are replaced by files of the suite's inputs.
BASE = {
    "sim": ["--duration", "0.1"],
    "pil": ["--duration", "0.1"],
    "fc": ["--iface", "nosuchcan9"],
    "plant": ["--iface", "nosuchcan9"],
    "canbench": ["--iface", "nosuchcan9"],
    "faultproxy": ["--fc-iface", "nosuchcan8", "--plant-iface", "nosuchcan9"],
    "campaign": ["--estimators", "nominal", "--seeds", "1", "--duration", "0.1"],
    "faults": ["--trajectories", "linear", "--faults", "drop:0.1", "--seeds", "1", "--duration", "0.1"],
    "train": ["{flight}", "-o", "w.json", "--epochs", "1"],
    "replay": ["{trace}"],
    "wcet": ["--ticks", "10"],
    "qformat": [],
}
# Flags a case about another flag needs (the flag only matters with them).
CONTEXT = {
    ("sim", "--weights"): ["--estimator", "neuro"],
    ("sim", "--save-weights"): ["--estimator", "neuro"],
    ("fc", "--weights"): ["--estimator", "neuro"],
    ("replay", "--weights"): ["--estimator", "neuro"],
    ("replay", "--image"): ["--target", "cortex-m7"],
    ("replay", "--qemu"): ["--target", "cortex-m7"],
    ("replay", "--tick-timeout"): ["--target", "cortex-m7"],
    ("wcet", "--image"): ["--target", "cortex-m7"],
    ("wcet", "--callgrind-tick"): [],
    ("pil", "--plant-phase"): ["--realtime"],
    ("pil", "--time-scale"): ["--realtime"],
    ("pil", "--ticks-csv"): ["--realtime"],
    ("pil", "--icount-align"): ["--realtime", "--icount", "1"],
}
# Flags whose FILE is not a file this suite can vary: a program to run, a directory to keep or
# write into, directories to merge (their own cases are in bad_input_test.py).
NOT_A_FILE = {("wcet", "--qemu"), ("pil", "--qemu"), ("replay", "--qemu"), ("wcet", "--keep"), ("campaign", "--out"),
              ("campaign", "--merge")}
# The programs that would open a CAN socket once their flags are accepted: a failing stdout or
# /dev/full output is only reached after the bus (tests/vcan covers those).
ON_A_BUS = {"fc", "plant", "canbench", "faultproxy"}

CLI_VALUE = (104, 105)  # docs/cli.md: a value not of the flag's type / refused by its check
BAD_INPUT = 2


class Flag:
    def __init__(self, names, type_text, help_text, positional=False):
        self.names = names
        self.name = [n for n in names if n.startswith("--")][0] if not positional else names[0]
        self.type_text = type_text
        self.help = help_text
        self.positional = positional

    @property
    def is_switch(self):
        return not self.type_text

    @property
    def is_file(self):
        return "FILE" in self.type_text.split("=")[0] or "DIR" in self.type_text.split("=")[0]

    @property
    def writes(self):
        h = self.help.lower()
        return h.startswith("write") or h.startswith("weights file to write") or h.startswith("directory for")

    def range(self):
        m = re.search(r"in \[([-+0-9.e]+)(?:,| -) ([-+0-9.e]+)\]", self.type_text)
        return (float(m.group(1)), float(m.group(2))) if m else None

    @property
    def numeric(self):
        head = self.type_text.split(":")[0]
        return head in ("FLOAT", "INT", "UINT") or "NUMBER" in self.type_text or "INT in" in self.type_text

    @property
    def floating(self):
        return self.type_text.startswith("FLOAT") or "NUMBER" in self.type_text

    @property
    def members(self):
        m = re.search(r"\{([^}]*)\}", self.type_text)
        return m.group(1).split(",") if m else None


def parse_help(text):
    """The options and positionals of a CLI11 --help text."""
    flags = []
    section = None
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if re.match(r"^(Options|OPTIONS):", line):
            section = "options"
            continue
        if re.match(r"^(Positionals|POSITIONALS):", line):
            section = "positionals"
            continue
        if section is None or not line.startswith("  ") or line.startswith("   " + " " * 20):
            continue
        # CLI11 writes REQUIRED and "..." right after the type, sometimes one space before the help.
        body = re.sub(r" (REQUIRED|\.\.\.)(?= |$)", "  ", line[2:])
        # "NAMES TYPE   help" or "NAMES TYPE" with the help on the next line.
        m = re.match(r"^(\S+)(?: (.*?))?(?:\s{2,}(.*))?$", body)
        if not m:
            continue
        names, rest, help_text = m.group(1), (m.group(2) or "").strip(), m.group(3) or ""
        if not help_text and i + 1 < len(lines) and lines[i + 1].startswith(" " * 20):
            help_text = lines[i + 1].strip()
        # A switch's help starts right after the names (no TYPE).
        if rest and not re.match(r"^[A-Z]", rest):
            help_text, rest = (rest + " " + help_text).strip(), ""
        if section == "positionals":
            flags.append(Flag([names], rest, help_text, positional=True))
        elif names.startswith("-") and "--help" not in names:
            flags.append(Flag(names.split(","), rest, help_text))
    return flags


def value_cases(f):
    """(label, value, allowed exit codes) for a flag's value."""
    cases = [("empty", "", CLI_VALUE + (BAD_INPUT,))]
    if f.members:
        cases.append(("unknown name", "no-such-name", CLI_VALUE))
    elif f.numeric:
        lo, hi = f.range() or (None, None)
        cases += [("wrong type", "abc", CLI_VALUE), ("nan", "nan", CLI_VALUE), ("inf", "inf", CLI_VALUE),
                  ("-inf", "-inf", CLI_VALUE), ("huge", "1e999", CLI_VALUE),
                  ("beyond 2^64", "99999999999999999999999", CLI_VALUE)]
        if not f.floating:
            cases += [("fraction", "1.5", CLI_VALUE), ("hex", "0x10", CLI_VALUE)]
        if lo is not None:
            cases.append(("below range", repr(lo - 1) if f.floating else str(int(lo) - 1), CLI_VALUE))
            cases.append(("above range", repr(hi * 10 + 1) if f.floating else str(int(hi) + 1), CLI_VALUE))
        else:
            cases.append(("negative", "-1", CLI_VALUE))
    elif "SPEC" in f.type_text:
        cases.append(("bad spec", "bogus:1", CLI_VALUE))
    if "comma" in f.help.lower() or "," in f.type_text.split("=")[-1]:
        cases.append(("empty list item", ",", CLI_VALUE))
    return cases


def file_kind(prog, f):
    n = f.name.lower()
    if "scenario" in n:
        return "toml"
    if "weights" in n:
        return "json"
    if n in ("trace",):
        return "trace"
    if n in ("flights",):
        return "csv"
    if n in ("--image",):
        return "elf"
    return "text"


def generate(progs, inp, make, run_case, flight, trace, scenario):
    """Runs the generated cases; returns {program: (flags, cases)} for the summary."""
    def fill(args):
        return [a.replace("{flight}", flight).replace("{trace}", trace).replace("{scenario}", scenario) for a in args]

    # The files every input flag is given in turn.
    deep_arrays = make("deep-arrays.toml", b"windhover_scenario = 1\nx = " + b"[" * 60000 + b"]" * 60000 + b"\n")
    deep_tables = make("deep-tables.toml", b"windhover_scenario = 1\nx = " + b"{a = " * 30000 + b"1" + b"}" * 30000 + b"\n")
    dotted = make("dotted-key.toml", b"windhover_scenario = 1\n" + b"a." * 60000 + b"a = 1\n")
    header = make("deep-header.toml", b"windhover_scenario = 1\n[" + b"a." * 60000 + b"a]\n")
    deep_json = make("deep.json", b"[" * 200000 + b"]" * 200000)
    garbage = make("garbage.bin", bytes((i * 7919 + 13) % 256 for i in range(65536)))
    empty = make("empty-file", b"")
    huge = os.path.join(inp, "huge-sparse")
    with open(huge, "wb") as fh:
        fh.truncate(3 * 1024 ** 3)  # sparse: no disk, but larger than every limit
    fifo = os.path.join(inp, "fifo")
    os.mkfifo(fifo)
    truncated = {
        "toml": make("cut.toml", b'windhover_scenario = 1\ntrajectory = "helical-lem'),
        "json": make("cut.json", b'{"format": "windhover-weights", "mass": [0.1, '),
        "trace": make("cut.log", b"(0.000100) vcan0 100#0011223"),
        "csv": make("cut.csv", open(flight, "rb").read(300) if os.path.exists(flight) else b"t_s,x"),
        "elf": make("cut.elf", b"\x7fELF\x01\x01\x01"),
        "text": make("cut.md", b"<!-- begin"),
    }
    nested = {"toml": [deep_arrays, deep_tables, dotted, header], "json": [deep_json]}
    devices = ["/dev/zero", "/dev/urandom", "/dev/null", "/dev/full"]

    summary = {}
    for prog, exe in sorted(progs.items()):
        help_run = subprocess.run([exe, "--help"], capture_output=True, timeout=30)
        if help_run.returncode != 0:
            run_case("gen", prog, ["--help"], "--help", want=(0,), label="--help exits 0")
            continue
        flags = parse_help(help_run.stdout.decode())
        base = fill(BASE.get(prog, []))
        base_flags = {a for a in base if a.startswith("-")}
        n_cases = 0

        def case(args, needle, want, what, stdout_path=None, extra_inputs=()):
            nonlocal n_cases
            n_cases += 1
            run_case("gen", prog, args, needle, want=want, label=what, stdout_path=stdout_path)

        def without(flag_names, args):
            """args without the base's own values of a flag a case gives itself."""
            out, skip = [], False
            for a in args:
                if skip:
                    skip = False
                    continue
                if a in flag_names:
                    skip = True
                    continue
                out.append(a)
            return out

        case(without(set(), base) + ["--no-such-flag"], "--no-such-flag", (109,), "unknown flag")
        if not any(f.positional for f in flags):
            case(base + ["unexpected-extra"], "unexpected-extra", (109,), "extra argument")
        # A program that needs its firmware image to get past its checks (windhover-pil): the
        # cases that reach the run are skipped when the image is not built.
        image = next((f for f in flags if f.name == "--image" and "=" in f.type_text), None)
        runs = not (prog == "pil" and not (image and os.path.exists(image.type_text.split("=", 1)[1])))
        outputs = [f for f in flags if f.is_file and f.writes and (prog, f.name) not in NOT_A_FILE]
        inputs = [f for f in flags if f.is_file and not f.writes and (prog, f.name) not in NOT_A_FILE]
        for f in flags:
            ctx = CONTEXT.get((prog, f.name), [])
            rest = without(set(f.names), base) + ctx
            if f.positional:
                if f.is_file:
                    # The positional's own file cases replace the base's (train's flight, replay's trace).
                    rest = [a for a in base if a not in (flight, trace)] + ctx
                else:
                    continue
            if f.is_switch:
                case(rest + [f.name + "=maybe"], f.name, (104, 109), "switch given a value")
                continue
            if not f.positional:
                case(rest + [f.name], f.name, (114, 106), "missing value")
                for label, value, want in value_cases(f):
                    if f.is_file and label != "empty":
                        continue
                    case(rest + [f.name, value], f.name, want, label)
            if f in inputs or (f.positional and f.is_file):
                kind = file_kind(prog, f)
                given = (lambda p: rest + [p]) if f.positional else (lambda p: rest + [f.name, p])
                for label, path in ([("missing", os.path.join(inp, "no-such-file")), ("directory", inp),
                                     ("fifo", fifo), ("empty", empty), ("truncated", truncated[kind]),
                                     ("binary garbage", garbage), ("larger than its limit", huge)] +
                                    [(d, d) for d in devices if os.path.exists(d)] +
                                    [("deeply nested", p) for p in nested.get(kind, [])]):
                    if kind == "elf" and label == "empty" and prog == "replay":
                        pass
                    case(given(path), path, (BAD_INPUT,), f"input {label}")
            if f in outputs:
                given = lambda p: rest + [f.name, p]
                case(given("no-such-dir/out"), "no-such-dir/out", (BAD_INPUT,), "output in a missing directory")
                case(given("."), f.name, (BAD_INPUT,), "output a directory")
                case(given(inp), inp, (BAD_INPUT,), "output an existing directory")
                if prog not in ON_A_BUS and runs and os.path.exists("/dev/full"):
                    case(given("/dev/full"), "/dev/full", (BAD_INPUT,), "output /dev/full")
                # The same file as an input of the case: the input must stay as it was.
                src = {"train": flight, "replay": trace}.get(prog, scenario)
                src_args = [] if prog in ("train", "replay") else ["--scenario", scenario]
                if prog in ("train", "replay") or any(g.name == "--scenario" for g in flags):
                    case(src_args + given(src), f.name, (BAD_INPUT,), "output the same file as an input")
                for g in outputs:
                    if g is not f and outputs.index(g) > outputs.index(f):
                        case(given("same.out") + CONTEXT.get((prog, g.name), []) + [g.name, "same.out"], "same.out",
                             (BAD_INPUT,), f"outputs {f.name} and {g.name} the same file")
        if prog not in ON_A_BUS and runs and os.path.exists("/dev/full"):
            # With every output it can write on its own: none of them may be left behind.
            extra = []
            for i, g in enumerate(outputs):
                if not CONTEXT.get((prog, g.name)) and (prog, g.name) != ("replay", "--plant-side") and \
                        not set(g.names) & base_flags:
                    extra += [g.name, f"out{i}"]
            case(base + extra, "standard output", (BAD_INPUT,), "stdout /dev/full", stdout_path="/dev/full")
        summary[prog] = (len(flags), n_cases)
    return summary
