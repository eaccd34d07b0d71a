:- module(foon_writer,
          [ write_foon/1,               % +File
            write_foon_stream/1,        % +Stream
            write_foon_json/1,          % +File
            write_foon_unit_list/1,     % +File
            write_foon_unit_list_stream/1, % +Stream
            foon_json/1,                % -Dict
            foon_unit_list/1,           % -List
            unit_list_dict/2,           % +Unit, -Dict
            unit_dict/2,                % +Unit, -Dict
            node_dict/2,                % ?Node, ?Dict
            state_json/2                % ?State, ?Json
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(lists), [member/2, list_to_set/2, append/3]).
:- use_module(library(http/json), [json_write_dict/3]).
:- use_module(store).
:- use_module(output, [with_output_file/3]).
:- use_module(schema).
:- use_module(merge, [unit_source_line/3]).
:- use_module(reader, [foon_field_text/2, plain_decimal/2]).

/** <module> Writing a universal FOON: id-dialect text and JSON

write_foon/1 writes the current store in the id dialect, one block per
distinct (level-3) unit, with the stable ids of label_id/3 (or, for a
file named `*.json`, as the JSON unit list of FOON course tools, see
write_foon_unit_list/1).  Read back, the file gives the same units at all
three levels, and the text gives the same units, times, weights, flags
and provenance: reading, writing and reading again is the identity.
Success rates are written as plain decimals (`0.00001`, never `1.0e-5`),
a unit without a time gets no time fields, and a path or URL that a
comment field could not hold as it is is written as a JSON string
(foon_field_text/2 of `reader.pl`).  The file appears whole or not at
all: it is written to a temporary file beside it and renamed
(with_output_file/3 of `output.pl`: `-` is standard output, a symbolic
link's target is replaced, a device or FIFO is written directly).

Provenance survives the round trip in comment lines, which other FOON
tools skip (`reader.pl` reads them back):

    # foonlogic-file:<TAB>12<TAB>/data/0001-whipped_cream.txt
    # foonlogic-url:<TAB>https://www.youtube.com/watch?v=...<TAB>/data/0001-whipped_cream.txt
    # Source:<TAB>https://www.youtube.com/watch?v=...
    //
    # foonlogic-from:<TAB>4<TAB>/data/0001-whipped_cream.txt
    # foonlogic-from:<TAB>31<TAB>/data/0009-potato_salad.txt
    O278<TAB>mixing bowl<TAB>1
    ...

The header names every file a unit came from (with the number of units
it held and its `# Source:` URLs), then lists every URL once as a plain
`# Source:` line as before; each unit is preceded by one
`# foonlogic-from:` line per source file, with the line of the unit in
that file.  Read back, every unit names those files and lines as its
sources, not the written file.

foon_json/1 gives the store as a dict of this schema (version 1):

    {"format": "foonlogic-units", "version": 1,
     "files": [{"path": str, "units": int, "urls": [str]}],
     "units": [Unit]}

    Unit   = {"id": int, "motion": str, "starred": bool,
              "time": {"start": str, "end": str} | null,
              "performer": str | null, "success_rate": float | null,
              "sources": [str], "source_lines": [int],
              "inputs": [Object], "outputs": [Object]}
    Object = {"label": str, "states": [State], "ingredients": [str],
              "active": 0 | 1 | null, "goal": bool,
              "recipe_category": int | null}
    State  = str | {"label": str, "relative": str}
*/

%!  write_foon(+File) is det.
%
%   Writes the current store to File in the id dialect, atomically
%   (File `-` is standard output; see with_output_file/3); a File named
%   `*.json` gets the JSON unit list (write_foon_unit_list/1).

write_foon(File) :-
    must_be(atom, File),
    (   file_name_extension(_, Ext, File),
        downcase_atom(Ext, json)
    ->  with_output_file(File, [encoding(utf8)], write_foon_unit_list_stream)
    ;   with_output_file(File, [encoding(utf8)], write_foon_stream)
    ).

%!  write_foon_unit_list(+File) is det.
%!  write_foon_unit_list_stream(+Out) is det.
%
%   Writes foon_unit_list/1 of the current store to File (atomically) or
%   to stream Out: the JSON unit list of FOON course tools, one unit per
%   line, which `json_reader.pl` reads back to the same units at all
%   three levels (times, weights, flags and provenance are not part of
%   the format).

write_foon_unit_list(File) :-
    with_output_file(File, [encoding(utf8)], write_foon_unit_list_stream).

write_foon_unit_list_stream(Out) :-
    format(Out, "[", []),
    forall(nth_unit_(K, U),
           ( ( K =:= 1 -> true ; format(Out, ",", []) ),
             format(Out, "~n", []),
             unit_list_dict(U, D),
             json_write_dict(Out, D, [width(0)]) )),
    format(Out, "~n]~n", []).

nth_unit_(K, U) :-
    findall(U0, unit(U0, _), Us),
    nth1_(Us, 1, K, U).

nth1_([U|_], K, K, U).
nth1_([_|Us], K0, K, U) :- K1 is K0 + 1, nth1_(Us, K1, K, U).

%!  foon_unit_list(-List:list(dict)) is det.
%
%   List holds unit_list_dict/2 of every unit of the current store.

foon_unit_list(List) :-
    findall(D, ( unit(U, _), unit_list_dict(U, D) ), List).

%!  unit_list_dict(+Unit, -Dict) is det.
%
%   Dict is Unit in the unit-list form of FOON course tools,
%   `{"input_nodes", "motion_node", "output_nodes"}`, each object in the
%   course form `{"label", "states", "ingredients", "container"}`: the
%   related object of the first `in` state is the container, the
%   ingredients of an object with a `contains` state are `ingredients`,
%   every other state is a string as the text dialect writes it
%   (`"on [cutting board]"`, and `"buttered {butter}"` for ingredients
%   without a `contains` state).  A starred motion is `"pour*"`.

unit_list_dict(U, _{input_nodes: Ins, motion_node: M, output_nodes: Outs}) :-
    unit(U, Motion),
    (   unit_starred(U) -> atom_concat(Motion, '*', M) ; M = Motion ),
    findall(D, ( unit_object(U, input, _, L, Ss, Is), course_object_(L, Ss, Is, D) ), Ins),
    findall(D, ( unit_object(U, output, _, L, Ss, Is), course_object_(L, Ss, Is, D) ), Outs).

course_object_(L, Ss, Is, _{label: L, states: States, ingredients: Ingr, container: C}) :-
    (   Is \== [], \+ memberchk(contains, Ss), Ss = [Carrier|_]
    ->  Ingr = []                           % written on the state: 'buttered {butter}'
    ;   Carrier = none, Ingr = Is
    ),
    (   member(St, Ss), St = in(C0), St \== Carrier
    ->  C = C0,
        container_state_(Ss, St, Rest)
    ;   C = null,
        Rest = Ss
    ),
    maplist(course_state_(Carrier, Is), Rest, States).

container_state_([], _, []).
container_state_([S|Ss], C, Rest) :-
    (   S == C
    ->  Rest = Ss
    ;   Rest = [S|Rest1],
        container_state_(Ss, C, Rest1)
    ).

course_state_(Carrier, Is, St, Text) :-
    state_label(St, SL),
    (   state_relative(St, R)
    ->  format(string(T0), "~w [~w]", [SL, R])
    ;   atom_string(SL, T0)
    ),
    (   St == Carrier
    ->  atomic_list_concat(Is, ',', IsText),
        format(string(Text), "~s {~w}", [T0, IsText])
    ;   Text = T0
    ).

%!  write_foon_json(+File) is det.
%
%   Writes foon_json/1 of the current store to File, atomically.

write_foon_json(File) :-
    with_output_file(File, [encoding(utf8)], write_json_).

write_json_(Out) :-
    foon_json(Dict),
    json_write_dict(Out, Dict, [width(0)]),
    nl(Out).

%!  write_foon_stream(+Out) is det.
%
%   Writes the current store to stream Out in the id dialect.

write_foon_stream(Out) :-
    provenance_files_(Files),
    forall(member(F-N, Files),
           ( foon_field_text(F, FT),
             format(Out, "# foonlogic-file:\t~w\t~s~n", [N, FT]),
             forall(source_url(F, Url),
                    ( foon_field_text(Url, UT),
                      format(Out, "# foonlogic-url:\t~s\t~s~n", [UT, FT]) )) )),
    forall(distinct_url_(Url), format(Out, "# Source:\t~w~n", [Url])),
    format(Out, "//~n", []),
    forall(unit(U, _), write_unit_(Out, U)).

% provenance_files_(-Pairs): File-Units for every file some unit names as
% its source: the files loaded, then the files named by loaded universal
% FOONs, each once

provenance_files_(Pairs) :-
    findall(F-N, ( source_file(F, N), once(unit_source(_, F)) ), Loaded),
    current_store(S),
    findall(F-N, ( S:origin_file(F, N, _), \+ source_file(F, _),
                   once(unit_source(_, F)) ), Named0),
    first_per_file_(Named0, [], Named),
    append(Loaded, Named, Pairs).

first_per_file_([], _, []).
first_per_file_([F-N|T], Seen, Out) :-
    (   memberchk(F, Seen)
    ->  Out = Out1
    ;   Out = [F-N|Out1]
    ),
    first_per_file_(T, [F|Seen], Out1).

distinct_url_(Url) :-
    findall(U, source_url(_, U), Urls0),
    list_to_set(Urls0, Urls),
    member(Url, Urls).

write_unit_(Out, U) :-
    unit(U, Motion),
    forall(unit_source(U, F),
           ( (   unit_source_line(U, F, Line) -> true ; Line = 0 ),
             foon_field_text(F, FT),
             format(Out, "# foonlogic-from:\t~w\t~s~n", [Line, FT]) )),
    forall(unit_object(U, input, P, L, Ss, Is),
           write_object_(Out, U, input, P, L, Ss, Is)),
    label_id(motion, Motion, MId),
    (   unit_starred(U) -> Star = '*' ; Star = '' ),
    format(Out, "M~w\t~w~w", [MId, Motion, Star]),
    (   unit_intervals(U, Pairs)
    ->  findall(T, ( member(P-Q, Pairs), format(atom(T), "~w-~w", [P, Q]) ), Ts),
        atomic_list_concat(Ts, ',', TsText),
        format(Out, "\t<~w>", [TsText])
    ;   unit_time(U, A, B)
    ->  format(Out, "\t~w\t~w", [A, B])
    ;   unit_weight(U, _, _)                % a weight needs times before it
    ->  format(Out, "\tAssumed\tAssumed", [])
    ;   true
    ),
    (   unit_weight(U, Performer, Rate)
    ->  plain_decimal(Rate, RateText),
        format(Out, "\t~w\t~s", [Performer, RateText])
    ;   true
    ),
    nl(Out),
    forall(unit_object(U, output, P, L, Ss, Is),
           write_object_(Out, U, output, P, L, Ss, Is)),
    format(Out, "//~n", []).

write_object_(Out, U, Role, P, L, Ss, Is) :-
    label_id(object, L, OId),
    (   object_flag(U, Role, P, F) -> true ; F = 0 ),
    format(Out, "O~w\t~w\t~w", [OId, L, F]),
    (   object_recipe(U, Role, P, C) -> format(Out, "\t~w", [C]) ; true ),
    (   object_goal(U, Role, P) -> format(Out, "\t!", []) ; true ),
    nl(Out),
    ingredient_state_(Ss, Is, Carrier),
    forall(member(St, Ss), write_state_(Out, St, Carrier, Is)).

% the ingredients go on the 'contains' state if there is one, else on the
% first state: identity only sees the sorted states and ingredients.

ingredient_state_(_, [], none) :- !.
ingredient_state_(Ss, _, contains) :- memberchk(contains, Ss), !.
ingredient_state_([St|_], _, St).

write_state_(Out, St, Carrier, Is) :-
    state_label(St, SL),
    label_id(state, SL, SId),
    format(Out, "S~w\t~w", [SId, SL]),
    (   St == Carrier
    ->  atomic_list_concat(Is, ',', IsText),
        format(Out, "\t{~w}", [IsText])
    ;   true
    ),
    (   state_relative(St, Rel) -> format(Out, "\t[~w]", [Rel]) ; true ),
    nl(Out).

%!  foon_json(-Dict) is det.
%
%   Dict is the current store in the JSON schema of this module.

foon_json(_{format: "foonlogic-units", version: 1, files: Files, units: Units}) :-
    findall(_{path: F, units: N, urls: Urls},
            ( source_file(F, N), findall(Url, source_url(F, Url), Urls) ),
            Files),
    findall(D, ( unit(U, _), unit_dict(U, D) ), Units).

%!  unit_dict(+Unit, -Dict) is det.
%
%   Dict describes Unit in the JSON schema of this module.

unit_dict(U, Dict) :-
    unit(U, Motion),
    (   unit_starred(U) -> Starred = true ; Starred = false ),
    (   unit_time(U, A, B)
    ->  (   unit_intervals(U, Pairs)
        ->  findall([P, Q], member(P-Q, Pairs), Is),
            Time = _{start: A, end: B, intervals: Is}
        ;   Time = _{start: A, end: B}
        )
    ;   Time = null
    ),
    (   unit_weight(U, Pf, R) -> true ; Pf = null, R = null ),
    unit_sources(U, Sources),
    maplist(source_line_(U), Sources, Lines),
    role_dicts_(U, input, Inputs),
    role_dicts_(U, output, Outputs),
    Dict = _{id: U, motion: Motion, starred: Starred, time: Time,
             performer: Pf, success_rate: R, sources: Sources,
             source_lines: Lines, inputs: Inputs, outputs: Outputs}.

source_line_(U, F, Line) :-
    (   unit_source_line(U, F, Line) -> true ; Line = 0 ).

role_dicts_(U, Role, Dicts) :-
    findall(P-D, ( unit_object(U, Role, P, L, Ss, Is),
                   object_dict_(U, Role, P, node(L, Ss, Is), D) ), Pairs),
    keysort(Pairs, Sorted),
    findall(D, member(_-D, Sorted), Dicts).

object_dict_(U, Role, P, Node, Dict) :-
    node_dict(Node, D0),
    (   object_flag(U, Role, P, F) -> true ; F = null ),
    (   object_goal(U, Role, P) -> G = true ; G = false ),
    (   object_recipe(U, Role, P, C) -> true ; C = null ),
    Dict = D0.put(_{active: F, goal: G, recipe_category: C}).

%!  node_dict(?Node, ?Dict) is det.
%
%   Converts between node(Label, States, Ingredients) and the canonical
%   JSON object `{"label", "states", "ingredients"}`.  From a dict,
%   labels become atoms and states and ingredients are sorted.

node_dict(node(L, Ss, Is), Dict), nonvar(L) =>
    maplist(state_json, Ss, Js),
    Dict = _{label: L, states: Js, ingredients: Is}.
node_dict(Node, Dict), is_dict(Dict) =>
    atom_string(L, Dict.label),
    (   get_dict(states, Dict, Js) -> true ; Js = [] ),
    (   get_dict(ingredients, Dict, Is0) -> true ; Is0 = [] ),
    maplist(state_json, Ss0, Js),
    maplist([S, A]>>atom_string(A, S), Is0, Is1),
    sort(Ss0, Ss),
    sort(Is1, Is),
    Node = node(L, Ss, Is).

%!  state_json(?State, ?Json) is det.
%
%   A plain state is a string in JSON, a state with a related object a
%   dict `{"label": L, "relative": R}`.

state_json(State, Json), nonvar(State) =>
    (   atom(State)
    ->  Json = State
    ;   compound_name_arguments(State, L, [R]),
        Json = _{label: L, relative: R}
    ).
state_json(State, Json), is_dict(Json) =>
    atom_string(L, Json.label),
    (   get_dict(relative, Json, R0), R0 \== null
    ->  atom_string(R, R0),
        compound_name_arguments(State, L, [R])
    ;   State = L
    ).
state_json(State, Json), string(Json) =>
    atom_string(State, Json).
state_json(State, Json), atom(Json) =>
    State = Json.
