:- module(foon_reader,
          [ read_foon/2,                % +File, -Parsed
            read_foon/3,                % +File, -Parsed, +Options
            read_foon_stream/3,         % +Stream, +Name, -Parsed
            read_foon_stream/4,         % +Stream, +Name, -Parsed, +Options
            foon_fold/4,                % +File, :Goal, +Acc0, -Acc
            foon_fold/5,                % +File, :Goal, +Acc0, -Acc, +Options
            foon_fold_stream/5,         % +Stream, +Name, :Goal, +Acc0, -Acc
            foon_fold_stream/6,         % +Stream, +Name, :Goal, +Acc0, -Acc, +Options
            foon_file_format/2,         % +File, -Format
            foon_reason_message/2,      % +Reason, -Message
            foon_limit/2,               % ?Name, ?Value
            foon_field_text/2,          % +Value, -Text
            plain_decimal/2             % +Number, -Text
          ]).
:- use_module(library(lists), [reverse/2, member/2, append/3, numlist/3, last/2]).
:- use_module(library(apply), [maplist/3, exclude/3, foldl/4]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(http/json), [json_read/3]).

/** <module> Reading FOON text files

Parses a FOON file into terms and asserts nothing: committing the units to
a store is the job of `merge.pl`, so a file that fails to parse leaves the
knowledge base as it was.  A file in the JSON unit-list format of FOON
course tools is read by `json_reader.pl` into the same terms
(foon_file_format/2 says which a file is: a `.json` name, or text whose
first character is `[` or `{`).

Two text dialects are read, line by line:

  - the id dialect of the public data set:
    `O<id>\t<label>\t<flag>[\t<recipe category>][\t!]`,
    `S<id>\t<label>[\t{a,b,...}|\t[related]]`,
    `M<id>\t<label>\t<start>\t<end>[\t<performer>\t<success rate>]`
    (the time also as one field `<start,end>`, `<Assumed>` or the
    intervals `<s1-e1,s2-e2,...>` of foon_api's writer);
  - the label-only dialect of FOON course material: `O\tonion`,
    `S\tin\t[cup]`, `S\tcontains\t{wheat flour,baking powder}`, `M\tchop`,
    also with the related object inside the state field
    (`S\tunder [cooking pan]`).

`//` ends a unit; `#` starts a comment and `# Source:\t<url>` names the
video the units came from.  The comments that write_foon/1 of `writer.pl`
adds to keep provenance are read too (other FOON tools skip them as
comments):

    # foonlogic-file:\t<units>\t<path>     a file the written FOON came from
    # foonlogic-url:\t<url>\t<path>        a `# Source:` URL of that file
    # foonlogic-from:\t<line>\t<path>      before a unit: it was read from
                                         line <line> of <path>

A path or URL that holds characters a line cannot hold (a line end, a
tab, a control character, blanks at its ends) or that starts with `"`
is written as a JSON string (foon_field_text/2).  A malformed comment is
an ordinary comment.  Blank lines, CRLF and bare-CR line ends and
trailing spaces or tabs are tolerated.  A trailing `*` on a motion label
(`pour*`) is an annotator's marker: the unit gets the `starred` extra and
the label loses the star.

*Degenerate units* -- a unit that ends without output objects, or whose
objects are followed by `//` without a motion line -- are skipped with a
warning, as are noted a file that does not end with a line end and a
last unit without `//` (it is kept).  Warnings are handed to the fold's
goal as `warning(Line, Reason)` items; with the option `strict(true)`
each is raised as a syntax error instead.

The result is `foon(Units, Urls)`: Urls lists the source URLs in file
order; each unit is

    unit(Motion, Inputs, Outputs, Extras)

with Extras a list of `line(N)`, `id(Id)`, `time(Start, End)`,
`intervals(Pairs)` (for more than one `Start-End` interval),
`weight(Performer, Rate)`, `starred` and `origins(Pairs)` (the
`Path-Line` pairs of the `# foonlogic-from:` comments just before the
unit, in file order).  Each object is

    obj(Label, States, Ingredients, Extras)

where States keeps the annotated order (atoms, or `Label(Related)` for a
state with a related object), Ingredients is the list read from `{...}`
and Extras holds `id(Id)`, `flag(0|1)`, `recipe(Category)`, `goal` and
`state_ids(Pairs)` (state label - id hints).

Malformed input raises

    error(syntax_error(foon(Reason)), foon_source(File, Line, Text))

naming the file, the line number and the offending line (at most 200
characters of it); foon_reason_message/2 says in words what was expected.
Reading takes time linear in the size of the file; foon_limit/2 names
the limits on line length, label length, states and ingredients per
object and digits of a number.

foon_fold/4 reads a file as a stream of items, handing each unit to a
goal as soon as it is read, so that a big file is never held as one term
(load_foon_file/2 of `merge.pl` commits the units one by one inside a
transaction; this keeps loading linear in the size of the file).
*/

:- meta_predicate
    foon_fold(+, 3, +, -),
    foon_fold(+, 3, +, -, +),
    foon_fold_stream(+, +, 3, +, -),
    foon_fold_stream(+, +, 3, +, -, +).

:- multifile prolog:error_message//1, prolog:message_context//1, prolog:message//1.

%!  foon_limit(?Name, ?Value:integer) is nondet.
%
%   The limits of the reader: `line_length` (characters of one line),
%   `label_length` (characters of one label: object, state, motion,
%   related object, ingredient), `states_per_object`,
%   `ingredients_per_object` and `number_digits` (of an id, a recipe
%   category or a line number).  Input past a limit is a syntax error.

foon_limit(line_length, 1000000).
foon_limit(label_length, 1000).
foon_limit(states_per_object, 1000).
foon_limit(ingredients_per_object, 1000).
foon_limit(number_digits, 18).

%!  read_foon(+File, -Parsed) is det.
%!  read_foon(+File, -Parsed, +Options) is det.
%
%   Parsed is `foon(Units, Urls)` for the FOON file File (text or JSON).
%   Options: `strict(Bool)` (default false) raises warnings as errors;
%   `warnings(-List)` gives the warnings as `warning(Line, Reason)`
%   terms.  Without `warnings(_)` they are printed (print_message/2).
%
%   @error syntax_error(foon(Reason)) with context
%          foon_source(File, Line, Text) for malformed input.
%   @error existence_error(source_sink, File) if File does not exist.

read_foon(File, Parsed) :-
    read_foon(File, Parsed, []).

read_foon(File, Parsed, Options) :-
    must_be(atom, File),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        read_foon_stream_(In, File, Parsed, Options),
        close(In)).

%!  read_foon_stream(+In, +Name, -Parsed) is det.
%!  read_foon_stream(+In, +Name, -Parsed, +Options) is det.
%
%   As read_foon/3, reading the bytes of stream In (opened with encoding
%   `octet`) and naming the source Name in errors.

