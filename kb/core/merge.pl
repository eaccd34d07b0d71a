:- module(foon_merge,
          [ load_foon/1,                % +FileOrDir
            load_foon/2,                % +FileOrDir, +Options
            load_foon_file/1,           % +File
            load_foon_file/2,           % +File, -NewUnits
            load_foon_file/3,           % +File, -NewUnits, -Status
            load_foon_file/4,           % +File, -NewUnits, -Status, +Options
            unit_source_line/3,         % ?Unit, ?File, ?Line
            foon_file_sha/2,            % +File, -Sha
            foon_files/2,               % +FileOrDir, -Files
            foon_files/3,               % +FileOrDir, -Files, -Skipped
            foon_path_problem/2,        % +Path, -Problem
            commit_parsed/3,            % +File, +Parsed, -NewUnits
            unit_level_key/3            % +Level, +Unit, -Key
          ]).
:- use_module(library(apply), [maplist/3, maplist/2, foldl/4]).
:- use_module(library(lists), [member/2, max_list/2, nth1/3]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(option), [option/3]).
:- use_module(library(assoc), [empty_assoc/1, get_assoc/3, put_assoc/4]).
:- use_module(library(crypto), [crypto_file_hash/3]).
:- use_module(store).
:- use_module(schema, [node_key/3]).
:- use_module(reader, [foon_fold/5, foon_file_format/2, foon_limit/2]).
:- use_module(options, [check_options/3]).

/** <module> Merging FOON files into a universal FOON

Algorithm 1 of the dissertation as facts: every unit read from a file is
added to the current store unless a unit with the same level-3 identity
is there already, in which case only its provenance grows (the file is
added to its unit_source/2 list).  Each new unit also records its class
at levels 1 and 2: unit_class(Level, Unit, Rep) where Rep is the first
unit loaded with the same identity at that level, so every level can be
queried without re-merging.

Identity keys are SHA-1 hashes of canonical terms (variant_sha1/2), looked
up through unit_key(Level, Sha, Rep): no scan over the units, so a merge
costs O(|FU|) as the dissertation's union does.

Loading is atomic per file: the file is read unit by unit (foon_fold/4 of
`reader.pl`, so a big file is never held as one term) and every unit is
committed as soon as it is read, all inside one transaction: a file that
fails anywhere leaves the store exactly as it was.

Loading is make-like.  Every loaded file's content hash (SHA-1) is kept
in source_hash/2.  Loading a file again whose content is unchanged does
nothing (load_foon_file/3 says `unchanged`); loading a file whose
content changed replaces what it contributed (`reloaded(Removed)`), in
the same one transaction: its provenance facts go, the new content is
merged as usual (a unit in both versions keeps its id), and the units
that no other file holds any more are retracted (Removed counts them;
a class representative at level 1 or 2 passes to the next member).

Provenance is kept per loaded file: unit_origin(Unit, File, Line, Via)
says that Unit is at Line of File as read from the loaded file Via.  For
a plain FOON file File == Via; a universal FOON written by write_foon/1
names the files its units came from in `# foonlogic-from:` comments, so
reading it back gives its units those files (and lines) as sources, not
itself; its `# foonlogic-file:` and `# foonlogic-url:` comments give
origin_file/3 and the files' source_url/2.  unit_source(Unit, File) holds
while some unit_origin/4 fact names File for Unit.

Ids are only hints.  label_id(Kind, Label, Id) gives every object, state
and motion label one id for the writer: the first id the files gave the
label if no other label holds it already, otherwise the next free id.
*/

%!  load_foon(+FileOrDir) is det.
%!  load_foon(+FileOrDir, +Options) is det.
%
%   Loads a FOON file, or every FOON file of a folder (its `*.txt`
%   files and its `*.json` files that hold a unit list, in sorted
%   order), into the current store.  Each file is atomic: if one fails,
%   the files before it stay loaded and the failing one adds nothing.  A
%   file loaded before is skipped if unchanged and replaced if changed
%   (see load_foon_file/3); both print an informational message.
%
%   Degenerate units (no motion, no outputs) are skipped and a file that
%   looks cut off is noted, each with a warning (print_message/2, and
%   load_warning/3); so is a `*.txt` or `*.json` entry of a folder that
%   is not a regular file (a FIFO, a device, a broken or looping link).
%   Options are those of load_foon_file/4:
%
%     - strict(+Bool)
%       With `true`, every such warning is an error.  Default `false`.
%
%   @error syntax_error(foon(Reason)) with context foon_source(File,
%          Line, Text) for malformed input.
%   @error existence_error(source_sink, Path) if Path does not exist;
%          with context foon_path(Problem) if it is not a file one can
%          read (foon_path_problem/2).
%   @error domain_error(load_foon_option, Option) for an option not
%          listed (check_options/3 of options.pl).
%   @error type_error(boolean, Value) for `strict(Value)` of another value.

