:- module(foon_weights,
          [ load_robot_profile/2,       % +File, ?Name
            read_robot_profile/2,       % +File, -Entries
            robot_profile_add/2,        % +Name, +Entries
            robot_profile_best_of/2,    % +Name, +Members
            robot_profile_drop/1,       % +Name
            robot_profile/1,            % ?Name
            robot_profile_entry/2,      % ?Name, ?Entry
            robot_profile_source/2,     % ?Name, ?File
            unit_rate/3,                % +Profile, +Unit, -Rate
            unit_human_rate/3,          % +Profile, +Unit, -Rate
            unit_rate_source/3,         % +Profile, +Unit, -Source
            robot_profile_version/2,    % +Profile, -Version
            unit_duration/3,            % +Profile, +Unit, -Seconds
            unit_duration_source/3,     % +Profile, +Unit, -Source
            unit_foon_duration/2,       % +Unit, -Seconds
            profile_reason_message/2    % +Reason, -Message
          ]).
:- use_module(library(apply), [maplist/2, maplist/3, foldl/4]).
:- use_module(library(lists), [member/2, min_list/2, append/3, last/2]).
:- use_module(library(yall)).
:- use_module(library(error), [must_be/2, existence_error/2, domain_error/2,
                               type_error/2]).
:- use_module(store).
:- use_module(schema, [unit/2, unit_object/6, unit_weight/3, unit_time/3]).
:- use_module(profile_reader, [read_robot_profile/2, profile_reason_message/2]).

/** <module> Robot profiles: success rates of motions (section 7.1)

A weighted FOON gives each functional unit the success rate with which
a robot performs it (section 7.1).  Rates depend on the robot, so they
live in *profiles*, one per robot, and several profiles coexist in the
same store: each is registered under a name in the current store (see
store.pl) and the retrieval queries name the profile to use.

A profile holds three kinds of entries:

  - rate(Motion, Rate): the robot's success rate for a motion;
  - override(Motion, Object, Rate): the rate for that motion when the
    unit involves an object with that label (section 7.1: rates depend
    on the objects too, pouring from a heavy pot is harder than from a
    cup);
  - default(Rate): the rate of motions the profile does not list.

Rates are numbers from 0 to 1; a rate of 0.01 is how section 7.1.1
writes "this robot cannot do it".  Labels are compared in lower case.

The rate of unit U for profile P (unit_rate/3) is, first that applies:

  1. the lowest rate among the overrides of P for U's motion and any
     object label of U (inputs or outputs): the hardest object decides;
  2. P's rate for U's motion;
  3. the weight of U's own motion line in the FOON file (a weighted
     motion line `M ... <performer> <rate>`), which is more specific
     than a catch-all guess;
  4. P's default;
  5. 1.0, the dissertation's assumption before weights (all motions
     succeed).

With no profile (the atom `none`) a unit's rate is its weighted motion
line's, else 1.0.  Human assistants have profiles too (unit_human_rate/3):
steps of the human use the same entries, but not the FOON's motion line
weights, which are robot rates; with no human profile the human's rate is
1.0, as in section 7.3.

Profile files (`label<TAB>rate` lines, an override `motion<TAB>object<TAB>rate`,
`*<TAB>rate` the default) are read by profile_reader.pl, whose module
documentation gives their format.

A profile can also be the best of several (robot_profile_best_of/2):
its rate for a unit is the highest rate any of its members has for it,
which is how a team of performers without limits is searched
(team.pl): every step goes to its best performer.

A profile may also say how long its performer takes for a motion, in
seconds, for schedules (foonlogic.schedule; a file's `duration`
column).  Entries are then duration(Motion, Seconds), duration(Motion, Object,
Seconds) and default_duration(Seconds) too.  The duration of unit U for
profile P (unit_duration/3) is, first that applies: the highest duration
among P's overrides for U's motion and an object label of U (the slowest
object decides); P's duration for U's motion; the FOON's own times of U
(end minus start of its motion line, when both are times such as
`1:10`); P's default duration.  Without any it fails.

Loading is atomic: a malformed file raises

    error(syntax_error(robot_profile(Reason)), robot_profile_source(File, Line, Text))

and leaves the profiles as they were.
*/

:- dynamic profile_/2,                  % Store, Name
           profile_best_of_/3,          % Store, Name, Members
           profile_entry_/3,            % Store, Name, Entry
           profile_source_/3,           % Store, Name, File
           profile_version_/1.          % a counter, raised by every change

