:- module(foon_reader,
          [ read_foon/2,                % +File, -Parsed
            read_foon_stream/3,         % +Stream, +Name, -Parsed
            foon_fold/4,                % +File, :Goal, +Acc0, -Acc
            foon_fold_stream/5,         % +Stream, +Name, :Goal, +Acc0, -Acc
            foon_reason_message/2       % +Reason, -Message
          ]).
:- use_module(library(lists), [reverse/2, member/2, append/3, numlist/3]).
:- use_module(library(apply), [maplist/3, exclude/3]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(readutil), [read_line_to_string/2]).

/** <module> Reading FOON text files

Parses a FOON file into terms and asserts nothing: committing the units to
a store is the job of `merge.pl`, so a file that fails to parse leaves the
knowledge base as it was.

Two dialects are read, line by line:

  - the id dialect of the public data set:
    `O<id>\t<label>\t<flag>[\t<recipe category>][\t!]`,
    `S<id>\t<label>[\t{a,b,...}|\t[related]]`,
    `M<id>\t<label>\t<start>\t<end>[\t<performer>\t<success rate>]`
    (the time also as one field `<start,end>`);
  - the label-only dialect of FOON course material: `O\tonion`,
    `S\tin\t[cup]`, `S\tcontains\t{wheat flour,baking powder}`, `M\tchop`.

`//` ends a unit; `#` starts a comment and `# Source:\t<url>` names the
video the units came from.  The comments that write_foon/1 of `writer.pl`
adds to keep provenance are read too (other FOON tools skip them as
comments):

    # foonlogic-file:\t<units>\t<path>     a file the written FOON came from
    # foonlogic-url:\t<url>\t<path>        a `# Source:` URL of that file
    # foonlogic-from:\t<line>\t<path>      before a unit: it was read from
                                         line <line> of <path>

A malformed one is an ordinary comment.  Blank lines, CRLF line ends and trailing
spaces or tabs are tolerated.  A trailing `*` on a motion label
(`pour*`) is an annotator's marker: the unit gets the `starred` extra and
the label loses the star.

The result is `foon(Units, Urls)`: Urls lists the source URLs in file
order; each unit is

    unit(Motion, Inputs, Outputs, Extras)

with Extras a list of `line(N)`, `id(Id)`, `time(Start, End)`,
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

naming the file, the line number and the offending line;
foon_reason_message/2 says in words what was expected.

foon_fold/4 reads a file as a stream of items, handing each unit to a
goal as soon as it is read, so that a big file is never held as one term
(load_foon_file/2 of `merge.pl` commits the units one by one inside a
transaction; this keeps loading linear in the size of the file).
*/

:- meta_predicate
    foon_fold(+, 3, +, -),
    foon_fold_stream(+, +, 3, +, -).

:- multifile prolog:error_message//1, prolog:message_context//1.

%!  read_foon(+File, -Parsed) is det.
%
%   Parsed is `foon(Units, Urls)` for the FOON text in File.
%
%   @error syntax_error(foon(Reason)) with context
%          foon_source(File, Line, Text) for malformed input.
%   @error existence_error(source_sink, File) if File does not exist.

read_foon(File, Parsed) :-
    must_be(atom, File),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        read_foon_stream(In, File, Parsed),
        close(In)).

%!  read_foon_stream(+In, +Name, -Parsed) is det.
%
%   As read_foon/2, reading the bytes of stream In (opened with encoding
%   `octet`) and naming the source Name in errors.

read_foon_stream(In, Name, foon(Units, Urls)) :-
    foon_fold_stream(In, Name, collect_, c(Units, Urls), c([], [])).

collect_(unit(M, I, O, X), c([unit(M, I, O, X)|Us], Rs), c(Us, Rs)).
collect_(source(Url), c(Us, [Url|Rs]), c(Us, Rs)).
collect_(origin_file(_, _), C, C).
collect_(origin_url(_, _), C, C).

