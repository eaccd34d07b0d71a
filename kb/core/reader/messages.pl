:- module(foon_reader_messages,
          [ foon_syntax_error/4,        % +Reason, +Name, +N, +Text
            clip_text/3,                % +Text0, +Max, -Text
            foon_reason_message/2,      % +Reason, -Message
            foon_reason/3               % ?Reason, -Format, -Args
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(limits, [bidi_control/1]).

/** <module> The reader's syntax errors and warnings in words

Malformed FOON input raises

    error(syntax_error(foon(Reason)), foon_source(File, Line, Text))

(foon_syntax_error/4, which also keeps the quoted text short); a
warning is an item `warning(Line, Reason)` of the fold (units.pl).
foon_reason_message/2 says either Reason in words, and the message hooks
below print them for print_message/2.
*/

:- multifile foon_reason/3.
:- multifile prolog:error_message//1, prolog:message_context//1, prolog:message//1.

%!  foon_syntax_error(+Reason, +Name, +N:integer, +Text) is det.
%
%   Raises error(syntax_error(foon(Reason)), foon_source(Name, N, Text))
%   for line N of the source Name, quoting at most 200 characters of the
%   line Text and 80 of each text in Reason.

foon_syntax_error(Reason0, Name, N, Text0) :-
    clip_text(Text0, 200, Text),
    clip_reason_(Reason0, Reason),
    throw(error(syntax_error(foon(Reason)), foon_source(Name, N, Text))).

%!  clip_text(+Text0, +Max:integer, -Text) is det.
%
%   Text is Text0 (a string or an atom) if it has at most Max
%   characters, else a string of its first Max characters and its
%   length; another term is itself.

clip_text(T0, Max, T) :-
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
    ->  clip_text(A0, 80, A)
    ;   atom(A0)
    ->  clip_text(A0, 80, A1), ( string(A1) -> atom_string(A, A1) ; A = A1 )
    ;   compound(A0), \+ is_list(A0), \+ is_dict(A0)
    ->  clip_reason_(A0, A)                 % json(bad_char(Where, Label, C)), m(Label, X)
    ;   A = A0
    ).

%!  foon_reason_message(+Reason, -Message:string) is det.
%
%   Message says in words what was wrong and what was expected, for a
%   Reason of a syntax_error(foon(Reason)) error or of a warning.

foon_reason_message(Reason, Message) :-
    (   foon_reason(Reason, Format, Args)
    ->  format(string(Message), Format, Args)
    ;   format(string(Message), "~q", [Reason])
    ).

%!  foon_reason(?Reason, -Format:string, -Args:list) is nondet.
%
%   The words of Reason, for format/3.  Multifile: json_reader.pl adds
%   the reasons json(_) of the JSON format, merge.pl skipped_entry(_).

foon_reason(state_before_object, "a state line (S) must follow an object line (O)", []).
foon_reason(motion_before_inputs, "a motion line (M) must follow the unit's input objects", []).
foon_reason(two_motions(m(M, _)), "a second motion line in one unit (the unit's motion is '~w'); end the unit with // first", [M]).
foon_reason(no_motion, "the unit ends without a motion line (M) between its inputs and outputs", []).
foon_reason(no_outputs, "the unit ends without output objects after its motion line", []).
foon_reason(no_inputs, "the unit has no input objects before its motion line", []).
foon_reason(skipped(no_motion, A, B), "unit skipped (lines ~w-~w): it has objects but no motion line (M) between its inputs and outputs", [A, B]).
foon_reason(skipped(no_outputs, A, B), "unit skipped (lines ~w-~w): it ends without output objects after its motion line", [A, B]).
foon_reason(no_final_end(L), "the file ends inside the unit that starts at line ~w, without //: it may have been cut off (the unit is kept)", [L]).
foon_reason(no_final_newline, "the file does not end with a line end: it may have been cut off", []).
foon_reason(non_text, "the line holds bytes that are not UTF-8 text (save the file as UTF-8)", []).
foon_reason(control_character(C), "the line holds the control character U+~|~`0t~16R~4+~w; FOON text holds no control characters but tabs", [C, Note]) :-
    (   bidi_control(C)
    ->  Note = " (a bidirectional control, which makes text display otherwise than it reads)"
    ;   Note = ""
    ).
foon_reason(line_too_long(L, Max), "the line is ~D characters long; a FOON line holds at most ~D", [L, Max]).
foon_reason(label_too_long(L, Max), "a label of ~D characters; a label holds at most ~D", [L, Max]).
foon_reason(too_many_states(O, Max), "the object '~w' has more than ~D states", [O, Max]).
foon_reason(too_many_ingredients(O, Max), "the object '~w' has more than ~D ingredients", [O, Max]).
foon_reason(number_too_long(F), "the number '~w' has too many digits (at most 18)", [F]).
foon_reason(leading_space, "a FOON line starts with O, S, M, // or #, not with a space", []).
foon_reason(unknown_line, "not a FOON line: expected O, S, M, //, # or a blank line", []).
foon_reason(not_tab_separated(K), "fields of a ~w line must be separated by tabs", [K]).
foon_reason(bad_id(K, Id), "the id after ~w must be a number, not '~w'", [K, Id]).
foon_reason(missing_label(K), "a ~w line needs a label after its tab", [K]).
foon_reason(bracket_in_label(K, C), "a ~w label cannot hold '~w'; ingredients {..} and related objects [..] go in a field of their own", [K, C]).
foon_reason(bad_flag(F), "expected the active flag 0 or 1 (or a recipe category number, or !), not '~w'", [F]).
foon_reason(bad_object_field(F), "expected a recipe category number or ! after the flag, not '~w'", [F]).
foon_reason(two_ingredient_lists, "a state line holds at most one {ingredients} list", []).
foon_reason(two_related_objects, "a state line holds at most one [related object]", []).
foon_reason(unbalanced(C), "unbalanced '~w' in the line", [C]).
foon_reason(bad_state_field(F), "expected {ingredients} or [related object] after the state label, not '~w'", [F]).
foon_reason(missing_end_time(F), "expected a start and an end time (or <start,end>) after the motion label, found only '~w'", [F]).
foon_reason(bad_angle_time(F), "expected a time <start,end>, <Assumed> or intervals <s1-e1,s2-e2,...>, not '~w'", [F]).
foon_reason(missing_performer, "a weighted motion line needs a performer before its success rate", []).
foon_reason(missing_rate, "a weighted motion line needs a performer and a success rate after its times", []).
foon_reason(too_many_fields(K), "too many fields on a ~w line", [K]).
foon_reason(bad_rate(R), "the success rate must be a plain decimal number from 0 to 1 (like 0.85), not '~w'", [R]).
foon_reason(rate_out_of_range(R), "the success rate must be from 0 to 1, not ~w", [R]).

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
