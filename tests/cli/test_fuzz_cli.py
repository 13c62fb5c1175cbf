"""Fuzzing the command line (issue 17): any argv is either accepted (exit 0) or refused with
exit code 2 and exactly one line ``zoopraxis: ...`` on stderr, never a traceback, and a
refusal leaves every file as it was.

The argv are drawn from the app's own commands and options (read from the parser, so a new
option is fuzzed too), mangled names, values of every kind (numbers, NaN, infinities, huge,
negative, empty, unicode, paths that do not exist, are files, are folders, hold a newline),
repeated options, ``--`` and stray arguments. Everything runs in-process through
:func:`zoopraxis.cli.main.main`, in a small world of files (a four-snapshot project, masks,
a picture, a cut-out) restored whenever a command changed it.

Two tiers keep the budget: every command with its long work replaced by a sentinel (what
is fuzzed is the parsing and the checks before any work), and the cheap commands (``order``,
``skeleton``, ``extract`` of a picture, ``new``) run for real with their sizes capped.
"""

from __future__ import annotations

import io
import logging
import os
import shutil
import sys
import unicodedata
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import typer
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bad_inputs"))
from cases import cutout, gallop_project, png_bytes, picture, tree_hash, write  # noqa: E402

from zoopraxis.cli.main import app, main  # noqa: E402


class Reached(BaseException):
    """Raised by a command's long work, replaced: the argv got past every check."""


#: The long work behind each command (module, attribute), replaced in the first tier.
WORK = [("zoopraxis.project.order", "order_folder"), ("zoopraxis.project.extract", "extract_project"),
        ("zoopraxis.project.extract", "extract_picture"), ("zoopraxis.project.import_masks", "import_masks"),
        ("zoopraxis.warp", "morph"), ("zoopraxis.project.refine", "refine_project"),
        ("zoopraxis.project.render", "render_project"), ("zoopraxis.project.animate", "animate_project"),
        ("zoopraxis.project.demo", "run_demo"), ("zoopraxis.project.demo3d", "run_demo3d"),
        ("zoopraxis.project.synth", "synthesise"), ("zoopraxis.project.model3d", "model_from_picture"),
        ("zoopraxis.body", "skeleton"), ("zoopraxis.terrain", "load_world"),
        ("zoopraxis.eval.order", "evaluate_order"), ("zoopraxis.eval.extract", "evaluate_extract"),
        ("zoopraxis.eval.interp", "evaluate_interp"), ("zoopraxis.eval.bullseye", "evaluate_bullseye"),
        ("zoopraxis.eval.motion", "evaluate_wave"), ("zoopraxis.eval.motion", "evaluate_gait"),
        ("zoopraxis.studio", "serve"), ("zoopraxis.project.batch", "batch_projects"),
        ("zoopraxis.cluster", "dask_client")]


def _commands(cmd, path=()):
    """``(path, params)`` of every command of the app, read from the parser."""
    if hasattr(cmd, "commands"):
        for name, sub in cmd.commands.items():
            yield from _commands(sub, path + (name,))
    else:
        yield path, cmd.params


COMMANDS = dict(_commands(typer.main.get_command(app)))
PATHS = ["proj", "proj/project.json", "proj/images", "proj/images/00000.png", "proj/masks", "proj/masks/h00000.png",
         "proj/out", "pic.png", "cut.png", "cut2.png", "text.png", "adir", "afile", "afile/below.json", "nowhere",
         "nowhere/deep/x.json", "new\nline.png", "écran 🐎.png", "out.json", "out.png", "out.glb", "o", "-", ".", "",
         "/nonexistent-zoopraxis/x.png"]
NUMBERS = ["0", "1", "-1", "2", "3", "7", "25", "-0", "0.5", "-2.5", "1e-300", "1e309", "-1e309", "nan", "NaN", "-nan",
           "inf", "-inf", "+Infinity", "1e30", "99999999999999999999", "-99999999999999999999", "0x10", "1_000", " 3",
           "٣", "½", "1e", "", "1,2", "10x10", "0x0", "-5x5", "1e9x1"]
WORDS = ["auto", "half", "full", "left", "right", "top", "bottom", "side", "snake", "water-snake", "lizard",
         "quadruped", "paper", "default", "hellinger", "chi2", "affine", "none", "gif", "gif,mp4", "png,sheet", ",",
         "avi", "10,10,50,40", "0,0,399,299", "nan,1,2,3", "1,2,3", "1,2;3,4", "5,5", "inf,inf", "1e309,0",
         "0,0,1e309,1e309", "0,0;nan,nan", "-5,-5,-1,-1", "10,10", "0-5", "5-0", "a-b", "0,0,10,10", "jacksboro",
         "1,1,1,1"]
text = st.text(st.characters(exclude_categories=("Cs",), exclude_characters="\x00"), max_size=10)
values = st.sampled_from(PATHS) | st.sampled_from(NUMBERS) | st.sampled_from(WORDS) | text


