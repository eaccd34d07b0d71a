:- module(foon_json_reader,
          [ json_fold_stream/6          % +Stream, +Name, :Goal, +Acc0, -Acc, +Strict
          ]).
:- use_module(library(lists), [append/3, nth1/3, member/2]).
:- use_module(library(apply), [maplist/3, foldl/4]).
:- use_module(library(http/json), [json_read_dict/3]).
:- use_module(reader/limits, [foon_limit/2, control_code/1]).
:- use_module(reader/text, [line_text/4, utf8_decode/2]).
:- use_module(reader/dialect, [inline_state/6, state_fields/8]).
:- use_module(reader/messages, [foon_syntax_error/4, clip_text/3]).

/** <module> Reading FOONs in the JSON unit-list format of FOON course tools

FOON course tools and the task-tree-generation work keep a FOON as a JSON
list of functional units:

    [{"input_nodes": [Object, ...], "motion_node": "pour",
      "output_nodes": [Object, ...]}, ...]

each object in the course form

    {"label": "bowl", "states": ["contains"], "ingredients": ["egg"],
     "container": null}

This module reads such a file into the unit terms of `reader.pl`, with
the same identity rules as FOON text: the object's states are the
strings of `states`, a `container` is the related object of an `in`
state (`in [container]`, replacing a plain `in` listed in `states`), and
a non-empty `ingredients` list is the object's `contains` set (the state
`contains` is added if `states` does not list it).  A state string may
hold its related object or ingredients as the text dialect writes them
(`"on [cutting board]"`, `"buttered {butter}"`), and a state may be a
canonical `{"label": "in", "relative": "bowl"}` object.  A trailing `*`
on a motion label marks the unit as starred, as in text.  Keys other
than these are ignored.

Every unit gets the line where it starts as its line in the file, so
provenance (unit_source_line/3) and messages name lines as for text.  As
in text, a unit without a motion or without output objects is skipped
with a warning (an error with strict(true)); everything else that does
not fit is a syntax error `syntax_error(foon(json(Reason)))` naming the
unit and the key: `unit 3: input_nodes[2].states: expected a list of
strings, not the number 5`.  Labels obey the limits and character rules
of the text reader (foon_limit/2; no control characters, no tabs).

The file must be UTF-8; it is decoded in chunks, strictly, so a big file
is read in time and memory linear in its size.
*/

:- meta_predicate json_fold_stream(+, +, 3, +, -, +).

%!  json_fold_stream(+In, +Name, :Goal, +Acc0, -Acc, +Strict:boolean) is det.
%
%   As foon_fold_stream/6 of `reader.pl` for a JSON unit list read from
%   In (opened with encoding `octet`): Goal gets every unit term and
%   every `warning(Line, Reason)` in file order.
%
%   @error syntax_error(foon(Reason)) with context
%          foon_source(Name, Line, Text) for malformed input.

json_fold_stream(In, Name, Goal, Acc0, Acc, Strict) :-
    read_string(In, _, Bytes),
    decode_(Bytes, Name, Text0),
    (   sub_string(Text0, 0, 1, _, "\uFEFF")
    ->  sub_string(Text0, 1, _, 0, Text)
    ;   Text = Text0
    ),
    Ctx = ctx(Name, Strict, Goal, Text),
    setup_call_cleanup(
        open_string(Text, S),
        list_(S, Ctx, Acc0, Acc),
        close(S)).

% decode_(+Bytes, +Name, -Text): strict UTF-8, in chunks of 64 KiB cut
% where no character is split; pure ASCII needs no decoding

decode_(Bytes, Name, Text) :-
    high_bytes_(High),
    (   split_string(Bytes, High, "", [_])
    ->  Text = Bytes
    ;   string_length(Bytes, Len),
        chunks_(Bytes, 0, Len, Name, Parts),
        atomics_to_string(Parts, Text)
    ).

high_bytes_(S) :-
    findall(C, between(128, 255, C), Cs),
    string_codes(S, Cs).

