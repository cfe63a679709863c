#!/usr/bin/env python3
"""Size and worst stack depth of a firmware image; fails when the tick's stack exceeds a budget.

Stack depth: the call graph GCC writes with -fcallgraph-info=su (one .ci file per object, with
each function's frame from -fstack-usage) is walked from the root (the control tick,
FlightTask::step); the depth of a path is the sum of its frames, the worst path is reported.
Indirect calls (the CanPort and the stage probe are virtual) are resolved to the functions
given by --indirect (the image's CanPort implementation). Functions without call-graph data
(newlib's libm and string functions, libgcc, the C library's start-up) are read from the linked
image's disassembly (--objdump): every instruction that lowers sp (push, vpush, stmdb sp!, sub
sp, a pre-decrementing store to sp) adds to the frame, and every bl/b to another function's
start is a callee (a tail call counted as if nested: an upper bound). A library function whose
frame cannot be read that way (an indirect call, sp set from a register) fails the report.

Two numbers: the tick's stack (from --root, what the budget limits) and a bound on the whole
stack (from --entry, the start-up code, plus the deepest interrupt handler of --isr on top of
an exception frame with the FPU context, 26 words and 4 bytes of alignment: the handlers share
one priority, so they do not nest). The measured high-water mark (the start-up paints the
stack) must not exceed the second.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

NODE = re.compile(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"')
EDGE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
FRAME = re.compile(r'(\d+) bytes \((static|dynamic|dynamic,bounded)\)')


def load_graph(root_dir, exclude=()):
    frames, kinds, edges = {}, {}, {}
    for ci in pathlib.Path(root_dir).rglob('*.ci'):
        if any(re.search(x, str(ci)) for x in exclude):
            continue  # another image's own objects (e.g. its own app_main)
        text = ci.read_text(errors='replace')
        for title, label in NODE.findall(text):
            m = FRAME.search(label.replace('\\n', '\n'))
            if m:
                frames[title] = max(frames.get(title, 0), int(m.group(1)))
                kinds[title] = m.group(2)
        for src, dst in EDGE.findall(text):
            edges.setdefault(src, set()).add(dst)
    return frames, kinds, edges


INSN = re.compile(r'^\s*[0-9a-f]+:\s+(\S+)\s*(.*)$')
FUNC = re.compile(r'^[0-9a-f]+ <([^>]+)>:$')
REGS = re.compile(r'\{([^}]*)\}')
IMM = re.compile(r'#(-?\d+)')
CALL = re.compile(r'^[0-9a-f]+ <([^>+]+)>$')


def reg_count(operands):
    m = REGS.search(operands)
    if not m:
        return 0
    n = 0
    for part in m.group(1).split(','):
        part = part.strip()
        if '-' in part:
            a, b = part.split('-')
            n += int(b.strip()[1:]) - int(a.strip()[1:]) + 1
        elif part:
            n += 1
    return n


def disassembly_frames(objdump, image):
    """Frame [bytes] and callees of every function in the image, from its instructions."""
    text = subprocess.run([objdump, '-d', '--no-show-raw-insn', image], check=True,
                          capture_output=True, text=True).stdout
    frames, calls, unreadable = {}, {}, {}
    fn = None
    for line in text.splitlines():
        m = FUNC.match(line)
        if m:
            fn = m.group(1)
            frames[fn], calls[fn] = 0, set()
            continue
        m = INSN.match(line)
        if not m or fn is None:
            continue
        op, args = m.group(1), m.group(2).split('@')[0].strip()
        base = op.split('.')[0]
        if base == 'push':
            frames[fn] += 4 * reg_count(args)
        elif base == 'vpush':
            frames[fn] += (8 if REGS.search(args) and 'd' in REGS.search(args).group(1) else 4) * reg_count(args)
        elif base in ('stmdb', 'stmfd') and args.startswith('sp!'):
            frames[fn] += 4 * reg_count(args)
        elif base in ('vstmdb',) and args.startswith('sp!'):
            frames[fn] += (8 if 'd' in REGS.search(args).group(1) else 4) * reg_count(args)
        elif base in ('sub', 'subw') and re.match(r'sp,\s*(sp,\s*)?#', args):
            frames[fn] += abs(int(IMM.search(args).group(1)))
        elif base in ('str', 'strd', 'vstr') and re.search(r'\[sp, #-(\d+)\]!', args):
            frames[fn] += int(re.search(r'\[sp, #-(\d+)\]!', args).group(1))
        elif base in ('mov', 'add', 'sub') and re.match(r'sp,\s*r', args):
            unreadable[fn] = line.strip()
        elif base in ('bl', 'blx') or re.fullmatch(r'b(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?', base):
            if re.match(r'^(r\d+|lr|ip)$', args):
                unreadable[fn] = line.strip()
                continue
            c = CALL.match(args)
            if c and c.group(1) != fn:
                calls[fn].add(c.group(1))
    return frames, calls, unreadable


def resolve_indirect(fn, frames, rules):
    targets, none = set(), False
    for caller_re, target_re in rules:
        if re.search(caller_re, fn):
            if target_re == '-':  # checked in main: the call has no target in this image
                none = True
                continue
            targets |= {f for f in frames if re.search(target_re, f)}
    if not targets and not none:
        raise SystemExit(f'image_report: {fn} makes an indirect call no --indirect rule resolves')
    return targets


def worst_path(root, frames, edges, rules, lib):
    memo, unknown, absent = {}, set(), set()
    lib_frames, lib_calls, unreadable = lib

    def lib_depth(fn, stack):
        if fn in memo:
            return memo[fn]
        if fn in stack:
            raise SystemExit(f'image_report: recursion through {fn} (library): no static stack bound')
        if fn not in lib_frames:
            # Called in an object's call graph but not linked: a caller in another image's
            # object, or an inline copy the image does not keep. It cannot run here.
            absent.add(fn)
            return (0, [])
        if fn in unreadable:
            raise SystemExit(f'image_report: the frame of {fn} cannot be read from its code: {unreadable[fn]}')
        best = (0, [])
        for c in sorted(lib_calls.get(fn, ())):
            d = depth(c, stack | {fn}) if (c in frames or c in edges) else lib_depth(c, stack | {fn})
            if d[0] > best[0]:
                best = d
        result = (lib_frames[fn] + best[0], [fn] + best[1])
        memo[fn] = result
        return result

    def depth(fn, stack):
        if fn in memo:
            return memo[fn]
        if fn in stack:
            raise SystemExit(f'recursion through {fn}: no static stack bound')
        callees = set(edges.get(fn, ()))
        if '__indirect_call' in callees:
            callees.discard('__indirect_call')
            callees |= resolve_indirect(fn, frames, rules)
        best = (0, [])
        for c in sorted(callees):
            if c not in frames and c not in edges:
                unknown.add(c)
                d = lib_depth(c, stack | {fn})
            else:
                d = depth(c, stack | {fn})
            if d[0] > best[0]:
                best = d
        result = (frames.get(fn, 0) + best[0], [fn] + best[1])
        memo[fn] = result
        return result

    total, path = depth(root, frozenset())
    return total, path, sorted(unknown - absent)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--image', required=True)
    ap.add_argument('--size', required=True)
    ap.add_argument('--nm', required=True)
    ap.add_argument('--objects', required=True, help='build tree with the .ci files')
    ap.add_argument('--exclude-objects', action='append', default=[], metavar='PATH_RE',
                    help='call-graph files of other images in the tree (their own main)')
    ap.add_argument('--root', required=True)
    ap.add_argument('--indirect', action='append', default=[], metavar='CALLER_RE=TARGET_RE',
                    help='the functions an indirect call in a matching caller may reach')
    ap.add_argument('--objdump', required=True, help='reads the library functions\' frames')
    ap.add_argument('--entry', required=True, help='the start-up function (the whole stack)')
    ap.add_argument('--isr', action='append', default=[], help='an interrupt handler the image enables')
    ap.add_argument('--budget', type=int, required=True, help='bytes')
    ap.add_argument('--out', required=True)
    a = ap.parse_args()

    out = subprocess.run([a.size, '-A', a.image], check=True, capture_output=True, text=True).stdout
    sections = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith('.') and parts[1].isdigit():
            sections[parts[0]] = int(parts[1])
    text = sections.get('.text', 0) + sections.get('.ARM.exidx', 0)
    data = sections.get('.data', 0)
    bss = sections.get('.bss', 0)
    stack = sections.get('.stack', 0)
    frames, kinds, edges = load_graph(a.objects, a.exclude_objects)
    if a.root not in frames:
        sys.exit(f'image_report: no call-graph data for {a.root} (built without -fcallgraph-info=su?)')
    rules = [tuple(r.split('=', 1)) for r in a.indirect]
    # The start-up calls the static constructors through .init_array; '-' says there are none.
    if any(t == '-' for _, t in rules) and sections.get('.init_array', 0) != 0:
        sys.exit('image_report: the image has static constructors (.init_array): resolve the start-up\'s indirect call')
    lib = disassembly_frames(a.objdump, a.image)
    total, path, unknown = worst_path(a.root, frames, edges, rules, lib)
    entry_total, entry_path, entry_unknown = worst_path(a.entry, frames, edges, rules, lib)
    if a.root not in entry_path and entry_total < total:
        sys.exit(f'image_report: {a.entry} does not reach {a.root}')
    isr_depth, isr_path = 0, []
    for h in a.isr:
        d, p, _ = worst_path(h, frames, edges, rules, lib)
        if d >= isr_depth:
            isr_depth, isr_path = d, p
    exception_frame = 26 * 4 + 4  # r0-r3, r12, lr, pc, xPSR, s0-s15, FPSCR, reserved; alignment
    bound = entry_total + exception_frame + isr_depth
    dynamic = [f for f in path if kinds.get(f, 'static') != 'static']
    demangled = subprocess.run(['c++filt'], input='\n'.join(path), capture_output=True,
                               text=True).stdout.splitlines() or path
    report = {
        'image': a.image, 'text': text, 'data': data, 'bss': bss, 'stack_reserved': stack,
        'tick_stack_bytes': total, 'tick_stack_budget': a.budget,
        'worst_path': [{'function': d, 'frame': frames.get(f, 0)} for f, d in zip(path, demangled)],
        'dynamic_frames_on_path': dynamic,
        'not_in_call_graph': unknown,
        'library_frames': {f: lib[0][f] for f in sorted(set(unknown) | set(entry_unknown)) if f in lib[0]},
        'stack_bound_bytes': bound,
        'stack_bound_parts': {'entry': a.entry, 'entry_path_bytes': entry_total,
                              'exception_frame_bytes': exception_frame,
                              'isr': isr_path[0] if isr_path else None, 'isr_bytes': isr_depth},
    }
    pathlib.Path(a.out).write_text(json.dumps(report, indent=1) + '\n')
    print(f'{pathlib.Path(a.image).name}: text {text} B, data {data} B, bss {bss} B, '
          f'stack reserved {stack} B; '
          f'tick stack {total} B (budget {a.budget} B) over {len(path)} frames; '
          f'{len(unknown)} library functions read from the image; '
          f'whole stack at most {bound} B (from {a.entry}, with an interrupt)')
    if total > a.budget:
        for f, d in zip(path, demangled):
            print(f'  {frames.get(f, 0):6d}  {d}')
        sys.exit(f'image_report: the tick needs {total} B of stack, above the budget of {a.budget} B')
    if stack and bound > stack:
        sys.exit(f'image_report: the stack may need {bound} B, above the {stack} B the linker script reserves')
    if dynamic:
        sys.exit(f'image_report: dynamic stack frames on the worst path: {dynamic}')


if __name__ == '__main__':
    main()
