:- module(py_api,
          [ solve/4,                    % +Store, +Name, +ArgsJson, -ReplyJson
            solve_all/6,                % +Store, +Name, +ArgsJson, +Offset, +Limit, -ReplyJson
            endpoint/3,                 % ?Name, +Args, -Value
            error_dict/2                % +Error, -Dict
          ]).
:- use_module(library(http/json), [atom_json_dict/3, json_write_dict/3]).
:- use_module(library(solution_sequences), [limit/2, offset/2]).
:- use_module(library(apply), [maplist/3]).
:- use_module('../core/store').
:- use_module('../core/schema').
:- use_module('../core/levels').
:- use_module('../core/merge').
:- use_module('../core/writer').
:- use_module('../core/reader', [foon_reason_message/2]).
:- use_module('../core/cache', [load_foon_cached/3]).
:- use_module(testing, [run_test_file/2]).

/** <module> The one door between Python and the knowledge base

Python calls exactly two predicates, with constant goal text and every
value a bound argument:

    py_api:solve(+Store, +Name, +ArgsJson, -ReplyJson)
    py_api:solve_all(+Store, +Name, +ArgsJson, +Offset, +Limit, -ReplyJson)

Name selects an entry of the endpoint/3 table (anything else is an
error); ArgsJson is a JSON object text; the goal runs in Store (a store
of store.pl, made on first use).  ReplyJson is always a JSON object:
`{"ok": true, "value": V}`, `{"ok": false, "failed": true}` when the
goal failed, or `{"ok": false, "error": E}` with E a dict naming the
error (see error_dict/2).  solve_all/6 gives as value the list of up to
Limit solutions after skipping Offset, so a Python generator can page
through a backtracking query without holding a Prolog query open.

JSON goes both ways so that janus-swi and pyswip, whose term conversions
differ (pyswip cannot pass floats or dicts), behave exactly alike, and
so that no text sent by Python is ever parsed as Prolog.
*/

:- multifile endpoint/3.

%!  solve(+Store, +Name, +ArgsJson, -ReplyJson:string) is det.
%
%   Runs endpoint Name on the decoded ArgsJson in Store; never throws.

solve(Store, Name, ArgsJson, ReplyJson) :-
    catch(solve_(Store, Name, ArgsJson, Reply), E, error_reply_(E, Reply)),
    reply_json_(Reply, ReplyJson).

solve_(Store0, Name0, ArgsJson, Reply) :-
    text_atom_(Store0, Store),
    text_atom_(Name0, Name),
    known_endpoint_(Name),
    atom_json_dict(ArgsJson, Args, [value_string_as(string), null(null)]),
    store_create(Store),
    (   with_store(Store, endpoint(Name, Args, Value))
    ->  Reply = _{ok: true, value: Value}
    ;   Reply = _{ok: false, failed: true}
    ).

%!  solve_all(+Store, +Name, +ArgsJson, +Offset, +Limit, -ReplyJson) is det.
%
%   As solve/4, collecting the solutions Offset+1 .. Offset+Limit of a
%   nondeterministic endpoint as a list (Limit -1: all of them).

solve_all(Store, Name, ArgsJson, Offset, Limit, ReplyJson) :-
    catch(solve_all_(Store, Name, ArgsJson, Offset, Limit, Reply),
          E, error_reply_(E, Reply)),
    reply_json_(Reply, ReplyJson).

solve_all_(Store0, Name0, ArgsJson, Offset0, Limit0, _{ok: true, value: Values}) :-
    text_atom_(Store0, Store),
    text_atom_(Name0, Name),
    known_endpoint_(Name),
    text_integer_(Offset0, Offset),
    text_integer_(Limit0, Limit),
    atom_json_dict(ArgsJson, Args, [value_string_as(string), null(null)]),
    store_create(Store),
    Goal = with_store(Store, endpoint(Name, Args, Value)),
    (   Limit < 0
    ->  findall(Value, offset(Offset, Goal), Values)
    ;   findall(Value, limit(Limit, offset(Offset, Goal)), Values)
    ).

text_atom_(T, A) :- atom(T), !, A = T.
text_atom_(T, A) :- string(T), !, atom_string(A, T).
text_atom_(T, _) :- type_error(text, T).

text_integer_(T, I) :- integer(T), !, I = T.
text_integer_(T, I) :- text_atom_(T, A), atom_number(A, I), integer(I), !.
text_integer_(T, _) :- type_error(integer, T).

known_endpoint_(Name) :-
    (   clause(endpoint(Name, _, _), _)
    ->  true
    ;   existence_error(py_api_endpoint, Name)
    ).

reply_json_(Reply, Json) :-
    with_output_to(string(Json),
                   json_write_dict(current_output, Reply, [width(0)])).

error_reply_(E, _{ok: false, error: D}) :-
    error_dict(E, D).

%!  error_dict(+Error, -Dict) is det.
%
%   Dict describes Error for Python: always `type` and `message`, and
%   for FOON syntax errors `path`, `line`, `text` and `reason`.  When the
%   error's context carries a message (`context(_, Text)`), `detail` is
%   that text alone: what the raising predicate says was wrong.

error_dict(error(syntax_error(foon(Reason)), foon_source(File, Line, Text)), D) :- !,
    foon_reason_message(Reason, Msg),
    format(string(Code), "~q", [Reason]),
    D = _{type: foon_syntax, path: File, line: Line, text: Text,
          reason: Msg, code: Code, message: Msg}.
error_dict(error(Formal, Ctx), D) :-
    nonvar(Ctx),
    Ctx = foon_path(Problem),
    formal_path_(Formal, Path),
    !,
    message_(error(Formal, Ctx), Msg),
    term_string_(Problem, P),
    (   catch(foon_merge:problem_text_(Problem, Reason), _, fail) -> true ; Reason = Msg ),
    D = _{type: foon_path, path: Path, problem: P, reason: Reason, message: Msg}.