:- predicate_options(load_foon/2, 2, [pass_to(load_foon_file/4, 4)]).

load_foon(Path) :-
    load_foon(Path, []).

load_foon(Path, Options) :-
    check_options(load_foon/2, 2, Options),
    option(strict(Strict), Options, false),
    must_be(boolean, Strict),
    foon_files(Path, Files, Skipped),
    forall(member(F-Problem, Skipped),
           (   Strict == true
           ->  path_error_(F, Problem)
           ;   print_message(warning, foon_warning(F, 0, skipped_entry(Problem)))
           )),
    maplist(load_noting_(Options), Files).

load_noting_(Options, File) :-
    load_foon_file(File, New, Status, Options),
    (   Status == loaded
    ->  true
    ;   print_message(informational, foon_load(File, New, Status))
    ),
    (   Status == unchanged
    ->  true
    ;   current_store(S),
        forall(S:load_warning(File, Line, Reason),
               print_message(warning, foon_warning(File, Line, Reason)))
    ).

:- multifile prolog:message//1, prolog:message_context//1.

prolog:message(foon_load(File, _, unchanged)) -->
    [ '~w: unchanged since it was loaded, 0 new units'-[File] ].
prolog:message(foon_load(File, New, reloaded(Removed))) -->
    [ '~w: changed since it was loaded, reloaded: ~D new units, ~D removed'-
      [File, New, Removed] ].

prolog:message_context(foon_path(Problem)) -->
    { problem_text_(Problem, Text) },
    [ nl, '  ~w'-[Text] ].

%!  foon_files(+FileOrDir, -Files:list(atom)) is det.
%!  foon_files(+FileOrDir, -Files:list(atom), -Skipped:list) is det.
%
%   Files is [FileOrDir] for a file and, for a folder (not recursing),
%   its sorted `*.txt` files and its `*.json` files that hold a FOON
%   unit list (a `*.json` that holds something else, such as a kitchen,
%   is no FOON file of the folder).  Skipped lists, as `Path-Problem`
%   pairs, the `*.txt` and `*.json` entries that are not regular files
%   (foon_path_problem/2).
%
%   @error existence_error(source_sink, Path) if Path does not exist;
%          with context foon_path(Problem) if it is there but is no
%          file one can read.

foon_files(Path, Files) :-
    foon_files(Path, Files, _).

foon_files(Path0, Files, Skipped) :-
    must_be(atom, Path0),
    absolute_file_name(Path0, Path, [file_errors(fail), access(exist),
                                     file_type(directory)]),
    exists_directory(Path),
    !,
    directory_files(Path, Entries0),
    msort(Entries0, Entries),
    foldl(folder_entry_(Path), Entries, []-[], Files0-Skipped0),
    msort(Files0, Files),
    msort(Skipped0, Skipped).
foon_files(Path0, [Path], []) :-
    (   absolute_file_name(Path0, Path, [file_errors(fail), access(read)]),
        exists_file(Path)
    ->  true
    ;   foon_path_problem(Path0, Problem),
        (   Problem == missing
        ->  existence_error(source_sink, Path0)
        ;   path_error_(Path0, Problem)
        )
    ).

folder_entry_(Dir, E, Fs0-Ss0, Fs-Ss) :-
    (   file_name_extension(_, Ext0, E),
        downcase_atom(Ext0, Ext),
        memberchk(Ext, [txt, json]),
        directory_file_path(Dir, E, F)
    ->  (   exists_file(F)
        ->  (   Ext == txt
            ->  Fs = [F|Fs0]
            ;   json_foon_file_(F)
            ->  Fs = [F|Fs0]
            ;   Fs = Fs0
            ),
            Ss = Ss0
        ;   exists_directory(F)
        ->  Fs = Fs0, Ss = Ss0
        ;   foon_path_problem(F, Problem),
            Fs = Fs0, Ss = [F-Problem|Ss0]
        )
    ;   Fs = Fs0, Ss = Ss0
    ).