%!  load_robot_profile(+File, ?Name:atom) is det.
%
%   Reads the profile file File and registers it in the current store as
%   Name, replacing a profile of that name.  An unbound Name becomes the
%   file's base name without extension (`nao.tsv` gives `nao`).
%
%   @error syntax_error(robot_profile(Reason)) with context
%          robot_profile_source(File, Line, Text) for a malformed line.
%   @error existence_error(source_sink, File) if File does not exist.

load_robot_profile(File0, Name) :-
    must_be(atom, File0),
    (   absolute_file_name(File0, File, [access(read), file_errors(fail)]),
        exists_file(File)
    ->  true
    ;   existence_error(source_sink, File0)
    ),
    (   var(Name)
    ->  file_base_name(File, Base),
        file_name_extension(Name, _, Base)
    ;   must_be(atom, Name)
    ),
    read_robot_profile(File, Entries),
    current_store(S),
    transaction(( profile_put_(S, Name, Entries),
                  assertz(profile_source_(S, Name, File)) )).

%!  robot_profile_add(+Name:atom, +Entries:list) is det.
%
%   Registers Entries (rate(Motion, Rate), override(Motion, Object,
%   Rate), default(Rate)) as profile Name of the current store, replacing
%   a profile of that name.
%
%   @error type_error(robot_profile_entry, E) for anything else.
%   @error domain_error(success_rate, R) for a rate outside 0..1.

robot_profile_add(Name, Entries0) :-
    must_be(atom, Name),
    must_be(list, Entries0),
    maplist(entry_, Entries0, Entries),
    current_store(S),
    transaction(profile_put_(S, Name, Entries)).

entry_(rate(M0, R0), rate(M, R)) :- !, key_(M0, M), rate_(R0, R).
entry_(override(M0, O0, R0), override(M, O, R)) :- !,
    key_(M0, M), key_(O0, O), rate_(R0, R).
entry_(default(R0), default(R)) :- !, rate_(R0, R).
entry_(duration(M0, D0), duration(M, D)) :- !, key_(M0, M), duration_(D0, D).
entry_(duration(M0, O0, D0), duration(M, O, D)) :- !, key_(M0, M), key_(O0, O), duration_(D0, D).
entry_(default_duration(D0), default_duration(D)) :- !, duration_(D0, D).
entry_(E, _) :- type_error(robot_profile_entry, E).

duration_(D0, D) :-
    must_be(number, D0),
    (   D0 >= 0 -> D is float(D0) ; domain_error(duration, D0) ).

key_(T, K) :-
    must_be(text, T),
    downcase_atom(T, K).

rate_(R0, R) :-
    must_be(number, R0),
    (   R0 >= 0, R0 =< 1 -> R is float(R0) ; domain_error(success_rate, R0) ).

profile_put_(S, Name, Entries) :-
    forget_profile_(S, Name),
    assertz(profile_(S, Name)),
    forall(member(E, Entries), put_entry_(S, Name, E)).

% a later line for the same motion (or object, or default) wins: an
% entry replaces the one that differs from it only in its value
put_entry_(S, Name, E) :-
    entry_slot_(E, Slot),
    retractall(profile_entry_(S, Name, Slot)),
    assertz(profile_entry_(S, Name, E)).

% entry_slot_(+Entry, -Slot): Entry with its value, the last argument
% of every kind of entry, left open
entry_slot_(E, Slot) :-
    E =.. [Kind|Args],
    append(Keys, [_Value], Args),
    append(Keys, [_], SlotArgs),
    Slot =.. [Kind|SlotArgs].

forget_profile_(S, Name) :-
    bump_version_,
    retractall(profile_(S, Name)),
    retractall(profile_best_of_(S, Name, _)),
    retractall(profile_entry_(S, Name, _)),
    retractall(profile_source_(S, Name, _)).

%!  robot_profile_drop(+Name:atom) is det.
%
%   Removes profile Name from the current store (nothing if absent).

robot_profile_drop(Name) :-
    must_be(atom, Name),
    current_store(S),
    forget_profile_(S, Name).

%!  robot_profile_best_of(+Name:atom, +Members:list) is det.
%
%   Registers Name as the best of Members: its rate for a unit (as a
%   robot's, unit_rate/3, or as a human's, unit_human_rate/3) is the
%   highest rate of its members, robot(P) meaning unit_rate(P, ...) and
%   human(P) unit_human_rate(P, ...), P a profile or `none`.
%   Registering the same members again changes nothing (no new
%   robot_profile_version/2).  A member may not itself be a best-of
%   profile.
%
%   @error domain_error(best_of_members, Members) for an empty list.
%   @error type_error(best_of_member, M) for another term.
%   @error existence_error(robot_profile, P) for an unknown member profile.

