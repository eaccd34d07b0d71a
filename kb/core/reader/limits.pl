:- module(foon_reader_limits,
          [ foon_limit/2,               % ?Name, ?Value
            control_code/1,             % +Code
            bidi_control/1              % +Code
          ]).

/** <module> What FOON text may hold: the reader's limits and forbidden characters

The limits of reader.pl (and json_reader.pl), each checked where the
text is read, and the characters a FOON text may not hold.  Both are
rules of the format, so the reader, the JSON reader and the writer's
field quoting (fields.pl) ask the same predicates.
*/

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

%!  control_code(+Code:integer) is semidet.
%
%   Code is a character FOON text may not hold: C0 controls but tab,
%   DEL, C1 controls, and the bidirectional controls (bidi_control/1).

control_code(C) :- C < 32, C =\= 9.
control_code(127).
control_code(C) :- C >= 0x80, C < 0xA0.
control_code(C) :- bidi_control(C).

%!  bidi_control(+Code:integer) is semidet.
%
%   Code is a bidirectional control, which makes text display otherwise
%   than it reads.

bidi_control(0x061C).
bidi_control(0x200E).
bidi_control(0x200F).
bidi_control(C) :- C >= 0x202A, C =< 0x202E.
bidi_control(C) :- C >= 0x2066, C =< 0x2069.
