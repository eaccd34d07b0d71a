:- module(foon_retrieval_optimal,
          [ optimal_/2,                 % +P, -Tree
            optimal_/3,                 % +P, +Seed, -Tree
            optimal_/4,                 % +P, +Seed, +Check, -Tree
            table_/4,                   % +P0, +M, +MaxUnits, -Table
            table_/5,                   % +P0, +Check, +M, +MaxUnits, -Table
            semantics_cut_off/1,        % -Seconds
            semantics_cut_off_reset/0
          ]).
:- use_module(library(apply), [foldl/4]).
:- use_module(library(time), [call_with_time_limit/3]).

:- create_prolog_flag(foonlogic_semantics_search_limit, 0.25, [type(float), keep(true)]).
:- use_module(library(lists), [member/2]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3, list_to_assoc/2,
                               assoc_to_keys/2, assoc_to_values/2]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(query, [p_graph/2, g_prod/2, g_info/2, g_derivable/2, p_avail/2, p_lim/2,
                      p_m/2, p_goal_keys/2, p_solvable/1, goal_available_/1, set_m_of_p/3]).
:- use_module(limits, [depth_ok_/2, lim_max_depth/2]).
:- use_module(search, [gen_/9, add_edge_/4]).
:- use_module(bounds, [make_best/2, best_prob/2, best_tree/2, best_check/2,
                       nb_set_prob_of_best/2, nb_set_tree_of_best/2, best_product_/3]).
:- use_module(trees, [order_/2, prob_/5, minimal_/2, minimise_/3, fires_/4, made_/4,
                      firing_order_/4, first_key_/4]).

/** <module> Retrieval: optimal retrieval by branch and bound (Lemma 3)

Method `optimal` returns a tree with the highest P_M.  The best tree
cannot be found object by object: with a unit shared by two subtrees,
dynamic programming over objects counts it twice, and the M-step rule
depends on the whole tree.  The problem is NP-hard in general (weighted
set cover: the goal unit needs n objects, each unit makes some of them
from the kitchen), so no exact method is polynomial on every FOON.  The
search of search.pl is made fast instead by pruning with an admissible
bound (bound_/5 in bounds.pl), exact by construction:

*Lemma 3 (bound).* Let C be the units chosen so far.  To each open need
whose key no unit of C outputs, attach a set of units that any
completion must draw from to meet it, and a factor: if no unit of C can
take part in making the key (its backward closure misses C), the closure
and H(key), an upper bound on the probability of any set of units that
makes the key (object_bounds_/5); otherwise the key's producers and the
best rate among them (a new producer is needed).  Take a family D of
open needs whose sets are pairwise disjoint.  Every completion T holds C
and, for each need of D, units from its own set, disjoint from the
others and from C, whose product is at most the need's factor.  So
P_M(T) =< B_M(C + D): the best product over the chosen units and one
virtual unit (rate: the factor, human rate 1) per need of D, choosing
freely which at most M of them the human does.  Proof: P_M(T)
multiplies one factor per unit of T, each at most 1; the units counted
are among T's, disjoint groups bounded by their factors; letting the
human do the M best instead of the M lowest-rated can only raise the
product, and one human step stands in for a whole virtual group, which
also only raises it.

The search starts from a tree to beat read off Knuth's pass (dp_seed_/2,
in time proportional to the tree), and a branch whose bound is at most the best probability found so far is
cut; no cut branch holds a better tree, and by Lemma 2 every other tree
is visited, so the result equals the maximum over all task trees
(tests/test_retrieval.py checks this against an independent exhaustive
enumeration in Python on random FOONs).  Producers are tried best first
(by the dynamic-programming estimate of Knuth's pass), so a good tree
comes first and most branches are cut at once: on the merged FOON-111
sample (548 units, a kitchen of its 302 starting objects) the median goal
takes under 2 ms and the hardest (50-unit trees) about 0.2 s
(benchmarks/RESULTS.md).  Ties keep the first tree found.

## Under the execution semantics

With option semantics(Check) (retrieval_api.pl passes executable.pl's
search_check(Context)) a tree counts with its *value* val(T) under the
execution semantics (docs/semantics.md): P_M(T) if some order of T
executes, P_M of the repaired plan T+R (R the restoring units the
post-pass adds; the M-step rule over all its steps) if the post-pass
repairs it, none if T conflicts.  Method `optimal` then returns a task
tree of the highest value (of more than M units), and only if no tree
has one the tree of the highest P_M, whose conflict the caller reports.
The search is the same; the best so far is only ever a value, the seed
counts only if it has one (made minimal first: the value of a set says
nothing about its minimal subset's), and each leaf that might beat the
best so far is checked.

*Lemma 4 (exact under the semantics).*  Let B*(T) be the best product
over the units of T with at most M of them done by the human, chosen
freely.  Then val(T) =< B*(T) =< B_M(C + D) for every completion T of
the chosen units C.  Proof: an ordered tree's value is P_M(T) =< B*(T).
For a repaired one, take the human steps the M-step rule picks on T+R
and keep those on T's units: at most M of them, and R's steps multiply
in factors at most 1, so P_M(T+R) is at most T's product under that
choice, at most B*(T).  Lemma 3's proof bounds B*(T), not only P_M(T),
by B_M(C + D) (it already lets the human take the M best).  The test
against Cap stays valid: T has more than M units, so a unit of T is a
robot step of T+R.  Hence no cut branch holds a tree whose value beats
the best so far.  A leaf is skipped only if B*(T) is at most the best
so far (with M = 0, B*(T) = P_M(T); with M > 0 the leaf's P_M is not
enough, as a repair's extra steps can let the M-step rule do better on
T's units, so B*(T) is computed), and every other leaf's value is
computed.  One more cut: a branch whose chosen units use up more
objects of a kind than the kitchen holds, of a kind no unit of the FOON
brings in, is abandoned (bound_ok_/5 asks dead(Chosen)): the count of
such a kind only falls, so no order of any tree holding those units
executes, and no repair adds one, so no tree with a value is lost.  By
Lemma 2 every task tree is a leaf or lies in a cut branch, so the best
value found is the highest.  The value is the post-pass's own:
`repaired` is as the post-pass repairs (up to 4 restoring units, best
rate first), and a tree whose order search exhausts its budget counts
as a conflict.  tests/test_retrieval_states.py checks the result
against an exhaustive enumeration whose executability test is a
simulator of its own, on random FOONs whose objects change state.

Loaded through kb/retrieval/api.pl.
*/