robot_profile_best_of(Name, Members) :-
    must_be(atom, Name),
    must_be(list, Members),
    (   Members == [] -> domain_error(best_of_members, Members) ; true ),
    current_store(S),
    maplist(best_member_(S), Members),
    (   profile_best_of_(S, Name, Members0), Members0 == Members
    ->  true
    ;   transaction(( profile_put_(S, Name, []),
                      assertz(profile_best_of_(S, Name, Members)) ))
    ).

best_member_(S, M) :-
    (   M = robot(P) -> true ; M = human(P) -> true ; type_error(best_of_member, M) ),
    must_be(atom, P),
    (   P == none -> true
    ;   profile_(S, P), \+ profile_best_of_(S, P, _) -> true
    ;   existence_error(robot_profile, P)
    ).

best_of_rate_(Ms, U, best(Member, R)) :-
    findall(R0-M, ( member(M, Ms), member_rate_(M, U, R0) ), Pairs),
    best_pair_(Pairs, R-Member).

member_rate_(robot(P), U, R) :- unit_rate(P, U, R).
member_rate_(human(P), U, R) :- unit_human_rate(P, U, R).

% the first pair of the highest rate
best_pair_([P|Ps], Best) :- foldl(better_, Ps, P, Best).
better_(R-M, R0-M0, B) :- ( R > R0 -> B = R-M ; B = R0-M0 ).

bump_version_ :-
    (   retract(profile_version_(V0)) -> true ; V0 = 0 ),
    V is V0 + 1,
    assertz(profile_version_(V)).

%!  robot_profile_version(+Profile, -Version:integer) is det.
%
%   Version changes whenever a profile is added, replaced or dropped
%   (any profile: it is a counter), so that results computed with
%   Profile's rates can tell that they are stale.  0 for `none`.

robot_profile_version(none, 0) :- !.
robot_profile_version(_, V) :-
    (   profile_version_(V0) -> V = V0 ; V = 0 ).

%!  robot_profile(?Name:atom) is nondet.
%
%   Name is a profile of the current store.

robot_profile(Name) :-
    current_store(S),
    profile_(S, Name).

%!  robot_profile_entry(?Name, ?Entry) is nondet.
%
%   Entry (rate/2, override/3 or default/1) belongs to profile Name.

robot_profile_entry(Name, Entry) :-
    current_store(S),
    profile_entry_(S, Name, Entry).

%!  robot_profile_source(?Name, ?File) is nondet.
%
%   Profile Name was read from File.

robot_profile_source(Name, File) :-
    current_store(S),
    profile_source_(S, Name, File).

%!  unit_rate(+Profile, +Unit:integer, -Rate:float) is det.
%
%   Rate is the success rate with which the robot of Profile performs
%   Unit: `none` for the FOON's own weights, else a profile name; the
%   rules are in the module documentation.
%
%   @error existence_error(robot_profile, Profile) for an unknown profile.
%   @error existence_error(foon_unit, Unit) if Unit is not a unit.

unit_rate(Profile, U, Rate) :-
    unit_rate_source(Profile, U, Source),
    source_rate_(Source, Rate).

%!  unit_rate_source(+Profile, +Unit, -Source) is det.
%
%   As unit_rate/3, saying where the rate comes from: override(Object, R),
%   motion(R), foon(R), default(R), assumed(1.0), or best(Member, R)
%   for a best-of profile.

unit_rate_source(Profile, U, Source) :-
    must_be(integer, U),
    (   unit(U, Motion0)
    ->  true
    ;   existence_error(foon_unit, U)
    ),
    (   Profile == none
    ->  (   unit_weight(U, _, R) -> Source = foon(R) ; Source = assumed(1.0) )
    ;   known_profile_(Profile, S),
        (   profile_best_of_(S, Profile, Ms)
        ->  best_of_rate_(Ms, U, Source)
        ;   downcase_atom(Motion0, Motion),
            profile_source_rate_(S, Profile, U, Motion, true, Source)
        )
    ).

%!  unit_human_rate(+Profile, +Unit:integer, -Rate:float) is det.
%
%   Rate is the success rate of a human assistant with Profile (`none`:
%   always 1.0) performing Unit; the FOON's motion-line weights, which
%   are the robot's, do not apply.
%
%   @error existence_error(robot_profile, Profile) for an unknown profile.

