:- module(foon_executable,
          [ executable_units/5,         % +Units, +Items, +GoalKeys, +Options, -Result
            exec_context/4,             % +Items, +GoalKeys, +Options, -Context
            context_units/3,            % +Context, +Units, -Result
            search_check/2,             % +Context, +Question
            steps_probability/5         % +Units, +Options, +M, -Probability, -Performers
          ]).
:- use_module(library(apply), [maplist/3, foldl/4, partition/4]).
:- use_module(library(yall)).
:- use_module(library(lists), [member/2, append/3, nth1/3, clumped/2]).
:- use_module(library(solution_sequences), [distinct/2]).
:- use_module(library(assoc), [get_assoc/3, assoc_to_keys/2]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2]).
:- use_module('../core/schema', [node_key/3, unit_inputs/2, unit_object/6]).
:- use_module('../core/weights', [unit_rate/3, unit_human_rate/3]).
:- use_module(semantics, [unit_effects/3, kitchen_state/4, state_add_needed_items/5,
                          executable_order/6, order_budget/1, order_conflict/5]).

/** <module> Task trees that execute: retrieval's post-pass and the search's check

A task tree (retrieval.pl) is found with a kitchen that only grows; under
the execution semantics of semantics.pl objects are used up.
executable_units/5 puts a tree's units in an order that executes, or
repairs it with units that restore a used-up object (washing the knife),
or describes the conflict; retrieval_api.pl applies it to every tree it
returns.  The optimal search asks the same of each tree that could beat
its best so far (search_check/2, through retrieval's option
semantics(Check)), with the kitchen's part made once per query
(exec_context/4) and each tree's answer remembered.  steps_probability/5
is the M-human-steps rule on a plan with repeated or added steps.
docs/semantics.md states it for people.
*/

%!  executable_units(+Units:list, +Items:list, +GoalKeys:list, +Options, -Result) is det.
%
%   Puts the FOON units Units (a task tree, in an order valid when
%   nothing is used up) in an order that executes under this semantics
%   from the kitchen Items (`item(KitchenItem, Count)`, see
%   kitchen_state/4), repairing it with units that restore a used-up
%   object when no order exists.  Result is
%
%     - `ordered(Order)`: Order, a permutation of Units, executes;
%     - `repaired(Order, Added)`: Order holds Units and the restoring
%       units Added (a unit may be added more than once) and executes;
%     - `conflict(Conflict)`: neither; Conflict (order_conflict/5) is
%       what goes wrong in the given order.
%
%   Options: level(L) (3), repair(Bool) (true), max_repairs(N) (4),
%   robot(Profile) (to rank restoring units by their rate).

executable_units(Units, Items, GoalKeys, Options, Result) :-
    exec_context(Items, GoalKeys, Options, Ctx),
    context_units(Ctx, Units, Result).

%!  exec_context(+Items:list, +GoalKeys:list, +Options, -Context) is det.
%
%   The part of executable_units/5 that depends on the kitchen only,
%   made once for the many trees of one query: the state
%   of the node items (an item that is a node enters under its own key,
%   whatever the tree needs), the course items (which enter as the first
%   need they stand for, so per tree) and a memo of the results by the
%   list of units.  Options as executable_units/5.  (The optimal search
%   checks each tree that would improve on its best: search_check/2.)

exec_context(Items, GoalKeys, Options, xc(Level, GoalKeys, Base, Courses, Options, Memo)) :-
    must_be(list, Items),
    must_be(list, GoalKeys),
    option(level(Level), Options, 3),
    kitchen_base_(Level, Items, Base, Courses),
    trie_new(Memo).                             % freed with the context (a blob)

% kitchen_base_(+Level, +Items, -Base, -Courses): the state of the node
% items and the course items; the last kitchen's is kept (the goals of a
% kitchen are asked one after another)
kitchen_base_(Level, Items, Base, Courses) :-
    (   nb_current(foon_executable_base, b(Level0, Items0, Base0, Courses0)),
        Level0 == Level,
        Items0 == Items
    ->  Base = Base0, Courses = Courses0
    ;   partition([item(I, _)]>>(I = course(_, _, _, _)), Items, Courses, Nodes),
        kitchen_state(Level, Nodes, [], Base),
        (   ground(Items)
        ->  nb_setval(foon_executable_base, b(Level, Items, Base, Courses))
        ;   true
        )
    ).