%!  foon_fold(+File, :Goal, +Acc0, -Acc) is det.
%!  foon_fold_stream(+In, +Name, :Goal, +Acc0, -Acc) is det.
%
%   Reads the FOON text of File (or of stream In, opened with encoding
%   `octet`, naming the source Name in errors) and calls
%   call(Goal, Item, A0, A1) for every item in file order, threading the
%   accumulator from Acc0 to Acc.  Item is a unit term as in read_foon/2,
%   `unit(Motion, Inputs, Outputs, Extras)`, `source(Url)` for a
%   `# Source:` line, `origin_file(Path, Units)` for a
%   `# foonlogic-file:` line or `origin_url(Path, Url)` for a
%   `# foonlogic-url:` line.  Goal sees each unit as soon as its `//` is read;
%   a syntax error is raised at the bad line, after Goal has seen the
%   items before it, so a caller that must be atomic runs the fold inside
%   transaction/1.
%
%   @error syntax_error(foon(Reason)) with context
%          foon_source(File, Line, Text) for malformed input.
%   @error existence_error(source_sink, File) if File does not exist.

foon_fold(File, Goal, Acc0, Acc) :-
    must_be(atom, File),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        foon_fold_stream(In, File, Goal, Acc0, Acc),
        close(In)).

foon_fold_stream(In, Name, Goal, Acc0, Acc) :-
    lines_(In, Name, 1, st(none), Goal, Acc0, Acc).

% lines_(+In, +Name, +LineNo, +State, :Goal, +Acc0, -Acc)
%
% State is st(none) between units, st(origins(PairsRev)) between units
% after `# foonlogic-from:` lines, or
% st(u(Phase, Inputs, Object, Motion, Outputs, at(FirstLine, Origins)))
% inside one, Phase being `inputs` or `outputs`, Object the object being
% read (o0(obj(Label, StatesRev, IngrRev, Extras)) or none), the lists
% reversed.

lines_(In, Name, N, State, Goal, Acc0, Acc) :-
    read_line_to_codes(In, Codes0),
    (   Codes0 == end_of_file
    ->  finish_(State, Name, N, Goal, Acc0, Acc)
    ;   (   N =:= 1
        ->  drop_bom_(Codes0, Codes)
        ;   Codes = Codes0
        ),
        line_text_(Codes, Name, N, Text),
        classify_(Text, Name, N, Line),
        step_(Line, Name, N, Text, State, State1, Goal, Acc0, Acc1),
        N1 is N + 1,
        lines_(In, Name, N1, State1, Goal, Acc1, Acc)
    ).

% a UTF-8 byte order mark at the start of the file is not part of the text

drop_bom_([0xEF, 0xBB, 0xBF|Codes], Codes) :- !.
drop_bom_(Codes, Codes).

finish_(st(none), _, _, _, Acc, Acc) :- !.
finish_(st(origins(_)), _, _, _, Acc, Acc) :- !.
finish_(st(U), Name, N, Goal, Acc0, Acc) :-
    Last is N - 1,
    close_unit_(U, Name, Last, "(end of file)", Unit),
    call(Goal, Unit, Acc0, Acc).

% step_(+Line, +Name, +N, +Text, +S0, -S, :Goal, +Acc0, -Acc)

step_(blank, _, _, _, S, S, _, A, A).
step_(comment, _, _, _, S, S, _, A, A).
step_(source(Url), _, _, _, S, S, Goal, A0, A) :-
    call(Goal, source(Url), A0, A).
step_(origin_file(F, U), _, _, _, S, S, Goal, A0, A) :-
    call(Goal, origin_file(F, U), A0, A).
step_(origin_url(F, Url), _, _, _, S, S, Goal, A0, A) :-
    call(Goal, origin_url(F, Url), A0, A).
step_(origin(F, L), _, _, _, S0, S, _, A, A) :-
    (   S0 = st(none)
    ->  S = st(origins([F-L]))
    ;   S0 = st(origins(Os))
    ->  S = st(origins([F-L|Os]))
    ;   S = S0                              % inside a unit: a comment
    ).
step_(end, Name, N, Text, S0, S, Goal, A0, A) :-
    (   between_units_(S0)
    ->  S = S0,
        A = A0
    ;   S0 = st(Unit0),
        S = st(none),
        close_unit_(Unit0, Name, N, Text, Unit),
        call(Goal, Unit, A0, A)
    ).
