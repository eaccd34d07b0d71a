:- module(foon_semantics,
          [ step_effects/4,             % +Level, +Inputs, +Outputs, -Effects
            unit_effects/3,             % +Level, +Unit, -Effects
            kitchen_state/4,            % +Level, +Items, +Needs, -State
            state_add_items/5,          % +Level, +Items, +Needs, +State0, -State
            state_add_needed_items/5,   % +Level, +Items, +Needs, +State0, -State
            course_index/3,             % +Level, +Items, -CourseIndex
            state_add_indexed_items/5,  % +Level, +CourseIndex, +Needs, +State0, -State
            course_supply/4,            % +Level, +CourseIndex, +Node, -Count
            kitchen_item_node/4,        % +Level, +Item, +Needs, -Node
            state_items/2,              % +State, -Items
            state_has/3,                % +Level, +State, +Node
            state_missing/4,            % +Level, +State, +Effects, -Missing
            state_apply/6,              % +Level, +State0, +Effects, -State, -Added, -Removed
            executable_order/5,         % +Level, +Steps, +State0, +GoalKeys, -Order
            order_conflict/5,           % +Level, +Steps, +State0, +GoalKeys, -Conflict
            executable_order/6,         % +Budget, +Level, +Steps, +State0, +GoalKeys, -Order
            order_search/6,             % +Budget, +Level, +Steps, +State0, +GoalKeys, -Order
            order_counts/5,             % +Level, +Steps, +State0, +GoalKeys, -Counts
            order_counts_add/4,         % +Level, +Step, +Counts0, -Counts
            order_deficit/2,            % +Counts, -Deficit
            order_budget/1,             % -Budget
            conflict_text/2             % +Conflict, -Text
          ]).
:- use_module(library(apply), [maplist/3, foldl/4, include/3, exclude/3]).
:- use_module(library(lists), [member/2, append/3, reverse/2, nth1/3, subtract/3]).
:- use_module(library(ordsets), [ord_memberchk/2]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3, del_assoc/4,
                               assoc_to_values/2, list_to_assoc/2, assoc_to_list/2]).
:- use_module(library(pairs), [group_pairs_by_key/2]).
:- use_module(library(error), [must_be/2]).
:- use_module('../core/schema', [node_key/3, unit_inputs/2, unit_outputs/2, state_relative/2]).
:- use_module('../retrieval/matching', [kitchen_item_matches/3, node_text/2, item_/2]).

:- create_prolog_flag(foonlogic_order_max_nodes, 5000, [type(integer), keep(true)]).

/** <module> Execution semantics: what a functional unit does to the kitchen

One definition, used by retrieval's post-pass and optimal search
(executable.pl: executable_units/5, search_check/2), the simulator (foonlogic.execution, through semantics_api.pl) and the PDDL
export (foonlogic.pddl, from unit_effects/3).  docs/semantics.md states
it for people; in short, with objects compared by their key at level L
(node_key/3):

  - a unit *needs* its inputs: each must be present to start it;
  - an input that reappears identical among the outputs is *kept*
    (a tool put back, a pot left on the stove);
  - an input whose label reappears among the outputs in other states
    or with other ingredients is *changed*: it is gone after the unit
    and the output is there (knife [clean] -> knife [dirty]);
  - an input whose label is not among the outputs is *kept*: FOON
    annotations leave out tools they do not change (bowl, spoon,
    cutting board are most of the 640 such inputs of the sample corpus),
    so reading them as used up would break most recipes;
  - every output that is not a kept input comes in.

The kitchen is a multiset: an item listed twice is two objects (two
bowls [empty]); an item marked `unlimited` (faucet water, salt in a
shaker) is never used up, so changing it leaves it where it was.

Effects are `effects(Needs, Keeps, Changes, Adds)`: Needs the inputs (one
per key), Keeps those left as they are, Changes `change(In, Out)` pairs
(Out the first output of In's label that is no input), Adds the outputs
that come in.  A state is an assoc from key to `c(Node, Count)`, Count
a positive integer or `inf`.
*/

%!  step_effects(+Level:integer, +Inputs:list, +Outputs:list, -Effects) is det.
%
%   Effects of a step with these input and output nodes at Level.

