"""The `icub-drake` command line.

Each subcommand lives in its own module exposing ``add_arguments(parser)`` and ``run(args) -> int``;
modules keep their heavy imports (pydrake, torch) inside ``run`` so that ``icub-drake --help`` is quick.

Exit status: 0 done, 2 bad input (one line naming what and why), 3 the work ran but an episode diverged
(``simulate``) or the campaign holds diverged or failed episodes (``evaluate``), 130 interrupted (Ctrl-C or
SIGTERM), 1 an internal error (one line; ``--debug`` shows its traceback, and the traceback of bad input too).
"""

from __future__ import annotations

import argparse
import importlib
import sys

import icub_drake
from icub_drake.signals import interrupted, interrupts_as_keyboard_interrupt

# name -> (module, one-line help)
EXIT_STATUS = ("exit status: 0 done; 2 bad input; 3 an episode diverged (simulate) or the campaign holds diverged or "
               "failed episodes (evaluate); 130 interrupted; 1 internal error")
COMMANDS: dict[str, tuple[str, str]] = {
    "demo": ("icub_drake.commands.demo", "render the station and write the camera image and diagram to a run folder"),
    "diagram": ("icub_drake.commands.diagram", "write the station diagram picture (SVG)"),
    "tpgmm-study": ("icub_drake.learning.fig4_study", "the paper's Fig. 4: GMR error vs number of demonstrations"),
    "train": ("icub_drake.commands.train", "train the CNN frame estimator (paper or default architecture) on a dataset"),
    "evaluate-estimator": ("icub_drake.commands.evaluate_estimator", "Table I, task accuracy, trajectory AME and Fig. 6 of a checkpoint"),
    "demos": ("icub_drake.commands.demos", "generate the dataset of scripted kinesthetic demonstrations"),
    "dagger-looks": ("icub_drake.commands.dagger_looks", "closed-loop looks of a network, with the teacher's plans for each (DAgger)"),
    "dagger-set": ("icub_drake.commands.dagger_set", "a data set with those later looks added to its fit split (DAgger)"),
    "simulate": ("icub_drake.commands.simulate", "run a cleaning episode: look, predict, execute for each pass"),
    "evaluate": ("icub_drake.commands.evaluate", "a resumable campaign of seeded episodes per task and condition, summarised"),
    "summarise": ("icub_drake.commands.summarise", "rewrite a campaign folder's summary from its episodes, running nothing"),
    "compare": ("icub_drake.commands.compare", "two campaigns on the seeds both completed: medians per pass, paired difference"),
    "demos-stats": ("icub_drake.commands.demos_stats", "the statistics table of a data set of demonstrations"),
    "overlay": ("icub_drake.commands.overlay", "draw a demonstration's frames and trajectory on its image (Fig. 5)"),
}


# A path that is missing, is not what it should be, or may not be read or written: the user's to fix.
_PATH_ERRORS = (FileNotFoundError, FileExistsError, PermissionError, IsADirectoryError, NotADirectoryError)


class CommandError(Exception):
    """A user-facing failure: printed as one line, exit status 2, no traceback."""


def build_parser() -> argparse.ArgumentParser:
    # --debug is accepted before and after the command name; SUPPRESS keeps the subparser from resetting it.
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show the Python traceback of any error")
    parser = argparse.ArgumentParser(prog="icub-drake", description=__doc__.splitlines()[0], parents=[debug],
                                     epilog=EXIT_STATUS)
    parser.add_argument("--version", action="version", version=f"icub-drake {icub_drake.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module_name, help_text) in COMMANDS.items():
        module = importlib.import_module(module_name)
        p = sub.add_parser(name, help=help_text, description=help_text, parents=[debug], epilog=EXIT_STATUS)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    debug = getattr(args, "debug", False)
    try:
        with interrupts_as_keyboard_interrupt():
            return int(args._run(args) or 0)
    except KeyboardInterrupt:
        print(f"icub-drake {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if interrupted():  # the interrupt surfaced as another error (an extension's, or a consequence of it)
            print(f"icub-drake {args.command}: interrupted ({type(exc).__name__} after it)", file=sys.stderr)
            return 130
        if debug:
            raise
        if isinstance(exc, (CommandError, ValueError, *_PATH_ERRORS)):
            print(f"icub-drake {args.command}: error: {exc}", file=sys.stderr)
            return 2
        print(f"icub-drake {args.command}: internal error: {type(exc).__name__}: {exc} "
              "(rerun with --debug for the traceback)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
