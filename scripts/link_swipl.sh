#!/usr/bin/env bash
# Link the SWI-Prolog that set-up chose into the virtual environment's bin/,
# so that `source .venv/bin/activate` puts swipl on PATH next to foonlogic and
# rerun (which rerun-sdk installs there).
#
#   scripts/link_swipl.sh VENV SWIPL_BIN
#
# Idempotent; a bin/swipl that is not a link (a file of the user's) is left alone.
set -euo pipefail
venv="$1" swipl="$2"
[ -x "$swipl" ] || { printf 'link_swipl: no executable swipl at %s\n' "$swipl" >&2; exit 1; }
[ -d "$venv/bin" ] || { printf 'link_swipl: no folder %s/bin\n' "$venv" >&2; exit 1; }
target="$venv/bin/swipl"
if [ -e "$target" ] && [ ! -L "$target" ]; then
    printf '    %s is not a link: left alone\n' "$target" >&2
    exit 0
fi
ln -sfn "$(cd "$(dirname "$swipl")" && pwd)/$(basename "$swipl")" "$target"
printf '    swipl on the venv PATH: %s -> %s\n' "$target" "$(readlink "$target")" >&2
