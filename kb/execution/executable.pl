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
:- use_module(library(assoc), [get_assoc/3, assoc_to_keys/2]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2]).
:- use_module('../core/schema', [node_key/3]).
:- use_module('../retrieval/index', [level_index_/3, ix_id_/3, ix_producers_/3, ix_unit_/4,
                                           ix_most_new_outputs_/2]).
:- use_module('../core/weights', [unit_rate/3, unit_human_rate/3]).
:- use_module(semantics, [unit_effects/3, kitchen_state/4, course_index/3,
                          state_add_indexed_items/5, course_supply/4,
                          executable_order/6, order_search/6, order_budget/1,
                          order_conflict/5, order_counts/5, order_counts_add/4,
                          order_deficit/2]).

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
%   robot(Profile) (to rank restoring units by their rate),
%   kitchen_key(Key) (exec_context/4: a ground term naming Items, which
%   the caller keeps unchanged, so that a query with the same kitchen
%   finds its state without comparing the items).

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
    option(kitchen_key(Key), Options, none),
    kitchen_base_(Level, Key, Items, Base, Courses),
    trie_new(Memo).                             % freed with the context (a blob)

% kitchen_base_(+Level, +Key, +Items, -Base, -Courses): the state of the
% node items, and the course items filed by signature (course_index/3;
% `none` if there are none); the last kitchen's is kept (the goals of a
% kitchen are asked one after another), found again by Key (option
% kitchen_key/1: a kitchen the caller keeps, whose items do not change)
% or, with Key `none`, by comparing the items
kitchen_base_(Level, Key, Items, Base, Courses) :-
    (   nb_current(foon_executable_base, b(Level0, Key0, Items0, Base0, Courses0)),
        Level0 == Level,
        (   Key == none -> Key0 == none, Items0 == Items ; Key0 == Key )
    ->  Base = Base0, Courses = Courses0
    ;   partition([item(I, _)]>>(I = course(_, _, _, _)), Items, CourseItems, Nodes),
        kitchen_state(Level, Nodes, [], Base),
        (   CourseItems == []
        ->  Courses = none
        ;   course_index(Level, CourseItems, Courses)
        ),
        (   ground(Items)
        ->  nb_setval(foon_executable_base, b(Level, Key, Items, Base, Courses))
        ;   true
        )
    ).

% store_memo_(+Level, -Index, -Memo): the level index of the store's units
% and a trie of what depends on them only (a unit's effects, the units that
% restore a key, the most keys a unit adds), kept until the store changes:
% it lives with the level index's generation (index.pl), which every load
% and store_clear/1 renew
store_memo_(Level, Index, Memo) :-
    level_index_(Level, Gen, Index),
    (   nb_current(foon_executable_memo, m(Gen0, Level0, Memo0)),
        Gen0 == Gen, Level0 == Level
    ->  Memo = Memo0
    ;   trie_new(Memo),
        nb_setval(foon_executable_memo, m(Gen, Level, Memo))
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
%       can); a branch of the search that chose them can be cut.  A
%       course item enters as the first need of a tree it stands for, so
%       what the kitchen holds of a kind is counted as the most its items
%       can bring to any tree (course_supply/4): every item that could
%       stand for it.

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

dead_units_(xc(Level, _, Base, Courses, _, Memo), Chosen) :-
    assoc_to_keys(Chosen, Us),
    foldl(hard_uses_(Level, Base, Courses, Memo), Us, Used0, []),
    Used0 = [_|_],
    msort(Used0, Used),
    clumped(Used, Counts),
    member(K-N, Counts),
    trie_lookup(Memo, s(K), Supply),
    N > Supply, !.

% the keys unit U uses up that only run out: of finite supply in the
% kitchen (supply_/6) and brought in by no unit of the FOON; remembered
hard_uses_(Level, Base, Courses, Memo, U, Ks0, Ks) :-
    (   trie_lookup(Memo, u(U), Hard)
    ->  true
    ;   unit_step_(Level, U, s(_, effects(_, _, Changes, _))),
        findall(K, ( member(change(In, _), Changes),
                     node_key(Level, In, K),
                     supply_(Level, Base, Courses, Memo, In, K, Supply),
                     Supply \== inf,
                     key_restorers_(Level, K, []) ), Hard),
        trie_insert(Memo, u(U), Hard)
    ),
    append(Hard, Ks, Ks0).