read_foon_stream(In, Name, Parsed) :-
    read_foon_stream(In, Name, Parsed, []).

read_foon_stream(In, Name, Parsed, Options) :-
    read_foon_stream_(In, Name, Parsed, Options).

read_foon_stream_(In, Name, foon(Units, Urls), Options) :-
    foon_fold_stream(In, Name, collect_, c(Units, Urls, Ws), c([], [], []), Options),
    (   option(warnings(Ws0), Options)
    ->  Ws0 = Ws
    ;   forall(member(warning(L, R), Ws),
               print_message(warning, foon_warning(Name, L, R)))
    ).

collect_(unit(M, I, O, X), c([unit(M, I, O, X)|Us], Rs, Ws), c(Us, Rs, Ws)).
collect_(source(Url), c(Us, [Url|Rs], Ws), c(Us, Rs, Ws)).
collect_(warning(L, R), c(Us, Rs, [warning(L, R)|Ws]), c(Us, Rs, Ws)).
collect_(origin_file(_, _), C, C).
collect_(origin_url(_, _), C, C).

%!  foon_fold(+File, :Goal, +Acc0, -Acc) is det.
%!  foon_fold(+File, :Goal, +Acc0, -Acc, +Options) is det.
%!  foon_fold_stream(+In, +Name, :Goal, +Acc0, -Acc) is det.
%!  foon_fold_stream(+In, +Name, :Goal, +Acc0, -Acc, +Options) is det.
%
%   Reads the FOON file File (or stream In, opened with encoding
%   `octet`, naming the source Name in errors) and calls
%   call(Goal, Item, A0, A1) for every item in file order, threading the
%   accumulator from Acc0 to Acc.  Item is a unit term as in read_foon/2,
%   `unit(Motion, Inputs, Outputs, Extras)`, `source(Url)` for a
%   `# Source:` line, `origin_file(Path, Units)` for a
%   `# foonlogic-file:` line, `origin_url(Path, Url)` for a
%   `# foonlogic-url:` line or `warning(Line, Reason)` for a skipped
%   unit or a file that looks cut off (foon_reason_message/2 words it).
%   Goal sees each unit as soon as its `//` is read; a syntax error is
%   raised at the bad line, after Goal has seen the items before it, so a
%   caller that must be atomic runs the fold inside transaction/1.
%   Options: `strict(true)` raises every warning as a syntax error.
%
%   @error syntax_error(foon(Reason)) with context
%          foon_source(File, Line, Text) for malformed input.
%   @error existence_error(source_sink, File) if File does not exist.

foon_fold(File, Goal, Acc0, Acc) :-
    foon_fold(File, Goal, Acc0, Acc, []).

foon_fold(File, Goal, Acc0, Acc, Options) :-
    must_be(atom, File),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        foon_fold_stream(In, File, Goal, Acc0, Acc, Options),
        close(In)).

foon_fold_stream(In, Name, Goal, Acc0, Acc) :-
    foon_fold_stream(In, Name, Goal, Acc0, Acc, []).

foon_fold_stream(In, Name, Goal, Acc0, Acc, Options) :-
    option(strict(Strict), Options, false),
    must_be(boolean, Strict),
    (   stream_format_(In, Name, json)
    ->  foon_json_reader:json_fold_stream(In, Name, Goal, Acc0, Acc, Strict)
    ;   lines_(In, ctx(Name, Strict, Goal), 1, st(none), "", Acc0, Acc)
    ).

%!  foon_file_format(+File, -Format) is det.
%
%   Format is `json` for a file named `*.json` or whose first character
%   (after a byte order mark and blanks) is `[` or `{`, else `text`.

foon_file_format(File, Format) :-
    must_be(atom, File),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        (   stream_format_(In, File, json) -> Format = json ; Format = text ),
        close(In)).