step_effects(Level, Inputs, Outputs, effects(Needs, Keeps, Changes, Adds)) :-
    must_be(oneof([1, 2, 3]), Level),
    must_be(list, Inputs),
    must_be(list, Outputs),
    distinct_keys_(Level, Inputs, Needs),
    distinct_keys_(Level, Outputs, Outs),
    maplist(node_key(Level), Needs, InKeys),
    exclude(key_in_(Level, InKeys), Outs, Adds),
    maplist(node_key(Level), Outs, OutKeys),
    effects_(Needs, Level, OutKeys, Adds, Keeps, Changes).

effects_([], _, _, _, [], []).
effects_([N|Ns], Level, OutKeys, Adds, Keeps, Changes) :-
    node_key(Level, N, K),
    N = node(Label, _, _),
    (   memberchk(K, OutKeys)
    ->  Keeps = [N|Keeps1], Changes = Changes1
    ;   member(Out, Adds), Out = node(Label, _, _)
    ->  Keeps = Keeps1, Changes = [change(N, Out)|Changes1]
    ;   Keeps = [N|Keeps1], Changes = Changes1
    ),
    effects_(Ns, Level, OutKeys, Adds, Keeps1, Changes1).

key_in_(Level, Keys, N) :-
    node_key(Level, N, K),
    memberchk(K, Keys).

distinct_keys_(Level, Nodes, Distinct) :-
    foldl(distinct_key_(Level), Nodes, []-[], _-Rev),
    reverse(Rev, Distinct).

distinct_key_(Level, N, Ks0-Ns0, Ks-Ns) :-
    node_key(Level, N, K),
    (   memberchk(K, Ks0) -> Ks = Ks0, Ns = Ns0 ; Ks = [K|Ks0], Ns = [N|Ns0] ).

%!  unit_effects(+Level:integer, +Unit:integer, -Effects) is det.
%
%   The effects of FOON unit Unit (step_effects/4 of its objects).

unit_effects(Level, U, Effects) :-
    must_be(integer, U),
    unit_inputs(U, Ins),
    unit_outputs(U, Outs),
    step_effects(Level, Ins, Outs, Effects).

%!  kitchen_state(+Level, +Items:list, +Needs:list, -State) is det.
%
%   The state of a kitchen of Items, each `item(KitchenItem, Count)`
%   with Count a positive integer or `inf` (unlimited) and KitchenItem a
%   node/3 or a course-form course/4 term, entering as
%   kitchen_item_node/4 says.  Items of one key add up.

kitchen_state(Level, Items, Needs, State) :-
    empty_assoc(S0),
    state_add_items(Level, Items, Needs, S0, State).

%!  state_add_items(+Level, +Items:list, +Needs:list, +State0, -State) is det.
%
%   State is State0 with the kitchen items Items (as kitchen_state/4).

state_add_items(Level, Items, Needs, S0, State) :-
    must_be(list, Items),
    needs_index_(Level, Needs, Index),
    foldl(add_item_(Level, Index), Items, S0, State).

%!  state_add_needed_items(+Level, +Items:list, +Needs:list, +State0, -State) is det.
%
%   As state_add_items/5, but only the items that stand for one of Needs
%   enter (the post-pass's steps need nothing else: Needs holds every
%   need of the steps and of their restoring units).  It scans every item;
%   the post-pass uses its indexed form below (course_index/3 once per
%   kitchen, state_add_indexed_items/5 per tree), and this scan is the
%   reference that form is tested against (tests/semantics.plt).

state_add_needed_items(Level, Items, Needs, S0, State) :-
    must_be(list, Items),
    needs_index_(Level, Needs, Index),
    foldl(add_needed_item_(Level, Index), Items, S0, State).

%!  course_index(+Level, +Items:list, -CourseIndex) is det.
%!  state_add_indexed_items(+Level, +CourseIndex, +Needs:list, +State0, -State) is det.
%
%   state_add_needed_items/5 in two halves, for the many trees of one
%   kitchen: course_index/3 files each item of Items (as there) under its
%   signature, once per kitchen; state_add_indexed_items/5 adds the items
%   that stand for one of Needs, looking up each signature of the needs
%   instead of each item of the kitchen (a tree has tens of needs, a course
%   kitchen a thousand items).  The state is the same: an item enters as
%   the first need it stands for, the items in kitchen order.

