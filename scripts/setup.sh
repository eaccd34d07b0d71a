#!/usr/bin/env bash
# Set up foonlogic on Debian 12: SWI-Prolog >= 9.1.12 and the virtual
# environment .venv/ with the package installed (editable).
#
#   scripts/setup.sh            (or: make setup)
#
# Idempotent: every step checks first and skips work already done, so a
# second run takes a second or two.  What it does and why: docs/setup.md.
#
# Environment (all optional):
#   PYTHON=python3        the interpreter that makes .venv/
#   FOONLOGIC_SETUP_FORCE_SWIPL_BUILD=1   rebuild .swipl/ even if it is fine
set -Eeuo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
# Everything set-up prints is a message for a person: all of it goes to stderr,
# so that `make run ARGS=--json` prints only the command's JSON on stdout.
exec 1>&2

MIN_SWIPL="9.1.12"                  # janus-swi needs 9.1.12 or newer
SWIPL_PREFIX="$ROOT/.swipl"         # where a source build is installed
CACHE="$ROOT/.cache"                # downloaded source tarball, build logs
VENV="$ROOT/.venv"
PYTHON="${PYTHON:-python3}"
EXTRAS="janus,test,similarity,ml,planning"
SRC_SUITE="trixie"                  # the Debian release whose source we build
SRC_LIST="/etc/apt/sources.list.d/foonlogic-trixie-src.sources"
STAMP="$VENV/.foonlogic-setup-stamp"
# Bump when the venv recipe below changes, so existing venvs are redone.
VENV_RECIPE=1

BUILD_DEPS=(cmake ninja-build build-essential pkg-config libgmp-dev zlib1g-dev
            libssl-dev libreadline-dev libedit-dev libpcre2-dev libyaml-dev
            libarchive-dev libncurses-dev libdb-dev uuid-dev)

export DEBIAN_FRONTEND=noninteractive

say()  { printf '==> setup: %s\n' "$*"; }
info() { printf '    %s\n' "$*"; }
die()  { printf '\nsetup: ERROR: %s\n' "$*" >&2; exit 1; }
trap 'rc=$?; printf "\nsetup: ERROR: command failed (exit %s) at scripts/setup.sh line %s:\n    %s\n" \
        "$rc" "$LINENO" "$BASH_COMMAND" >&2; exit "$rc"' ERR

start_time=$SECONDS

# ---------------------------------------------------------------- helpers

# version_ge A B: true when dotted version A >= B.
version_ge() {
    [ "$(printf '%s\n%s\n' "$2" "$1" | sort -V | head -n1)" = "$2" ]
}

# swipl_version BIN: print BIN's version (e.g. 9.2.9), or nothing.
swipl_version() {
    local out
    out="$("$1" --version 2>/dev/null)" || return 0
    printf '%s\n' "$out" | sed -n 's/^SWI-Prolog version \([0-9][0-9.]*\).*/\1/p' | head -n1
}

# swipl_ok BIN: BIN runs, is new enough and has the libraries we use.
swipl_ok() {
    local bin="$1" v
    [ -x "$bin" ] || return 1
    v="$(swipl_version "$bin")"
    [ -n "$v" ] && version_ge "$v" "$MIN_SWIPL" || return 1
    "$bin" -q -g "use_module(library(plunit)),use_module(library(http/json)),use_module(library(readutil))" \
           -t halt >/dev/null 2>&1
}

as_root() {
    if [ "$(id -u)" = 0 ]; then
        "$@"
    elif command -v sudo >/dev/null 2>&1; then
        sudo -n "$@" || die "needs root for: $* (run as root, or allow sudo without a password)"
    else
        die "needs root for: $* (run as root, or install sudo)"
    fi
}

pkg_installed() {
    [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true)" = "install ok installed" ]
}

APT_UPDATED=0
apt_update_once() {
    if [ "$APT_UPDATED" = 0 ]; then
        say "apt-get update"
        as_root apt-get update -q >"$CACHE/logs/apt-update.log" 2>&1 \
            || { tail -n 20 "$CACHE/logs/apt-update.log" >&2; die "apt-get update failed (log: .cache/logs/apt-update.log)"; }
        APT_UPDATED=1
    fi
}

