:- module(foon_reader_dialect,
          [ classify_line/4,            % +Text, +Name, +N, -Line
            inline_state/6,             % +Field, -Label, -Fields, +Name, +N, +Text
            state_fields/8              % +Fields, +Rel0, -Rel, +Ingr0, -Ingr, +Name, +N, +Text
          ]).
:- use_module(library(lists), [member/2, append/3]).
:- use_module(library(apply), [maplist/3, exclude/3]).
:- use_module(limits, [foon_limit/2]).
:- use_module(fields, [comment_field_value/2, digit_codes/1, plain_decimal_codes/2]).
:- use_module(messages, [foon_syntax_error/4]).

/** <module> What one line of FOON text says

The lexer of both text dialects (reader.pl's module documentation lists
them): a line of text becomes one term, `object(Obj)`, `state(St)`,
`motion(M)`, `end`, `source(Url)`, a provenance comment or `blank` /
`comment`, or a syntax error naming what was expected.  The JSON reader
uses the state-field rules too (a JSON state string may be written as
in text).
*/

%!  classify_line(+Text:string, +Name, +N:integer, -Line) is det.
%
%   Line is what line N (Text) of the source Name says: blank, comment, source(Url), origin(Path, Line),
%   origin_file(Path, Units), origin_url(Path, Url), end, object(Obj),
%   state(st(Label, Related, Ingredients, IdHint)) or
%   motion(m(Label, Extras)).
%
%   @error syntax_error(foon(Reason)) for a malformed line.