% a *.json of a folder is a FOON when it holds a list whose first item
% has a key of a unit ("input_nodes", "motion_node", "output_nodes")

json_foon_file_(F) :-
    catch(setup_call_cleanup(
              open(F, read, In, [encoding(octet)]),
              peek_string(In, 4096, Head),
              close(In)),
          _, fail),
    split_string(Head, "", " \t\r\n\xEF\\xBB\\xBF\", [Trimmed]),
    sub_string(Trimmed, 0, 1, _, "["),
    sub_string(Trimmed, 1, _, 0, Rest0),
    split_string(Rest0, "", " \t\r\n", [Rest]),
    sub_string(Rest, 0, 1, _, "{"),
    once(( member(Key, ["\"input_nodes\"", "\"motion_node\"", "\"output_nodes\""]),
           sub_string(Head, _, _, _, Key) )).

%!  foon_path_problem(+Path, -Problem) is det.
%
%   Problem says why Path is not a file the reader can read: `missing`
%   (nothing of that name), `not_regular` (a FIFO, a device or a socket,
%   which reading could block on or never finish), `link_loop` (a
%   symbolic link that leads back to itself), `dangling_link(Target)` (a
%   symbolic link to nothing), `folder` or `unreadable` (no permission);
%   `none` if it is a readable regular file.

foon_path_problem(Path, Problem) :-
    must_be(atom, Path),
    (   exists_file(Path)
    ->  (   access_file(Path, read) -> Problem = none ; Problem = unreadable )
    ;   exists_directory(Path)
    ->  Problem = folder
    ;   access_file(Path, exist)
    ->  Problem = not_regular
    ;   catch(read_link(Path, Target, _), _, fail)
    ->  Problem = dangling_link(Target)
    ;   file_directory_name(Path, Dir),
        file_base_name(Path, Base),
        catch(directory_files(Dir, Entries), _, fail),
        memberchk(Base, Entries)
    ->  Problem = link_loop
    ;   Problem = missing
    ).

path_error_(Path, Problem) :-
    (   Problem == not_regular
    ->  Formal = domain_error(regular_file, Path)
    ;   Problem == unreadable
    ->  Formal = permission_error(open, source_sink, Path)
    ;   Formal = existence_error(source_sink, Path)
    ),
    throw(error(Formal, foon_path(Problem))).

problem_text_(not_regular, "it is not a regular file (a FIFO, a device or a socket); FOON files are read from regular files").
problem_text_(link_loop, "it is a symbolic link that leads back to itself (a loop of links)").
problem_text_(dangling_link(T), Text) :-
    format(string(Text), "it is a symbolic link to ~w, which does not exist", [T]).
problem_text_(folder, "it is a folder").
problem_text_(unreadable, "it cannot be read (no permission)").
problem_text_(missing, "no such file or folder").

:- multifile foon_reader_messages:foon_reason/3.
foon_reader_messages:foon_reason(skipped_entry(Problem), "not read: ~w", [Text]) :-
    problem_text_(Problem, Text).

%!  load_foon_file(+File) is det.
%!  load_foon_file(+File, -NewUnits:integer) is det.
%!  load_foon_file(+File, -NewUnits:integer, -Status) is det.
%!  load_foon_file(+File, -NewUnits:integer, -Status, +Options) is det.
%
%   Parses File and merges its units into the current store; NewUnits is
%   how many were not there before.  Status is
%
%     - `loaded`: File was not loaded into this store before;
%     - `unchanged`: File was loaded before and its content (SHA-1) is
%       the same: nothing is done, NewUnits is 0;
%     - `reloaded(Removed)`: File was loaded before and has changed: its
%       earlier contribution is replaced by its content now, atomically.
%       Units that only File held and that it no longer holds are
%       retracted (Removed of them); units shared with other files keep
%       the other files' provenance.
%
%   Options:
%
%     - strict(+Bool)
%       With `true`, a warning of the reader (a degenerate unit, a file
%       that looks cut off) is an error, and a file loaded before with
%       warnings is read again.  Default `false`.
%
%   @error syntax_error(foon(Reason)) for malformed input; the store is
%          left as it was (also when File was loaded before).
%   @error existence_error(source_sink, File) if File does not exist.
%   @error domain_error(load_foon_file_option, Option) for an option not
%          listed.

:- predicate_options(load_foon_file/4, 4, [strict(boolean)]).

load_foon_file(File) :-
    load_foon_file(File, _, _).

load_foon_file(File, New) :-
    load_foon_file(File, New, _).

load_foon_file(File, New, Status) :-
    load_foon_file(File, New, Status, []).

load_foon_file(File0, New, Status, Options) :-
    check_options(load_foon_file/4, 4, Options),
    option(strict(Strict), Options, false),
    must_be(boolean, Strict),
    foon_files(File0, [File]),
    current_store(S),
    foon_file_sha(File, Sha),
    (   S:source_hash(File, Sha),
        \+ ( Strict == true, S:load_warning(File, _, _) )
    ->  New = 0,
        Status = unchanged
    ;   S:source_file(File, _)
    ->  transaction(reload_(S, File, Sha, Strict, New, Removed)),
        Status = reloaded(Removed)
    ;   transaction(load_(S, File, Sha, Strict, New)),
        Status = loaded
    ).

%!  foon_file_sha(+File, -Sha:atom) is det.
%
%   Sha is the SHA-1 of File's bytes, as hex digits (about 0.3 s for a
%   21 MB file of 100,000 units).