course_index(Level, Items, ix(Index)) :-
    must_be(list, Items),
    findall(Sig-(P-Count), ( nth1(P, Items, item(Item, Count)),
                             item_(Item, Canon),
                             item_signature_(Level, Canon, Sig) ), Pairs0),
    keysort(Pairs0, Pairs),
    group_pairs_by_key(Pairs, Groups),
    list_to_assoc(Groups, Index).

state_add_indexed_items(Level, ix(CIndex), Needs, S0, S) :-
    needs_index_(Level, Needs, NIndex),
    assoc_to_list(NIndex, SigNodes),
    findall(P-(Node-Count), ( member(Sig-Node, SigNodes),
                              get_assoc(Sig, CIndex, PCs),
                              member(P-Count, PCs) ), Hits0),
    keysort(Hits0, Hits),
    foldl(add_hit_(Level), Hits, S0, S).

add_hit_(Level, _-(Node-Count), S0, S) :-
    add_count_(Level, Node, Count, S0, S).

%!  course_supply(+Level, +CourseIndex, +Node, -Count) is det.
%
%   The most objects of Node's key the course items of CourseIndex
%   (course_index/3) can bring into any plan: the sum of the counts of the
%   items that stand for Node (each item enters as one need, so no plan
%   has more), `inf` if one is unlimited, 0 if none stands for it.

course_supply(Level, ix(CIndex), Node, Count) :-
    findall(Sig, need_signature_(Level, Node, Sig), Sigs0),
    sort(Sigs0, Sigs),
    foldl(sig_supply_(CIndex), Sigs, 0, Count).

sig_supply_(CIndex, Sig, C0, C) :-
    (   get_assoc(Sig, CIndex, PCs)
    ->  foldl(pos_count_add_, PCs, C0, C)
    ;   C = C0
    ).

pos_count_add_(_-N, C0, C) :- count_add_(C0, N, C).

add_needed_item_(Level, Index, item(Item, Count), S0, S) :-
    (   indexed_need_(Level, Index, Item, Node)
    ->  add_count_(Level, Node, Count, S0, S)
    ;   S = S0
    ).

% needs_index_(+Level, +Needs, -Index): an assoc from the *signature* of
% a kitchen item to the first need (in the order of Needs) that such an
% item stands for (kitchen_item_matches/3), so that each item is one
% look-up, not a match against every need of its label (a 1,200-item
% course kitchen against a tree's needs and the inputs of their restoring
% units was 80% of a warm query).  A node item stands for the needs of
% its key: signature k(Key).  A course item course(CL, CSs, CIs, CC)
% stands for node(L, Ss, Is) when L in lower case is CL and, at levels 2
% and 3, CC is one of the need's related objects (none if it has none),
% its plain states are CSs (or, for a need with ingredients, CSs and one
% more), and at level 3 Is is CIs: signature c(CL, CSs, CC, CIs) (CIs
% `any` at level 2), or c1(CL) at level 1 -- item_key_match_/3 of
% retrieval/matching.pl, read the other way round.
needs_index_(Level, Needs, Index) :-
    findall(Sig-(I-N), ( nth1(I, Needs, N), need_signature_(Level, N, Sig) ), Pairs0),
    msort(Pairs0, Pairs),
    first_per_key_(Pairs, Firsts),
    list_to_assoc(Firsts, Index).

first_per_key_([], []).
first_per_key_([K-(_-N)|Ps], [K-N|Fs]) :-
    skip_key_(Ps, K, Rest),
    first_per_key_(Rest, Fs).

skip_key_([K0-_|Ps], K, Rest) :- K0 == K, !, skip_key_(Ps, K, Rest).
skip_key_(Ps, _, Ps).

need_signature_(Level, N, k(K)) :-
    node_key(Level, N, K).
need_signature_(Level, node(L, Ss, Is), Sig) :-
    downcase_atom(L, CL),
    (   Level =:= 1
    ->  Sig = c1(CL)
    ;   include(atom, Ss, Plain),
        findall(R, ( member(S, Ss), state_relative(S, R) ), Rels),
        (   Rels == [] -> C = none ; member(C, Rels) ),
        (   CSs = Plain
        ;   Is \== [],
            member(X, Plain),
            subtract(Plain, [X], CSs)
        ),
        ( Level =:= 3 -> IsK = Is ; IsK = any ),
        Sig = c(CL, CSs, C, IsK)
    ).

item_signature_(Level, node(L, Ss, Is), k(K)) :- !,
    node_key(Level, node(L, Ss, Is), K).