def _mangled(opt: str, draw) -> str:
    how = draw(st.integers(0, 6))
    if how == 0:
        return opt[: draw(st.integers(1, max(1, len(opt) - 1)))]  # a prefix: --poi
    if how == 1:
        return opt.upper()
    if how == 2:
        return "-" + opt
    if how == 3:
        return "--no-" + opt.lstrip("-")
    if how == 4:
        return opt + draw(text)
    if how == 5:
        return opt.lstrip("-")
    return opt.replace("-", "_")


@st.composite
def argvs(draw, commands=tuple(sorted(COMMANDS)), value=values):
    """An argv: a command (or a mangled one), its arguments and options, real and mangled."""
    path = draw(st.sampled_from(commands))
    head = list(path)
    if draw(st.integers(0, 9)) == 0:  # a command that is not one
        head = draw(st.sampled_from([[], ["eval"], [path[-1][:-1] or "x"], [path[-1].upper()], ["eval", "orde"],
                                     [draw(text)], ["--" + path[-1]], list(reversed(path))]))
    params = COMMANDS[path]
    options = [p for p in params if getattr(p, "opts", None) and p.opts[0].startswith("-")]
    arguments = [p for p in params if p not in options]
    argv = head + [draw(value) for _ in range(draw(st.integers(max(0, len(arguments) - 1), len(arguments) + 1)))]
    for _ in range(draw(st.integers(0, 6))):
        kind = draw(st.integers(0, 9))
        if options and kind <= 5:
            p = draw(st.sampled_from(options))
            name = draw(st.sampled_from(list(p.opts) + list(p.secondary_opts)))
            if getattr(p, "is_flag", False):
                argv.append(name if kind else name + "=" + draw(value))
            elif kind == 0:
                argv.append(name + "=" + draw(value))
            elif kind == 1:
                argv.append(name)  # no value: at the end, or it takes the next token
            else:
                argv += [name, draw(value)]
        elif options and kind == 6:
            argv += [_mangled(draw(st.sampled_from(options)).opts[0], draw), draw(value)]
        elif kind == 7:
            argv.append("--")
        elif kind == 8:
            argv.append(draw(value))  # a stray argument
        else:
            argv.insert(draw(st.integers(0, len(argv))), draw(st.sampled_from(["--help", "-h", "--version", "-"])))
    return argv


#: An argv each command accepts in the world (the fuzzing mutates them, to get past the parser).
GOOD = {
    ("order",): ["order", "proj"], ("new",): ["new", "newproj", "pic.png"],
    ("extract",): ["extract", "pic.png", "--box", "10,10,50,40", "--out", "o"],
    ("import-masks",): ["import-masks", "proj", "proj/masks"],
    ("morph",): ["morph", "cut.png", "cut2.png", "--frames", "2", "--out", "o"], ("refine",): ["refine", "proj"],
    ("render",): ["render", "proj", "--format", "gif", "--seconds", "1"], ("animate",): ["animate", "proj"],
    ("demo",): ["demo", "--out", "o", "--seconds", "1"], ("skeleton",): ["skeleton", "proj/masks/h00000.png", "--json", "out.json"],
    ("model3d",): ["model3d", "cut.png", "--mask", "proj/masks/h00000.png", "--out", "out.glb"],
    ("synth",): ["synth", "snake", "--from", "proj/masks", "--out", "out.glb"],
    ("plan",): ["plan", "jacksboro", "--waypoints", "10,10;60,75", "--animal-length", "1", "--json", "out.json"],
    ("demo3d",): ["demo3d", "--out", "o"], ("studio",): ["studio", "proj", "--no-browser", "--port", "0"],
    ("eval", "order"): ["eval", "order", "proj"], ("eval", "extract"): ["eval", "extract", "proj"],
    ("eval", "interp"): ["eval", "interp", "proj"], ("eval", "bullseye"): ["eval", "bullseye", "adir"],
    ("eval", "wave"): ["eval", "wave", "proj/masks"], ("eval", "gait"): ["eval", "gait", "proj"],
    ("batch",): ["batch", "proj", "--stage", "order", "--workers", "2"],
}


@st.composite
def mutated(draw, commands=tuple(sorted(COMMANDS)), value=values):
    """A good argv of a command with one to three tokens replaced, added, removed or repeated."""
    path = draw(st.sampled_from(commands))
    argv = list(GOOD[path])
    options = [o for p in COMMANDS[path] for o in list(getattr(p, "opts", [])) + list(getattr(p, "secondary_opts", []))
               if o.startswith("-")]
    for _ in range(draw(st.integers(1, 3))):
        k = draw(st.integers(len(path), max(len(path), len(argv) - 1)))
        how = draw(st.integers(0, 3))
        if how == 0 and k < len(argv):
            argv[k] = draw(value)
        elif how == 1 and options:
            argv[k:k] = [draw(st.sampled_from(options)), draw(value)]
        elif how == 2 and k < len(argv):
            del argv[k]
        else:
            argv += argv[k:k + 2]
    return argv