error_dict(error(existence_error(Kind, What), Ctx), D) :- !,
    term_string_(What, W),
    message_(error(existence_error(Kind, What), _), Msg),
    with_detail_(Ctx, _{type: existence, kind: Kind, what: W, message: Msg}, D).
error_dict(error(Formal, Ctx), D) :- !,
    functor(Formal, Type, _),
    message_(error(Formal, Ctx), Msg),
    term_string_(Formal, F),
    with_detail_(Ctx, _{type: Type, formal: F, message: Msg}, D).
error_dict(E, _{type: exception, message: Msg}) :-
    message_(E, Msg).

formal_path_(domain_error(_, P), P).
formal_path_(existence_error(_, P), P).
formal_path_(permission_error(_, _, P), P).

with_detail_(Ctx, D0, D) :-
    (   nonvar(Ctx), Ctx = context(_, Text), ( string(Text) ; atom(Text) ), Text \== ''
    ->  atom_string(Text, Detail),
        D = D0.put(detail, Detail)
    ;   D = D0
    ).

term_string_(T, S) :- ( atom(T) ; string(T) ), !, atom_string(T, S).
term_string_(T, S) :- format(string(S), "~q", [T]).

message_(E, Msg) :-
    (   catch(message_to_string(E, Msg0), _, fail)
    ->  split_string(Msg0, "", "\n", [Msg])     % as print_message/2 words it
    ;   format(string(Msg), "~q", [E])
    ).

% ---------------------------------------------------------------------
% Endpoints of the knowledge-base core.  Args is a dict decoded from
% JSON (strings stay strings); Value is anything json_write_dict/3 takes.

%!  endpoint(?Name, +Args:dict, -Value) is nondet.
%
%   The table of what Python may call.  Other modules add entries.

endpoint(files, Args, _{files: Files, skipped: Skipped}) :-
    atom_string(Path, Args.path),
    foon_files(Path, Files, Skipped0),
    findall(_{path: F, problem: P, message: M},
            ( member(F-Problem, Skipped0),
              term_string_(Problem, P),
              foon_reason_message(skipped_entry(Problem), M) ),
            Skipped).
endpoint(load_file, Args, _{path: File, new_units: New, status: St, removed_units: R,
                            warnings: Ws}) :-
    atom_string(Path, Args.path),
    strict_option_(Args, Options),
    foon_files(Path, [File]),
    load_foon_file(File, New, Status, Options),
    (   Status = reloaded(R) -> St = reloaded ; St = Status, R = 0 ),
    file_warnings_(File, Ws).
endpoint(warnings, _, Ws) :-
    findall(W, ( source_file(F, _), file_warnings_(F, Ws0), member(W, Ws0) ), Ws).
endpoint(clear, _, true) :-
    current_store(S),
    store_clear(S).
endpoint(drop_store, _, true) :-
    current_store(S),
    store_drop(S).
endpoint(stats, Args, Stats) :-
    Level = Args.level,
    foon_stats(Level, Stats).
endpoint(unit_count, _, N) :-
    aggregate_all(count, unit(_, _), N).
endpoint(units, Args, Units) :-
    Level = Args.level,
    findall(D, ( level_unit(Level, U), unit_dict(U, D) ), Units).
endpoint(unit, Args, D) :-
    unit_dict(Args.id, D).
endpoint(unit_classes, Args, Pairs) :-
    Level = Args.level,
    findall([U, Rep], unit_class(Level, U, Rep), Pairs).
endpoint(objects, Args, Objects) :-
    Level = Args.level,
    findall(D, ( level_object(Level, O), object_json_(O, D) ), Objects).
endpoint(sources, _, Files) :-
    findall(_{path: F, units: N, urls: Urls},
            ( source_file(F, N), findall(U, source_url(F, U), Urls) ),
            Files).
endpoint(write_foon, Args, true) :-
    atom_string(Path, Args.path),
    write_foon(Path).
endpoint(write_json, Args, true) :-
    atom_string(Path, Args.path),
    write_foon_json(Path).
endpoint(foon_text, _, Text) :-            % what write_foon('-') prints, for Python's stdout
    with_output_to(string(Text), write_foon('-')).
endpoint(json_text, _, Text) :-
    with_output_to(string(Text), write_foon_json('-')).
endpoint(run_tests, Args, Summary) :-       % {file: F}: the units of F
    atom_string(File, Args.file),
    run_test_file(File, Summary).
endpoint(load_cached, Args, _{how: How, files: Files, units: Units}) :-
    maplist([P, A]>>atom_string(A, P), Args.paths, Paths),
    atom_string(Cache, Args.cache),
    strict_option_(Args, Options),
    load_foon_cached(Paths, Cache, How, Options),
    findall(F, source_file(F, _), Files),
    aggregate_all(count, unit(_, _), Units).

strict_option_(Args, [strict(Strict)]) :-
    (   get_dict(strict, Args, true) -> Strict = true ; Strict = false ).

% file_warnings_(+File, -Dicts): the warnings of loading File, in order
file_warnings_(File, Ws) :-
    findall(_{path: File, line: L, message: M, code: C},
            ( load_warning(File, L, R),
              foon_reason_message(R, M),
              format(string(C), "~q", [R]) ),
            Ws).

object_json_(obj(L), _{label: L}).
object_json_(obj(L, Ss), _{label: L, states: Js}) :-
    maplist(state_json, Ss, Js).
object_json_(obj(L, Ss, Is), D) :-
    node_dict(node(L, Ss, Is), D).