%!  context_units(+Context, +Units:list, -Result) is det.
%
%   executable_units/5 of Units from the kitchen and goal of Context
%   (exec_context/4), remembered: the same Units again cost a look-up.

context_units(xc(_, _, _, _, _, Memo), Units, Result) :-
    trie_lookup(Memo, r(Units), Result0), !,
    Result = Result0.
context_units(Ctx, Units, Result) :-
    units_result_(Ctx, Units, Result),
    Ctx = xc(_, _, _, _, _, Memo),
    trie_insert(Memo, r(Units), Result).

%!  search_check(+Context, +Question) is semidet.
%
%   What the optimal search asks of the semantics (retrieval's option
%   semantics(Check), Check = search_check(Context)):
%
%     - `value(Units, M, Probability, Value)`: the value of a task tree
%       of Units (Probability: its P_M) under this semantics:
%       Probability if an order of Units executes, the probability of
%       the repaired plan (steps_probability/5, the restoring units
%       counted) if a repair does; fails if the tree conflicts;
%     - `dead(Chosen)` (Chosen an assoc whose keys are units): true if
%       every set of units holding them conflicts: they use up more
%       objects of some kind than the kitchen holds, and no unit of the
%       FOON brings one in (so neither a tree's other units nor a repair
%       can); a branch of the search that chose them can be cut.  Only
%       for kitchens of node items (a course item enters as what a tree
%       needs): with one, nothing is dead.

search_check(Ctx, dead(Chosen)) :-
    dead_units_(Ctx, Chosen).
search_check(Ctx, value(Units, M, Prob, Value)) :-
    context_units(Ctx, Units, R),
    (   R = ordered(_)
    ->  Value = Prob
    ;   R = repaired(Ids, _),
        Ctx = xc(_, _, _, _, Options, _),
        steps_probability(Ids, Options, M, Value, _)
    ).

dead_units_(xc(Level, _, Base, [], _, Memo), Chosen) :-
    assoc_to_keys(Chosen, Us),
    foldl(hard_uses_(Level, Base, Memo), Us, Used0, []),
    Used0 = [_|_],
    msort(Used0, Used),
    clumped(Used, Counts),
    member(K-N, Counts),
    (   get_assoc(K, Base, c(_, C)) -> N > C ; true ), !.

% the keys unit U uses up that only run out: of finite count in the
% kitchen (or none) and brought in by no unit of the FOON; remembered
hard_uses_(Level, Base, Memo, U, Ks0, Ks) :-
    (   trie_lookup(Memo, u(U), Hard)
    ->  true
    ;   unit_effects(Level, U, effects(_, _, Changes, _)),
        findall(K, ( member(change(In, _), Changes),
                     node_key(Level, In, K),
                     \+ get_assoc(K, Base, c(_, inf)),
                     \+ brought_in_(Level, Memo, K) ), Hard),
        trie_insert(Memo, u(U), Hard)
    ),
    append(Hard, Ks, Ks0).

% some unit of the FOON outputs an object of key K that is not its input
brought_in_(Level, Memo, K) :-
    (   trie_lookup(Memo, a(K), Answer)
    ->  true
    ;   key_label_(Level, K, Label),
        (   unit_object(U, output, _, Label, Ss, Is),
            node_key(Level, node(Label, Ss, Is), K),
            unit_inputs(U, Ins),
            \+ ( member(I, Ins), node_key(Level, I, K) )
        ->  Answer = true
        ;   Answer = false
        ),
        trie_insert(Memo, a(K), Answer)
    ),
    Answer == true.

key_label_(1, L, L).
key_label_(2, L-_, L).
key_label_(3, node(L, _, _), L).

units_result_(_, [], Result) :- !,
    Result = ordered([]).                       % the kitchen holds the goal
units_result_(xc(Level, GoalKeys, Base, Courses, Options, _), Units, Result) :-
    must_be(list(integer), Units),
    maplist(unit_step_(Level), Units, Steps),
    (   Courses == []
    ->  S0 = Base
    ;   steps_needs_(Steps, Needs0),
        restoring_needs_(Level, Needs0, Needs),
        state_add_needed_items(Level, Courses, Needs, Base, S0)
    ),
    order_budget(Budget),
    (   executable_order(Budget, Level, Steps, S0, GoalKeys, Order)
    ->  maplist(step_id_, Order, Ids), Result = ordered(Ids)
    ;   order_conflict(Level, Steps, S0, GoalKeys, Conflict)
    ->  option(repair(Repair), Options, true),
        option(max_repairs(Max), Options, 4),
        (   Repair == true,
            repair_(Max, Budget, Level, Steps, S0, GoalKeys, Options, Conflict, Order, Added)
        ->  maplist(step_id_, Order, Ids), Result = repaired(Ids, Added)
        ;   Result = conflict(Conflict)
        )
    ;   Result = conflict(goal_gone(0, none, none))
    ).