chunks_(_, Len, Len, _, []) :- !.
chunks_(Bytes, B, Len, Name, [Part|Parts]) :-
    E0 is min(Len, B + 65536),
    cut_point_(Bytes, B, E0, Len, E),
    L is E - B,
    sub_string(Bytes, B, L, _, Chunk),
    string_codes(Chunk, Cs),
    (   utf8_decode(Cs, Codes)
    ->  string_codes(Part, Codes)
    ;   bad_bytes_(Bytes, Name)
    ),
    chunks_(Bytes, E, Len, Name, Parts).

% move the cut back over continuation bytes (at most three)
cut_point_(Bytes, B, E0, Len, E) :-
    (   E0 >= Len
    ->  E = Len
    ;   cut_back_(Bytes, B, E0, 3, E)
    ).

cut_back_(Bytes, B, E0, K, E) :-
    sub_string(Bytes, E0, 1, _, Ch),
    char_code(Ch, C),
    (   K > 0, E0 > B + 1, C >= 0x80, C =< 0xBF
    ->  E1 is E0 - 1, K1 is K - 1,
        cut_back_(Bytes, B, E1, K1, E)
    ;   E = E0
    ).

% the first line that is no UTF-8, named as the text reader names it
bad_bytes_(Bytes, Name) :-
    split_string(Bytes, "\n", "", Lines),
    nth1(N, Lines, Line),
    string_codes(Line, Cs),
    \+ utf8_decode(Cs, _),
    !,
    line_text(Line, Name, N, _),
    foon_syntax_error(non_text, Name, N, Line).

% the list of units

list_(S, Ctx, Acc0, Acc) :-
    ws_(S),
    line_count(S, Line),
    get_char(S, C),
    (   C == '['
    ->  ws_(S),
        (   peek_char(S, ']')
        ->  get_char(S, _),
            end_(S, Ctx),
            Acc = Acc0
        ;   elements_(S, Ctx, 1, Acc0, Acc)
        )
    ;   C == end_of_file
    ->  error_(Ctx, Line, empty)
    ;   error_(Ctx, Line, not_unit_list)
    ).

elements_(S, Ctx, K, Acc0, Acc) :-
    ws_(S),
    line_count(S, Line),
    read_value_(S, Ctx, Value),
    unit_(Value, K, Line, Ctx, Acc0, Acc1),
    ws_(S),
    line_count(S, Line1),
    get_char(S, C),
    (   C == ','
    ->  K1 is K + 1,
        elements_(S, Ctx, K1, Acc1, Acc)
    ;   C == ']'
    ->  end_(S, Ctx),
        Acc = Acc1
    ;   C == end_of_file
    ->  error_(Ctx, Line1, syntax(ends_early))
    ;   error_(Ctx, Line1, expected_comma(K))
    ).

end_(S, Ctx) :-
    ws_(S),
    line_count(S, Line),
    (   peek_char(S, end_of_file)
    ->  true
    ;   error_(Ctx, Line, after_list)
    ).

ws_(S) :-
    peek_char(S, C),
    (   memberchk(C, [' ', '\t', '\n', '\r'])
    ->  get_char(S, _),
        ws_(S)
    ;   true
    ).

read_value_(S, Ctx, Value) :-
    catch(json_read_dict(S, Value, [value_string_as(string), null(null),
                                    true(true), false(false), tag('')]),
          E,
          json_error_(E, Ctx)).

json_error_(error(syntax_error(json(What)), stream(_, Line, _, _)), Ctx) :- !,
    error_(Ctx, Line, syntax(What)).
json_error_(error(resource_error(_), _), Ctx) :- !,
    error_(Ctx, 1, too_deep).
json_error_(E, _) :-
    throw(E).

% error_(+Ctx, +Line, +Reason): the syntax error at Line, quoting it

error_(ctx(Name, _, _, Text), Line, Reason) :-
    line_of_(Text, Line, LineText),
    foon_syntax_error(json(Reason), Name, Line, LineText).