unit_human_rate(none, U, Rate) :- !,
    must_be(integer, U),
    Rate = 1.0.
unit_human_rate(Profile, U, Rate) :-
    must_be(integer, U),
    known_profile_(Profile, S),
    (   unit(U, Motion0)
    ->  true
    ;   existence_error(foon_unit, U)
    ),
    (   profile_best_of_(S, Profile, Ms)
    ->  best_of_rate_(Ms, U, Source)
    ;   downcase_atom(Motion0, Motion),
        profile_source_rate_(S, Profile, U, Motion, false, Source)
    ),
    source_rate_(Source, Rate).

known_profile_(Profile, S) :-
    must_be(atom, Profile),
    current_store(S),
    (   profile_(S, Profile)
    ->  true
    ;   existence_error(robot_profile, Profile)
    ).

profile_source_rate_(S, P, U, Motion, UseFoon, Source) :-
    (   findall(R-O, ( profile_entry_(S, P, override(Motion, O, R)),
                       unit_has_label_(U, O) ), Pairs),
        Pairs \== []
    ->  keysort(Pairs, [R-O|_]),
        Source = override(O, R)
    ;   profile_entry_(S, P, rate(Motion, R))
    ->  Source = motion(R)
    ;   UseFoon == true,
        unit_weight(U, _, R)
    ->  Source = foon(R)
    ;   profile_entry_(S, P, default(R))
    ->  Source = default(R)
    ;   Source = assumed(1.0)
    ).

unit_has_label_(U, O) :-
    unit_object(U, _, _, L, _, _),
    downcase_atom(L, O),
    !.

source_rate_(override(_, R), R).
source_rate_(motion(R), R).
source_rate_(foon(R), R).
source_rate_(default(R), R).
source_rate_(assumed(R), R).
source_rate_(best(_, R), R).

%!  unit_duration(+Profile, +Unit:integer, -Seconds:float) is semidet.
%
%   Seconds is how long the performer of Profile (`none`: no profile,
%   the FOON's times only) takes for Unit, by the rules of the module
%   documentation.  Fails when neither the profile nor the FOON says.
%
%   @error existence_error(robot_profile, Profile) for an unknown profile.
%   @error existence_error(foon_unit, Unit) if Unit is not a unit.

unit_duration(Profile, U, D) :-
    unit_duration_source(Profile, U, Source),
    Source \== none,
    arg(_, Source, D), number(D), !.

%!  unit_duration_source(+Profile, +Unit, -Source) is det.
%
%   As unit_duration/3, saying where the duration comes from:
%   override(Object, D), motion(D), foon(D), default(D) or `none`.

unit_duration_source(Profile, U, Source) :-
    must_be(integer, U),
    (   unit(U, Motion0)
    ->  true
    ;   existence_error(foon_unit, U)
    ),
    (   Profile == none
    ->  (   unit_foon_duration(U, D) -> Source = foon(D) ; Source = none )
    ;   known_profile_(Profile, S),
        downcase_atom(Motion0, Motion),
        (   findall(D-O, ( profile_entry_(S, Profile, duration(Motion, O, D)),
                           unit_has_label_(U, O) ), Pairs),
            Pairs \== []
        ->  keysort(Pairs, Sorted),
            last(Sorted, D-O),
            Source = override(O, D)
        ;   profile_entry_(S, Profile, duration(Motion, D))
        ->  Source = motion(D)
        ;   unit_foon_duration(U, D)
        ->  Source = foon(D)
        ;   profile_entry_(S, Profile, default_duration(D))
        ->  Source = default(D)
        ;   Source = none
        )
    ).

%!  unit_foon_duration(+Unit:integer, -Seconds:float) is semidet.
%
%   Seconds is end minus start of Unit's motion line when both are
%   times (`1:10`, `0:29`, `1:02:03`, or plain seconds) and the end is
%   after the start; fails for `Assumed` and other annotations.

unit_foon_duration(U, D) :-
    unit_time(U, A, B),
    time_seconds_(A, SA),
    time_seconds_(B, SB),
    SB > SA,
    D is float(SB - SA).

time_seconds_(T, S) :-
    atom_string(T, Text),
    split_string(Text, ":", " ", Parts),
    Parts \== [],
    length(Parts, N), N =< 3,
    maplist([P, X]>>( catch(number_string(X, P), _, fail), X >= 0 ), Parts, Xs),
    foldl([X, A0, A]>>(A is A0 * 60 + X), Xs, 0, S).

