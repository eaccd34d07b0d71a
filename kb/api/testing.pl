:- module(foon_testing,
          [ run_test_file/2             % +File, -Summary
          ]).
:- use_module(library(plunit)).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(gensym), [gensym/2]).
:- use_module('../core/store', [store_create/1, store_drop/1, with_store/2]).

/** <module> Running the plunit tests of a .plt file

The Python test suite runs every `.plt` file of `tests/` through the engine,
so that the Prolog tests run on both bridges as part of pytest:

    ?- run_test_file('tests/reader.plt', Summary).
    Summary = _{blocked:0, failed:0, passed:31, timeout:0, total:31}.

run_test_file/2 loads the file (again if it changed) into a module of
its own, `plt_<name>`, so that the helper predicates of different test
files cannot clash in one process; runs exactly the test units the file
defines; and reports the counts instead of failing, so that the caller
can tell "a test failed" from "no test ran".  The tests run in a fresh
store of their own (see store.pl), dropped afterwards, so that a test that
clears or loads the current store cannot touch the caller's FOON.
*/

%!  run_test_file(+File, -Summary:dict) is det.
%
%   Loads File, runs the plunit units it defines and gives Summary, a
%   dict with the keys `total`, `passed`, `failed`, `timeout` and
%   `blocked` (numbers of tests).  Test output goes to the user_error
%   stream.  The tests see a new, empty store as the current store.
%
%   @error existence_error(source_sink, File) if File does not exist.
%   @error existence_error(plunit_unit, File) if File defines no test
%          unit.

run_test_file(File0, Summary) :-
    must_be(atom, File0),
    (   absolute_file_name(File0, File, [access(read), file_errors(fail)])
    ->  true
    ;   existence_error(source_sink, File0)
    ),
    file_base_name(File, Base),
    file_name_extension(Name, _, Base),
    atom_concat(plt_, Name, Module),
    load_files(Module:File, [if(changed)]),
    findall(Unit, plunit:unit_file(Unit, File), Units0),
    sort(Units0, Units),
    (   Units == []
    ->  existence_error(plunit_unit, File)
    ;   true
    ),
    gensym(plt_store_, Store),
    setup_call_cleanup(store_create(Store),
                       once(with_store(Store, run_tests(Units, [summary(S)]))),
                       store_drop(Store)),
    Summary = _{total: S.total, passed: S.passed, failed: S.failed,
                timeout: S.timeout, blocked: S.blocked}.