line_of_(Text, Line, LineText) :-
    (   split_string(Text, "\n", "\r", Lines),
        nth1(Line, Lines, LineText0)
    ->  LineText = LineText0
    ;   LineText = ""
    ).

% one unit

unit_(D, K, Line, Ctx, A0, A) :-
    Ctx = ctx(_, Strict, Goal, _),
    (   is_dict(D)
    ->  true
    ;   error_(Ctx, Line, schema(unit(K), "a unit object {\"input_nodes\", \"motion_node\", \"output_nodes\"}", D))
    ),
    nodes_(D, input_nodes, K, Line, Ctx, Inputs),
    motion_(D, K, Line, Ctx, Motion),
    nodes_(D, output_nodes, K, Line, Ctx, Outputs),
    (   Motion == none
    ->  Why = no_motion
    ;   Outputs == []
    ->  Why = no_outputs
    ;   Inputs == []
    ->  error_(Ctx, Line, no_inputs(K))
    ;   Why = none
    ),
    (   Why == none
    ->  Motion = m(M, X),
        call(Goal, unit(M, Inputs, Outputs, [line(Line)|X]), A0, A)
    ;   Strict == true
    ->  error_(Ctx, Line, degenerate(Why, K))
    ;   call(Goal, warning(Line, json(skipped(Why, K))), A0, A)
    ).

motion_(D, K, Line, Ctx, Motion) :-
    (   get_dict(motion_node, D, M0), M0 \== null
    ->  (   string(M0)
        ->  split_string(M0, "", " ", [M1]),
            (   M1 == ""
            ->  Motion = none
            ;   sub_string(M1, B, 1, 0, "*")
            ->  sub_string(M1, 0, B, _, Bare0),
                split_string(Bare0, "", " ", [Bare]),
                (   Bare == ""
                ->  Motion = none
                ;   label_(Bare, motion, key(K, motion_node), Line, Ctx, L),
                    Motion = m(L, [starred])
                )
            ;   label_(M1, motion, key(K, motion_node), Line, Ctx, L),
                Motion = m(L, [])
            )
        ;   error_(Ctx, Line, schema(key(K, motion_node), "a string (the motion label)", M0))
        )
    ;   Motion = none
    ).

nodes_(D, Key, K, Line, Ctx, Objects) :-
    (   get_dict(Key, D, V), V \== null
    ->  (   is_list(V)
        ->  foldl(node_(Key, K, Line, Ctx), V, Objects, 1, _)
        ;   error_(Ctx, Line, schema(key(K, Key), "a list of objects", V))
        )
    ;   Objects = []
    ).

node_(Key, K, Line, Ctx, V, Obj, I, I1) :-
    I1 is I + 1,
    Where = item(K, Key, I),
    (   is_dict(V)
    ->  true
    ;   error_(Ctx, Line, schema(Where, "an object {\"label\", \"states\", \"ingredients\", \"container\"}", V))
    ),
    (   get_dict(label, V, L0), string(L0)
    ->  label_(L0, object, field(Where, label), Line, Ctx, Label)
    ;   get_dict(label, V, L0)
    ->  error_(Ctx, Line, schema(field(Where, label), "a string", L0))
    ;   error_(Ctx, Line, missing(Where, label))
    ),
    strings_(V, states, Where, Line, Ctx, States0),
    strings_(V, ingredients, Where, Line, Ctx, Ingr0),
    (   get_dict(container, V, C0), C0 \== null
    ->  (   string(C0)
        ->  split_string(C0, "", " ", [C1]),
            (   C1 == ""
            ->  Container = none
            ;   label_(C1, related, field(Where, container), Line, Ctx, Container)
            )
        ;   error_(Ctx, Line, schema(field(Where, container), "a string or null", C0))
        )
    ;   Container = none
    ),
    foldl(state_(field(Where, states), Line, Ctx), States0, []-[], Ss0-InlineIngr),
    maplist(ingredient_(field(Where, ingredients), Line, Ctx), Ingr0, Ingr1),
    append(InlineIngr, Ingr1, Ingr),
    (   Container == none
    ->  Ss1 = Ss0
    ;   exclude_plain_in_(Ss0, Ss2),
        append(Ss2, [in(Container)], Ss1)
    ),
    (   Ingr1 \== [], \+ memberchk(contains, Ss1)
    ->  append(Ss1, [contains], States)
    ;   States = Ss1
    ),
    limits_(Label, States, Ingr, Line, Ctx),
    Obj = obj(Label, States, Ingr, []).