def _world(d: Path) -> Path:
    """The files the argv name: a four-snapshot project, a picture, two cut-outs, a text
    file named .png, a folder, a file, names with a newline and with unicode."""
    gallop_project(d)
    write(d / "pic.png", png_bytes(picture((60, 80))))
    cutout(d, "cut.png")
    cutout(d, "cut2.png", frame="00002")
    write(d / "text.png", b"not a picture\n")
    (d / "adir").mkdir()
    write(d / "afile", b"a file\n")
    write(d / "new\nline.png", png_bytes(picture((30, 40))))
    write(d / "écran 🐎.png", png_bytes(picture((30, 40))))
    return d


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    base = _world(tmp_path_factory.mktemp("pristine"))
    run = tmp_path_factory.mktemp("fuzz") / "w"
    shutil.copytree(base, run, symlinks=True)
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(run)
        mp.setenv("COLUMNS", "40")  # the parser's own box would wrap over several lines
        yield mp, base, run, tree_hash(base)


def _run(argv: list[str]) -> tuple[int | None, str, str]:
    """``main(argv)`` with its streams and its log captured: (code, stdout, stderr); code
    None when the command's long work was reached."""
    out, err = io.StringIO(), io.StringIO()
    handler = logging.StreamHandler(err)  # what main's logging.basicConfig would print
    handler.setFormatter(logging.Formatter("zoopraxis: %(message)s"))
    handler.setLevel(logging.WARNING)
    logging.getLogger().addHandler(handler)
    try:
        with redirect_stdout(out), redirect_stderr(err):
            try:
                code = main(argv)
            except Reached:
                code = None
    finally:
        logging.getLogger().removeHandler(handler)
    return code, out.getvalue(), err.getvalue()


def _reached(*args, **kwargs):
    raise Reached


@contextmanager
def _replaced(work):
    with pytest.MonkeyPatch.context() as mp:
        for module, name in work:
            mp.setattr(f"{module}.{name}", _reached)
        yield


def _check(world, argv: list[str]) -> int | None:
    """Run ``argv`` and assert it was accepted or refused cleanly; its exit code (None: it
    reached the long work)."""
    _, base, run, pristine = world
    code, out, err = _run(argv)
    try:
        assert "Traceback" not in err, (argv, err)
        assert code in (None, 0, 2), (argv, code, err)
        if code == 2:
            lines = err.splitlines()
            assert len(lines) == 1 and lines[0].startswith("zoopraxis: ") and err.endswith("\n"), (argv, err)
            assert not any(unicodedata.category(c) == "Cc" for c in lines[0]), (argv, err)  # an escape sequence
            assert "wrote" not in out, (argv, out)
            assert tree_hash(run) == pristine, (argv, "files changed by a refusal")
    finally:
        if tree_hash(run) != pristine:  # an accepted command wrote: back to the pristine world
            shutil.rmtree(run)
            shutil.copytree(base, run, symlinks=True)
            os.chdir(run)  # the folder made again, not the removed one the process stood in
    return code


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(argv=argvs() | mutated())
def test_any_argv_up_to_the_work(world, argv):
    """Every command, its long work replaced: the parsing and every check before the work."""
    with _replaced(WORK):
        _check(world, argv)


CHEAP = (("order",), ("skeleton",), ("extract",), ("new",))
SMALL = st.sampled_from(["-3", "0", "1", "2", "3", "5", "12", "20", "nan", "inf", "-inf", "1e309", "-0.5", "0.25",
                         "0.999", "1.5", "7e-9"])


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(argv=st.one_of([f(commands=CHEAP, value=SMALL | st.sampled_from(PATHS) | st.sampled_from(WORDS) | text)
                       for f in (argvs, mutated)]))
def test_the_cheap_commands_run_for_real(world, argv):
    """``order``, ``skeleton``, ``extract`` of a picture and ``new`` run whole, with sizes
    (contour and skeleton points) small enough to run in the suite (a project's
    extraction, GrabCut of four snapshots, stays replaced)."""
    if argv[:1] == ["order"]:
        argv = ["order", "--points", "12", *argv[1:]]  # a fuzzed --points later wins
    with _replaced([("zoopraxis.project.extract", "extract_project")]):
        _check(world, argv)


def test_the_world_is_what_the_argv_name(world):
    _, base, run, _ = world
    assert (run / "proj" / "project.json").is_file() and (run / "new\nline.png").is_file()
    assert sorted(p.name for p in (run / "proj" / "masks").iterdir()) == ["h00000.png", "h00002.png", "h00004.png",
                                                                         "h00006.png"]
    assert set(COMMANDS) >= {("order",), ("render",), ("eval", "order"), ("studio",), ("plan",)}
    assert tree_hash(run) == tree_hash(base)