apt_install() {
    apt_update_once
    say "apt-get install $*"
    as_root apt-get install -y -q --no-install-recommends "$@" >"$CACHE/logs/apt-install.log" 2>&1 \
        || { tail -n 20 "$CACHE/logs/apt-install.log" >&2; die "apt-get install failed (log: .cache/logs/apt-install.log)"; }
}

# debian_mirror SUITE: the first URI of the machine's own binary entries for
# SUITE (so that nothing about any mirror is written into the repository).
debian_mirror() {
    local suite="$1" f="/etc/apt/sources.list.d/debian.sources"
    if [ -r "$f" ]; then
        awk -v suite="$suite" '
            BEGIN { RS = ""; FS = "\n" }
            {
                types = ""; suites = ""; uris = ""
                for (i = 1; i <= NF; i++) {
                    if ($i ~ /^Types:/)       types  = " " substr($i, 7) " "
                    else if ($i ~ /^Suites:/) suites = " " substr($i, 8) " "
                    else if ($i ~ /^URIs:/)   uris   = substr($i, 6)
                }
                gsub(/[ \t]+/, " ", types); gsub(/[ \t]+/, " ", suites)
                if (types ~ / deb / && index(suites, " " suite " ")) {
                    sub(/^[ \t]+/, "", uris); split(uris, u, /[ \t]+/)
                    if (u[1] != "") { print u[1]; exit }
                }
            }' "$f"
    fi
    if [ -r /etc/apt/sources.list ]; then
        awk -v suite="$suite" '$1 == "deb" && $3 == suite { print $2; exit }' /etc/apt/sources.list
    fi
}

# add_source_entry: a deb-src entry for the newer release, taking the
# mirror from the machine's own entries.  Source entries only: binary
# packages of another release would mix two Debian releases here.
add_source_entry() {
    local mirror entry
    mirror="$(debian_mirror "$CODENAME" | head -n1)"
    [ -n "$mirror" ] || die "cannot find this machine's Debian mirror for '$CODENAME' in /etc/apt/sources.list.d/debian.sources or /etc/apt/sources.list"
    entry="$(printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
             "$mirror" "$SRC_SUITE")"
    if [ "$(cat "$SRC_LIST" 2>/dev/null || true)" != "$entry" ]; then
        say "adding a source-only (deb-src) entry for Debian $SRC_SUITE: $SRC_LIST"
        printf '%s\n' "$entry" | as_root tee "$SRC_LIST" >/dev/null
        APT_UPDATED=0
    fi
}

# ---------------------------------------------------------------- 1. system packages

mkdir -p "$CACHE/logs"
say "foonlogic set-up in $ROOT"
# Several people (or `make` runs) may share this checkout: one set-up at a time.
if command -v flock >/dev/null 2>&1; then
    exec 9>"$CACHE/setup.lock"
    flock -n 9 || { info "waiting for another scripts/setup.sh in this checkout"; flock 9; }
fi

CODENAME="$( (. /etc/os-release 2>/dev/null && printf '%s' "${VERSION_CODENAME:-}") || true)"
info "system: $( (. /etc/os-release 2>/dev/null && printf '%s' "${PRETTY_NAME:-}") || uname -sr)"
command -v apt-get >/dev/null 2>&1 || info "no apt-get here: system packages must be installed by hand"

command -v "$PYTHON" >/dev/null 2>&1 || die "no $PYTHON on PATH (set PYTHON=/path/to/python3.10+)"
"$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 10))' \
    || die "$PYTHON is $("$PYTHON" -V 2>&1 || echo 'not a working Python'); foonlogic needs Python 3.10 or newer"

# Run-time tools: graphviz draws task trees (retrieve/plan --svg/--png), Chromium
# runs the explorer's browser tests (driven by playwright, which never
# downloads a browser of its own), DejaVu fonts for both.
RUNTIME_DEPS=(graphviz chromium fonts-dejavu-core)

wanted=("${BUILD_DEPS[@]}" "${RUNTIME_DEPS[@]}")
# Debian's own python3 needs python3-venv for `-m venv` and python3-dev for
# the headers janus-swi compiles against; other interpreters bring both.
"$PYTHON" -c 'import venv, ensurepip' >/dev/null 2>&1 || wanted+=(python3-venv)
"$PYTHON" -c 'import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
    || wanted+=(python3-dev)

missing=()
for p in "${wanted[@]}"; do
    pkg_installed "$p" || missing+=("$p")
