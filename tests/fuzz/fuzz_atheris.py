"""Coverage-guided fuzzing with atheris (libFuzzer), run once outside the suite (issue 17):
the command line's argv and the picture and mask readers, for a fixed time each.

    make fuzz                                   # 120 s each
    python tests/fuzz/fuzz_atheris.py cli 60    # one target, 60 s

It asserts what the hypothesis tests assert (``tests/cli/test_fuzz_cli.py``,
``tests/io/test_fuzz_readers.py``, whose helpers it uses): an argv is accepted or refused
with exit code 2 in one line ``zoopraxis: ...``, files unchanged; bytes are a picture or one
InputFileError naming the file. A violation stops the run with the input that caused it
(libFuzzer writes it to ``crash-<sha1>``); a clean run prints its counts.

atheris is not a dependency: ``pip install atheris==3.0.0`` (a cp311 wheel).
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

import atheris

TESTS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(TESTS / "cli"), str(TESTS / "io"), str(TESTS / "bad_inputs")]

with atheris.instrument_imports(include=["zoopraxis"]):
    import zoopraxis.cli.main  # noqa: F401
    import zoopraxis.io  # noqa: F401

import test_fuzz_cli as cli  # noqa: E402
import test_fuzz_readers as readers  # noqa: E402
from cases import tree_hash  # noqa: E402

COMMANDS = sorted(cli.COMMANDS)
POOL = cli.PATHS + cli.NUMBERS + cli.WORDS
COUNTS = {"runs": 0, "refused": 0, "accepted": 0, "reached the work": 0}


def argv_of(data: bytes) -> list[str]:
    """An argv from the fuzzer's bytes: a command, then tokens each an option of it, a value
    of the pool, or free text (the fuzzer's own strings)."""
    fdp = atheris.FuzzedDataProvider(data)
    path = COMMANDS[fdp.ConsumeIntInRange(0, len(COMMANDS) - 1)]
    options = [o for p in cli.COMMANDS[path] for o in list(getattr(p, "opts", [])) + list(getattr(p, "secondary_opts", []))
               if o.startswith("-")]
    argv = list(cli.GOOD[path]) if fdp.ConsumeBool() else list(path)
    for _ in range(fdp.ConsumeIntInRange(0, 8)):
        kind = fdp.ConsumeIntInRange(0, 3)
        if kind == 0 and options:
            argv.append(options[fdp.ConsumeIntInRange(0, len(options) - 1)])
        elif kind == 1:
            argv.append(POOL[fdp.ConsumeIntInRange(0, len(POOL) - 1)])
        else:
            argv.append(fdp.ConsumeUnicodeNoSurrogates(fdp.ConsumeIntInRange(0, 12)).replace("\x00", ""))
    return argv


def fuzz_cli(seconds: int) -> None:
    d = Path(tempfile.mkdtemp(prefix="zoopraxis-atheris-"))
    base = cli._world(d / "pristine")
    run = d / "w"
    shutil.copytree(base, run, symlinks=True)
    world = (None, base, run, tree_hash(base))
    import os

    os.chdir(run)
    os.environ["COLUMNS"] = "40"
    replaced = cli._replaced(cli.WORK)
    replaced.__enter__()

    def one(data: bytes) -> None:
        code = cli._check(world, argv_of(data))
        COUNTS["runs"] += 1
        COUNTS[{None: "reached the work", 0: "accepted"}.get(code, "refused")] += 1
        _report()

    _fuzz(one, seconds)


def fuzz_readers(seconds: int) -> None:
    corpus = Path(tempfile.mkdtemp(prefix="zoopraxis-atheris-seeds-"))
    for fmt, data in readers.SEEDS.items():
        (corpus / fmt.lower()).write_bytes(data)

    def one(data: bytes) -> None:
        COUNTS["runs"] += 1
        readers._read_both(data)
        _report()

    _fuzz(one, seconds, corpus)


T0 = [time.perf_counter(), 0.0]  # start, last report


def _report() -> None:
    now = time.perf_counter()
    if now - T0[1] > 10:
        T0[1] = now
        print(f"zoopraxis fuzz: {COUNTS} after {now - T0[0]:.0f} s", flush=True)


def _fuzz(one, seconds: int, corpus: Path | None = None) -> None:
    T0[:] = [time.perf_counter(), time.perf_counter()]
    args = [sys.argv[0], f"-max_total_time={seconds}", "-rss_limit_mb=4096", "-timeout=30"]
    atheris.Setup(args + ([str(corpus)] if corpus else []), one)
    atheris.Fuzz()


if __name__ == "__main__":
    target, seconds = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 120
    sys.argv[1:] = []
    {"cli": fuzz_cli, "readers": fuzz_readers}[target](seconds)
