"""``foonlogic completion bash|zsh|fish``: the shell code that completes foonlogic's commands.

The completion itself is argcomplete's: the shell calls ``foonlogic`` with
argcomplete's environment variables set, and :func:`foonlogic.cli.main`
answers from the same argument parser that parses the command line, so
every command, option and choice completes, and FILE arguments complete
as file names.
"""

from __future__ import annotations

from .common import CommandError

__all__ = ["register", "SHELLS", "completion_script"]

SHELLS = ("bash", "zsh", "fish")


def register(sub) -> None:
    p = sub.add_parser(
        "completion",
        help="print the shell code that completes foonlogic's commands and options",
        description="Print the code that makes SHELL complete foonlogic's commands, options, "
        "choices and file names. Load it in the current shell with "
        "`source <(foonlogic completion bash)` (or zsh), or for every new shell "
        "with `foonlogic completion bash >> ~/.bashrc`; fish: "
        "`foonlogic completion fish > ~/.config/fish/completions/foonlogic.fish`.",
        epilog="The code calls `foonlogic` by name, so foonlogic must be on PATH "
        "(e.g. after `source .venv/bin/activate`).",
    )
    p.add_argument("shell", choices=SHELLS, metavar="SHELL", help="bash, zsh or fish")
    p.set_defaults(func=cmd_completion)


def completion_script(shell: str) -> str:
    """The completion code for ``shell``.

    Raises
    ------
    CommandError
        If argcomplete is not installed.
    """
    try:
        import argcomplete
    except ImportError:
        raise CommandError(
            "shell completion needs the argcomplete package (pip install argcomplete)"
        ) from None
    return argcomplete.shellcode(["foonlogic"], shell=shell)


def cmd_completion(args) -> int:
    print(completion_script(args.shell), end="")
    return 0