step_(object(O), _, N, _, S0, st(u(Phase, In, o0(O), Mo, Out, First)),
      _, A, A) :-
    (   between_units_(S0, OsRev)
    ->  Phase = inputs, In = [], Mo = none, Out = [],
        reverse(OsRev, Os),
        First = at(N, Os)
    ;   S0 = st(u(Phase, In0, Obj0, Mo, Out0, First)),
        push_object_(Phase, Obj0, In0, Out0, In, Out)
    ).
step_(state(St), Name, N, Text, S0, S, _, A, A) :-
    (   S0 = st(u(Phase, In, Obj0, Mo, Out, First)),
        Obj0 \== none
    ->  add_state_(Obj0, St, Obj),
        S = st(u(Phase, In, Obj, Mo, Out, First))
    ;   syntax_(state_before_object, Name, N, Text)
    ).
step_(motion(M), Name, N, Text, S0, S, _, A, A) :-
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

% objects under construction: o0(obj(Label, [], [], Extras)) holds the
% parsed object line; states are added in front and put in order later.

add_state_(o0(obj(L, Ss, Is, X)), st(Label, Rel, Ingr, Id),
           o0(obj(L, [S|Ss], Is1, X1))) :-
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

close_unit_(u(Phase, In0, Obj, Mo, Out0, at(First, Os)), Name, N, Text,
            unit(Motion, Inputs, Outputs, [line(First)|X])) :-
    push_object_(Phase, Obj, In0, Out0, In1, Out1),
    (   Mo == none
    ->  syntax_(no_motion, Name, N, Text)
    ;   Out1 == []
    ->  syntax_(no_outputs, Name, N, Text)
    ;   In1 == []
    ->  syntax_(no_inputs, Name, N, Text)
    ;   true
    ),
    Mo = m(Motion, MX),
    (   Os == [] -> X = MX ; X = [origins(Os)|MX] ),
    reverse(In1, In2), maplist(finish_object_, In2, Inputs),
    reverse(Out1, Out2), maplist(finish_object_, Out2, Outputs).

finish_object_(o0(obj(L, SsRev, IsRev, X0)), obj(L, Ss, Is, X)) :-
    reverse(SsRev, Ss),
    reverse(IsRev, Is),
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

syntax_(Reason, Name, N, Text) :-
    throw(error(syntax_error(foon(Reason)), foon_source(Name, N, Text))).

%   line_text_(+Bytes, +Name, +N, -Text)
%
%   Text is the line as a string, decoded from UTF-8, without the line
%   end and trailing blanks; Bytes are the line's bytes as read from an
%   octet stream.  Raises non_text for bytes that are no UTF-8 or are
%   control characters other than tab.  Printable ASCII, the common
%   case, is recognised by one split_string/4 call (whose separators
%   cannot hold NUL, hence the memberchk/2 for it).

line_text_(Bytes0, Name, N, Text) :-
    string_codes(Raw, Bytes0),
    strip_trailing_(Raw, Bytes),
    non_ascii_bytes_(Bad),
    (   split_string(Bytes, Bad, "", [_]),
        \+ memberchk(0, Bytes0)
    ->  Text = Bytes
    ;   string_codes(Bytes, Cs),
        (   utf8_decode_(Cs, Codes),
            \+ (member(C, Codes), control_(C))
        ->  string_codes(Text, Codes)
        ;   (   catch(utf8_decode_(Cs, Cs1), _, fail)
            ->  true
            ;   Cs1 = Cs
            ),
            exclude_controls_(Cs1, Shown),
            string_codes(Text, Shown),
            syntax_(non_text, Name, N, Text)
        )
    ).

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

strip_trailing_(S0, S) :-
    string_length(S0, L0),
    trailing_end_(S0, L0, L),
    (   L =:= L0
    ->  S = S0
    ;   sub_string(S0, 0, L, _, S)
    ).

trailing_end_(S, L0, L) :-
    (   L0 > 0,
        string_code(L0, S, C),
        blank_byte_(C)
    ->  L1 is L0 - 1,
        trailing_end_(S, L1, L)
    ;   L = L0
    ).

