#!/usr/bin/env python3
"""`make embedded` (docs/embedded.md): the generated controller of two committed systems,
cross-compiled for a Cortex-M7 (bare metal, newlib, no heap, QEMU mps2-an500) and for aarch64
Linux (static, qemu-aarch64), replaying a host closed-loop trace; one JSON line per target,
system and controller. Exits 1 when a build, a run or a check fails.

Every step is a process started with an argument list (no shell). The checks:
- each target reproduces every host command: abs / peak <= 1e-12 and no status differs;
- the Cortex-M7 link refuses malloc, operator new and printf (the stdio buffer and the float
  conversion allocate), while the same probe without the call links;
- the Cortex-M7's stack high-water mark stays below the linker script's STACK_SIZE;
- the comparison itself can fail: a copy of a trace with one host command moved by 1e-9 of the
  run's peak must be reported as above the limit, at that sample.
"""
import argparse
import os
import re
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SYSTEMS = [("vertical_coin", "pcdgen_sys_vertical_coin"), ("wmr_formation4", "pcdgen_sys_wmr_formation4")]
CONTROLLERS = ["pbvc", "pbsc"]
REL_LIMIT = 1e-12
COUNTED_UPDATES = 200  # the first updates of each trace, counted instruction by instruction
M7_STACK_SIZE = 64 * 1024  # mps2_an500.ld's STACK_SIZE
# -icount shift=6: every instruction advances QEMU's virtual clock by 2^6 ns; SysTick runs at the
# board's 25 MHz core clock, so 1.6 ticks per instruction (tick_clock() in platform.hpp).
ICOUNT_SHIFT = 6
TICKS_PER_INSTRUCTION = 25e6 * (2 ** ICOUNT_SHIFT) * 1e-9
# The ticks also hold the marker calls and the clock's read (~17 instructions an update here), so
# the two counts of the first updates agree to this fraction, not exactly.
TICK_AGREEMENT = 0.02

INCLUDES = ["-I" + os.path.join(ROOT, "runtime"), "-I" + os.path.join(ROOT, "generated"), "-I" + HERE,
            "-I/usr/include/eigen3"]
M7_ARCH = ["-mcpu=cortex-m7", "-mfpu=fpv5-d16", "-mfloat-abi=hard", "-mthumb"]
# The controller's flags as the issue fixes them, plus -DNDEBUG (the project's Release build has
# it: Eigen's range checks off) and sections per function so that --gc-sections drops the unused.
M7_CXX = ["arm-none-eabi-g++", "-std=c++20", *M7_ARCH, "-fno-exceptions", "-fno-rtti", "-O2", "-DNDEBUG",
          "-ffunction-sections", "-fdata-sections"]
M7_CC = ["arm-none-eabi-gcc", *M7_ARCH, "-O2", "-ffunction-sections", "-fdata-sections"]
# Linked by gcc, not g++: neither libstdc++ nor libsupc++ is on the line, so exceptions, RTTI and
# operator new cannot link. The --wrap names send malloc's family to __wrap_* symbols nothing
# defines, and no _sbrk exists, so newlib's own allocating calls (stdio) cannot link either.
M7_LINK = ["arm-none-eabi-gcc", *M7_ARCH, "-nostartfiles", "-T", os.path.join(HERE, "mps2_an500.ld"),
           "-Wl,--gc-sections", "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free"]
M7_LIBS = ["-Wl,--start-group", "-lm", "-lc", "-lgcc", "-Wl,--end-group"]
# A Raspberry Pi 4 or 5 class core; static, so qemu-aarch64 needs no aarch64 root file system.
A64_CXX = ["aarch64-linux-gnu-g++", "-std=c++20", "-march=armv8-a", "-mtune=cortex-a72", "-fno-exceptions",
           "-fno-rtti", "-O2", "-DNDEBUG", "-static"]
HOST_CXX = ["g++", "-std=c++20", "-O2"]


class Failure(Exception):
    pass


def run(argv, **kw):
    """The process's stdout and stderr, joined: QEMU writes the semihosting console to stderr."""
    done = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if done.returncode != 0:
        raise Failure("{} exited {}:\n{}{}".format(" ".join(argv), done.returncode, done.stdout, done.stderr))
    return done.stdout + done.stderr


