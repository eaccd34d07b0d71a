:- module(plunit_support,
          [ fixture/2,                  % +Name, -Path
            in_store/2,                 % +Fixtures, :Goal
            text_file/2,                % +Text, -File
            bytes_file/2,               % +Bytes, -File
            parse_text/2,               % +Text, -Parsed
            store_snapshot/1,           % -Facts
            unit_level_term/3,          % +Level, +Unit, -Term
            level_terms/2,              % +Level, -Terms
            quietly/1,                  % :Goal
            quietly/2                   % :Goal, -Warnings
          ]).
:- use_module('../kb/foon').
:- use_module(library(apply), [maplist/2, maplist/3]).
:- use_module(library(lists), [member/2]).

/** <module> Helpers shared by the plunit files of tests/

Fixture FOONs live in `tests/fixtures/core/`.  Every test runs in a store
of its own (in_store/2), made and dropped around the test, so tests never
see each other's facts nor the default store.
*/

:- meta_predicate in_store(+, 0), quietly(0), quietly(0, -).

:- dynamic user:thread_message_hook/3.
:- multifile user:thread_message_hook/3.
:- dynamic quiet_warning_/1.

%!  quietly(:Goal) is semidet.
%!  quietly(:Goal, -Warnings:list) is semidet.
%
%   Runs Goal once; the FOON loading warnings it prints (foon_warning/3
%   messages) are not printed but collected in Warnings, in order, as
%   `File-Line-Reason` (plunit takes a printed warning for a failure).

quietly(Goal) :-
    quietly(Goal, _).

quietly(Goal, Warnings) :-
    retractall(quiet_warning_(_)),
    setup_call_cleanup(
        asserta((user:thread_message_hook(foon_warning(F, L, R), warning, _) :-
                    assertz(plunit_support:quiet_warning_(F-L-R))), Ref),
        once(Goal),
        erase(Ref)),
    findall(W, retract(quiet_warning_(W)), Warnings).

:- dynamic fixture_dir_/1.
:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, 'fixtures/core', F),
   retractall(fixture_dir_(_)),
   assertz(fixture_dir_(F)).

%!  fixture(+Name, -Path) is det.
%
%   Path is the absolute path of tests/fixtures/core/Name.

fixture(Name, Path) :-
    fixture_dir_(Dir),
    directory_file_path(Dir, Name, Path).

%!  in_store(+Fixtures:list, :Goal) is semidet.
%
%   Runs Goal once in a fresh store into which the fixture files named in
%   Fixtures (names in tests/fixtures/core, or absolute paths) were
%   loaded in order; the store is dropped afterwards.  Goal's bindings
%   are kept.

in_store(Fixtures, Goal) :-
    gensym(plunit_store_, S),
    setup_call_cleanup(
        store_create(S),
        findall(Goal, with_store(S, ( maplist(load_fixture_, Fixtures),
                                      once(Goal) )), Sols),
        store_drop(S)),
    Sols = [Goal].

load_fixture_(Name) :-
    (   is_absolute_file_name(Name)
    ->  Path = Name
    ;   fixture(Name, Path)
    ),
    load_foon(Path).

%!  text_file(+Text, -File) is det.
%
%   File is a new temporary file holding Text in UTF-8 (removed at halt).

text_file(Text, File) :-
    tmp_file_stream(File, Out, [encoding(utf8), extension(txt)]),
    write(Out, Text),
    close(Out).

%!  bytes_file(+Bytes:list, -File) is det.
%
%   File is a new temporary file holding exactly the bytes Bytes.

bytes_file(Bytes, File) :-
    tmp_file_stream(File, Out, [encoding(octet), extension(txt)]),
    maplist(put_byte(Out), Bytes),
    close(Out).

%!  parse_text(+Text, -Parsed) is det.
%
%   Parsed is read_foon/2 of a temporary file holding Text.

parse_text(Text, Parsed) :-
    text_file(Text, File),
    read_foon(File, Parsed).

%!  store_snapshot(-Facts:list) is det.
%
%   Facts lists every fact of the current store, relation by relation in
%   the order they were asserted: equal snapshots mean equal stores.

store_snapshot(Facts) :-
    current_store(S),
    findall(Name/Arity-Clauses,
            ( store_predicate(Name/Arity),
              functor(Head, Name, Arity),
              findall(Head, S:Head, Clauses) ),
            Facts).

%!  unit_level_term(+Level, +Unit, -Term) is det.
%
%   Term is k(Motion, InKeys, OutKeys) with the msorted node keys of
%   Unit's inputs and outputs at Level: Algorithm 1's identity, built from
%   the facts without the merge module's hashes.

unit_level_term(Level, U, k(Motion, In, Out)) :-
    unit(U, Motion),
    role_keys_(Level, U, input, In),
    role_keys_(Level, U, output, Out).

role_keys_(Level, U, Role, Keys) :-
    findall(K, ( unit_node(U, Role, _, Node), node_key(Level, Node, K) ), Keys0),
    msort(Keys0, Keys).

%!  level_terms(+Level, -Terms:list) is det.
%
%   Terms is the msorted list of unit_level_term/3 of the units that
%   represent Level.

level_terms(Level, Terms) :-
    findall(T, ( level_unit(Level, U), unit_level_term(Level, U, T) ), Terms0),
    msort(Terms0, Terms).