exclude_plain_in_([], []).
exclude_plain_in_([S|Ss], Out) :-
    (   S == in
    ->  Out = Out1
    ;   Out = [S|Out1]
    ),
    exclude_plain_in_(Ss, Out1).

limits_(Label, States, Ingr, Line, Ctx) :-
    length(States, NS),
    length(Ingr, NI),
    foon_limit(states_per_object, MS),
    foon_limit(ingredients_per_object, MI),
    (   NS > MS
    ->  error_(Ctx, Line, too_many(Label, states, MS))
    ;   NI > MI
    ->  error_(Ctx, Line, too_many(Label, ingredients, MI))
    ;   true
    ).

strings_(V, Key, Where, Line, Ctx, List) :-
    (   get_dict(Key, V, L), L \== null
    ->  (   is_list(L)
        ->  List = L
        ;   error_(Ctx, Line, schema(field(Where, Key), "a list", L))
        )
    ;   List = []
    ).

% state_(+Where, +Line, +Ctx, +Item, +Ss0-Is0, -Ss-Is): states in the
% order given, and the ingredients of states written 'buttered {butter}'

state_(Where, Line, Ctx, Item, Ss0-Is0, Ss-Is) :-
    (   string(Item)
    ->  text_ok_(Item, Where, Line, Ctx),
        Ctx = ctx(Name, _, _, Text),
        catch(( inline_state(Item, Label0, Fields, Name, Line, ""),
                state_fields(Fields, none, Rel, none, Ingr0, Name, Line, "") ),
              error(syntax_error(foon(R)), foon_source(_, _, _)),
              ( line_of_(Text, Line, LineText),       % the line only when it is needed
                foon_syntax_error(R, Name, Line, LineText) )),
        label_(Label0, state, Where, Line, Ctx, Label),
        (   Rel == none -> St = Label ; St =.. [Label, Rel] ),
        (   Ingr0 == none -> Ingr = [] ; Ingr = Ingr0 )
    ;   is_dict(Item),
        get_dict(label, Item, L0), string(L0)
    ->  label_(L0, state, Where, Line, Ctx, Label),
        (   get_dict(relative, Item, R0), string(R0), R0 \== ""
        ->  label_(R0, related, Where, Line, Ctx, R),
            St =.. [Label, R]
        ;   St = Label
        ),
        Ingr = []
    ;   error_(Ctx, Line, schema(Where, "strings (or {\"label\", \"relative\"} objects)", Item))
    ),
    append(Ss0, [St], Ss),
    append(Is0, Ingr, Is).

ingredient_(Where, Line, Ctx, Item, A) :-
    (   string(Item)
    ->  (   sub_string(Item, _, 1, _, ",")
        ->  error_(Ctx, Line, bad_char(Where, Item, ","))
        ;   label_(Item, ingredient, Where, Line, Ctx, A)
        )
    ;   error_(Ctx, Line, schema(Where, "a list of strings", Item))
    ).

% label_(+String, +Kind, +Where, +Line, +Ctx, -Atom): a label as text
% gives it: trimmed of spaces, not empty, within the length limit, with
% no control character or tab, and no brackets

label_(S0, Kind, Where, Line, Ctx, A) :-
    split_string(S0, "", " ", [S]),
    (   S == ""
    ->  error_(Ctx, Line, empty_label(Where))
    ;   true
    ),
    text_ok_(S, Where, Line, Ctx),
    (   Kind \== state,
        sub_string(S, _, 1, _, C),
        memberchk(C, ["{", "}", "[", "]"])
    ->  error_(Ctx, Line, bad_char(Where, S, C))
    ;   true
    ),
    string_length(S, Len),
    foon_limit(label_length, Max),
    (   Len =< Max
    ->  atom_string(A, S)
    ;   error_(Ctx, Line, label_too_long(Where, Len, Max))
    ).