% -------------------------------------------------------------------
% Optimal retrieval: branch and bound

optimal_(P, Tree) :-
    optimal_(P, none, none, Tree).

optimal_(P, Seed, Tree) :-
    optimal_(P, Seed, none, Tree).

% optimal_(+P, +Seed, +Check, -Tree): Seed, a task tree or none, is the
% tree to beat; with none, a valid set read off Knuth's pass is
% (dp_seed_/2: found fast, often good).  Check is sem(G) for option
% semantics(G) (none: every tree counts): G gives a tree's value under
% the execution semantics, call(G, value(Units, M, P, Value)), failing
% for a tree that does not execute, and call(G, dead(Chosen)) says no
% tree holding the chosen units executes (executable.pl,
% search_check/2).  The best tree that executes is returned (Lemma 4),
% or, when none does, the best tree, whose conflict the caller reports.
%
% Under a Check the search runs in its own time limit, the flag
% foonlogic_semantics_search_limit (seconds, default 0.25; 0 cuts it off
% at once, leaving the search without the check): when no tree
% executes, no bound cuts (nothing has a value to beat), and on a large
% FOON proving that can take longer than any query may (on the
% 2,400-unit label-only FOON a quarter of the goals ran into the 10 s
% timeout).  Cut off, the search gives the best tree of the search
% without the check, which the caller orders, repairs or reports as a
% conflict (as before the check existed), and semantics_cut_off/1 says
% so until the next query resets it: the answer is then not proven the
% best that executes.
optimal_(P, Seed, Check, Tree) :-
    (   Check == none
    ->  optimal_run_(P, Seed, none, Tree)
    ;   current_prolog_flag(foonlogic_semantics_search_limit, S),
        (   S =< 0                      % cut off at once (call_with_time_limit/3
        ->  nb_setval(foonlogic_semantics_cut_off, S),  % throws another error for 0)
            R = cut_off
        ;   catch(call_with_time_limit(S, ( optimal_run_(P, Seed, Check, T0) -> R = T0
                                          ; R = none ),
                                       foon_semantics_search),
                  time_limit_exceeded(foon_semantics_search),
                  ( nb_setval(foonlogic_semantics_cut_off, S), R = cut_off ))
        ),
        (   R = tree(_, _, _)
        ->  Tree = R
        ;   optimal_run_(P, Seed, none, Tree)
        )
    ).

%!  semantics_cut_off(-Seconds) is semidet.
%
%   True if an optimal search under the semantics was cut off after
%   Seconds since semantics_cut_off_reset/0.

semantics_cut_off(S) :-
    nb_current(foonlogic_semantics_cut_off, S),
    S \== none.

semantics_cut_off_reset :-
    nb_setval(foonlogic_semantics_cut_off, none).

