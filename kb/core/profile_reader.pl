:- module(foon_profile_reader,
          [ read_robot_profile/2,       % +File, -Entries
            profile_reason_message/2    % +Reason, -Message
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(lists), [member/2, append/3]).
:- use_module(library(yall)).
:- use_module(library(readutil), [read_line_to_string/2]).

/** <module> Reading robot profile files

A robot profile (weights.pl) is read from a file of the `label<TAB>rate`
lines of FOON course material (`motion.txt`), plus two optional kinds of
line:

    # comment lines and blank lines are ignored
    pour	0.9
    pour	pot	0.01            an override: pouring with a pot
    *	0.5                     the default for other motions

A header row naming the columns `motion<TAB>rate<TAB>duration` turns the
third column into a duration in seconds; after it a line is
`motion<TAB>rate<TAB>seconds`, `motion<TAB>object<TAB>rate<TAB>seconds`
or `*<TAB>rate<TAB>seconds`, and `-` stands for "not given" in either
column:

    motion	rate	duration
    pour	0.9	12
    pour	pot	0.01	40        pouring from a pot is slow too
    stir	-	8                 a duration only
    *	0.5	20

Labels are compared in lower case.  A malformed line raises

    error(syntax_error(robot_profile(Reason)), robot_profile_source(File, Line, Text))

and profile_reason_message/2 says Reason in words.
*/

:- multifile prolog:error_message//1, prolog:message_context//1.

%!  read_robot_profile(+File, -Entries:list) is det.
%
%   Entries are the rate/2, override/3 and default/1 terms of the profile
%   file File, in file order.  Nothing is registered.
%
%   @error syntax_error(robot_profile(Reason)) for a malformed line.

read_robot_profile(File, Entries) :-
    setup_call_cleanup(open(File, read, In, [encoding(utf8)]),
                       profile_lines_(In, File, 1, Entries),
                       close(In)).

profile_lines_(In, File, N, Entries) :-
    profile_lines_(In, File, N, rate, Entries).

profile_lines_(In, File, N, Cols, Entries) :-
    read_line_to_string(In, Line0),
    (   Line0 == end_of_file
    ->  Entries = []
    ;   split_string(Line0, "", " \t\r", [Line]),
        (   ( Line == "" ; sub_string(Line, 0, 1, _, "#") )
        ->  Entries = Rest, Cols1 = Cols
        ;   profile_header_(Line, Cols1)
        ->  Entries = Rest
        ;   profile_line_(Cols, Line, File, N, LineEntries),
            append(LineEntries, Rest, Entries),
            Cols1 = Cols
        ),
        N1 is N + 1,
        profile_lines_(In, File, N1, Cols1, Rest)
    ).

% a header row names the columns: motion, [object,] rate [, duration]
profile_header_(Line, Cols) :-
    split_string(Line, "\t", " ", Fields0),
    exclude_empty_(Fields0, Fields1),
    maplist([F, L]>>string_lower(F, L), Fields1, Fields),
    Fields = ["motion"|_],
    (   memberchk(Fields, [["motion", "rate", "duration"],
                           ["motion", "object", "rate", "duration"]])
    ->  Cols = rate_duration
    ;   memberchk(Fields, [["motion", "rate"], ["motion", "object", "rate"]])
    ->  Cols = rate
    ).

profile_line_(rate, Line, File, N, [Entry]) :-
    rate_line_(Line, File, N, Entry).
profile_line_(rate_duration, Line, File, N, Entries) :-
    split_string(Line, "\t", " ", Fields0),
    exclude_empty_(Fields0, Fields),
    (   Fields = [_, _]
    ->  rate_line_(Line, File, N, Entry),
        Entries = [Entry]
    ;   Fields = [Label, RateText, DurText]
    ->  optional_rate_(RateText, File, N, Line, Rate),
        profile_duration_text_(DurText, File, N, Line, Dur),
        (   Label == "*"
        ->  Pairs = [Rate-default, Dur-default_duration]
        ;   label_key_(Label, M),
            Pairs = [Rate-rate(M), Dur-duration(M)]
        ),
        pair_entries_(Pairs, Entries)
    ;   Fields = [Label, Object, RateText, DurText]
    ->  (   Label == "*"
        ->  profile_syntax_(star_override, File, N, Line)
        ;   true
        ),
        optional_rate_(RateText, File, N, Line, Rate),
        profile_duration_text_(DurText, File, N, Line, Dur),
        label_key_(Label, M),
        label_key_(Object, O),
        pair_entries_([Rate-override(M, O), Dur-duration(M, O)], Entries)
    ;   profile_syntax_(duration_fields(Fields), File, N, Line)
    ).

rate_line_(Line, File, N, Entry) :-
    split_string(Line, "\t", " ", Fields0),
    exclude_empty_(Fields0, Fields),
    (   Fields = [Label, RateText]
    ->  profile_rate_text_(RateText, File, N, Line, Rate),
        (   Label == "*"
        ->  Entry = default(Rate)
        ;   label_key_(Label, M),
            Entry = rate(M, Rate)
        )
    ;   Fields = [Label, Object, RateText]
    ->  (   Label == "*"
        ->  profile_syntax_(star_override, File, N, Line)
        ;   true
        ),
        profile_rate_text_(RateText, File, N, Line, Rate),
        label_key_(Label, M),
        label_key_(Object, O),
        Entry = override(M, O, Rate)
    ;   profile_syntax_(fields(Fields), File, N, Line)
    ).

% Value-Head pairs to entries Head(..., Value), skipping values not given
pair_entries_([], []).
pair_entries_([V-H|Ps], Es) :-
    (   V == none
    ->  Es = Es1
    ;   H =.. L0, append(L0, [V], L), E =.. L, Es = [E|Es1]
    ),
    pair_entries_(Ps, Es1).

optional_rate_("-", _, _, _, none) :- !.
optional_rate_(Text, File, N, Line, Rate) :-
    profile_rate_text_(Text, File, N, Line, Rate).

profile_duration_text_("-", _, _, _, none) :- !.
profile_duration_text_(Text, File, N, Line, D) :-
    (   catch(number_string(D0, Text), _, fail), D0 >= 0
    ->  D is float(D0)
    ;   profile_syntax_(bad_duration(Text), File, N, Line)
    ).

exclude_empty_([], []).
exclude_empty_([F|Fs], Out) :-
    (   F == "" -> Out = Out1 ; Out = [F|Out1] ),
    exclude_empty_(Fs, Out1).

profile_rate_text_(Text, File, N, Line, Rate) :-
    (   catch(number_string(R0, Text), _, fail)
    ->  (   R0 >= 0, R0 =< 1
        ->  Rate is float(R0)
        ;   profile_syntax_(rate_out_of_range(Text), File, N, Line)
        )
    ;   profile_syntax_(bad_rate(Text), File, N, Line)
    ).

profile_syntax_(Reason, File, N, Line) :-
    throw(error(syntax_error(robot_profile(Reason)),
                robot_profile_source(File, N, Line))).

label_key_(Text, Key) :-
    string_lower(Text, Lower),
    atom_string(Key, Lower).

%!  profile_reason_message(+Reason, -Message:string) is det.
%
%   Message says in words what was wrong with a profile line, for the
%   Reason of a syntax_error(robot_profile(Reason)) error.

profile_reason_message(Reason, Message) :-
    (   phrase(profile_reason_(Reason), Parts)
    ->  format_parts_(Parts, Message)
    ;   format(string(Message), "~q", [Reason])
    ).

format_parts_(Parts, Message) :-
    with_output_to(string(Message),
                   forall(member(P, Parts),
                          (   P = F-A -> format(F, A) ; format(P) ))).

% messages for swipl users

prolog:error_message(syntax_error(robot_profile(Reason))) -->
    [ 'robot profile syntax error: ' ],
    profile_reason_(Reason).

prolog:message_context(robot_profile_source(File, Line, Text)) -->
    [ nl, '  in ~w, line ~w: ~s'-[File, Line, Text] ].

profile_reason_(fields(Fs)) -->
    { length(Fs, N) },
    [ 'expected motion<TAB>rate, motion<TAB>object<TAB>rate or *<TAB>rate, found ~w field(s)'-[N] ].
profile_reason_(bad_rate(T)) -->
    [ 'the success rate must be a number from 0 to 1, not \'~w\''-[T] ].
profile_reason_(rate_out_of_range(T)) -->
    [ 'the success rate must be from 0 to 1, not ~w'-[T] ].
profile_reason_(bad_duration(T)) -->
    [ 'a duration is a number of seconds, 0 or more (or -), not \'~w\''-[T] ].
profile_reason_(duration_fields(Fs)) -->
    { length(Fs, N) },
    [ 'after the header motion<TAB>rate<TAB>duration a line is motion<TAB>rate<TAB>seconds, motion<TAB>object<TAB>rate<TAB>seconds or *<TAB>rate<TAB>seconds, found ~w field(s)'-[N] ].
profile_reason_(star_override) -->
    [ 'an override names a motion, not *' ].