unit_step_(Level, U, s(U, E)) :- unit_effects(Level, U, E).
step_id_(s(Id, _), Id).

steps_needs_(Steps, Needs) :-
    findall(N, ( member(s(_, effects(Ns, _, _, _)), Steps), member(N, Ns) ), Needs).

% the inputs of the units that could restore what the steps use up, so
% kitchen items they need enter the state too
restoring_needs_(Level, Needs0, Needs) :-
    findall(N, ( member(X, Needs0), restorer_(Level, X, R),
                 unit_inputs(R, Ins), member(N, Ins) ), More),
    append(Needs0, More, Needs).

% R makes an object of X's key from something else of X's label
restorer_(Level, X, R) :-
    X = node(Label, _, _),
    node_key(Level, X, K),
    distinct(R, ( unit_object(R, output, _, Label, Ss, Is),
                  node_key(Level, node(Label, Ss, Is), K) )),
    unit_inputs(R, Ins),
    \+ ( member(I, Ins), node_key(Level, I, K) ).

% repair_(+Left, ..., +Conflict, -Order, -Added): insert a restoring unit
% before the step whose needed object was used up, and order again
repair_(Left, Budget, Level, Steps, S0, GoalKeys, Options, conflict(I, _, X, J, _, _),
        Order, Added) :-
    Left > 0, J > 0,
    arg(1, Budget, B), B > 0,
    option(robot(Robot), Options, none),
    findall(NR-R, ( restorer_(Level, X, R), unit_rate(Robot, R, Rate), NR is -Rate ), Rs0),
    keysort(Rs0, Rs),
    member(_-R, Rs),
    unit_step_(Level, R, RS),
    I0 is I - 1,
    length(Before, I0),
    append(Before, After, Steps),
    append(Before, [RS|After], Steps1),
    (   executable_order(Budget, Level, Steps1, S0, GoalKeys, Order)
    ->  Added = [R]
    ;   order_conflict(Level, Steps1, S0, GoalKeys, C1),
        C1 \= conflict(I, _, X, _, _, _),
        Left1 is Left - 1,
        repair_(Left1, Budget, Level, Steps1, S0, GoalKeys, Options, C1, Order, Added1),
        Added = [R|Added1]
    ), !.

times_(F, P0, P) :- P is P0 * F.

%!  steps_probability(+Units:list, +Options, +M:integer, -Probability, -Performers:list) is semidet.
%
%   The success probability of a plan of Units (repeats allowed) with M
%   human steps: the M steps of the lowest robot rate (ties: higher
%   human rate first, then earlier) go to the human (section 7.3), the
%   product of the performers' rates.  Performers lists `robot` or
%   `human` per step.  Fails if M is not below the number of steps
%   (except 0 of 0).  Options: robot(P), human(P).

steps_probability(Units, Options, M, Prob, Performers) :-
    option(robot(Robot), Options, none),
    option(human(HumanP), Options, none),
    length(Units, N),
    (   N =:= 0
    ->  M =:= 0, Prob = 1.0, Performers = []
    ;   M < N,
        findall(k(R, NH, I)-(R-H),
                ( nth1(I, Units, U), unit_rate(Robot, U, R),
                  unit_human_rate(HumanP, U, H), NH is -H ), Ks),
        msort(Ks, Sorted),
        length(HumanKs, M),
        append(HumanKs, _, Sorted),
        findall(I, member(k(_, _, I)-_, HumanKs), HumanIs),
        findall(Pf-F, ( member(k(_, _, I)-(R-H), Ks),
                        (   memberchk(I, HumanIs) -> Pf = human, F = H ; Pf = robot, F = R ) ),
                PFs),
        pairs_values(PFs, Fs),
        foldl(times_, Fs, 1.0, Prob),
        findall(Pf, member(Pf-_, PFs), Performers)
    ).
