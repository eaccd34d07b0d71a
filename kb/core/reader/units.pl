:- module(foon_reader_units,
          [ unit_step/8,                % +Line, +Ctx, +N, +Text, +S0, -S, +Acc0, -Acc
            unit_finish/7               % +State, +Ctx, +N, +LastText, +How, +Acc0, -Acc
          ]).
:- use_module(library(lists), [reverse/2]).
:- use_module(library(apply), [maplist/3]).
:- use_module(limits, [foon_limit/2]).
:- use_module(messages, [foon_syntax_error/4]).

/** <module> FOON lines into units

The state machine of the reader: the classified lines of a file, in
order, become units, each handed to the fold's goal as soon as its `//`
is read.  Degenerate units (no motion line, no outputs) are skipped and
a file that looks cut off is noted, each with an item
`warning(Line, Reason)`; with strict(true) each is a syntax error
instead.

Ctx is ctx(Name, Strict, Goal): the source's name, `true` or `false`,
and the goal called as call(Goal, Item, Acc0, Acc).  The state is
st(none) between units, st(origins(PairsRev)) between units after
`# foonlogic-from:` lines, or
st(u(Phase, Inputs, Object, Motion, Outputs, at(FirstLine, Origins)))
inside one, Phase being `inputs` or `outputs`, Object the object being
read (o0(obj(Label, StatesRev, IngrRev, Extras), NStates) or none), the
lists reversed.
*/

%!  unit_finish(+State, +Ctx, +N:integer, +LastText, +How, +Acc0, -Acc) is det.
%
%   The file ended before line N, in State; How is `ended` or
%   `unterminated` (no line end after the last line, a warning).  A unit
%   still open is closed (and a warning says that `//` is missing).

unit_finish(State, Ctx, N, Last, How, Acc0, Acc) :-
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
    ->  foon_syntax_error(Reason, Name, Line, Text)
    ;   call(Goal, warning(Line, Reason), Acc0, Acc)
    ).

%!  unit_step(+Line, +Ctx, +N:integer, +Text, +S0, -S, +Acc0, -Acc) is det.
%
%   Line (classify_line/4 of dialect.pl), line N with text Text, takes
%   the reader from state S0 to S, handing the items it completes (a
%   unit, a source URL, a provenance comment, a warning) to the goal of
%   Ctx.
%
%   @error syntax_error(foon(Reason)) for a line out of place.

unit_step(blank, _, _, _, S, S, A, A).
unit_step(comment, _, _, _, S, S, A, A).
unit_step(source(Url), ctx(_, _, Goal), _, _, S, S, A0, A) :-
    call(Goal, source(Url), A0, A).
unit_step(origin_file(F, U), ctx(_, _, Goal), _, _, S, S, A0, A) :-
    call(Goal, origin_file(F, U), A0, A).
unit_step(origin_url(F, Url), ctx(_, _, Goal), _, _, S, S, A0, A) :-
    call(Goal, origin_url(F, Url), A0, A).
unit_step(origin(F, L), _, _, _, S0, S, A, A) :-
    (   S0 = st(none)
    ->  S = st(origins([F-L]))
    ;   S0 = st(origins(Os))
    ->  S = st(origins([F-L|Os]))
    ;   S = S0                              % inside a unit: a comment
    ).
unit_step(end, Ctx, N, Text, S0, S, A0, A) :-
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
unit_step(object(O), _, N, _, S0, st(u(Phase, In, o0(O, 0), Mo, Out, First)), A, A) :-
    (   between_units_(S0, OsRev)
    ->  Phase = inputs, In = [], Mo = none, Out = [],
        reverse(OsRev, Os),
        First = at(N, Os)
    ;   S0 = st(u(Phase, In0, Obj0, Mo, Out0, First)),
        push_object_(Phase, Obj0, In0, Out0, In, Out)
    ).
unit_step(state(St), ctx(Name, _, _), N, Text, S0, S, A, A) :-
    (   S0 = st(u(Phase, In, Obj0, Mo, Out, First)),
        Obj0 \== none
    ->  add_state_(Obj0, St, Name, N, Text, Obj),
        S = st(u(Phase, In, Obj, Mo, Out, First))
    ;   foon_syntax_error(state_before_object, Name, N, Text)
    ).
unit_step(motion(M), ctx(Name, _, _), N, Text, S0, S, A, A) :-
    (   S0 = st(u(Phase, In0, Obj0, Mo, Out0, First))
    ->  (   Phase == outputs
        ->  foon_syntax_error(two_motions(Mo), Name, N, Text)
        ;   push_object_(inputs, Obj0, In0, Out0, In, _),
            S = st(u(outputs, In, none, M, Out0, First))
        )
    ;   foon_syntax_error(motion_before_inputs, Name, N, Text)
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
    ;   foon_syntax_error(too_many_states(L, Max), Name, N, Text)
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
    ->  foon_syntax_error(no_inputs, Name, N, Text)
    ;   Why = none
    ),
    (   Why \== none
    ->  (   Strict == true
        ->  foon_syntax_error(Why, Name, N, Text)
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
    ;   foon_syntax_error(too_many_ingredients(L, Max), Name, N, Text)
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