foon_file_sha(File, Sha) :-
    crypto_file_hash(File, Sha, [algorithm(sha1), encoding(octet)]).

load_(S, File, Sha, Strict, New) :-
    retractall(S:level_cache(_, _)),
    retractall(S:load_warning(File, _, _)),
    foon_fold(File, commit_item_(S, File), n(0, 0), n(Count, New), [strict(Strict)]),
    source_count_(S, File, Count),
    assertz(S:source_hash(File, Sha)).

% reload_(+S, +File, +Sha, -New, -Removed): forget what File gave, read
% it again, then drop the units and origin files nobody holds any more

reload_(S, File, Sha, Strict, New, Removed) :-
    findall(U-F, S:unit_origin(U, F, _, File), Pairs0),
    sort(Pairs0, Pairs),
    findall(O, S:origin_file(O, _, File), Origins),
    retractall(S:unit_origin(_, _, _, File)),
    retractall(S:origin_file(_, _, File)),
    retractall(S:source_file(File, _)),
    retractall(S:source_url(File, _)),
    retractall(S:source_hash(File, _)),
    load_(S, File, Sha, Strict, New),
    forall(member(U-F, Pairs), drop_source_(S, U, F)),
    findall(U, ( member(U-_, Pairs), \+ S:unit_source(U, _) ), Orphans0),
    sort(Orphans0, Orphans),
    maplist(remove_unit_(S), Orphans),
    length(Orphans, Removed),
    forall(( member(O, Origins),
             O \== File,
             \+ S:source_file(O, _),
             \+ S:origin_file(O, _, _) ),
           retractall(S:source_url(O, _))).

drop_source_(S, U, F) :-
    (   S:unit_origin(U, F, _, _)
    ->  true
    ;   retractall(S:unit_source(U, F))
    ).

remove_unit_(S, U) :-
    retract(S:unit(U, _)),
    retractall(S:unit_object(U, _, _, _, _, _)),
    retractall(S:object_flag(U, _, _, _)),
    retractall(S:object_goal(U, _, _)),
    retractall(S:object_recipe(U, _, _, _)),
    retractall(S:unit_time(U, _, _)),
    retractall(S:unit_intervals(U, _)),
    retractall(S:unit_weight(U, _, _)),
    retractall(S:unit_starred(U)),
    forall(member(L, [1, 2, 3]), unclass_(S, L, U)).

% unclass_(+S, +Level, +U): U leaves its class at Level; if it was the
% representative, the next member loaded (the smallest id) takes over

unclass_(S, L, U) :-
    retract(S:unit_class(L, U, Rep)),
    (   Rep \== U
    ->  true
    ;   retract(S:unit_key(L, Sha, U)),
        (   aggregate_all(min(V), S:unit_class(L, V, U), Next)
        ->  assertz(S:unit_key(L, Sha, Next)),
            forall(retract(S:unit_class(L, V, U)),
                   assertz(S:unit_class(L, V, Next)))
        ;   true
        )
    ).

commit_item_(S, File, source(Url), N, N) :-
    add_url_(S, File, Url).
commit_item_(S, File, origin_file(F, Count), N, N) :-
    (   S:origin_file(F, _, File)
    ->  true
    ;   assertz(S:origin_file(F, Count, File))
    ).