optimal_run_(P, Seed0, Check, Tree) :-
    (   goal_available_(P)
    ->  p_m(P, 0),
        Tree = tree([], 1.0, [])
    ;   p_solvable(P),
        p_goal_keys(P, GKs),
        empty_assoc(E),
        (   Seed0 == none, dp_seed_(P, seed(Us0))
        ->  p_lim(P, Lim0),
            (   p_m(P, 0), lim_max_depth(Lim0, inf), Check == none
            ->  Seed = seed(Us0, false)  % made minimal only if it is the answer
            ;   minimise_(P, Us0, Us1),
                length(Us1, GN),
                depth_ok_(Lim0, GN),
                Seed = seed(Us1, true)
            )
        ;   Seed = Seed0
        ),
        seed_best_(P, Check, Seed, Best),
        (   member(GK, GKs),
            gen_(bb(Best), P, [need(goal, GK)], E, E, o(E, E), 0, C, S),
            improving_leaf_(P, C, S, Best),
            fail
        ;   true
        ),
        best_tree(Best, Tree0),
        Tree0 \== none,
        seed_tree_(P, Tree0, Tree)
    ).

% seed_tree_(+P, +Best, -Tree): the answer; the seed of dp_seed_/2, if no
% tree beat it, made minimal and put in order now.  (With M = 0 a valid
% set's probability is at most that of its minimal subsets, so an
% unminimised seed is a safe tree to beat: every tree better than it is
% still searched, and if none is found its minimal subset, at least as
% good, is the best.)
seed_tree_(_, Tree, Tree) :-
    Tree = tree(_, _, _), !.
seed_tree_(P, seed(Us0, Minimal), tree(Order, Prob, Human)) :-
    (   Minimal == true -> Us = Us0 ; minimise_(P, Us0, Us) ),
    p_graph(P, G),
    g_info(G, Info),
    p_avail(P, A),
    p_goal_keys(P, GKs),
    seed_order_(Us, GKs, Info, A, Order),
    findall(U-(R-H), ( member(U, Us), get_assoc(U, Info, u(_, _, R, H)) ), Pairs),
    list_to_assoc(Pairs, C),
    p_m(P, M),
    prob_(C, Order, M, Prob, Human).

% dp_seed_(+P, -Seed): seed(Units), a valid set of units to beat, read off
% Knuth's pass in time proportional to the tree: from the goal key of the
% best estimate, each needed key takes its first producer (the best
% estimate), whose inputs have smaller derivations (so no cycle); Units
% in an executable order, not yet minimal (seed_tree_/3).
% (Greedy's tree served before; Algorithm 2 wanders over much of a large
% FOON before it finds one.)
dp_seed_(P, seed(Units1)) :-
    p_graph(P, G),
    g_prod(G, Prod),
    g_info(G, Info),
    g_derivable(G, D),
    p_avail(P, A),
    p_goal_keys(P, GKs),
    findall(k(NE, Z, K), ( member(K, GKs), get_assoc(K, D, pv(E, Z)), NE is -E ), Ks),
    msort(Ks, [k(_, _, GK)|_]),
    empty_assoc(E0),
    dp_units_([GK], Prod, Info, A, E0, E0, Chosen),
    assoc_to_keys(Chosen, Units0),
    % an executable order: a unit's inputs have smaller derivations
    findall(Z-U, ( member(U, Units0),
                   get_assoc(U, Info, u(In, _, _, _)),
                   foldl(input_size_(A, D), In, 1, Z) ), ZUs0),
    keysort(ZUs0, ZUs),
    pairs_values(ZUs, Units1).

% seed_order_(+Units, +GKs, +Info, +A, -Order): the order gen_/9 gives a
% tree: the post-order of its supplier graph from the goal, each needed
% key supplied by its first maker in Units (an executable order)
seed_order_(Units, GKs, Info, A, Order) :-
    empty_assoc(E),
    foldl(seed_maker_(Info), Units, E, Makers),
    (   member(GK, GKs), get_assoc(GK, Makers, G0) -> true ),
    empty_assoc(S0),
    add_edge_(goal, G0, S0, S1),
    foldl(seed_edges_(Info, A, Makers), Units, S1, S),
    order_(S, Order0),
    (   length(Units, N), length(Order0, N),
        empty_assoc(M0),
        foldl(fires_then_(Info, A), Order0, M0, _)
    ->  Order = Order0
    ;   firing_order_(Units, Info, A, Order)     % a first maker after its consumer
    ).

fires_then_(Info, A, U, M0, M) :-
    fires_(Info, A, M0, U),
    made_(Info, U, M0, M).

seed_maker_(Info, U, M0, M) :-
    get_assoc(U, Info, u(_, Out, _, _)),
    foldl(first_key_(U), Out, M0, M).

seed_edges_(Info, A, Makers, U, S0, S) :-
    get_assoc(U, Info, u(In, _, _, _)),
    foldl(seed_edge_(A, Makers, U), In, S0, S).

seed_edge_(A, Makers, U, K, S0, S) :-
    (   \+ get_assoc(K, A, _),
        get_assoc(K, Makers, W)
    ->  add_edge_(U, W, S0, S)
    ;   S = S0
    ).