% supply_(+Level, +Base, +Courses, +Memo, +Node, +Key, -Supply): the most
% objects of Key (Node's) any plan can start with: the node items' count
% and, for a course kitchen, what its items can bring (course_supply/4);
% remembered in Memo as s(Key)
supply_(Level, Base, Courses, Memo, Node, K, Supply) :-
    (   trie_lookup(Memo, s(K), Supply0)
    ->  Supply = Supply0
    ;   (   get_assoc(K, Base, c(_, C0)) -> true ; C0 = 0 ),
        (   Courses == none
        ->  Supply = C0
        ;   C0 == inf
        ->  Supply = inf
        ;   course_supply(Level, Courses, Node, C1),
            ( C1 == inf -> Supply = inf ; Supply is C0 + C1 )
        ),
        trie_insert(Memo, s(K), Supply)
    ).

% The state the steps start from holds the kitchen's node items and the
% course items that stand for the steps' needs; when no order executes,
% the course items that stand for the needs of the units that could
% restore what the steps use up enter too, for the conflict and the
% repair (an item that stands for no need of the steps changes no order:
% only needed objects are looked up, and only changed ones used up).
units_result_(_, [], Result) :- !,
    Result = ordered([]).                       % the kitchen holds the goal
units_result_(xc(Level, GoalKeys, Base, Courses, Options, _), Units, Result) :-
    must_be(list(integer), Units),
    maplist(unit_step_(Level), Units, Steps),
    steps_needs_(Steps, Needs0),
    start_state_(Courses, Level, Needs0, Base, S0),
    order_budget(Budget),
    (   executable_order(Budget, Level, Steps, S0, GoalKeys, Order)
    ->  maplist(step_id_, Order, Ids), Result = ordered(Ids)
    ;   restoring_needs_(Level, Needs0, Needs),
        start_state_(Courses, Level, Needs, Base, S1),
        (   order_conflict(Level, Steps, S1, GoalKeys, Conflict)
        ->  option(repair(Repair), Options, true),
            option(max_repairs(Max), Options, 4),
            (   Repair == true,
                repair_steps_(Max, Budget, Level, Steps, S1, GoalKeys, Options, Conflict,
                              Order, Added)
            ->  maplist(step_id_, Order, Ids), Result = repaired(Ids, Added)
            ;   Result = conflict(Conflict)
            )
        ;   Result = conflict(goal_gone(0, none, none))
        )
    ).

start_state_(none, _, _, Base, Base) :- !.
start_state_(Courses, Level, Needs, Base, S0) :-
    state_add_indexed_items(Level, Courses, Needs, Base, S0).

% unit_step_(+Level, +Unit, -Step): s(Unit, Effects), the effects
% (unit_effects/3) made once per store
unit_step_(Level, U, s(U, E)) :-
    store_memo_(Level, _, Memo),
    (   trie_lookup(Memo, e(U), E0)
    ->  E = E0
    ;   unit_effects(Level, U, E),
        trie_insert(Memo, e(U), E)
    ).
step_id_(s(Id, _), Id).

steps_needs_(Steps, Needs) :-
    findall(N, ( member(s(_, effects(Ns, _, _, _)), Steps), member(N, Ns) ), Needs).

% the inputs of the units that could restore what the steps use up, so
% kitchen items they need enter the state too
restoring_needs_(Level, Needs0, Needs) :-
    findall(N, ( member(X, Needs0), restorer_(Level, X, R),
                 unit_step_(Level, R, s(_, effects(Ins, _, _, _))), member(N, Ins) ), More),
    append(Needs0, More, Needs).

% R makes an object of X's key from something else of X's label: a unit
% that outputs X's key and has no input of it
restorer_(Level, X, R) :-
    node_key(Level, X, K),
    key_restorers_(Level, K, Rs),
    member(R, Rs).

% key_restorers_(+Level, +Key, -Units): the units of the level index
% (one per class of equal units, index.pl) that output Key and have no
% input of it, by unit id; made once per store and key
key_restorers_(Level, K, Rs) :-
    store_memo_(Level, Index, Memo),
    (   trie_lookup(Memo, r(K), Rs0)
    ->  Rs = Rs0
    ;   ix_id_(Index, K, Id),
        ix_producers_(Index, Id, Us),
        findall(U, ( member(U, Us),
                     ix_unit_(Index, U, In, _),
                     \+ memberchk(Id, In) ), Rs),
        trie_insert(Memo, r(K), Rs)
    ).

% repair_steps_(+Max, !Budget, +Level, +Steps, +State0, +GoalKeys, +Options,
%               +Conflict, -Order, -Added): up to Max units of the FOON added
%               to Steps (repair_/8) so that they execute in Order
repair_steps_(Max, Budget, Level, Steps, S0, GoalKeys, Options, Conflict, Order, Added) :-
    option(robot(Robot), Options, none),
    store_memo_(Level, Index, Memo),
    (   trie_lookup(Memo, most_new, Most)
    ->  true
    ;   ix_most_new_outputs_(Index, Most),
        trie_insert(Memo, most_new, Most)
    ),
    Fall is Most + 1,
    order_counts(Level, Steps, S0, GoalKeys, Counts),
    trie_new(Tried),
    (   repair_(Max, rp(Budget, Level, S0, GoalKeys, Robot, Fall, Tried),
                Steps, Counts, [], Conflict, Order, Added)
    ->  trie_destroy(Tried)
    ;   trie_destroy(Tried), fail
    ).

% repair_(+Left, +Context, +Steps, +Counts, +Added0, +Conflict, -Order, -Added):
% insert a unit that restores the object step I needs and step J used up
% (the best rated first) before step I, and order again; when the steps
% still conflict, repair the new conflict, up to Left units.  The search
% over added units is bounded: every attempt costs one expansion of the
% shared order budget; each set of added units is tried once (the order
% search tries every order, so where a unit went in changes only which
% conflict comes next); and an attempt whose counts (order_counts/5) miss
% more than the units left can make up is dropped before any search: one
% added unit lowers the deficit by at most Fall (the most keys a unit of
% the FOON adds, plus 1 for the goal), and with no unit left it must be 0.
repair_(Left, RC, Steps, Counts, Added0, conflict(I, _, X, J, _, _), Order, Added) :-
    Left > 0, J > 0,
    RC = rp(Budget, Level, S0, GoalKeys, Robot, Fall, Tried),
    findall(NR-R, ( restorer_(Level, X, R), unit_rate(Robot, R, Rate), NR is -Rate ), Rs0),
    keysort(Rs0, Rs),
    Left1 is Left - 1,
    member(_-R, Rs),
    (   arg(1, Budget, B0), B0 > 0
    ->  B is B0 - 1, nb_setarg(1, Budget, B)
    ;   !, fail
    ),
    msort([R|Added0], Set),
    \+ trie_lookup(Tried, Set, _),
    trie_insert(Tried, Set, tried),
    unit_step_(Level, R, RS),
    order_counts_add(Level, RS, Counts, Counts1),
    order_deficit(Counts1, Deficit),
    Deficit =< Left1 * Fall,
    I0 is I - 1,
    length(Before, I0),
    append(Before, After, Steps),
    append(Before, [RS|After], Steps1),
    (   Deficit =:= 0,
        order_search(Budget, Level, Steps1, S0, GoalKeys, Order)
    ->  Added = [R]
    ;   Left1 > 0,
        order_conflict(Level, Steps1, S0, GoalKeys, C1),
        C1 \= conflict(I, _, X, _, _, _),
        repair_(Left1, RC, Steps1, Counts1, [R|Added0], C1, Order, Added1),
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