commit_item_(S, _File, origin_url(F, Url), N, N) :-
    add_url_(S, F, Url).
commit_item_(S, File, warning(Line, Reason), N, N) :-
    assertz(S:load_warning(File, Line, Reason)).
commit_item_(S, File, unit(M, I, O, X), n(C0, New0), n(C, New)) :-
    C is C0 + 1,
    commit_unit_(S, File, unit(M, I, O, X), New0, New).

add_url_(S, File, Url) :-
    (   S:source_url(File, Url) -> true ; assertz(S:source_url(File, Url)) ).

source_count_(S, File, Count) :-
    (   retract(S:source_file(File, Old))
    ->  Count1 is Old + Count
    ;   Count1 = Count
    ),
    assertz(S:source_file(File, Count1)).

%!  commit_parsed(+File, +Parsed, -NewUnits) is det.
%
%   Merges Parsed, the foon(Units, Urls) term of reader.pl, into the
%   current store as the contents of File, in one transaction.

commit_parsed(File, foon(Units, Urls), New) :-
    current_store(S),
    transaction(commit_(S, File, Units, Urls, New)).

commit_(S, File, Units, Urls, New) :-
    retractall(S:level_cache(_, _)),
    forall(member(Url, Urls), add_url_(S, File, Url)),
    length(Units, Count),
    source_count_(S, File, Count),
    foldl(commit_unit_(S, File), Units, 0, New).

commit_unit_(S, File, unit(Motion, Inputs0, Outputs0, X), New0, New) :-
    maplist(canonical_object_, Inputs0, Inputs),
    maplist(canonical_object_, Outputs0, Outputs),
    unit_sha_(3, Motion, Inputs, Outputs, Sha3),
    origins_(X, File, Origins),
    (   S:unit_key(3, Sha3, U)
    ->  add_origins_(Origins, S, U, File),
        New = New0
    ;   retract(S:next_unit_id(U)),
        U1 is U + 1,
        assertz(S:next_unit_id(U1)),
        assert_unit_(S, U, Motion, Inputs, Outputs, X),
        add_origins_(Origins, S, U, File),
        assertz(S:unit_key(3, Sha3, U)),
        assertz(S:unit_class(3, U, U)),
        forall(member(L, [1, 2]),
               class_(S, L, U, Motion, Inputs, Outputs)),
        New is New0 + 1
    ).

% origins_(+Extras, +File, -Pairs): where the unit comes from, File-Line
% for a unit of File itself

origins_(X, File, Origins) :-
    (   memberchk(origins(Origins0), X)
    ->  Origins = Origins0
    ;   memberchk(line(Line), X)
    ->  Origins = [File-Line]
    ;   Origins = [File-0]
    ).

add_origins_([], _, _, _).
add_origins_([F-Line|Os], S, U, Via) :-
    (   S:unit_origin(U, F, _, Via)
    ->  true
    ;   assertz(S:unit_origin(U, F, Line, Via))
    ),
    (   S:unit_source(U, F) -> true ; assertz(S:unit_source(U, F)) ),
    add_origins_(Os, S, U, Via).

%!  unit_source_line(?Unit, ?File, ?Line:integer) is nondet.
%
%   Unit is at Line of File, one of its sources (unit_sources/2): the
%   line of its first object line, where it was first seen in File.
%   For a unit read from a universal FOON written by write_foon/1, File
%   and Line are those of the file the unit was merged from.

unit_source_line(U, F, Line) :-
    current_store(S),
    S:unit_source(U, F),
    once(S:unit_origin(U, F, Line, _)).

class_(S, L, U, Motion, Inputs, Outputs) :-
    unit_sha_(L, Motion, Inputs, Outputs, Sha),
    (   S:unit_key(L, Sha, Rep)
    ->  true
    ;   Rep = U,
        assertz(S:unit_key(L, Sha, U))
    ),
    assertz(S:unit_class(L, U, Rep)).

canonical_object_(obj(L, Ss0, Is0, X), obj(node(L, Ss, Is), X)) :-
    sort(Ss0, Ss),
    sort(Is0, Is).

unit_sha_(Level, Motion, Inputs, Outputs, Sha) :-
    maplist(object_key_(Level), Inputs, InKeys0),
    maplist(object_key_(Level), Outputs, OutKeys0),
    msort(InKeys0, InKeys),
    msort(OutKeys0, OutKeys),
    variant_sha1(k(Motion, InKeys, OutKeys), Sha).