text_ok_(S, Where, Line, Ctx) :-
    string_codes(S, Cs),
    (   member(C, Cs),
        ( C =:= 9 ; control_code(C) ; ( C >= 0xD800, C =< 0xDFFF ) )
    ->  error_(Ctx, Line, control(Where, C))
    ;   true
    ).

% messages: the reasons json(Reason) of foon_reason_message/2 (reader/messages.pl)

:- multifile foon_reader_messages:foon_reason/3.

foon_reader_messages:foon_reason(json(R), Format, Args) :-
    json_reason_(R, Format, Args).

json_reason_(empty, "the file is empty: expected a JSON list of units", []).
json_reason_(not_unit_list, "expected a JSON list of units, [{\"input_nodes\": [...], \"motion_node\": \"...\", \"output_nodes\": [...]}, ...]", []).
json_reason_(syntax(ends_early), "not valid JSON: the file ends before the list of units does", []).
json_reason_(syntax(W), "not valid JSON: ~w", [W]).
json_reason_(too_deep, "not valid JSON: nested too deeply", []).
json_reason_(after_list, "text after the end of the JSON list of units", []).
json_reason_(expected_comma(K), "expected ',' or ']' after unit ~w", [K]).
json_reason_(schema(Where, Expected, Got), "~w: expected ~w, not ~w", [W, Expected, G]) :-
    where_(Where, W),
    got_(Got, G).
json_reason_(missing(Where, Key), "~w: missing \"~w\"", [W, Key]) :-
    where_(Where, W).
json_reason_(skipped(no_motion, K), "unit ~w skipped: it has no motion_node", [K]).
json_reason_(skipped(no_outputs, K), "unit ~w skipped: it has no output_nodes", [K]).
json_reason_(degenerate(no_motion, K), "unit ~w has no motion_node (a motion label)", [K]).
json_reason_(degenerate(no_outputs, K), "unit ~w has no output_nodes", [K]).
json_reason_(no_inputs(K), "unit ~w has no input_nodes", [K]).
json_reason_(empty_label(Where), "~w: an empty label", [W]) :-
    where_(Where, W).
json_reason_(bad_char(Where, S, C), "~w: the label '~w' cannot hold '~w'", [W, S, C]) :-
    where_(Where, W).
json_reason_(control(Where, C), "~w: a label cannot hold the control character U+~|~`0t~16R~4+ (nor a tab)", [W, C]) :-
    where_(Where, W).
json_reason_(label_too_long(Where, L, Max), "~w: a label of ~D characters; a label holds at most ~D", [W, L, Max]) :-
    where_(Where, W).
json_reason_(too_many(Label, What, Max), "the object '~w' has more than ~D ~w", [Label, Max, What]).

where_(unit(K), W) :- format(string(W), "unit ~w", [K]).
where_(key(K, Key), W) :- format(string(W), "unit ~w: ~w", [K, Key]).
where_(item(K, Key, I), W) :- format(string(W), "unit ~w: ~w[~w]", [K, Key, I]).
where_(field(Where, Key), W) :-
    where_(Where, W0),
    format(string(W), "~w.~w", [W0, Key]).

got_(V, G) :-
    (   is_dict(V) -> G = "an object"
    ;   is_list(V) -> G = "a list"
    ;   string(V) -> clip_text(V, 40, V1), format(string(G), "the string \"~w\"", [V1])
    ;   number(V) -> format(string(G0), "~w", [V]), clip_text(G0, 40, G1),
                     format(string(G), "the number ~w", [G1])
    ;   V == null -> G = "null"
    ;   V == true -> G = "true"
    ;   V == false -> G = "false"
    ;   format(string(G), "~q", [V])
    ).
