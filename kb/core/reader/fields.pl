:- module(foon_reader_fields,
          [ comment_field_value/2,      % +Text, -Value
            foon_field_text/2,          % +Value, -Text
            digit_codes/1,              % +Codes
            plain_decimal_codes/2,      % +Codes, -Norm
            plain_decimal/2             % +Number, -Text
          ]).
:- use_module(library(lists), [member/2, append/3]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(http/json), [json_read/3]).
:- use_module(limits, [control_code/1]).

/** <module> FOON field values both ways

The reader and the writer (writer.pl) agree here on how a value stands
in a field: a path or URL of a provenance comment, written plain or as
a JSON string when a line could not hold it (foon_field_text/2, read
back by comment_field_value/2), and a success rate, a plain decimal
without exponent (plain_decimal/2, read back through
plain_decimal_codes/2).
*/

%!  comment_field_value(+Text, -Value:atom) is det.
%
%   Value is what a comment field Text says, as written by
%   foon_field_text/2: a JSON string if Text starts with `"` and is
%   one, else the text itself.

comment_field_value(Text, Value) :-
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
    (   member(C, Cs), ( control_code(C) ; C =:= 0'\t )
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
    { control_code(C) ; C =:= 0'\t }, !,
    { format(codes(Hex), "\\u~|~`0t~16r~4+", [C]) },
    Hex.
json_char_(C) --> [C].

%!  digit_codes(+Codes:list(integer)) is semidet.
%
%   Codes is a non-empty list of ASCII digits.

digit_codes([C|Cs]) :-
    C >= 0'0, C =< 0'9,
    (   Cs == []
    ->  true
    ;   digit_codes(Cs)
    ).

%!  plain_decimal_codes(+Codes:list(integer), -Norm:list(integer)) is semidet.
%
%   Codes write a plain decimal number (an optional `-`, digits, at
%   most one point), and Norm is that number in Prolog syntax (`.5` is
%   `0.5`).  Fails for anything else: an exponent, `0b1`, `1r2`, `0'a`.

plain_decimal_codes([0'-|Cs], [0'-|Norm]) :- !,
    plain_decimal_codes(Cs, Norm).
plain_decimal_codes(Cs, Norm) :-
    (   append(Int, [0'.|Frac], Cs)
    ->  digit_codes(Frac),
        (   Int == []
        ->  Norm = [0'0|Cs]
        ;   digit_codes(Int),
            Norm = Cs
        )
    ;   digit_codes(Cs),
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
