:- module(foonlogic, []).

/** <module> foonlogic as a SWI-Prolog library

The pack entry point: `use_module(library(foonlogic))` loads kb/foon.pl,
the knowledge base, and re-exports its public API (load_foon/1,
task_tree/4, foon_stats/2, ...), exactly as `[kb/foon]` from a checkout.
Install from a checkout with `pack_install('/path/to/foonlogic')`, or
use the checkout in place with `pack_attach('/path/to/foonlogic', [])`.
*/

:- reexport('../kb/foon').