def system_defines(name, namespace):
    return ['-DPCDGEN_EMBEDDED_HEADER="{0}/{0}.hpp"'.format(name), "-DPCDGEN_EMBEDDED_NS=" + namespace]


def build_m7_support(out):
    startup = os.path.join(out, "startup_m7.o")
    platform = os.path.join(out, "platform_semihosting.o")
    run(M7_CC + ["-c", os.path.join(HERE, "startup_m7.c"), "-o", startup])
    run(M7_CXX + ["-c", os.path.join(HERE, "platform_semihosting.cpp"), "-o", platform])
    return [startup, platform]


def check_no_heap(out, support):
    """Each probe must link without its call and fail to link with it, naming the missing symbol."""
    source = os.path.join(HERE, "heap_probe.cpp")
    for probe, symbol in [("MALLOC", "__wrap_malloc"), ("NEW", "operator new"), ("PRINTF", "_sbrk")]:
        for with_call in (False, True):
            obj = os.path.join(out, "heap_probe_{}_{}.o".format(probe.lower(), int(with_call)))
            defines = ["-DPCDGEN_PROBE_" + probe] if with_call else []
            run(M7_CXX + defines + ["-c", source, "-o", obj])
            link = subprocess.run(M7_LINK + support + [obj] + M7_LIBS + ["-o", obj + ".elf"],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if not with_call and link.returncode != 0:
                raise Failure("heap probe {} without the call does not link:\n{}".format(probe, link.stdout))
            if with_call and (link.returncode == 0 or symbol not in link.stdout):
                raise Failure("a Cortex-M7 program calling {} linked, or failed without naming {}:\n{}".format(
                    probe.lower(), symbol, link.stdout))
    print("embedded: cortex-m7: malloc, new and printf refused at link time (no heap)", flush=True)


def sizes(size_tool, elf):
    text, data, bss = (int(v) for v in run([size_tool, elf]).splitlines()[1].split()[:3])  # Berkeley format
    return text + data, data + bss


def object_bytes(nm_tool, elf, name):
    """The size of the static object `name` (the harness's ControlLoop) from the symbol table."""
    for line in run([nm_tool, "-S", "-C", elf]).splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[3] == name:
            return int(parts[1], 16)
    raise Failure("{}: no symbol {}".format(elf, name))


def parse_result(output, what):
    m = re.search(r"result samples=(\d+) rel=0x([0-9a-f]{16}) pointwise=0x([0-9a-f]{16}) abs=0x([0-9a-f]{16}) "
                  r"peak=0x([0-9a-f]{16}) worst=(\d+) status_mismatch=(\d+) stack=(\d+) update_stack=(\d+) "
                  r"ticks=(\d+) ticks_max=(\d+)", output)
    if not m:
        raise Failure("{}: no result line in:\n{}".format(what, output))
    as_double = lambda h: struct.unpack("<d", bytes.fromhex(h)[::-1])[0]
    return {"samples": int(m.group(1)), "rel": as_double(m.group(2)), "pointwise": as_double(m.group(3)),
            "abs": as_double(m.group(4)), "peak": as_double(m.group(5)), "worst": int(m.group(6)),
            "status_mismatch": int(m.group(7)), "stack": int(m.group(8)), "update_stack": int(m.group(9)),
            "ticks": int(m.group(10)), "ticks_max": int(m.group(11))}


def count_instructions(qemu, program, what):
    """Instructions executed between pcdgen_count_begin's return and pcdgen_count_end's call, per
    update, from QEMU's log of every executed translation block with one instruction per block
    (-singlestep -d nochain,exec): each line names the function of its guest pc. The log goes
    through a pipe, never to disk. Returns the counts and the run's result line."""
    read_end, write_end = os.pipe()
    argv = qemu + ["-singlestep", "-d", "nochain,exec", "-D", "/dev/fd/{}".format(write_end)] + program
    proc = subprocess.Popen(argv, pass_fds=(write_end,),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    os.close(write_end)
    counts, inside, n, previous = [], False, 0, ""
    with os.fdopen(read_end, "rb", buffering=1 << 20) as log:
        for line in log:
            if not line.startswith(b"Trace "):
                continue
            function = line.rsplit(b"] ", 1)[-1].strip()
            if function == b"pcdgen_count_end" and inside:
                counts.append(n)
                inside = False
            elif inside:
                n += 1
            elif previous == b"pcdgen_count_begin" and function != b"pcdgen_count_begin":
                inside, n = True, 1
            previous = function
    out, err = proc.communicate()
    if proc.returncode != 0 or not counts:
        raise Failure("{}: the counting run failed ({}):\n{}{}".format(what, proc.returncode, out.decode(),
                                                                        err.decode()))
    return counts, parse_result(out.decode() + err.decode(), what + " (counting run)")


TRACE_HEADER = struct.Struct("<6I2d")  # trace_format.hpp's TraceHeader


def corrupt_trace(trace, copy, sample):
    """A copy of `trace` whose host command u_0 at `sample` is moved by 1e-9 of the run's peak."""
    with open(trace, "rb") as f:
        data = bytearray(f.read())
    _, _, n, ni, samples, _, _, _ = TRACE_HEADER.unpack_from(data)
    doubles = 1 + 2 * n + ni + 1
    us = [struct.unpack_from("<{}d".format(ni), data, TRACE_HEADER.size + 8 * (k * doubles + 1 + 2 * n))
          for k in range(samples)]
    peak = max(abs(v) for u in us for v in u)
    at = TRACE_HEADER.size + 8 * (sample * doubles + 1 + 2 * n)
    struct.pack_into("<d", data, at, struct.unpack_from("<d", data, at)[0] + 1e-9 * peak)
    with open(copy, "wb") as f:
        f.write(data)


def json_line(target, system, controller, flash, ram, loop_bytes, result, counts, run_counts):
    fields = [("target", target), ("system", system), ("controller", controller), ("flash_bytes", flash),
              ("ram_bytes", ram), ("control_loop_bytes", loop_bytes), ("stack_bytes", result["stack"]),
              ("update_stack_bytes", result["update_stack"]),
              ("instructions_per_update", round(sum(counts) / len(counts))),
              ("instructions_per_update_max", max(counts)), ("counted_updates", len(counts)),
              ("instructions_per_update_run", run_counts[0]), ("instructions_per_update_run_max", run_counts[1]),
              ("samples", result["samples"]), ("max_rel_diff", result["rel"]),
              ("max_pointwise_rel_diff", result["pointwise"]), ("max_abs_diff", result["abs"]),
              ("status_mismatches", result["status_mismatch"])]

    def value(v):
        if v is None:
            return "null"
        if isinstance(v, str):
            return '"{}"'.format(v)
        if isinstance(v, float):
            return "{:.3e}".format(v)
        return str(v)

    return "{" + ", ".join('"{}": {}'.format(k, value(v)) for k, v in fields) + "}"


def run_counts_m7(result, counts, counting, what):
    """The whole run's mean and largest instructions per update from the SysTick ticks under
    -icount, after checking the conversion against the exact count of the first updates."""
    exact = sum(counts)
    from_ticks = counting["ticks"] / TICKS_PER_INSTRUCTION
    if abs(from_ticks - exact) > TICK_AGREEMENT * exact:
        raise Failure("{}: SysTick under -icount gives {:.0f} instructions for the first {} updates, the "
                      "execution log {}".format(what, from_ticks, len(counts), exact))
    return (round(result["ticks"] / TICKS_PER_INSTRUCTION / result["samples"]),
            round(result["ticks_max"] / TICKS_PER_INSTRUCTION))


def check(result, what):
    if not (result["rel"] <= REL_LIMIT):
        raise Failure("{}: max_rel_diff {:.3e} > {:g} (sample {})".format(what, result["rel"], REL_LIMIT,
                                                                         result["worst"]))
    if result["status_mismatch"] != 0:
        raise Failure("{}: {} update statuses differ from the host's".format(what, result["status_mismatch"]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "embedded"))
    args = parser.parse_args()
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    start = time.monotonic()
    support = build_m7_support(out)
    check_no_heap(out, support)
    lines = []
    for name, namespace in SYSTEMS:
        defines = system_defines(name, namespace)
        recorder = os.path.join(out, "record_" + name)
        run(HOST_CXX + INCLUDES + defines + [os.path.join(HERE, "record_trace.cpp"), "-o", recorder])
        traces = {}
        for controller in CONTROLLERS:
            traces[controller] = os.path.join(out, "{}-{}.trace".format(name, controller))
            print("embedded: " + run([recorder, controller, traces[controller]]).strip(), flush=True)

        m7_obj = os.path.join(out, "replay_{}_m7.o".format(name))
        m7_elf = os.path.join(out, "replay_{}_m7.elf".format(name))
        run(M7_CXX + INCLUDES + defines + ["-c", os.path.join(HERE, "replay.cpp"), "-o", m7_obj])
        run(M7_LINK + support + [m7_obj] + M7_LIBS + ["-o", m7_elf])
        m7_flash, m7_ram = sizes("arm-none-eabi-size", m7_elf)
        m7_loop = object_bytes("arm-none-eabi-nm", m7_elf, "(anonymous namespace)::loop")

        a64 = os.path.join(out, "replay_{}_aarch64".format(name))
        run(A64_CXX + INCLUDES + defines + [os.path.join(HERE, "replay.cpp"), os.path.join(HERE, "platform_linux.cpp"),
                                            "-o", a64])
        a64_flash, a64_ram = sizes("aarch64-linux-gnu-size", a64)
        a64_loop = object_bytes("aarch64-linux-gnu-nm", a64, "(anonymous namespace)::loop")

        for controller in CONTROLLERS:
            trace = traces[controller]

            def m7(limit=None):
                semihosting = "enable=on,target=native,arg=replay,arg=" + trace
                semihosting += ",arg={}".format(limit) if limit else ""
                return ["qemu-system-arm", "-M", "mps2-an500", "-nographic", "-semihosting-config", semihosting,
                        "-kernel", m7_elf, "-icount", "shift={}".format(ICOUNT_SHIFT)]

            what = "cortex-m7 {} {}".format(name, controller)
            result = parse_result(run(m7(), timeout=600), what)
            check(result, what)
            if result["stack"] >= M7_STACK_SIZE:
                raise Failure("{}: the stack reached the bottom of its {} bytes".format(what, M7_STACK_SIZE))
            counts, counting = count_instructions(m7(limit=COUNTED_UPDATES), [], what)
            run_counts = run_counts_m7(result, counts, counting, what)
            if name == SYSTEMS[0][0] and controller == CONTROLLERS[-1]:
                corrupted, sample = os.path.join(out, "corrupted.trace"), 1234
                corrupt_trace(trace, corrupted, sample)
                bad = parse_result(run(["qemu-system-arm", "-M", "mps2-an500", "-nographic", "-semihosting-config",
                                        "enable=on,target=native,arg=replay,arg=" + corrupted, "-kernel", m7_elf]),
                                   what + " (corrupted trace)")
                if bad["rel"] <= REL_LIMIT or bad["worst"] != sample:
                    raise Failure("{}: a command moved by 1e-9 of the peak at sample {} went unseen ({:.3e} at {})"
                                  .format(what, sample, bad["rel"], bad["worst"]))
                print("embedded: cortex-m7: a host command moved by 1e-9 of the peak is caught ({:.2e} at sample {})"
                      .format(bad["rel"], bad["worst"]), flush=True)
            lines.append(json_line("cortex-m7", name, controller, m7_flash, m7_ram, m7_loop, result, counts,
                                   run_counts))
            print(lines[-1], flush=True)

            what = "aarch64-linux {} {}".format(name, controller)
            result = parse_result(run(["qemu-aarch64", a64, trace], timeout=600), what)
            check(result, what)
            # Linux's start-up frames above main are the C library's: its stack is counted from main.
            result["stack"] = result["update_stack"]
            counts, _ = count_instructions(["qemu-aarch64"], [a64, trace, str(COUNTED_UPDATES)], what)
            # qemu-user has no -icount: the whole run is not counted there.
            lines.append(json_line("aarch64-linux", name, controller, a64_flash, a64_ram, a64_loop, result, counts,
                                   (None, None)))
            print(lines[-1], flush=True)
    with open(os.path.join(out, "results.jsonl"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("embedded: {} runs passed in {:.0f} s; results in {}".format(len(lines), time.monotonic() - start,
                                                                     os.path.join(out, "results.jsonl")))


if __name__ == "__main__":
    try:
        main()
    except (Failure, subprocess.TimeoutExpired) as e:
        print("embedded: error: {}".format(e), file=sys.stderr)
        sys.exit(1)