object_key_(Level, obj(Node, _), Key) :- node_key(Level, Node, Key).

assert_unit_(S, U, Motion, Inputs, Outputs, X) :-
    assertz(S:unit(U, Motion)),
    (   memberchk(time(A, B), X) -> assertz(S:unit_time(U, A, B)) ; true ),
    (   memberchk(intervals(Ps), X) -> assertz(S:unit_intervals(U, Ps)) ; true ),
    (   memberchk(weight(P, R), X) -> assertz(S:unit_weight(U, P, R)) ; true ),
    (   memberchk(starred, X) -> assertz(S:unit_starred(U)) ; true ),
    (   memberchk(id(MId), X) -> true ; MId = none ),
    label_id_(S, motion, Motion, MId),
    assert_objects_(S, U, input, Inputs),
    assert_objects_(S, U, output, Outputs).

assert_objects_(S, U, Role, Objects) :-
    forall(nth1(P, Objects, obj(node(L, Ss, Is), X)),
           assert_object_(S, U, Role, P, L, Ss, Is, X)).

assert_object_(S, U, Role, P, L, Ss, Is, X) :-
    assertz(S:unit_object(U, Role, P, L, Ss, Is)),
    (   memberchk(flag(F), X) -> assertz(S:object_flag(U, Role, P, F)) ; true ),
    (   memberchk(goal, X) -> assertz(S:object_goal(U, Role, P)) ; true ),
    (   memberchk(recipe(C), X) -> assertz(S:object_recipe(U, Role, P, C)) ; true ),
    (   memberchk(id(OId), X) -> true ; OId = none ),
    label_id_(S, object, L, OId),
    (   memberchk(state_ids(Pairs), X) -> true ; Pairs = [] ),
    first_ids_(Pairs, Ids),
    forall(member(St, Ss),
           ( state_name_(St, SL),
             (   get_assoc(SL, Ids, SId) -> true ; SId = none ),
             label_id_(S, state, SL, SId)
           )),
    forall(member(I, Is), label_id_(S, object, I, none)).

% first_ids_(+Pairs, -Assoc): the first id hint of every state label
% (an assoc, so that an object of many states costs n log n, not n^2)

first_ids_(Pairs, Ids) :-
    empty_assoc(Ids0),
    foldl(first_id_, Pairs, Ids0, Ids).

first_id_(L-Id, A0, A) :-
    (   get_assoc(L, A0, _) -> A = A0 ; put_assoc(L, A0, Id, A) ).

state_name_(St, L) :-
    (   atom(St) -> L = St ; compound_name_arity(St, L, 1) ).

% label_id_(+Store, +Kind, +Label, +Hint): give Label an id once

label_id_(S, Kind, Label, Hint) :-
    (   S:label_id(Kind, Label, _)
    ->  true
    ;   integer(Hint),
        \+ S:label_id(Kind, _, Hint)
    ->  assertz(S:label_id(Kind, Label, Hint)),
        bump_next_(S, Kind, Hint)
    ;   next_free_id_(S, Kind, Id),
        assertz(S:label_id(Kind, Label, Id)),
        bump_next_(S, Kind, Id)
    ).

% the next free id: one more than the largest, unless that would have
% more digits than the reader reads (foon_limit/2); then the smallest free

next_free_id_(S, Kind, Id) :-
    (   S:label_next(Kind, Id0) -> true ; Id0 = 0 ),
    foon_limit(number_digits, D),
    (   Id0 < 10^D
    ->  Id = Id0
    ;   between(0, inf, Id),
        \+ S:label_id(Kind, _, Id)
    ->  true
    ).

bump_next_(S, Kind, Id) :-
    (   S:label_next(Kind, Next0) -> true ; Next0 = 0 ),
    (   Id >= Next0
    ->  Next is Id + 1,
        retractall(S:label_next(Kind, _)),
        assertz(S:label_next(Kind, Next))
    ;   true
    ).

%!  unit_level_key(+Level, +Unit, -Sha:atom) is det.
%
%   Sha is the identity key of Unit at Level, as used for merging.

unit_level_key(Level, U, Sha) :-
    current_store(S),
    S:unit_class(Level, U, Rep),
    S:unit_key(Level, Sha, Rep),
    !.