stream_format_(In, Name, Format) :-
    (   atom(Name),
        file_name_extension(_, Ext, Name),
        downcase_atom(Ext, json)
    ->  Format = json
    ;   catch(peek_string(In, 4096, Head0), _, Head0 = ""),
        (   sub_string(Head0, 0, 3, _, "\xEF\\xBB\\xBF\")
        ->  sub_string(Head0, 3, _, 0, Head)
        ;   Head = Head0
        ),
        split_string(Head, "", " \t\r\n", [Trimmed]),
        (   sub_string(Trimmed, 0, 1, _, C),
            memberchk(C, ["[", "{"])
        ->  Format = json
        ;   Format = text
        )
    ).

% lines_(+In, +Ctx, +LineNo, +State, +LastText, +Acc0, -Acc)
%
% Ctx is ctx(Name, Strict, Goal).  State is st(none) between units,
% st(origins(PairsRev)) between units after `# foonlogic-from:` lines, or
% st(u(Phase, Inputs, Object, Motion, Outputs, at(FirstLine, Origins)))
% inside one, Phase being `inputs` or `outputs`, Object the object being
% read (o0(obj(Label, StatesRev, IngrRev, Extras), NStates) or none), the
% lists reversed.  LastText is the text of the line before.
%
% One read_string/5 call reads a line (linear, and the line end is
% known: Sep is -1 for a last line without one); a line holding carriage
% returns is several lines (bare-CR line ends), a CRLF line end one.

lines_(In, Ctx, N, State, Last, Acc0, Acc) :-
    read_line_(In, Sep, Raw0),
    (   Sep == -1, Raw0 == ""
    ->  finish_(State, Ctx, N, Last, ended, Acc0, Acc)
    ;   (   N =:= 1
        ->  drop_bom_(Raw0, Raw)
        ;   Raw = Raw0
        ),
        segments_(Raw, Sep, Segs, Terminated),
        segs_(Segs, Ctx, N, N1, State, State1, Last, Last1, Acc0, Acc1),
        (   Sep == -1
        ->  (   Terminated == true -> How = ended ; How = unterminated ),
            finish_(State1, Ctx, N1, Last1, How, Acc1, Acc)
        ;   lines_(In, Ctx, N1, State1, Last1, Acc1, Acc)
        )
    ).

% read_line_(+In, -Sep, -Raw): read_string/5 takes a NUL byte for a
% separator too (Sep = 0); such a line is read on and the NUL kept, so
% that the line is one line and its NUL an error

read_line_(In, Sep, Raw) :-
    read_string(In, "\n", "", Sep0, Raw0),
    (   Sep0 == 0
    ->  read_line_(In, Sep, Raw1),
        atomics_to_string([Raw0, "\u0000", Raw1], Raw)
    ;   Sep = Sep0,
        Raw = Raw0
    ).

% a UTF-8 byte order mark at the start of the file is not part of the text

drop_bom_(Raw0, Raw) :-
    (   sub_string(Raw0, 0, 3, _, "\xEF\\xBB\\xBF\")
    ->  sub_string(Raw0, 3, _, 0, Raw)
    ;   Raw = Raw0
    ).

% segments_(+Raw, +Sep, -Lines, -Terminated): the lines in Raw, split at
% carriage returns (one at the very end is a CRLF line end); Terminated
% says whether the last one ended with a line end

segments_(Raw, Sep, Segs, Terminated) :-
    (   sub_string(Raw, _, _, _, "\r")
    ->  split_string(Raw, "\r", "", Parts),
        (   last(Parts, "")
        ->  drop_last_(Parts, Segs),
            Terminated = true
        ;   Segs = Parts,
            (   Sep == -1 -> Terminated = false ; Terminated = true )
        )
    ;   Segs = [Raw],
        (   Sep == -1 -> Terminated = false ; Terminated = true )
    ).

drop_last_([_], []) :- !.
drop_last_([X|Xs], [X|Ys]) :- drop_last_(Xs, Ys).

segs_([], _, N, N, S, S, L, L, A, A).
segs_([Raw|Raws], Ctx, N0, N, S0, S, _, L, A0, A) :-
    line_(Raw, Ctx, N0, S0, S1, Text, A0, A1),
    N1 is N0 + 1,
    segs_(Raws, Ctx, N1, N, S1, S, Text, L, A1, A).

line_(Raw, Ctx, N, S0, S, Text, A0, A) :-
    Ctx = ctx(Name, _, _),
    line_length_ok_(Raw, Name, N),
    line_text_(Raw, Name, N, Text),
    classify_(Text, Name, N, Line),
    step_(Line, Ctx, N, Text, S0, S, A0, A).

line_length_ok_(Raw, Name, N) :-
    string_length(Raw, Len),
    foon_limit(line_length, Max),
    (   Len =< Max
    ->  true
    ;   sub_string(Raw, 0, 200, _, Shown),
        syntax_(line_too_long(Len, Max), Name, N, Shown)
    ).

% finish_(+State, +Ctx, +N, +LastText, +How, +Acc0, -Acc): the file
% ended before line N; How is `ended` or `unterminated` (no line end
% after the last line)

finish_(State, Ctx, N, Last, How, Acc0, Acc) :-
    Ctx = ctx(_, _, Goal),
    LastLine is N - 1,
    (   How == unterminated
    ->  warn_(Ctx, LastLine, no_final_newline, Last, Acc0, Acc1)
    ;   Acc1 = Acc0
    ),
    (   State = st(U), U = u(_, _, _, _, _, at(First, _))
    ->  close_unit_(U, Ctx, LastLine, "(end of file)", Acc1, Acc2, Closed),
        (   Closed = unit(Unit)
        ->  call(Goal, Unit, Acc2, Acc3)
        ;   Acc3 = Acc2
        ),
        warn_(Ctx, LastLine, no_final_end(First), "(end of file)", Acc3, Acc)
    ;   Acc = Acc1
    ).

% warn_(+Ctx, +Line, +Reason, +Text, +Acc0, -Acc): a warning item, or
% with strict(true) a syntax error

warn_(ctx(Name, Strict, Goal), Line, Reason, Text, Acc0, Acc) :-
    (   Strict == true
    ->  syntax_(Reason, Name, Line, Text)
    ;   call(Goal, warning(Line, Reason), Acc0, Acc)
    ).

% step_(+Line, +Ctx, +N, +Text, +S0, -S, +Acc0, -Acc)

step_(blank, _, _, _, S, S, A, A).
step_(comment, _, _, _, S, S, A, A).
step_(source(Url), ctx(_, _, Goal), _, _, S, S, A0, A) :-
    call(Goal, source(Url), A0, A).
step_(origin_file(F, U), ctx(_, _, Goal), _, _, S, S, A0, A) :-
    call(Goal, origin_file(F, U), A0, A).
step_(origin_url(F, Url), ctx(_, _, Goal), _, _, S, S, A0, A) :-
    call(Goal, origin_url(F, Url), A0, A).
step_(origin(F, L), _, _, _, S0, S, A, A) :-
    (   S0 = st(none)
    ->  S = st(origins([F-L]))
    ;   S0 = st(origins(Os))
    ->  S = st(origins([F-L|Os]))
    ;   S = S0                              % inside a unit: a comment
    ).
step_(end, Ctx, N, Text, S0, S, A0, A) :-
    (   between_units_(S0)
    ->  S = S0,
        A = A0
    ;   S0 = st(Unit0),
        S = st(none),
        close_unit_(Unit0, Ctx, N, Text, A0, A1, Closed),
        Ctx = ctx(_, _, Goal),
        (   Closed = unit(Unit)
        ->  call(Goal, Unit, A1, A)
        ;   A = A1
        )
    ).
step_(object(O), _, N, _, S0, st(u(Phase, In, o0(O, 0), Mo, Out, First)), A, A) :-
    (   between_units_(S0, OsRev)
    ->  Phase = inputs, In = [], Mo = none, Out = [],
        reverse(OsRev, Os),
        First = at(N, Os)
    ;   S0 = st(u(Phase, In0, Obj0, Mo, Out0, First)),
        push_object_(Phase, Obj0, In0, Out0, In, Out)
    ).
step_(state(St), ctx(Name, _, _), N, Text, S0, S, A, A) :-
    (   S0 = st(u(Phase, In, Obj0, Mo, Out, First)),
        Obj0 \== none
    ->  add_state_(Obj0, St, Name, N, Text, Obj),
        S = st(u(Phase, In, Obj, Mo, Out, First))
    ;   syntax_(state_before_object, Name, N, Text)
    ).
step_(motion(M), ctx(Name, _, _), N, Text, S0, S, A, A) :-
    (   S0 = st(u(Phase, In0, Obj0, Mo, Out0, First))
    ->  (   Phase == outputs
        ->  syntax_(two_motions(Mo), Name, N, Text)
        ;   push_object_(inputs, Obj0, In0, Out0, In, _),
            S = st(u(outputs, In, none, M, Out0, First))
        )
    ;   syntax_(motion_before_inputs, Name, N, Text)
    ).

between_units_(S) :- between_units_(S, _).

between_units_(st(none), []).
between_units_(st(origins(OsRev)), OsRev).

push_object_(_, none, In, Out, In, Out) :- !.
push_object_(inputs, Obj, In, Out, [Obj|In], Out).
push_object_(outputs, Obj, In, Out, In, [Obj|Out]).

% objects under construction: o0(obj(Label, [], [], Extras), NStates)
% holds the parsed object line; states are added in front and put in
% order later; NStates counts them (for the limit, in constant time).

add_state_(o0(obj(L, Ss, Is, X), K0), st(Label, Rel, Ingr, Id), Name, N, Text,
           o0(obj(L, [S|Ss], Is1, X1), K)) :-
    K is K0 + 1,
    foon_limit(states_per_object, Max),
    (   K =< Max
    ->  true
    ;   syntax_(too_many_states(L, Max), Name, N, Text)
    ),
    (   Rel == none
    ->  S = Label
    ;   compound_name_arguments(S, Label, [Rel])
    ),
    append_rev_(Ingr, Is, Is1),
    (   Id == none
    ->  X1 = X
    ;   X1 = [state_id(Label, Id)|X]
    ).

append_rev_([], L, L).
append_rev_([H|T], L0, L) :- append_rev_(T, [H|L0], L).

% close_unit_(+U, +Ctx, +N, +Text, +Acc0, -Acc, -Closed): Closed is
% unit(Unit), or `skipped` for a degenerate unit (after its warning)

close_unit_(u(Phase, In0, Obj, Mo, Out0, at(First, Os)), Ctx, N, Text, A0, A, Closed) :-
    Ctx = ctx(Name, Strict, _),
    push_object_(Phase, Obj, In0, Out0, In1, Out1),
    (   Mo == none
    ->  Why = no_motion
    ;   Out1 == []
    ->  Why = no_outputs
    ;   In1 == []
    ->  syntax_(no_inputs, Name, N, Text)
    ;   Why = none
    ),
    (   Why \== none
    ->  (   Strict == true
        ->  syntax_(Why, Name, N, Text)
        ;   warn_(Ctx, First, skipped(Why, First, N), Text, A0, A),
            Closed = skipped
        )
    ;   A = A0,
        Mo = m(Motion, MX),
        (   Os == [] -> X = MX ; X = [origins(Os)|MX] ),
        reverse(In1, In2), maplist(finish_object_(Name, N, Text), In2, Inputs),
        reverse(Out1, Out2), maplist(finish_object_(Name, N, Text), Out2, Outputs),
        Closed = unit(unit(Motion, Inputs, Outputs, [line(First)|X]))
    ).

finish_object_(Name, N, Text, o0(obj(L, SsRev, IsRev, X0), _), obj(L, Ss, Is, X)) :-
    reverse(SsRev, Ss),
    reverse(IsRev, Is),
    length(Is, NI),
    foon_limit(ingredients_per_object, Max),
    (   NI =< Max
    ->  true
    ;   syntax_(too_many_ingredients(L, Max), Name, N, Text)
    ),
    split_state_ids_(X0, Pairs, X1),
    (   Pairs == []
    ->  X = X1
    ;   reverse(Pairs, PairsInOrder),
        X = [state_ids(PairsInOrder)|X1]
    ).

split_state_ids_([], [], []).
split_state_ids_([E|T], Pairs, X) :-
    (   E = state_id(SL, SI)
    ->  Pairs = [SL-SI|Pairs1],
        split_state_ids_(T, Pairs1, X)
    ;   X = [E|X1],
        split_state_ids_(T, Pairs, X1)
    ).

% syntax_(+Reason, +Name, +N, +Text): raise the syntax error, quoting at
% most 200 characters of the line and 80 of each text in Reason

syntax_(Reason0, Name, N, Text0) :-
    clip_(Text0, 200, Text),
    clip_reason_(Reason0, Reason),
    throw(error(syntax_error(foon(Reason)), foon_source(Name, N, Text))).

clip_(T0, Max, T) :-
    (   (string(T0) ; atom(T0)),
        string_length(T0, Len),
        Len > Max
    ->  sub_string(T0, 0, Max, _, Head),
        format(string(T), "~s... (~D characters in all)", [Head, Len])
    ;   T = T0
    ).

clip_reason_(R0, R) :-
    (   compound(R0), \+ is_dict(R0)
    ->  R0 =.. [F|Args0],
        maplist(clip_arg_, Args0, Args),
        R =.. [F|Args]
    ;   R = R0
    ).

clip_arg_(A0, A) :-
    (   string(A0)
    ->  clip_(A0, 80, A)
    ;   atom(A0)
    ->  clip_(A0, 80, A1), ( string(A1) -> atom_string(A, A1) ; A = A1 )
    ;   compound(A0), \+ is_list(A0), \+ is_dict(A0)
    ->  clip_reason_(A0, A)                 % json(bad_char(Where, Label, C)), m(Label, X)
    ;   A = A0
    ).

%   line_text_(+Raw, +Name, +N, -Text)
%
%   Text is the line as a string, decoded from UTF-8, without trailing
%   blanks; Raw holds the line's bytes as read from an octet stream.
%   Raises non_text for bytes that are no UTF-8 and control_character
%   for control characters other than tab (bidirectional controls
%   included).  Printable ASCII, the common case, is recognised by one
%   split_string/4 call (whose separators cannot hold NUL, hence the
%   check for it).

line_text_(Raw, Name, N, Text) :-
    (   sub_string(Raw, _, _, _, "\u0000")   % split_string/4 cannot see NUL
    ->  string_codes(Raw, Cs0),
        exclude(==(0), Cs0, Cs1),
        lenient_decode_(Cs1, Cs2),
        exclude_controls_(Cs2, Shown0),
        string_codes(Shown1, Shown0),
        strip_trailing_(Shown1, Shown),
        syntax_(control_character(0), Name, N, Shown)
    ;   true
    ),
    strip_trailing_(Raw, Bytes),
    non_ascii_bytes_(Bad),
    (   split_string(Bytes, Bad, "", [_])
    ->  Text = Bytes
    ;   string_codes(Bytes, Cs),
        (   utf8_decode_(Cs, Codes)
        ->  (   member(C, Codes), control_(C)
            ->  exclude_controls_(Codes, Shown),
                string_codes(Text, Shown),
                syntax_(control_character(C), Name, N, Text)
            ;   string_codes(Text, Codes)
            )
        ;   lenient_decode_(Cs, Cs1),
            exclude_controls_(Cs1, Shown),
            string_codes(Text, Shown),
            syntax_(non_text, Name, N, Text)
        )
    ).

% the printable part of bytes that are no UTF-8: what decodes, without
% the bytes that do not

lenient_decode_([], []).
lenient_decode_([B|Bs], Cs) :-
    (   utf8_char_(B, Bs, C, Rest)
    ->  Cs = [C|Cs1]
    ;   Cs = Cs1, Rest = Bs
    ),
    lenient_decode_(Rest, Cs1).

exclude_controls_([], []).
exclude_controls_([C|Cs], Shown) :-
    (   control_(C)
    ->  Shown = Shown1
    ;   Shown = [C|Shown1]
    ),
    exclude_controls_(Cs, Shown1).

% non_ascii_bytes_(-Bytes): every byte but NUL, tab and printable ASCII

:- dynamic non_ascii_bytes_/1.

non_ascii_bytes_init_ :-
    numlist(1, 8, A),
    numlist(10, 31, B),
    numlist(127, 255, C),
    append(A, B, AB),
    append(AB, C, Codes),
    string_codes(S, Codes),
    retractall(non_ascii_bytes_(_)),
    assertz(non_ascii_bytes_(S)).

:- initialization(non_ascii_bytes_init_).

% strip_trailing_(+S0, -S): S0 without its trailing spaces and tabs, in
% linear time (string_code/3 is not constant-time, so no index walk)

strip_trailing_(S0, S) :-
    split_string(S0, "", " \t", [Both]),
    (   Both == ""
    ->  S = ""
    ;   sub_string(S0, 0, 1, _, First),
        \+ memberchk(First, [" ", "\t"])
    ->  S = Both
    ;   string_codes(S0, Cs),
        leading_blanks_(Cs, Lead),
        string_codes(LeadS, Lead),
        string_concat(LeadS, Both, S)
    ).

leading_blanks_([C|Cs], [C|Lead]) :-
    ( C =:= 0'\s ; C =:= 0'\t ), !,
    leading_blanks_(Cs, Lead).
leading_blanks_(_, []).

% control_(+Code): a character FOON text may not hold: C0 controls but
% tab, DEL, C1 controls, and the bidirectional controls (which make text
% display otherwise than it reads)

control_(C) :- C < 32, C =\= 9.
control_(127).
control_(C) :- C >= 0x80, C < 0xA0.
control_(C) :- bidi_control_(C).

bidi_control_(0x061C).
bidi_control_(0x200E).
bidi_control_(0x200F).
bidi_control_(C) :- C >= 0x202A, C =< 0x202E.
bidi_control_(C) :- C >= 0x2066, C =< 0x2069.

% strict UTF-8: shortest forms only, no surrogates, at most U+10FFFF

utf8_decode_([], []).
utf8_decode_([B|Bs], [C|Cs]) :-
    utf8_char_(B, Bs, C, Rest),
    utf8_decode_(Rest, Cs).

utf8_char_(B, Bs, C, Rest) :-
    (   B < 0x80
    ->  C = B, Rest = Bs
    ;   B >= 0xC2, B =< 0xDF
    ->  Bs = [B1|Rest], cont_(B1),
        C is ((B /\ 0x1F) << 6) \/ (B1 /\ 0x3F)
    ;   B >= 0xE0, B =< 0xEF
    ->  Bs = [B1, B2|Rest], cont_(B1), cont_(B2),
        C is ((B /\ 0x0F) << 12) \/ ((B1 /\ 0x3F) << 6) \/ (B2 /\ 0x3F),
        C >= 0x800, \+ (C >= 0xD800, C =< 0xDFFF)
    ;   B >= 0xF0, B =< 0xF4
    ->  Bs = [B1, B2, B3|Rest], cont_(B1), cont_(B2), cont_(B3),
        C is ((B /\ 0x07) << 18) \/ ((B1 /\ 0x3F) << 12)
             \/ ((B2 /\ 0x3F) << 6) \/ (B3 /\ 0x3F),
        C >= 0x10000, C =< 0x10FFFF
    ).

cont_(B) :- B >= 0x80, B =< 0xBF.

%   classify_(+Text, +Name, +N, -Line)
%
%   Line is blank, comment, source(Url), origin(Path, Line),
%   origin_file(Path, Units), origin_url(Path, Url), end, object(Obj),
%   state(st(Label, Related, Ingredients, IdHint)) or
%   motion(m(Label, Extras)).

classify_("", _, _, blank) :- !.
classify_(Text, Name, N, Line) :-
    sub_string(Text, 0, 1, _, C),
    (   C == "/", sub_string(Text, 1, 1, _, "/")
    ->  Line = end
    ;   C == "#"
    ->  comment_(Text, Line)
    ;   C == " "
    ->  split_string(Text, "", " ", [Trimmed]),
        (   Trimmed == ""
        ->  Line = blank
        ;   syntax_(leading_space, Name, N, Text)
        )
    ;   memberchk(C, ["O", "S", "M"])
    ->  split_string(Text, "\t", " ", [Head|Fields]),
        kind_id_(C, Head, Name, N, Text, IdHint),
        kind_line_(C, Fields, IdHint, Name, N, Text, Line)
    ;   syntax_(unknown_line, Name, N, Text)
    ).

comment_(Text, Line) :-
    (   provenance_comment_(Text, Line0)
    ->  Line = Line0
    ;   sub_string(Text, 1, _, 0, Rest0),
        split_string(Rest0, "", " \t", [Rest]),
        string_lower(Rest, Lower),
        sub_string(Lower, 0, 7, _, "source:")
    ->  sub_string(Rest, 7, _, 0, Url0),
        split_string(Url0, "", " \t", [Url]),
        (   Url == ""
        ->  Line = comment
        ;   atom_string(UrlA, Url),
            Line = source(UrlA)
        )
    ;   Line = comment
    ).

% '# foonlogic-from:<TAB>Line<TAB>Path' and its kin (module comment);
% the path is the rest of the line, so it may hold tabs, or a JSON string

provenance_comment_(Text, Line) :-
    sub_string(Text, 0, _, _, "# foonlogic-"),
    split_string(Text, "\t", "", [Tag, Field|Rest]),
    Rest \== [],
    atomic_list_concat(Rest, '\t', Path0),
    field_value_(Path0, Path),
    Path \== '',
    provenance_line_(Tag, Field, Path, Line).

provenance_line_("# foonlogic-from:", Field, Path, origin(Path, N)) :-
    count_field_(Field, N).
provenance_line_("# foonlogic-file:", Field, Path, origin_file(Path, N)) :-
    count_field_(Field, N).
provenance_line_("# foonlogic-url:", Field, Path, origin_url(Path, Url)) :-
    Field \== "",
    field_value_(Field, Url).

count_field_(Field, N) :-
    string_codes(Field, Cs),
    digits_(Cs),
    short_number_(Cs),
    number_codes(N, Cs).

% field_value_(+Text, -Atom): a field as written by foon_field_text/2: a
% JSON string if it starts with '"' and is one, else the text itself

field_value_(Text, Value) :-
    (   sub_atom(Text, 0, 1, _, '"'),
        catch(setup_call_cleanup(
                  open_string(Text, In),
                  ( json_read(In, Value0, [value_string_as(atom)]),
                    peek_char(In, end_of_file) ),
                  close(In)),
              _, fail),
        atom(Value0)
    ->  Value = Value0
    ;   atom_string(Value, Text)
    ).

%!  foon_field_text(+Value, -Text:string) is det.
%
%   Text is how a path or URL is written in a comment field so that the
%   reader gives Value back: Value itself, or a JSON string when Value
%   holds a character a line cannot hold or a tab (control characters,
%   line ends, bidirectional controls), has blanks at its ends or starts
%   with `"`.  Characters that are not printable are written `\uXXXX`.

foon_field_text(Value, Text) :-
    atom_string(Value, S),
    string_codes(S, Cs),
    (   needs_quotes_(S, Cs)
    ->  phrase(json_quoted_(Cs), Qs),
        string_codes(Text, Qs)
    ;   Text = S
    ).

needs_quotes_(S, Cs) :-
    (   member(C, Cs), ( control_(C) ; C =:= 0'\t )
    ->  true
    ;   sub_string(S, 0, 1, _, F), memberchk(F, ["\"", " "])
    ->  true
    ;   sub_string(S, _, 1, 0, " ")
    ).

json_quoted_(Cs) --> "\"", json_chars_(Cs), "\"".

json_chars_([]) --> [].
json_chars_([C|Cs]) --> json_char_(C), json_chars_(Cs).

json_char_(0'") --> !, "\\\"".
json_char_(0'\\) --> !, "\\\\".
json_char_(C) -->
    { control_(C) ; C =:= 0'\t }, !,
    { format(codes(Hex), "\\u~|~`0t~16r~4+", [C]) },
    Hex.
json_char_(C) --> [C].

% the first field is the kind letter, alone or followed by a numeric id

kind_id_(Kind, Head, Name, N, Text, IdHint) :-
    string_codes(Head, [_|Cs]),
    (   Cs == []
    ->  IdHint = none
    ;   memberchk(0'\s, Cs)
    ->  syntax_(not_tab_separated(Kind), Name, N, Text)
    ;   digits_(Cs)
    ->  (   short_number_(Cs)
        ->  number_codes(IdHint, Cs)
        ;   sub_string(Head, 1, _, 0, IdText),
            syntax_(number_too_long(IdText), Name, N, Text)
        )
    ;   sub_string(Head, 1, _, 0, IdText),
        syntax_(bad_id(Kind, IdText), Name, N, Text)
    ).

% digits_(+Codes): Codes is a non-empty list of ASCII digits

digits_([C|Cs]) :-
    C >= 0'0, C =< 0'9,
    (   Cs == []
    ->  true
    ;   digits_(Cs)
    ).

short_number_(Cs) :-
    foon_limit(number_digits, Max),
    length(Cs, L),
    L =< Max.

kind_line_(Kind, Fields, IdHint, Name, N, Text, Line) :-
    (   Fields = [Label0|Rest], Label0 \== ""
    ->  true
    ;   syntax_(missing_label(Kind), Name, N, Text)
    ),
    kind_line_(Kind, Label0, Rest, IdHint, Name, N, Text, Line).

kind_line_("O", Label0, Rest, IdHint, Name, N, Text, object(obj(Label, [], [], X))) :-
    no_brackets_(Label0, "O", Name, N, Text),
    label_atom_(Label0, Name, N, Text, Label),
    object_fields_(Rest, first, Name, N, Text, X0),
    (   IdHint == none -> X = X0 ; X = [id(IdHint)|X0] ).
kind_line_("S", Field0, Rest0, IdHint, Name, N, Text, state(st(Label, Rel, Ingr, IdHint))) :-
    inline_state_(Field0, Label0, Inline, Name, N, Text),
    label_atom_(Label0, Name, N, Text, Label),
    append(Inline, Rest0, Rest),
    state_fields_(Rest, none, Rel, none, Ingr0, Name, N, Text),
    (   Ingr0 == none -> Ingr = [] ; Ingr = Ingr0 ).
kind_line_("M", Label0, Rest, IdHint, Name, N, Text, motion(m(Label, X))) :-
    no_brackets_(Label0, "M", Name, N, Text),
    (   sub_string(Label0, B, 1, 0, "*")
    ->  sub_string(Label0, 0, B, _, Bare0),
        split_string(Bare0, "", " ", [Bare]),
        (   Bare == ""
        ->  syntax_(missing_label("M"), Name, N, Text)
        ;   true
        ),
        X1 = [starred]
    ;   Bare = Label0, X1 = []
    ),
    label_atom_(Bare, Name, N, Text, Label),
    motion_fields_(Rest, Name, N, Text, X2),
    append(X1, X2, X3),
    (   IdHint == none -> X = X3 ; X = [id(IdHint)|X3] ).

label_atom_(S, Name, N, Text, A) :-
    string_length(S, Len),
    foon_limit(label_length, Max),
    (   Len =< Max
    ->  atom_string(A, S)
    ;   syntax_(label_too_long(Len, Max), Name, N, Text)
    ).

no_brackets_(Label, Kind, Name, N, Text) :-
    (   split_string(Label, "{}[]", "", [_])
    ->  true
    ;   sub_string(Label, _, 1, _, C),
        memberchk(C, ["{", "}", "[", "]"])
    ->  syntax_(bracket_in_label(Kind, C), Name, N, Text)
    ;   true
    ).

% inline_state_(+Field, -Label, -Fields, ...): a state field that holds
% its related object or ingredients after the label ('under [cooking
% pan]', as label-only FOONs write it) is the label and those fields

inline_state_(Field, Label, Fields, Name, N, Text) :-
    (   split_string(Field, "{}[]", "", [_])
    ->  Label = Field, Fields = []
    ;   once(( sub_string(Field, B, 1, _, C), memberchk(C, ["{", "["]) ))
    ->  sub_string(Field, 0, B, _, Label0),
        sub_string(Field, B, _, 0, Tail),
        split_string(Label0, "", " ", [Label]),
        (   Label == ""
        ->  syntax_(missing_label("S"), Name, N, Text)
        ;   no_brackets_(Label, "S", Name, N, Text)
        ),
        bracket_groups_(Tail, Fields)
    ;   no_brackets_(Field, "S", Name, N, Text)
    ).

% bracket_groups_(+Text, -Fields): '[a] {b,c}' is ["[a]", "{b,c}"]; what
% is no group is a field of its own (state_fields_/8 names the error)

bracket_groups_(Text0, Fields) :-
    split_string(Text0, "", " ", [Text]),
    (   Text == ""
    ->  Fields = []
    ;   sub_string(Text, 0, 1, _, Open),
        close_of_(Open, Close),
        sub_string(Text, E, 1, _, Close)
    ->  Len is E + 1,
        sub_string(Text, 0, Len, _, Field),
        sub_string(Text, Len, _, 0, Rest),
        Fields = [Field|Fields1],
        bracket_groups_(Rest, Fields1)
    ;   Fields = [Text]
    ).

close_of_("[", "]").
close_of_("{", "}").

% object fields after the label: an active flag (0/1) first, then a
% recipe-category number, and '!' anywhere

object_fields_([], _, _, _, _, []).
object_fields_([F|Fs], Pos, Name, N, Text, X) :-
    (   F == "!"
    ->  X = [goal|X1], Pos1 = Pos
    ;   F == ""
    ->  X = X1, Pos1 = Pos
    ;   Pos == first, memberchk(F, ["0", "1"])
    ->  number_string(Flag, F), X = [flag(Flag)|X1], Pos1 = second
    ;   Pos \== done, string_codes(F, Cs), digits_(Cs)
    ->  (   short_number_(Cs)
        ->  number_codes(Cat, Cs), X = [recipe(Cat)|X1], Pos1 = done
        ;   syntax_(number_too_long(F), Name, N, Text)
        )
    ;   Pos == first
    ->  syntax_(bad_flag(F), Name, N, Text)
    ;   syntax_(bad_object_field(F), Name, N, Text)
    ),
    object_fields_(Fs, Pos1, Name, N, Text, X1).

% state fields after the label: at most one {ingredients} and one
% [related object]

state_fields_([], R, R, I, I, _, _, _).
state_fields_([F|Fs], R0, R, I0, I, Name, N, Text) :-
    (   F == ""
    ->  R1 = R0, I1 = I0
    ;   sub_string(F, 0, 1, _, "{")
    ->  (   I0 \== none
        ->  syntax_(two_ingredient_lists, Name, N, Text)
        ;   bracketed_(F, "{", "}", Inner, Name, N, Text),
            split_string(Inner, ",", " ", Parts0),
            exclude(==(""), Parts0, Parts),
            maplist(label_of_(Name, N, Text), Parts, I1),
            R1 = R0
        )
    ;   sub_string(F, 0, 1, _, "[")
    ->  (   R0 \== none
        ->  syntax_(two_related_objects, Name, N, Text)
        ;   bracketed_(F, "[", "]", Inner0, Name, N, Text),
            split_string(Inner0, "", " ", [Inner]),
            (   Inner == ""                 % 'on []' in the data set
            ->  R1 = R0
            ;   label_atom_(Inner, Name, N, Text, R1)
            ),
            I1 = I0
        )
    ;   sub_string(F, _, 1, _, C), memberchk(C, ["}", "]"])
    ->  syntax_(unbalanced(C), Name, N, Text)
    ;   syntax_(bad_state_field(F), Name, N, Text)
    ),
    state_fields_(Fs, R1, R, I1, I, Name, N, Text).

label_of_(Name, N, Text, S, A) :-
    label_atom_(S, Name, N, Text, A).

bracketed_(F, Open, Close, Inner, Name, N, Text) :-
    string_length(F, Len),
    (   Len >= 2, sub_string(F, _, 1, 0, Close)
    ->  L1 is Len - 2,
        sub_string(F, 1, L1, 1, Inner),
        (   split_string(Inner, "{}[]", "", [_])
        ->  true
        ;   sub_string(Inner, _, 1, _, C),
            memberchk(C, ["{", "}", "[", "]"])
        ->  syntax_(unbalanced(C), Name, N, Text)
        ;   true
        )
    ;   syntax_(unbalanced(Open), Name, N, Text)
    ).

% motion fields after the label: times, then a performer and a rate

motion_fields_([], _, _, _, []) :- !.
motion_fields_([F|Fs], Name, N, Text, X) :-
    (   sub_string(F, 0, 1, _, "<")
    ->  angle_time_(F, Time, Name, N, Text),
        Rest = Fs
    ;   Fs = [F2|Rest]
    ->  atom_string(Start, F), atom_string(End, F2),
        Time = [time(Start, End)]
    ;   syntax_(missing_end_time(F), Name, N, Text)
    ),
    (   Rest == []
    ->  X = Time
    ;   Rest = [P, R]
    ->  (   P == ""
        ->  syntax_(missing_performer, Name, N, Text)
        ;   label_atom_(P, Name, N, Text, Performer)
        ),
        success_rate_(R, Rate, Name, N, Text),
        append(Time, [weight(Performer, Rate)], X)
    ;   Rest = [_]
    ->  syntax_(missing_rate, Name, N, Text)
    ;   syntax_(too_many_fields("M"), Name, N, Text)
    ).

% angle_time_(+Field, -Extras, ...): `<start,end>`, `<Assumed>` or the
% intervals `<s1-e1,s2-e2,...>`; no part may hold '<', '>' or ','
% (the writer could not write it back), an interval no second '-'

angle_time_(F, Time, Name, N, Text) :-
    (   sub_string(F, _, 1, 0, ">")
    ->  sub_string(F, 1, _, 1, Inner),
        split_string(Inner, ",", " ", Parts),
        (   \+ ( member(P, Parts), ( P == "" ; sub_string(P, _, 1, _, "<")
                                            ; sub_string(P, _, 1, _, ">") ) )
        ->  true
        ;   syntax_(bad_angle_time(F), Name, N, Text)
        ),
        (   Parts = [One], string_lower(One, "assumed")
        ->  atom_string(A, One), Time = [time(A, A)]
        ;   member(P, Parts), sub_string(P, _, 1, _, "-")
        ->  maplist(interval_(F, Name, N, Text), Parts, Pairs),
            Pairs = [S-_|_],
            append(_, [_-E], Pairs),
            (   Pairs = [_]
            ->  Time = [time(S, E)]
            ;   Time = [time(S, E), intervals(Pairs)]
            )
        ;   Parts = [S0, E0]
        ->  atom_string(S, S0), atom_string(E, E0),
            Time = [time(S, E)]
        ;   syntax_(bad_angle_time(F), Name, N, Text)
        )
    ;   syntax_(unbalanced("<"), Name, N, Text)
    ).

interval_(F, Name, N, Text, Part, S-E) :-
    (   split_string(Part, "-", " ", [S0, E0]),
        S0 \== "", E0 \== ""
    ->  atom_string(S, S0), atom_string(E, E0)
    ;   syntax_(bad_angle_time(F), Name, N, Text)
    ).

% a success rate is a plain decimal number (digits, one optional point)
% from 0 to 1: no exponent, no Prolog number syntax (0b1, 1r2, 0'a, ...)

success_rate_(R, Rate, Name, N, Text) :-
    (   string_codes(R, Cs),
        plain_decimal_codes_(Cs, Norm),
        number_codes(Rate0, Norm)
    ->  (   Rate0 >= 0, Rate0 =< 1
        ->  Rate is float(Rate0)
        ;   syntax_(rate_out_of_range(R), Name, N, Text)
        )
    ;   syntax_(bad_rate(R), Name, N, Text)
    ).

plain_decimal_codes_([0'-|Cs], [0'-|Norm]) :- !,
    plain_decimal_codes_(Cs, Norm).
plain_decimal_codes_(Cs, Norm) :-
    (   append(Int, [0'.|Frac], Cs)
    ->  digits_(Frac),
        (   Int == []
        ->  Norm = [0'0|Cs]
        ;   digits_(Int),
            Norm = Cs
        )
    ;   digits_(Cs),
        Norm = Cs
    ).

%!  plain_decimal(+Number, -Text:string) is det.
%
%   Text writes Number (a float or integer, not negative) as a plain
%   decimal that reads back as the same float: digits and a point, never
%   an exponent (`0.00001`, not `1.0e-5`).

plain_decimal(X, Text) :-
    must_be(number, X),
    format(string(S), "~w", [X]),
    (   sub_string(S, B, 1, _, "e")
    ->  sub_string(S, 0, B, _, Mant),
        B1 is B + 1,
        sub_string(S, B1, _, 0, ExpS),
        number_string(Exp, ExpS),
        (   sub_string(Mant, P, 1, _, ".")
        ->  sub_string(Mant, 0, P, _, IntD),
            P1 is P + 1,
            sub_string(Mant, P1, _, 0, FracD)
        ;   IntD = Mant, FracD = ""
        ),
        string_concat(IntD, FracD, Digits),
        string_length(IntD, IL),
        Point is IL + Exp,
        shift_point_(Digits, Point, Text0),
        trim_decimal_(Text0, Text)
    ;   Text = S
    ).

shift_point_(Digits, Point, Text) :-
    string_length(Digits, L),
    (   Point =< 0
    ->  Zeros is -Point,
        length(Zs, Zeros), maplist(=(0'0), Zs), string_codes(ZS, Zs),
        format(string(Text), "0.~s~s", [ZS, Digits])
    ;   Point >= L
    ->  Zeros is Point - L,
        length(Zs, Zeros), maplist(=(0'0), Zs), string_codes(ZS, Zs),
        format(string(Text), "~s~s.0", [Digits, ZS])
    ;   sub_string(Digits, 0, Point, _, I),
        sub_string(Digits, Point, _, 0, F),
        format(string(Text), "~s.~s", [I, F])
    ).

trim_decimal_(T0, T) :-
    (   sub_string(T0, _, _, 0, "0"),
        \+ sub_string(T0, _, 2, 0, ".0")
    ->  sub_string(T0, 0, _, 1, T1),
        trim_decimal_(T1, T)
    ;   T = T0
    ).

%!  foon_reason_message(+Reason, -Message:string) is det.
%
%   Message says in words what was wrong and what was expected, for a
%   Reason of a syntax_error(foon(Reason)) error or of a warning.

foon_reason_message(Reason, Message) :-
    (   reason_(Reason, Format, Args)
    ->  format(string(Message), Format, Args)
    ;   format(string(Message), "~q", [Reason])
    ).

reason_(state_before_object, "a state line (S) must follow an object line (O)", []).
reason_(motion_before_inputs, "a motion line (M) must follow the unit's input objects", []).
reason_(two_motions(m(M, _)), "a second motion line in one unit (the unit's motion is '~w'); end the unit with // first", [M]).
reason_(no_motion, "the unit ends without a motion line (M) between its inputs and outputs", []).
reason_(no_outputs, "the unit ends without output objects after its motion line", []).
reason_(no_inputs, "the unit has no input objects before its motion line", []).
reason_(skipped(no_motion, A, B), "unit skipped (lines ~w-~w): it has objects but no motion line (M) between its inputs and outputs", [A, B]).
reason_(skipped(no_outputs, A, B), "unit skipped (lines ~w-~w): it ends without output objects after its motion line", [A, B]).
reason_(no_final_end(L), "the file ends inside the unit that starts at line ~w, without //: it may have been cut off (the unit is kept)", [L]).
reason_(no_final_newline, "the file does not end with a line end: it may have been cut off", []).
reason_(non_text, "the line holds bytes that are not UTF-8 text (save the file as UTF-8)", []).
reason_(control_character(C), "the line holds the control character U+~|~`0t~16R~4+~w; FOON text holds no control characters but tabs", [C, Note]) :-
    (   bidi_control_(C)
    ->  Note = " (a bidirectional control, which makes text display otherwise than it reads)"
    ;   Note = ""
    ).
reason_(line_too_long(L, Max), "the line is ~D characters long; a FOON line holds at most ~D", [L, Max]).
reason_(label_too_long(L, Max), "a label of ~D characters; a label holds at most ~D", [L, Max]).
reason_(too_many_states(O, Max), "the object '~w' has more than ~D states", [O, Max]).
reason_(too_many_ingredients(O, Max), "the object '~w' has more than ~D ingredients", [O, Max]).
reason_(number_too_long(F), "the number '~w' has too many digits (at most 18)", [F]).
reason_(leading_space, "a FOON line starts with O, S, M, // or #, not with a space", []).
reason_(unknown_line, "not a FOON line: expected O, S, M, //, # or a blank line", []).
reason_(not_tab_separated(K), "fields of a ~w line must be separated by tabs", [K]).
reason_(bad_id(K, Id), "the id after ~w must be a number, not '~w'", [K, Id]).
reason_(missing_label(K), "a ~w line needs a label after its tab", [K]).
reason_(bracket_in_label(K, C), "a ~w label cannot hold '~w'; ingredients {..} and related objects [..] go in a field of their own", [K, C]).
reason_(bad_flag(F), "expected the active flag 0 or 1 (or a recipe category number, or !), not '~w'", [F]).
reason_(bad_object_field(F), "expected a recipe category number or ! after the flag, not '~w'", [F]).
reason_(two_ingredient_lists, "a state line holds at most one {ingredients} list", []).
reason_(two_related_objects, "a state line holds at most one [related object]", []).
reason_(unbalanced(C), "unbalanced '~w' in the line", [C]).
reason_(bad_state_field(F), "expected {ingredients} or [related object] after the state label, not '~w'", [F]).
reason_(missing_end_time(F), "expected a start and an end time (or <start,end>) after the motion label, found only '~w'", [F]).
reason_(bad_angle_time(F), "expected a time <start,end>, <Assumed> or intervals <s1-e1,s2-e2,...>, not '~w'", [F]).
reason_(missing_performer, "a weighted motion line needs a performer before its success rate", []).
reason_(missing_rate, "a weighted motion line needs a performer and a success rate after its times", []).
reason_(too_many_fields(K), "too many fields on a ~w line", [K]).
reason_(bad_rate(R), "the success rate must be a plain decimal number from 0 to 1 (like 0.85), not '~w'", [R]).
reason_(rate_out_of_range(R), "the success rate must be from 0 to 1, not ~w", [R]).
reason_(json(R), Format, Args) :-
    foon_json_reader:json_reason_(R, Format, Args).

prolog:error_message(syntax_error(foon(Reason))) -->
    { foon_reason_message(Reason, Message) },
    [ 'FOON syntax error: ~s'-[Message] ].

prolog:message_context(foon_source(File, Line, Text)) -->
    [ nl, '  in ~w, line ~w: ~s'-[File, Line, Text] ].

prolog:message(foon_warning(File, Line, Reason)) -->
    { foon_reason_message(Reason, Message) },
    (   { integer(Line), Line > 0 }
    ->  [ '~w:~w: ~s'-[File, Line, Message] ]
    ;   [ '~w: ~s'-[File, Message] ]
    ).

:- use_module(json_reader, []).