blank_byte_(0' ).
blank_byte_(0'\t).
blank_byte_(0'\r).

control_(C) :- C < 32, C =\= 9.
control_(127).
control_(C) :- C >= 0x80, C < 0xA0.

% strict UTF-8: shortest forms only, no surrogates, at most U+10FFFF

utf8_decode_([], []).
utf8_decode_([B|Bs], [C|Cs]) :-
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
    ),
    utf8_decode_(Rest, Cs).

cont_(B) :- B >= 0x80, B =< 0xBF.

%   classify_(+Text, +Name, +N, -Line)
%
%   Line is blank, comment, source(Url), origin(Path, Line),
%   origin_file(Path, Units), origin_url(Path, Url), end, object(Obj),
%   state(st(Label, Related, Ingredients, IdHint)) or
%   motion(m(Label, Extras)).

classify_("", _, _, blank) :- !.
classify_(Text, Name, N, Line) :-
    string_code(1, Text, C),
    (   C =:= 0'/, string_code(2, Text, 0'/)
    ->  Line = end
    ;   C =:= 0'#
    ->  comment_(Text, Line)
    ;   C =:= 0'\s
    ->  split_string(Text, "", " ", [Trimmed]),
        (   Trimmed == ""
        ->  Line = blank
        ;   syntax_(leading_space, Name, N, Text)
        )
    ;   kind_letter_(C, First)
    ->  split_string(Text, "\t", " ", [Head|Fields]),
        kind_id_(First, Head, Name, N, Text, IdHint),
        kind_line_(First, Fields, IdHint, Name, N, Text, Line)
    ;   syntax_(unknown_line, Name, N, Text)
    ).

kind_letter_(0'O, "O").
kind_letter_(0'S, "S").
kind_letter_(0'M, "M").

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
% the path is the rest of the line, so it may hold tabs

provenance_comment_(Text, Line) :-
    sub_string(Text, 0, _, _, "# foonlogic-"),
    split_string(Text, "\t", "", [Tag, Field|Rest]),
    Rest \== [],
    atomic_list_concat(Rest, '\t', Path),
    Path \== '',
    provenance_line_(Tag, Field, Path, Line).

provenance_line_("# foonlogic-from:", Field, Path, origin(Path, N)) :-
    count_field_(Field, N).
provenance_line_("# foonlogic-file:", Field, Path, origin_file(Path, N)) :-
    count_field_(Field, N).
provenance_line_("# foonlogic-url:", Field, Path, origin_url(Path, Url)) :-
    Field \== "",
    atom_string(Url, Field).

count_field_(Field, N) :-
    string_codes(Field, Cs),
    digits_(Cs),
    number_codes(N, Cs).

% the first field is the kind letter, alone or followed by a numeric id

kind_id_(Kind, Head, Name, N, Text, IdHint) :-
    string_codes(Head, [_|Cs]),
    (   Cs == []
    ->  IdHint = none
    ;   memberchk(0'\s, Cs)
    ->  syntax_(not_tab_separated(Kind), Name, N, Text)
    ;   digits_(Cs)
    ->  number_codes(IdHint, Cs)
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

kind_line_(Kind, Fields, IdHint, Name, N, Text, Line) :-
    (   Fields = [Label0|Rest], Label0 \== ""
    ->  true
    ;   syntax_(missing_label(Kind), Name, N, Text)
    ),
    kind_line_(Kind, Label0, Rest, IdHint, Name, N, Text, Line).

kind_line_("O", Label0, Rest, IdHint, Name, N, Text, object(obj(Label, [], [], X))) :-
    no_brackets_(Label0, "O", Name, N, Text),
    atom_string(Label, Label0),
    object_fields_(Rest, first, Name, N, Text, X0),
    (   IdHint == none -> X = X0 ; X = [id(IdHint)|X0] ).
kind_line_("S", Label0, Rest, IdHint, Name, N, Text, state(st(Label, Rel, Ingr, IdHint))) :-
    no_brackets_(Label0, "S", Name, N, Text),
    atom_string(Label, Label0),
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
    atom_string(Label, Bare),
    motion_fields_(Rest, Name, N, Text, X2),
    append(X1, X2, X3),
    (   IdHint == none -> X = X3 ; X = [id(IdHint)|X3] ).

no_brackets_(Label, Kind, Name, N, Text) :-
    (   split_string(Label, "{}[]", "", [_])
    ->  true
    ;   sub_string(Label, _, 1, _, C),
        memberchk(C, ["{", "}", "[", "]"])
    ->  syntax_(bracket_in_label(Kind, C), Name, N, Text)
    ;   true
    ).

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
    ->  number_codes(Cat, Cs), X = [recipe(Cat)|X1], Pos1 = done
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
            maplist(atom_string, I1, Parts),
            R1 = R0
        )
    ;   sub_string(F, 0, 1, _, "[")
    ->  (   R0 \== none
        ->  syntax_(two_related_objects, Name, N, Text)
        ;   bracketed_(F, "[", "]", Inner0, Name, N, Text),
            split_string(Inner0, "", " ", [Inner]),
            (   Inner == ""                 % 'on []' in the data set
            ->  R1 = R0
            ;   atom_string(R1, Inner)
            ),
            I1 = I0
        )
    ;   sub_string(F, _, 1, _, C), memberchk(C, ["}", "]"])
    ->  syntax_(unbalanced(C), Name, N, Text)
    ;   syntax_(bad_state_field(F), Name, N, Text)
    ),
    state_fields_(Fs, R1, R, I1, I, Name, N, Text).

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
    ->  angle_time_(F, Start, End, Name, N, Text),
        Rest = Fs
    ;   Fs = [F2|Rest]
    ->  atom_string(Start, F), atom_string(End, F2)
    ;   syntax_(missing_end_time(F), Name, N, Text)
    ),
    (   Rest == []
    ->  X = [time(Start, End)]
    ;   Rest = [P, R]
    ->  (   P == ""
        ->  syntax_(missing_performer, Name, N, Text)
        ;   atom_string(Performer, P)
        ),
        success_rate_(R, Rate, Name, N, Text),
        X = [time(Start, End), weight(Performer, Rate)]
    ;   Rest = [_]
    ->  syntax_(missing_rate, Name, N, Text)
    ;   syntax_(too_many_fields("M"), Name, N, Text)
    ).

angle_time_(F, Start, End, Name, N, Text) :-
    (   sub_string(F, _, 1, 0, ">")
    ->  sub_string(F, 1, _, 1, Inner),
        (   split_string(Inner, ",", " ", [S, E])
        ->  atom_string(Start, S), atom_string(End, E)
        ;   syntax_(bad_angle_time(F), Name, N, Text)
        )
    ;   syntax_(unbalanced("<"), Name, N, Text)
    ).

success_rate_(R, Rate, Name, N, Text) :-
    (   catch(number_string(Rate0, R), _, fail),
        number(Rate0)
    ->  (   Rate0 >= 0, Rate0 =< 1
        ->  Rate is float(Rate0)
        ;   syntax_(rate_out_of_range(R), Name, N, Text)
        )
    ;   syntax_(bad_rate(R), Name, N, Text)
    ).

%!  foon_reason_message(+Reason, -Message:string) is det.
%
%   Message says in words what was wrong and what was expected, for a
%   Reason of a syntax_error(foon(Reason)) error.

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
reason_(non_text, "the line holds bytes that are not UTF-8 text (or control characters)", []).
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
reason_(bad_angle_time(F), "expected a time <start,end>, not '~w'", [F]).
reason_(missing_performer, "a weighted motion line needs a performer before its success rate", []).
reason_(missing_rate, "a weighted motion line needs a performer and a success rate after its times", []).
reason_(too_many_fields(K), "too many fields on a ~w line", [K]).
reason_(bad_rate(R), "the success rate must be a number from 0 to 1, not '~w'", [R]).
reason_(rate_out_of_range(R), "the success rate must be from 0 to 1, not ~w", [R]).

prolog:error_message(syntax_error(foon(Reason))) -->
    { foon_reason_message(Reason, Message) },
    [ 'FOON syntax error: ~s'-[Message] ].

prolog:message_context(foon_source(File, Line, Text)) -->
    [ nl, '  in ~w, line ~w: ~s'-[File, Line, Text] ].