item_signature_(1, course(CL, _, _, _), c1(CL)) :- !.
item_signature_(Level, course(CL, CSs, CIs, CC), c(CL, CSs, CC, IsK)) :-
    ( Level =:= 3 -> IsK = CIs ; IsK = any ).

add_item_(Level, Index, item(Item, Count), S0, S) :-
    (   indexed_need_(Level, Index, Item, N)
    ->  Node = N
    ;   kitchen_item_node(Level, Item, [], Node)
    ),
    add_count_(Level, Node, Count, S0, S).

% indexed_need_(+Level, +Index, +Item, -Node): the first need Item stands
% for (needs_index_/3), failing if none; a bad item is a type error
indexed_need_(Level, Index, Item, Node) :-
    item_(Item, Canon),
    item_signature_(Level, Canon, Sig),
    get_assoc(Sig, Index, Node).

% add_count_(+Level, +Node, +Count, +State0, -State): Count more objects of
% Node's key (the node first seen stays the key's node)
add_count_(Level, Node, Count, S0, S) :-
    node_key(Level, Node, K),
    (   get_assoc(K, S0, c(N0, C0))
    ->  count_add_(C0, Count, C), put_assoc(K, S0, c(N0, C), S)
    ;   put_assoc(K, S0, c(Node, Count), S)
    ).

%!  kitchen_item_node(+Level, +Item, +Needs:list, -Node) is det.
%
%   The object kitchen item Item is in a plan whose steps need Needs:
%   the first node of Needs it stands for (kitchen_item_matches/3),
%   else itself; a course-form item `course(L, Ss, Is, C)` then becomes
%   `node(L, Ss + [in(C)], Is)` (no `in` state when C is `none`).

kitchen_item_node(Level, Item, Needs, Node) :-
    (   member(N, Needs), kitchen_item_matches(Level, Item, N)
    ->  Node = N
    ;   Item = course(L, Ss, Is, C)
    ->  (   C == none -> Ss1 = Ss ; Ss1 = [in(C)|Ss] ),
        sort(Ss1, Ss2),
        Node = node(L, Ss2, Is)
    ;   Node = Item
    ).

count_add_(inf, _, inf) :- !.
count_add_(_, inf, inf) :- !.
count_add_(A, B, C) :- C is A + B.

%!  state_items(+State, -Items:list) is det.
%
%   The objects of State as `item(Node, Count)`, in key order.

state_items(State, Items) :-
    assoc_to_values(State, Vs),
    maplist(c_item_, Vs, Items).

c_item_(c(N, C), item(N, C)).

%!  state_has(+Level, +State, +Node) is semidet.
%
%   True if an object of Node's key is present.

state_has(Level, State, Node) :-
    node_key(Level, Node, K),
    get_assoc(K, State, _).

%!  state_missing(+Level, +State, +Effects, -Missing:list) is det.
%
%   The needed nodes of Effects that State lacks ([]: the step can start).

state_missing(Level, State, effects(Needs, _, _, _), Missing) :-
    exclude(state_has(Level, State), Needs, Missing).

%!  state_apply(+Level, +State0, +Effects, -State, -Added, -Removed) is det.
%
%   State is State0 after a step of Effects: each changed input used up
%   (one object of its key, none of an unlimited one), each added output
%   one more.  Added lists the outputs not present before, Removed the
%   inputs of which no object is left.

state_apply(Level, S0, effects(_, _, Changes, Adds), S, Added, Removed) :-
    foldl(use_up_(Level), Changes, S0-[], S1-Rem0),
    reverse(Rem0, Removed),
    foldl(bring_(Level), Adds, S1, S),
    include(was_absent_(Level, S0), Adds, Added).

was_absent_(Level, S0, N) :- \+ state_has(Level, S0, N).

use_up_(Level, change(In, _), S0-R0, S-R) :-
    node_key(Level, In, K),
    (   get_assoc(K, S0, c(N, C))
    ->  (   C == inf
        ->  S = S0, R = R0
        ;   C > 1
        ->  C1 is C - 1, put_assoc(K, S0, c(N, C1), S), R = R0
        ;   del_assoc(K, S0, _, S), R = [N|R0]
        )
    ;   S = S0, R = R0
    ).

bring_(Level, N, S0, S) :-
    add_count_(Level, N, 1, S0, S).