done

# Which SWI-Prolog?  The project's own build, else swipl on PATH, else
# Debian's package, else a build of the newer Debian release's source.
SWIPL_BIN=""
if [ "${FOONLOGIC_SETUP_FORCE_SWIPL_BUILD:-0}" != 1 ] && swipl_ok "$SWIPL_PREFIX/bin/swipl"; then
    SWIPL_BIN="$SWIPL_PREFIX/bin/swipl"
    info "SWI-Prolog $(swipl_version "$SWIPL_BIN") already built in .swipl/ (cached)"
elif [ "${FOONLOGIC_SETUP_FORCE_SWIPL_BUILD:-0}" != 1 ] && command -v swipl >/dev/null 2>&1 \
        && swipl_ok "$(command -v swipl)"; then
    SWIPL_BIN="$(command -v swipl)"
    info "using SWI-Prolog $(swipl_version "$SWIPL_BIN") from PATH ($SWIPL_BIN)"
fi

if [ -z "$SWIPL_BIN" ]; then
    # Debian 12 (bookworm) ships 9.0.4, too old: the source entry must be in
    # place before the one apt-get update.  Elsewhere Debian's own package may
    # do, and the entry is added only if it does not (section 2).
    if [ "$CODENAME" = bookworm ]; then
        add_source_entry
    fi
    apt_update_once
fi

if [ "${#missing[@]}" -gt 0 ]; then
    apt_install "${missing[@]}"
else
    info "system packages: all present"
fi

# ---------------------------------------------------------------- 2. SWI-Prolog