input_size_(A, D, K, Z0, Z) :-
    (   get_assoc(K, A, _) -> Z = Z0
    ;   get_assoc(K, D, pv(_, ZK)) -> Z is Z0 + ZK
    ;   Z = Z0
    ).

dp_units_([], _, _, _, _, C, C).
dp_units_([K|Ks], Prod, Info, A, Seen, C0, C) :-
    (   ( get_assoc(K, A, _) ; get_assoc(K, Seen, _) )
    ->  dp_units_(Ks, Prod, Info, A, Seen, C0, C)
    ;   put_assoc(K, Seen, t, Seen1),
        get_assoc(K, Prod, [U|_]),
        (   get_assoc(U, C0, _)
        ->  dp_units_(Ks, Prod, Info, A, Seen1, C0, C)
        ;   put_assoc(U, C0, t, C1),
            get_assoc(U, Info, u(In, _, _, _)),
            append(In, Ks, Ks1),
            dp_units_(Ks1, Prod, Info, A, Seen1, C1, C)
        )
    ).

% seed_best_(+P, +Check, +Seed, -Best): the best record (bounds.pl) the
% search starts from: the seed's probability and the seed, or -1.0 if the
% seed is no tree for M human steps; under a Check the seed's value under
% the semantics (-1.0 and no tree if it does not execute)
seed_best_(P, none, Seed, Best) :- !,
    seed_prob_(P, Seed, Prob, Tree),
    make_best([prob(Prob), tree(Tree)], Best).
seed_best_(P, Check, Seed, Best) :-
    seed_prob_(P, Seed, Prob0, T0),
    (   T0 \== none,
        seed_tree_(P, T0, T),
        T = tree(Order, _, _),
        p_m(P, M),
        Check = sem(G),
        call(G, value(Order, M, Prob0, Value))
    ->  make_best([prob(Value), tree(T), check(Check)], Best)
    ;   make_best([check(Check)], Best)
    ).

seed_prob_(P, seed(Units, Minimal), Prob, seed(Units, Minimal)) :- !,
    seed_prob_(P, tree(Units, _, _), Prob, _).
seed_prob_(P, tree(Units, _, _), Prob, tree(Units, Prob, Human)) :-
    Units \== [],
    p_graph(P, G),
    g_info(G, Info),
    findall(U-(R-H), ( member(U, Units), get_assoc(U, Info, u(_, _, R, H)) ), Pairs),
    length(Pairs, N),
    length(Units, N),
    list_to_assoc(Pairs, C),
    p_m(P, M),
    prob_(C, Units, M, Prob, Human),
    !.
seed_prob_(_, _, -1.0, none).

% under a Check a tree counts with its value under the semantics (Lemma
% 4); a repaired tree's value may exceed its P_M (the M-step rule over
% more steps) but not B*(T), the product with the M human steps chosen
% at best, which prefilters then
improving_leaf_(P, C, S, Best) :-
    order_(S, Order),
    p_m(P, M),
    prob_(C, Order, M, Prob, Human),
    best_prob(Best, B0),
    best_check(Best, Check),
    (   Prob > B0
    ->  true
    ;   Check \== none, M > 0,
        assoc_to_values(C, RHs),
        best_product_(RHs, M, UB),
        UB > B0
    ),
    assoc_to_keys(C, Units),
    minimal_(P, Units),
    (   Check == none
    ->  Value = Prob
    ;   Check = sem(G),
        call(G, value(Order, M, Prob, Value)),
        Value > B0
    ),
    nb_set_prob_of_best(Value, Best),
    nb_set_tree_of_best(tree(Order, Prob, Human), Best).

% table_(+P0, +M, +MaxUnits, -Table): the rows M..MaxUnits of a success
% table (success_table/4), [M-Tree, ...], the optimal tree with each
% number of human steps, up to the first M for which there is none
table_(P0, M, MaxUnits, Table) :-
    table_(P0, none, M, MaxUnits, none, Table).

% table_(+P0, +Check, +M, +MaxUnits, -Table): the same, each row under
% the semantics of Check (optimal_/4)
table_(P0, Check, M, MaxUnits, Table) :-
    table_(P0, Check, M, MaxUnits, none, Table).

% each M starts from the best tree for M-1 as the tree to beat: still a
% task tree, usually near the best, so the bound cuts at once
table_(P0, Check, M, MaxUnits, Seed, Table) :-
    (   M =< MaxUnits,
        set_m_of_p(M, P0, P),
        optimal_(P, Seed, Check, Tree)
    ->  Table = [M-Tree|Rest],
        M1 is M + 1,
        table_(P0, Check, M1, MaxUnits, Tree, Rest)
    ;   Table = []
    ).
