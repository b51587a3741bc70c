"""hexvolume-render on corrupt files: mutated copies of the shipped datasets (one per
format: legacy binary .vtk, .vts with base64 appended data, .vtu with raw appended
data, compressed and not, Exodus .ex2) go through the CLI, each a tiny render (16x16,
one timed frame). Every run must end with exit status 0, or 2 and exactly one line on
stderr; none by a signal, none with status 1 (the renderer failing on a file that
passed as good), none with an OpenGL error.

Mutations, from one seeded generator (the same mutants on every run): bytes set or
bit-flipped (half of them in the file's header: XML, netCDF header, legacy keyword
lines), truncation, a number of the text header edited (counts, extents, offsets made
huge, negative, off by one), and a binary count made huge: a compressed block header
of the XML appended data (raw or base64), or a 32-bit word of the netCDF header.

Environment: HEXVOLUME_RENDER, HEXVOLUME_DATA_DIR; HEXVOLUME_FUZZ_MUTANTS (per file),
HEXVOLUME_FUZZ_METHOD (the CLI's --method; the sanitized tree uses the CPU reference,
which needs no window), HEXVOLUME_FUZZ_SEED (each file's mutants come from their own
generator, so a smaller count runs the first mutants of a larger one),
HEXVOLUME_FUZZ_SANITIZER_LOGS (set in the sanitized tree: the sanitizers write their
reports to files, any report fails the run, and a signal is left to kill the process as
it would unsanitized). Mutants live in a temporary folder; the ones that fail are copied
to HEXVOLUME_TEST_OUTPUT_DIR/fuzz-failures to reproduce."""
import base64
import concurrent.futures
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

exe = os.environ["HEXVOLUME_RENDER"]
data = os.environ["HEXVOLUME_DATA_DIR"]
out = os.environ.get("HEXVOLUME_TEST_OUTPUT_DIR", tempfile.gettempdir())
per_file = int(os.environ.get("HEXVOLUME_FUZZ_MUTANTS", "200"))
method = os.environ.get("HEXVOLUME_FUZZ_METHOD", "quadrature")
seed = int(os.environ.get("HEXVOLUME_FUZZ_SEED", "18"))
sanitizer_logs = bool(os.environ.get("HEXVOLUME_FUZZ_SANITIZER_LOGS"))
# Past the reading process's CPU budget (a minute and a second per MB) on loaded cores.
run_timeout = 300

# (file, its share of the mutants): one per format; the uncompressed .vtu exposes
# connectivity and offsets to byte edits, the compressed one its block headers.
datasets = [
    ("office/office.binary.vtk", 1.0),
    ("bluntfin/bluntfin.vts", 1.0),
    ("disk_out_ref/disk_out_ref.vtu", 1.0),
    ("patch_antenna/patch_antenna.vtu", 0.5),
    ("disk_out_ref/disk_out_ref.ex2", 1.5),
]

HUGE_TEXT = [b"0", b"-1", b"1", b"2147483647", b"2147483648", b"4294967295", b"4294967296",
             b"9223372036854775807", b"18446744073709551616", b"99999999999999999999", b"1e9", b"-2147483648"]
HUGE_WORDS = [0, 1, 0x7FFFFFFF, 0x80000000, 0xFFFFFFFF, 0x10000, 0xFFFF]


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def header_end(blob):
    """Where the structure ends and bulk data begins (a guess good enough for biasing)."""
    if blob.startswith(b"CDF"):
        return min(len(blob), 12288)  # the netCDF header of disk_out_ref.ex2 is ~10 KB
    at = blob.find(b"<AppendedData")
    if at >= 0:
        return blob.find(b"_", at) + 1
    return min(len(blob), 512)


def legacy_keyword_lines(blob):
    """Spans of the legacy format's keyword lines (DIMENSIONS 21 20 20, POINTS 8400 float...)."""
    return [m.span() for m in re.finditer(
        rb"(?m)^(DIMENSIONS|POINTS|CELLS|CELL_TYPES|POINT_DATA|CELL_DATA|SCALARS|VECTORS|NORMALS|"
        rb"TENSORS|FIELD|LOOKUP_TABLE|SPACING|ORIGIN|OFFSETS|CONNECTIVITY|METADATA)\b[^\n]*", blob)]


def flip_bytes(blob, rng):
    b = bytearray(blob)
    end = header_end(blob)
    for _ in range(rng.choice([1, 1, 2, 3, 8, 32])):
        at = rng.randrange(end) if rng.random() < 0.5 else rng.randrange(len(b))
        b[at] = rng.randrange(256) if rng.random() < 0.5 else b[at] ^ (1 << rng.randrange(8))
    return bytes(b), "bytes"


def truncate(blob, rng):
    end = header_end(blob)
    cut = rng.randrange(1, end) if rng.random() < 0.3 else rng.randrange(1, len(blob))
    return blob[:cut], "truncated at %d" % cut