build_swipl() {
    local src_dir="$CACHE/swipl-src" tarball top build stage v log
    mkdir -p "$src_dir"
    tarball="$(ls -1 "$src_dir"/swi-prolog_*.orig.tar.* 2>/dev/null | sort -V | tail -n1 || true)"
    if [ -z "$tarball" ]; then
        say "downloading the SWI-Prolog source of Debian $SRC_SUITE (apt-get source)"
        # apt-get exits 100 here when the .dsc and the debian tarball cannot be
        # fetched; we need only the upstream tarball, so we look for that.
        (cd "$src_dir" && apt-get source --download-only "swi-prolog/$SRC_SUITE") \
            >"$CACHE/logs/swipl-source.log" 2>&1 || true
        tarball="$(ls -1 "$src_dir"/swi-prolog_*.orig.tar.* 2>/dev/null | sort -V | tail -n1 || true)"
        [ -n "$tarball" ] || { tail -n 20 "$CACHE/logs/swipl-source.log" >&2
                               die "apt-get source swi-prolog/$SRC_SUITE fetched no swi-prolog_*.orig.tar.* (log: .cache/logs/swipl-source.log)"; }
    else
        info "source tarball cached: ${tarball#"$ROOT"/}"
    fi
    v="$(basename "$tarball" | sed -n 's/^swi-prolog_\([0-9][0-9.]*\).*/\1/p')"
    version_ge "$v" "$MIN_SWIPL" || die "Debian $SRC_SUITE has SWI-Prolog $v, older than $MIN_SWIPL"

    say "building SWI-Prolog $v into .swipl/ (CMake + Ninja, takes a few minutes)"
    build="$CACHE/swipl-build"
    stage="$CACHE/swipl-stage"
    rm -rf "$build" "$stage"
    mkdir -p "$build/src"
    tar -xf "$tarball" -C "$build/src"
    top="$(dirname "$(ls -1 "$build"/src/*/CMakeLists.txt | head -n1)")"
    [ -f "$top/CMakeLists.txt" ] || die "no CMakeLists.txt in $tarball"
    log="$CACHE/logs/swipl-build.log"
    : >"$log"
    info "configuring (log: .cache/logs/swipl-build.log)"
    cmake -S "$top" -B "$build/out" -G Ninja \
          -DCMAKE_BUILD_TYPE=Release \
          -DCMAKE_INSTALL_PREFIX="$SWIPL_PREFIX" \
          -DSWIPL_PACKAGES_X=OFF -DSWIPL_PACKAGES_JAVA=OFF -DSWIPL_PACKAGES_ODBC=OFF \
          -DSWIPL_PACKAGES_QT=OFF -DINSTALL_DOCUMENTATION=OFF -DBUILD_TESTING=OFF \
          >>"$log" 2>&1 || { tail -n 30 "$log" >&2; die "cmake failed (log: .cache/logs/swipl-build.log)"; }
    info "compiling"
    # Progress every 10%; the full output goes to the log.
    if ! ninja -C "$build/out" 2>&1 | tee -a "$log" | awk '
            /^\[[0-9]+\/[0-9]+\]/ {
                split(substr($1, 2, length($1) - 2), a, "/"); p = int(100 * a[1] / a[2])
                if (p >= last + 10) { last = p - p % 10; printf "    ... %d%% (%d/%d)\n", p, a[1], a[2]; fflush() }
            }'; then
        tail -n 40 "$log" >&2
        die "building SWI-Prolog failed (log: .cache/logs/swipl-build.log)"
    fi
    info "installing"
    # Install into a staging folder first, so that .swipl/ never holds half
    # an installation; the prefix is absolute, so DESTDIR mirrors it.
    DESTDIR="$stage" ninja -C "$build/out" install >>"$log" 2>&1 \
        || { tail -n 30 "$log" >&2; die "installing SWI-Prolog failed (log: .cache/logs/swipl-build.log)"; }
    [ -d "$stage$SWIPL_PREFIX" ] || die "the install did not produce $stage$SWIPL_PREFIX"
    rm -rf "$SWIPL_PREFIX"
    mv "$stage$SWIPL_PREFIX" "$SWIPL_PREFIX"
    rm -rf "$build" "$stage"
    swipl_ok "$SWIPL_PREFIX/bin/swipl" || die "the new .swipl/bin/swipl does not run or lacks libraries"
    SWIPL_BIN="$SWIPL_PREFIX/bin/swipl"
    info "SWI-Prolog $(swipl_version "$SWIPL_BIN") installed in .swipl/"
}

debian_candidate() {
    apt-cache policy swi-prolog-nox 2>/dev/null | sed -n 's/^ *Candidate: *//p' | head -n1
}

if [ -z "$SWIPL_BIN" ] && [ "${FOONLOGIC_SETUP_FORCE_SWIPL_BUILD:-0}" = 1 ]; then
    info "FOONLOGIC_SETUP_FORCE_SWIPL_BUILD=1: building from source"
    add_source_entry
    apt_update_once
    build_swipl
elif [ -z "$SWIPL_BIN" ]; then
    candidate="$(debian_candidate)"
    candidate_v="$(printf '%s' "$candidate" | sed -n 's/^\([0-9]*:\)\{0,1\}\([0-9][0-9.]*\).*/\2/p')"
    if [ -n "$candidate_v" ] && version_ge "$candidate_v" "$MIN_SWIPL"; then
        info "Debian's swi-prolog-nox $candidate is new enough"
        apt_install swi-prolog-nox
        swipl_ok /usr/bin/swipl || die "swi-prolog-nox is installed but /usr/bin/swipl does not work"
        SWIPL_BIN=/usr/bin/swipl
    else
        info "Debian's swi-prolog-nox is ${candidate:-not available} (need >= $MIN_SWIPL): building Debian $SRC_SUITE's source"
        add_source_entry
        apt_update_once
        build_swipl
    fi
fi

SWIPL_DIR="$(dirname "$SWIPL_BIN")"
export PATH="$SWIPL_DIR:$PATH"
SWIPL_V="$(swipl_version "$SWIPL_BIN")"
SWIPL_LIB="$("$SWIPL_BIN" --dump-runtime-variables 2>/dev/null | sed -n 's/^PLLIBSWIPL="\(.*\)";$/\1/p')"
[ -n "$SWIPL_LIB" ] && [ -e "$SWIPL_LIB" ] \
    || die "$SWIPL_BIN has no shared libswipl (PLLIBSWIPL); janus-swi and pyswip need one"
info "SWI-Prolog $SWIPL_V: $SWIPL_BIN"

# ---------------------------------------------------------------- 3. virtual environment

want_stamp="$( {
    printf 'recipe %s\nextras %s\nswipl %s %s\n' "$VENV_RECIPE" "$EXTRAS" "$SWIPL_V" "$SWIPL_LIB"
    "$PYTHON" -c 'import sys; print("python", sys.version)'
    cat pyproject.toml
} | sha256sum | cut -d' ' -f1)"