%!  executable_order(+Level, +Steps:list, +State0, +GoalKeys:list, -Order:list) is semidet.
%
%   Order is a permutation of Steps, each `s(Id, Effects)`, that runs
%   from State0 (every step's needs present when it starts) and ends
%   with an object of some key of GoalKeys present (GoalKeys [] asks
%   nothing).  The search is depth first, trying first the steps that
%   use up nothing another remaining step needs, then the given order;
%   as the state depends only on the set of steps done, sets that
%   failed are remembered.  Fails if there is no such order, or none in
%   50 000 expansions.

executable_order(Level, Steps, S0, GoalKeys, Order) :-
    order_budget(Budget),
    executable_order(Budget, Level, Steps, S0, GoalKeys, Order).

%!  order_budget(-Budget) is det.
%!  executable_order(!Budget, +Level, +Steps, +State0, +GoalKeys, -Order) is semidet.
%
%   As executable_order/5, drawing its expansions from Budget (made by
%   order_budget/1), which several searches may share.

% One budget of search nodes (flag foonlogic_order_max_nodes) for all the
% order searches of one post-pass: the first order and every repair
% attempt draw from it, so that a tree with no order costs a bounded
% time, not one budget per restoring unit tried.
order_budget(budget(N)) :-
    current_prolog_flag(foonlogic_order_max_nodes, N).

executable_order(Budget, Level, Steps, S0, GoalKeys, Order) :-
    must_be(list, Steps),
    order_counts(Level, Steps, S0, GoalKeys, Counts),
    order_deficit(Counts, 0),
    order_search(Budget, Level, Steps, S0, GoalKeys, Order).

%!  order_search(!Budget, +Level, +Steps, +State0, +GoalKeys, -Order) is semidet.
%
%   executable_order/6 without its first test, for a caller that has
%   made the order counts (order_counts/5) and found no deficit.

order_search(Budget, Level, Steps, S0, GoalKeys, Order) :-
    trie_new(Trie),
    length(Steps, N),
    numlist_(1, N, Ixs),
    pair_up_(Ixs, Steps, Indexed),
    (   catch(once(search_(ctx(Level, GoalKeys, Trie, Budget), Indexed, S0, [], Order0)),
              foon_semantics_budget, fail)
    ->  trie_destroy(Trie), Order = Order0
    ;   trie_destroy(Trie), fail
    ).

%!  order_counts(+Level, +Steps:list, +State0, +GoalKeys:list, -Counts) is det.
%!  order_counts_add(+Level, +Step, +Counts0, -Counts) is det.
%!  order_deficit(+Counts, -Deficit:integer) is det.
%
%   A necessary condition for an order, checked before any search: every
%   step that changes an object of key K uses one up, and only the kitchen
%   and the steps that add K supply one, so for every K the steps change
%   at most (objects of K in State0) + (steps adding K) of them, every
%   needed key is in State0 or added by some step, and some goal key is
%   still present at the end.  A tree the kitchen only ever grows for
%   (chapter 5) fails it when, say, two steps change the one knife
%   [clean] and none makes a clean one; the search would have to try
%   every order to find that out.
%
%   Counts holds, per key, the steps that use it up, add it and need it;
%   Deficit is how far they are from the condition: the sum over keys of
%   the objects missing (used up or needed beyond what State0 holds and
%   the steps add), plus 1 if no goal key can be present at the end.  It
%   is 0 exactly when the condition holds.  A step added to the steps
%   (order_counts_add/4, the time of one step, not of all) adds 1 to the
%   count of each key it adds, so it lowers Deficit by at most the number
%   of keys it adds, plus 1 for the goal: the repair of a tree that
%   executes in no order (executable.pl) knows from Deficit how few units
%   can not be enough.

order_counts(Level, Steps, S0, GoalKeys, oc(S0, GoalKeys, T, D)) :-
    empty_assoc(T0),
    foldl(step_counts_(Level, S0), Steps, T0-0, T-D).

order_counts_add(Level, Step, oc(S0, GoalKeys, T0, D0), oc(S0, GoalKeys, T, D)) :-
    step_counts_(Level, S0, Step, T0-D0, T-D).

order_deficit(oc(S0, GoalKeys, T, D0), D) :-
    (   GoalKeys == []
    ->  G = 0
    ;   foldl(goal_deficit_(S0, T), GoalKeys, 1, G)
    ),
    D is D0 + G.

goal_deficit_(S0, T, K, G0, G) :-
    (   get_assoc(K, S0, c(_, Have)) -> true ; Have = 0 ),
    (   get_assoc(K, T, n(U, M, _)) -> true ; U = 0, M = 0 ),
    (   Have == inf -> G = 0 ; G is min(G0, max(0, 1 - (Have + M - U))) ).

step_counts_(Level, S0, s(_, effects(Needs, _, Changes, Adds)), TD0, TD) :-
    foldl(count_key_(Level, S0, needed), Needs, TD0, TD1),
    foldl(count_change_(Level, S0), Changes, TD1, TD2),
    foldl(count_key_(Level, S0, made), Adds, TD2, TD).

count_change_(Level, S0, change(In, _), TD0, TD) :-
    count_key_(Level, S0, used, In, TD0, TD).

count_key_(Level, S0, What, Node, T0-D0, T-D) :-
    node_key(Level, Node, K),
    (   get_assoc(K, T0, C0) -> true ; C0 = n(0, 0, 0) ),
    C0 = n(U0, M0, N0),
    (   What == used -> U is U0 + 1, M = M0, N = N0
    ;   What == made -> U = U0, M is M0 + 1, N = N0
    ;   U = U0, M = M0, N is N0 + 1
    ),
    C = n(U, M, N),
    put_assoc(K, T0, C, T),
    key_deficit_(S0, K, C0, X0),
    key_deficit_(S0, K, C, X),
    D is D0 + X - X0.

% the objects of key K the steps miss: used up beyond what State0 holds
% and they add; for a key State0 does not hold, also 1 if one is needed
% and none added
key_deficit_(S0, K, n(U, M, N), X) :-
    (   get_assoc(K, S0, c(_, Have))
    ->  ( Have == inf -> X = 0 ; X is max(0, U - Have - M) )
    ;   X is max(0, max(U, min(N, 1)) - M)
    ).

numlist_(L, H, []) :- L > H, !.
numlist_(L, H, [L|T]) :- L1 is L + 1, numlist_(L1, H, T).

pair_up_([], [], []).
pair_up_([I|Is], [S|Ss], [I-S|Ps]) :- pair_up_(Is, Ss, Ps).

search_(ctx(Level, GoalKeys, _, _), [], S, _, []) :- !,
    goal_present_(Level, S, GoalKeys).
search_(Ctx, Rem, S, Done, Order) :-
    Ctx = ctx(Level, _, Trie, Budget),
    msort(Done, DoneKey),
    \+ trie_lookup(Trie, DoneKey, _),
    arg(1, Budget, B0),
    (   B0 =< 0 -> throw(foon_semantics_budget) ; B is B0 - 1, nb_setarg(1, Budget, B) ),
    (   reachable_needs_(Level, Rem, S)
    ->  true
    ;   trie_insert(Trie, DoneKey, failed),
        fail
    ),
    candidates_(Level, Rem, S, Cands),
    (   member(I-Step, Cands),
        Step = s(_, E),
        state_apply(Level, S, E, S1, _, _),
        exclude_ix_(Rem, I, Rem1),
        search_(Ctx, Rem1, S1, [I|Done], Order1)
    *-> Order = [Step|Order1]
    ;   trie_insert(Trie, DoneKey, failed),
        fail
    ).

% every need of a remaining step is present or added by a remaining step
% (else no order of the rest can work: prune)
reachable_needs_(Level, Rem, S) :-
    findall(K, ( member(_-s(_, effects(_, _, _, Adds)), Rem),
                 member(A, Adds), node_key(Level, A, K) ), AddKeys0),
    sort(AddKeys0, AddKeys),
    forall(( member(_-s(_, effects(Needs, _, _, _)), Rem), member(N, Needs) ),
           (   state_has(Level, S, N)
           ->  true
           ;   node_key(Level, N, K), ord_memberchk(K, AddKeys)
           )).

goal_present_(_, _, []) :- !.
goal_present_(_, S, Keys) :-
    member(K, Keys),
    get_assoc(K, S, _), !.

exclude_ix_([], _, []).
exclude_ix_([J-X|T], I, R) :-
    (   J == I -> R = T ; R = [J-X|R1], exclude_ix_(T, I, R1) ).

% the steps of Rem that can start in S: harmless ones (using up nothing
% another remaining step needs) first, each group in the given order
candidates_(Level, Rem, S, Cands) :-
    include(ready_(Level, S), Rem, Ready),
    findall(K, ( member(_-s(_, effects(Needs, _, _, _)), Rem),
                 member(N, Needs), node_key(Level, N, K) ), NeedKeys0),
    msort(NeedKeys0, NeedKeys),
    partition_harmless_(Ready, Level, Rem, NeedKeys, Harmless, Harmful),
    append(Harmless, Harmful, Cands).

ready_(Level, S, _-s(_, E)) :- state_missing(Level, S, E, []).

partition_harmless_([], _, _, _, [], []).
partition_harmless_([I-St|T], Level, Rem, NeedKeys, H, F) :-
    St = s(_, effects(Own, _, Changes, _)),
    (   member(change(In, _), Changes),
        node_key(Level, In, K),
        needed_by_other_(K, Level, Own, NeedKeys)
    ->  H = H1, F = [I-St|F1]
    ;   H = [I-St|H1], F = F1
    ),
    partition_harmless_(T, Level, Rem, NeedKeys, H1, F1).

% K is needed by a remaining step other than the one whose needs are Own
needed_by_other_(K, Level, Own, NeedKeys) :-
    include(==(K), NeedKeys, Hits),
    length(Hits, N),
    (   member(O, Own), node_key(Level, O, K) -> N > 1 ; N > 0 ).

%!  order_conflict(+Level, +Steps:list, +State0, +GoalKeys, -Conflict) is semidet.
%
%   Runs Steps (`s(Id, Effects)`) in the given order from State0 and
%   describes the first thing that goes wrong:
%   `conflict(I, IdI, Node, J, IdJ, Into)`: step I (1-based) needs Node,
%   which step J used up, changing it into Into (J = 0, IdJ and Into
%   `none` if no step did: the kitchen holds too few);
%   `goal_gone(J, IdJ, Node)`: every step ran but step J changed the
%   goal object Node.  Fails if nothing goes wrong.

order_conflict(Level, Steps, S0, GoalKeys, Conflict) :-
    conflict_(Steps, 1, Level, S0, GoalKeys, [], Conflict).

conflict_([], _, Level, S, GoalKeys, Done, goal_gone(J, IdJ, Node)) :-
    \+ goal_present_(Level, S, GoalKeys),
    (   member(J-s(IdJ, effects(_, _, Changes, _)), Done),
        member(change(Node, _), Changes),
        node_key(Level, Node, K), memberchk(K, GoalKeys)
    ->  true
    ;   J = 0, IdJ = none, Node = none
    ).
conflict_([s(Id, E)|Steps], I, Level, S, GoalKeys, Done, Conflict) :-
    (   state_missing(Level, S, E, [X|_])
    ->  node_key(Level, X, K),
        (   member(J-s(IdJ, effects(_, _, Changes, _)), Done),
            member(change(In, Into), Changes),
            node_key(Level, In, K)
        ->  Conflict = conflict(I, Id, X, J, IdJ, Into)
        ;   Conflict = conflict(I, Id, X, 0, none, none)
        )
    ;   state_apply(Level, S, E, S1, _, _),
        I1 is I + 1,
        conflict_(Steps, I1, Level, S1, GoalKeys, [I-s(Id, E)|Done], Conflict)
    ).

%!  conflict_text(+Conflict, -Text:string) is det.
%
%   Conflict in words: "step 9 (unit 12) needs knife [clean], which
%   step 8 (unit 11) changes into knife [dirty]".

conflict_text(conflict(I, Id, X, 0, _, _), Text) :- !,
    node_text(X, XT),
    format(string(Text), "step ~d (unit ~w) needs ~w, which the kitchen does not hold \c
                          (or holds too few of)", [I, Id, XT]).
conflict_text(conflict(I, Id, X, J, IdJ, Into), Text) :- !,
    node_text(X, XT),
    node_text(Into, IT),
    format(string(Text), "step ~d (unit ~w) needs ~w, which step ~d (unit ~w) changes into ~w",
           [I, Id, XT, J, IdJ, IT]).
conflict_text(goal_gone(0, _, _), "no step leaves the goal in the kitchen") :- !.
conflict_text(goal_gone(J, IdJ, Node), Text) :-
    node_text(Node, NT),
    format(string(Text), "the goal ~w is changed again by step ~d (unit ~w)", [NT, J, IdJ]).