def edit_text_number(blob, rng):
    if blob.startswith(b"CDF"):
        return edit_binary_count(blob, rng)
    end = header_end(blob)
    spans = legacy_keyword_lines(blob) if not blob.lstrip().startswith(b"<") else [(0, end)]
    numbers = [(a + m.start(), a + m.end()) for a, e in spans for m in re.finditer(rb"-?\d+", blob[a:e])]
    if not numbers:
        return flip_bytes(blob, rng)
    s, e = rng.choice(numbers)
    value = int(blob[s:e])
    new = rng.choice(HUGE_TEXT + [str(value + 1).encode(), str(value - 1).encode(), str(value * 1000).encode()])
    return blob[:s] + new + blob[e:], "number %s -> %s" % (blob[s:e].decode(), new.decode())


def edit_binary_count(blob, rng):
    """A count of a binary header made huge (or zero, or off by one)."""
    if blob.startswith(b"CDF"):
        # Big-endian 32-bit words of the netCDF header: dimension lengths, counts of
        # attributes and variables, sizes, begin offsets. Words that are small are the
        # likely counts.
        end = header_end(blob)
        words = [at for at in range(4, end - 4, 4) if struct.unpack(">I", blob[at:at + 4])[0] < 1 << 20]
        at = rng.choice(words)
        old = struct.unpack(">I", blob[at:at + 4])[0]
        new = rng.choice(HUGE_WORDS + [old + 1, max(old - 1, 0), old * 1000 & 0xFFFFFFFF])
        return blob[:at] + struct.pack(">I", new) + blob[at + 4:], "netCDF word at %d: %d -> %d" % (at, old, new)
    start = header_end(blob)
    offsets = [int(m.group(1)) for m in re.finditer(rb'offset="\s*(\d+)\s*"', blob[:start])]
    if not offsets or start <= 0:
        return flip_bytes(blob, rng)
    wide = b'header_type="UInt64"' in blob[:start]
    size, fmt = (8, "<Q") if wide else (4, "<I")
    base64_encoded = b'encoding="base64"' in blob[:start]
    offset = rng.choice(offsets)
    index = rng.randrange(4)  # blocks, block size, last block size, first compressed size
    new = rng.choice([0, 1, 2**31 - 1, 2**32 - 1, 2**40 if wide else 2**31, 2**63 - 1 if wide else 2**32 - 2])
    at = start + offset
    if not base64_encoded:
        if at + size * (index + 1) > len(blob):
            return flip_bytes(blob, rng)
        return (blob[:at + size * index] + struct.pack(fmt, new) + blob[at + size * (index + 1):],
                "raw block header word %d at offset %d -> %d" % (index, offset, new))
    # base64: the header is encoded on its own; decode enough of it, edit, re-encode to
    # the same length.
    chars = 4 * ((size * 4 + 2) // 3)
    header = bytearray(base64.b64decode(blob[at:at + chars] + b"=" * (-chars % 4))[:size * 4])
    if len(header) < size * (index + 1):
        return flip_bytes(blob, rng)
    header[size * index:size * (index + 1)] = struct.pack(fmt, new)
    encoded = base64.b64encode(bytes(header))[:chars]
    return (blob[:at] + encoded + blob[at + len(encoded):],
            "base64 block header word %d at offset %d -> %d" % (index, offset, new))


mutators = [flip_bytes, flip_bytes, truncate, edit_text_number, edit_text_number, edit_binary_count]


def sanitizer_environment(logs):
    env = dict(os.environ)
    env["ASAN_OPTIONS"] = ":".join(filter(None, [
        # The unsanitized CLI gives its reading process a 4 GiB address-space budget,
        # which ASan's shadow memory rules out: its allocator's limit stands in for it.
        # malloc past it returns null as it would there; operator new cannot, so ASan
        # reports and aborts instead of throwing: such a report is the budget at work,
        # not a memory error (see allocator_limit below).
        os.environ.get("ASAN_OPTIONS", ""), "handle_segv=0", "handle_sigbus=0", "handle_sigfpe=0",
        "allocator_may_return_null=1", "max_allocation_size_mb=4096",
        "log_path=" + os.path.join(logs, "asan")]))
    env["UBSAN_OPTIONS"] = ":".join(filter(None, [
        os.environ.get("UBSAN_OPTIONS", ""), "log_path=" + os.path.join(logs, "ubsan")]))
    return env


def allocator_limit(report):
    """An ASan report that is only an allocation past the limit set above: one error
    saying so (operator new), or only warnings that an allocation failed (malloc, which
    then returns null: the reader reports it, the file is refused)."""
    lines = [l for l in report.splitlines() if l.strip()]
    errors = [l for l in lines if "ERROR: AddressSanitizer" in l]
    if errors:
        return len(errors) == 1 and ("exceeds maximum supported size" in errors[0] or
                                     "allocator is out of memory" in errors[0])
    return bool(lines) and all("WARNING: AddressSanitizer failed to allocate" in l for l in lines)


def run(path, png):
    start = time.monotonic()
    logs = path + ".logs"
    env = None
    if sanitizer_logs:
        os.makedirs(logs)
        env = sanitizer_environment(logs)
    # A session of its own, so that a run past the timeout goes with its reading process.
    p = subprocess.Popen([exe, path, "--size", "16x16", "--frames", "1", "--method", method, "--output", png],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, errors="replace", env=env,
                         start_new_session=True)
    try:
        _, stderr = p.communicate(timeout=run_timeout)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        rc, stderr = None, "timed out after %d s" % run_timeout
    if sanitizer_logs:
        for name in sorted(os.listdir(logs)):
            with open(os.path.join(logs, name), errors="replace") as f:
                text = f.read()
            if allocator_limit(text) and rc == 2:
                continue
            report = [l for l in text.splitlines() if l.strip()]
            rc, stderr = "report", "%s: %s" % (name, " | ".join(report[:12]))
            break
        shutil.rmtree(logs)
    return rc, stderr, time.monotonic() - start


def check(rc, stderr):
    """'' if the outcome is one the CLI may have, else what is wrong with it."""
    lines = [l for l in stderr.splitlines() if l.strip()]
    if rc is None or rc == "report":
        return stderr
    if rc < 0:
        return "killed by signal %d, stderr ending %r" % (-rc, lines[-6:])
    if rc not in (0, 2):
        return "exit status %d: %r" % (rc, lines[-3:])
    if any("OpenGL error" in l for l in lines):
        return "an OpenGL error: %r" % lines
    if rc == 2 and (len(lines) != 1 or not lines[0].startswith("hexvolume-render: ")):
        return "exit status 2 with %d lines on stderr: %r" % (len(lines), lines[:4])
    return ""


started = time.monotonic()
workdir = tempfile.mkdtemp(prefix="hexvolume-fuzz-")
failures_dir = os.path.join(out, "fuzz-failures")
shutil.rmtree(failures_dir, ignore_errors=True)
failures = []
summary = []
total = total_rendered = 0
try:
    for name, share in datasets:
        source = os.path.join(data, name)
        with open(source, "rb") as f:
            blob = f.read()
        ext = os.path.splitext(name)[1]
        count = max(1, int(round(per_file * share)))
        # The file itself first: a harness in which every run fails to read would pass
        # every check below.
        rc, stderr, seconds = run(source, os.path.join(workdir, "original.png"))
        if rc != 0:
            fail("%s unmutated: exit %r: %s" % (name, rc, stderr.strip()))
        rng = random.Random("%d %s" % (seed, name))
        mutants = []
        for i in range(count):
            mutated, what = rng.choice(mutators)(blob, rng)
            path = os.path.join(workdir, "%s-%03d%s" % (os.path.basename(name).split(".")[0], i, ext))
            with open(path, "wb") as f:
                f.write(mutated)
            mutants.append((path, what))
        outcomes = {0: 0, 2: 0}
        crashed_readers = 0
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            results = list(pool.map(lambda m: run(m[0], m[0] + ".png"), mutants))
        slowest = 0.0
        for (path, what), (rc, stderr, seconds) in zip(mutants, results):
            slowest = max(slowest, seconds)
            problem = check(rc, stderr)
            if problem:
                os.makedirs(failures_dir, exist_ok=True)
                shutil.copy(path, failures_dir)
                # Once more, alone: whether the mutant does it every time or the machine
                # did (a SIGABRT of the CLI on a loaded machine was VTK aborting when the
                # shared Xvfb refused a connection; the CLI now opens the display itself).
                again = check(*run(path, path + ".again.png")[:2]) or "fine"
                failures.append("%s (%s): %s; run again: %s" % (os.path.basename(path), what, problem, again))
                continue
            outcomes[rc] += 1
            crashed_readers += "the reader crashed" in stderr
            os.remove(path)
        line = "%s: %d mutants, %d rendered (exit 0), %d refused (exit 2; %d of them crashed the reading process), " \
               "slowest run %.1f s" % (name, count, outcomes[0], outcomes[2], crashed_readers, slowest)
        print(line)
        summary.append(line)
        total_rendered += outcomes[0]
        total += count
        # The mutations bite: some mutants of each file are refused. (Some of them also
        # render, but not for every file: a flipped byte of zlib-compressed data fails
        # its checksum.)
        if count >= 10 and outcomes[2] == 0:
            failures.append("%s: none of %d mutants refused" % (name, count))
finally:
    shutil.rmtree(workdir, ignore_errors=True)
print("%d mutants of %d files in %.0f s, %d rendered" % (total, len(datasets), time.monotonic() - started,
                                                        total_rendered))
# ... and over all files, a fair share still renders: the render stage sees corrupt data.
if total >= 50 and total_rendered < total // 10:
    failures.append("only %d of %d mutants rendered" % (total_rendered, total))
for f in failures:
    print("  ", f)
if failures:
    fail("%d mutants ended badly (copies in %s)" % (len(failures), failures_dir))
print("OK")