classify_line("", _, _, blank) :- !.
classify_line(Text, Name, N, Line) :-
    sub_string(Text, 0, 1, _, C),
    (   C == "/", sub_string(Text, 1, 1, _, "/")
    ->  Line = end
    ;   C == "#"
    ->  comment_(Text, Line)
    ;   C == " "
    ->  split_string(Text, "", " ", [Trimmed]),
        (   Trimmed == ""
        ->  Line = blank
        ;   foon_syntax_error(leading_space, Name, N, Text)
        )
    ;   memberchk(C, ["O", "S", "M"])
    ->  split_string(Text, "\t", " ", [Head|Fields]),
        kind_id_(C, Head, Name, N, Text, IdHint),
        kind_line_(C, Fields, IdHint, Name, N, Text, Line)
    ;   foon_syntax_error(unknown_line, Name, N, Text)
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
    comment_field_value(Path0, Path),
    Path \== '',
    provenance_line_(Tag, Field, Path, Line).

provenance_line_("# foonlogic-from:", Field, Path, origin(Path, N)) :-
    count_field_(Field, N).
provenance_line_("# foonlogic-file:", Field, Path, origin_file(Path, N)) :-
    count_field_(Field, N).
provenance_line_("# foonlogic-url:", Field, Path, origin_url(Path, Url)) :-
    Field \== "",
    comment_field_value(Field, Url).

count_field_(Field, N) :-
    string_codes(Field, Cs),
    digit_codes(Cs),
    short_number(Cs),
    number_codes(N, Cs).

% the first field is the kind letter, alone or followed by a numeric id

kind_id_(Kind, Head, Name, N, Text, IdHint) :-
    string_codes(Head, [_|Cs]),
    (   Cs == []
    ->  IdHint = none
    ;   memberchk(0'\s, Cs)
    ->  foon_syntax_error(not_tab_separated(Kind), Name, N, Text)
    ;   digit_codes(Cs)
    ->  (   short_number(Cs)
        ->  number_codes(IdHint, Cs)
        ;   sub_string(Head, 1, _, 0, IdText),
            foon_syntax_error(number_too_long(IdText), Name, N, Text)
        )
    ;   sub_string(Head, 1, _, 0, IdText),
        foon_syntax_error(bad_id(Kind, IdText), Name, N, Text)
    ).

short_number(Cs) :-
    foon_limit(number_digits, Max),
    length(Cs, L),
    L =< Max.

kind_line_(Kind, Fields, IdHint, Name, N, Text, Line) :-
    (   Fields = [Label0|Rest], Label0 \== ""
    ->  true
    ;   foon_syntax_error(missing_label(Kind), Name, N, Text)
    ),
    kind_line_(Kind, Label0, Rest, IdHint, Name, N, Text, Line).

kind_line_("O", Label0, Rest, IdHint, Name, N, Text, object(obj(Label, [], [], X))) :-
    no_brackets_(Label0, "O", Name, N, Text),
    label_atom_(Label0, Name, N, Text, Label),
    object_fields_(Rest, first, Name, N, Text, X0),
    (   IdHint == none -> X = X0 ; X = [id(IdHint)|X0] ).
kind_line_("S", Field0, Rest0, IdHint, Name, N, Text, state(st(Label, Rel, Ingr, IdHint))) :-
    inline_state(Field0, Label0, Inline, Name, N, Text),
    label_atom_(Label0, Name, N, Text, Label),
    append(Inline, Rest0, Rest),
    state_fields(Rest, none, Rel, none, Ingr0, Name, N, Text),
    (   Ingr0 == none -> Ingr = [] ; Ingr = Ingr0 ).
kind_line_("M", Label0, Rest, IdHint, Name, N, Text, motion(m(Label, X))) :-
    no_brackets_(Label0, "M", Name, N, Text),
    (   sub_string(Label0, B, 1, 0, "*")
    ->  sub_string(Label0, 0, B, _, Bare0),
        split_string(Bare0, "", " ", [Bare]),
        (   Bare == ""
        ->  foon_syntax_error(missing_label("M"), Name, N, Text)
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
    ;   foon_syntax_error(label_too_long(Len, Max), Name, N, Text)
    ).

no_brackets_(Label, Kind, Name, N, Text) :-
    (   split_string(Label, "{}[]", "", [_])
    ->  true
    ;   sub_string(Label, _, 1, _, C),
        memberchk(C, ["{", "}", "[", "]"])
    ->  foon_syntax_error(bracket_in_label(Kind, C), Name, N, Text)
    ;   true
    ).

%!  inline_state(+Field:string, -Label:string, -Fields:list(string),
%!               +Name, +N:integer, +Text) is det.
%
%   A state field that holds its related object or ingredients after
%   the label (`under [cooking pan]`, as label-only FOONs write it) is
%   the label Label and those fields Fields; another field is its own
%   Label.  Name, N and Text name the line in errors.

inline_state(Field, Label, Fields, Name, N, Text) :-
    (   split_string(Field, "{}[]", "", [_])
    ->  Label = Field, Fields = []
    ;   once(( sub_string(Field, B, 1, _, C), memberchk(C, ["{", "["]) ))
    ->  sub_string(Field, 0, B, _, Label0),
        sub_string(Field, B, _, 0, Tail),
        split_string(Label0, "", " ", [Label]),
        (   Label == ""
        ->  foon_syntax_error(missing_label("S"), Name, N, Text)
        ;   no_brackets_(Label, "S", Name, N, Text)
        ),
        bracket_groups_(Tail, Fields)
    ;   no_brackets_(Field, "S", Name, N, Text)
    ).

% bracket_groups_(+Text, -Fields): '[a] {b,c}' is ["[a]", "{b,c}"]; what
% is no group is a field of its own (state_fields/8 names the error)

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
    ;   Pos \== done, string_codes(F, Cs), digit_codes(Cs)
    ->  (   short_number(Cs)
        ->  number_codes(Cat, Cs), X = [recipe(Cat)|X1], Pos1 = done
        ;   foon_syntax_error(number_too_long(F), Name, N, Text)
        )
    ;   Pos == first
    ->  foon_syntax_error(bad_flag(F), Name, N, Text)
    ;   foon_syntax_error(bad_object_field(F), Name, N, Text)
    ),
    object_fields_(Fs, Pos1, Name, N, Text, X1).

%!  state_fields(+Fields:list(string), +Rel0, -Rel, +Ingr0, -Ingr,
%!               +Name, +N:integer, +Text) is det.
%
%   The fields after a state's label: at most one `{ingredients}` (Ingr,
%   a list of atoms, from Ingr0 = `none`) and one `[related object]`
%   (Rel, an atom, from Rel0 = `none`).  Name, N and Text name the line
%   in errors.

state_fields([], R, R, I, I, _, _, _).
state_fields([F|Fs], R0, R, I0, I, Name, N, Text) :-
    (   F == ""
    ->  R1 = R0, I1 = I0
    ;   sub_string(F, 0, 1, _, "{")
    ->  (   I0 \== none
        ->  foon_syntax_error(two_ingredient_lists, Name, N, Text)
        ;   bracketed_(F, "{", "}", Inner, Name, N, Text),
            split_string(Inner, ",", " ", Parts0),
            exclude(==(""), Parts0, Parts),
            maplist(label_of_(Name, N, Text), Parts, I1),
            R1 = R0
        )
    ;   sub_string(F, 0, 1, _, "[")
    ->  (   R0 \== none
        ->  foon_syntax_error(two_related_objects, Name, N, Text)
        ;   bracketed_(F, "[", "]", Inner0, Name, N, Text),
            split_string(Inner0, "", " ", [Inner]),
            (   Inner == ""                 % 'on []' in the data set
            ->  R1 = R0
            ;   label_atom_(Inner, Name, N, Text, R1)
            ),
            I1 = I0
        )
    ;   sub_string(F, _, 1, _, C), memberchk(C, ["}", "]"])
    ->  foon_syntax_error(unbalanced(C), Name, N, Text)
    ;   foon_syntax_error(bad_state_field(F), Name, N, Text)
    ),
    state_fields(Fs, R1, R, I1, I, Name, N, Text).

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
        ->  foon_syntax_error(unbalanced(C), Name, N, Text)
        ;   true
        )
    ;   foon_syntax_error(unbalanced(Open), Name, N, Text)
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
    ;   foon_syntax_error(missing_end_time(F), Name, N, Text)
    ),
    (   Rest == []
    ->  X = Time
    ;   Rest = [P, R]
    ->  (   P == ""
        ->  foon_syntax_error(missing_performer, Name, N, Text)
        ;   label_atom_(P, Name, N, Text, Performer)
        ),
        success_rate_(R, Rate, Name, N, Text),
        append(Time, [weight(Performer, Rate)], X)
    ;   Rest = [_]
    ->  foon_syntax_error(missing_rate, Name, N, Text)
    ;   foon_syntax_error(too_many_fields("M"), Name, N, Text)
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
        ;   foon_syntax_error(bad_angle_time(F), Name, N, Text)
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
        ;   foon_syntax_error(bad_angle_time(F), Name, N, Text)
        )
    ;   foon_syntax_error(unbalanced("<"), Name, N, Text)
    ).

interval_(F, Name, N, Text, Part, S-E) :-
    (   split_string(Part, "-", " ", [S0, E0]),
        S0 \== "", E0 \== ""
    ->  atom_string(S, S0), atom_string(E, E0)
    ;   foon_syntax_error(bad_angle_time(F), Name, N, Text)
    ).

% a success rate is a plain decimal number (digits, one optional point)
% from 0 to 1: no exponent, no Prolog number syntax (0b1, 1r2, 0'a, ...)

success_rate_(R, Rate, Name, N, Text) :-
    (   string_codes(R, Cs),
        plain_decimal_codes(Cs, Norm),
        number_codes(Rate0, Norm)
    ->  (   Rate0 >= 0, Rate0 =< 1
        ->  Rate is float(Rate0)
        ;   foon_syntax_error(rate_out_of_range(R), Name, N, Text)
        )
    ;   foon_syntax_error(bad_rate(R), Name, N, Text)
    ).