venv_ok() {
    [ -x "$VENV/bin/python" ] && [ -x "$VENV/bin/foonlogic" ] \
        && [ "$(cat "$STAMP" 2>/dev/null || true)" = "$want_stamp" ] \
        && "$VENV/bin/python" -c '
import importlib.util, sys
sys.exit(any(importlib.util.find_spec(m) is None
             for m in ("foonlogic", "janus_swi", "pyswip", "numpy", "rerun", "pytest",
                       "starlette", "uvicorn", "graphviz", "playwright", "ruff", "mypy")))' 2>/dev/null
}

if venv_ok; then
    info ".venv/ is complete (stamp matches pyproject.toml and SWI-Prolog $SWIPL_V)"
else
    if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import pip' >/dev/null 2>&1; then
        say "creating .venv/ with $("$PYTHON" -V 2>&1)"
        rm -rf "$VENV"
        "$PYTHON" -m venv "$VENV"
    fi
    rm -f "$STAMP"
    pip_log="$CACHE/logs/pip.log"
    : >"$pip_log"
    run_pip() { "$VENV/bin/python" -m pip --disable-pip-version-check "$@" >>"$pip_log" 2>&1 \
                || { tail -n 30 "$pip_log" >&2; die "pip $* failed (log: .cache/logs/pip.log)"; }; }
    say "pip: upgrading pip and setuptools"
    run_pip install -q --upgrade pip "setuptools>=68" wheel
    # janus-swi links the libswipl of the SWI-Prolog on PATH when it is
    # built; a wheel cached from another checkout would link that one's.
    # So: build it here, from source, without the wheel cache.
    say "pip: building janus-swi against $SWIPL_LIB"
    run_pip install -q --no-cache-dir --force-reinstall --no-deps --no-binary janus-swi "janus-swi>=1.5"
    say "pip: installing foonlogic (editable) with extras [$EXTRAS]"
    run_pip install -q -e ".[$EXTRAS]"
    say "checking both Prolog bridges"
    "$VENV/bin/python" - "$SWIPL_LIB" <<'EOF' || die "the Prolog bridges do not work in .venv/ (see above)"
import os, sys
want = os.path.realpath(sys.argv[1])
import janus_swi as janus
home = janus.query_once("current_prolog_flag(home, H)")["H"]
version = janus.query_once("current_prolog_flag(version, V)")["V"]
assert version >= 90112, f"janus runs SWI-Prolog {version}, need >= 90112"
libs = [line.split()[-1] for line in open("/proc/self/maps") if "libswipl" in line]
got = {os.path.realpath(p) for p in libs}
assert got == {want}, f"janus loaded {sorted(got)}, expected {want}"
print(f"    janus-swi: SWI-Prolog {version} from {home}")
EOF
    # pyswip in a process of its own: it starts Prolog when imported.
    "$VENV/bin/python" - "$SWIPL_LIB" <<'EOF' || die "pyswip, numpy or rerun-sdk does not work in .venv/ (see above)"
import os, sys
want = os.path.realpath(sys.argv[1])
from pyswip import Prolog
version = list(Prolog.query("current_prolog_flag(version, V)"))[0]["V"]
libs = {os.path.realpath(line.split()[-1]) for line in open("/proc/self/maps") if "libswipl" in line}
assert libs == {want}, f"pyswip loaded {sorted(libs)}, expected {want}"
import numpy, rerun
print(f"    pyswip: SWI-Prolog {version}; numpy {numpy.__version__}; rerun-sdk {rerun.__version__}")
EOF
    printf '%s\n' "$want_stamp" >"$STAMP"
fi

# `source .venv/bin/activate` puts foonlogic, rerun (from rerun-sdk) and swipl on PATH.
bash "$ROOT/scripts/link_swipl.sh" "$VENV" "$SWIPL_BIN"

# ---------------------------------------------------------------- 4. extra data

# Written by the similarity work (issue 6); idempotent and quiet when done.
if [ -f "$ROOT/scripts/setup_wordnet.sh" ]; then
    say "WordNet for NLTK (scripts/setup_wordnet.sh)"
    bash "$ROOT/scripts/setup_wordnet.sh" 2>&1 | sed 's/^/    /'
fi

say "done in $((SECONDS - start_time)) s: SWI-Prolog $SWIPL_V ($SWIPL_BIN), .venv/ ready"
