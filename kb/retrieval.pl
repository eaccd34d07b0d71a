:- module(foon_retrieval,
          [ task_tree/3,                % +Goal, +Kitchen, -Tree
            task_tree/4,                % +Goal, +Kitchen, -Tree, +Options
            success_table/4,            % +Goal, +Kitchen, -Table, +Options
            choose_human_steps/3,       % +Table, +Options, -M
            missing_items/4,            % +Goal, +Kitchen, -Alternatives, +Options
            retrieve_tree/4,            % +Goal, +Kitchen, +Options, -Result
            task_tree_steps/3,          % +Tree, +Options, -Steps
            task_tree_goal/5,           % +Goal, +Kitchen, +Tree, +Options, -Node
            tree_probability/5,         % +Units, +Options, +M, -Probability, -Human
            tree_substitutions/5,       % +Goal, +Kitchen, +Tree, +Options, -Uses
            kitchen_prepare/3,          % +Items, -Kitchen, +Options
            kitchen_items/2,            % +Kitchen, -Items
            kitchen_unmatched/3,        % +Kitchen, +Level, -Items
            kitchen_unmatched_positions/3, % +Kitchen, +Level, -Positions
            kitchen_drop/1              % +Kitchen
          ]).
:- use_module(library(apply), [maplist/2, maplist/3, foldl/4, foldl/5, include/3, exclude/3,
                               partition/4]).
:- use_module(library(lists), [member/2, append/2, append/3, reverse/2, nth0/3, nth0/4, last/2,
                               sum_list/2, max_list/2, min_list/2, list_to_set/2,
                               subtract/3, intersection/3]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3, del_assoc/4,
                               del_min_assoc/4, gen_assoc/3, max_assoc/3,
                               list_to_assoc/2, assoc_to_keys/2, assoc_to_values/2,
                               assoc_to_list/2]).
:- use_module(library(pairs), [pairs_keys_values/3, pairs_values/2, pairs_keys/2,
                               group_pairs_by_key/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2,
                               type_error/2]).
:- use_module(library(solution_sequences), [distinct/2]).
:- use_module(library(ugraphs), [vertices_edges_to_ugraph/3]).
:- use_module(library(ordsets), [ord_disjoint/2, ord_union/3, ord_memberchk/2]).
:- use_module(library(time), [call_with_time_limit/2]).
:- use_module(store).
:- use_module(retrieval/queue, [heap_new/3, heap_push/2, heap_pop/2, heap_slots/2]).
:- reexport(retrieval/matching, [kitchen_item_matches/3, goal_nodes/3, nearest_objects/4,
                                 node_text/2]).
:- use_module(retrieval/bounds, [object_bounds_/5, max_rate_/3, sccs_/3]).
:- use_module(retrieval/index, [level_index_/3, forward_pass_/4, ix_has_key_/2, ix_id_/3,
                                ix_key_/3, ix_producers_/3, ix_unit_/4]).
:- use_module(retrieval/matching, [item_/2, item_key_match_/3, item_keys_/5, goal_keys_/4,
                                   kitchen_term_keys_/3, object_table_/1, take_/3]).
:- use_module(schema, [unit/2, unit_object/6, node_key/3, state_label/2,
                       state_relative/2, unit_inputs/2, unit_outputs/2]).
:- use_module(levels, [level_unit/2]).
:- use_module(weights, [unit_rate/3, unit_human_rate/3, robot_profile/1,
                        robot_profile_version/2]).

/** <module> Task tree retrieval: greedy, optimal and exhaustive (chapters 5 and 7)

Given a goal object and the objects of a kitchen, a *task tree* is a set
of functional units that makes the goal from the kitchen (chapter 5).
This module finds task trees in the FOON of the current store, as
backtracking queries:

    ?- task_tree(node(orange, [halved, on('cutting board')], []),
                 [node('cutting board', [contains, on(surface)], [orange]),
                  node(orange, [whole, on('cutting board')], []),
                  node(knife, [clean], [])], Tree).
    Tree = tree([6], 1.0, []).

(queries/retrieval.pl has more, on the embedded examples.)

A tree is `tree(Units, Probability, Human)`: Units in an executable order
(every input of a unit is in the kitchen or an output of an earlier
unit), Probability the success probability of the whole tree (the
product of the success rates of its steps, section 7.2), and Human the
units given to a human assistant (section 7.3).

## The problem, precisely

Fix a hierarchy level L (option `level`, default 3).  Objects are
compared by their key at L (node_key/3): label, states and ingredients at
level 3, label and states at level 2, label at level 1; the units are
the representatives of the unit classes at L (levels.pl).  The kitchen K
is a set of keys (kitchen_item_matches/3 says which FOON objects a
kitchen item stands for) and the goal a set G of keys (a goal pattern may
match several FOON objects at levels 1 and 2, or in the course form).

  - A set T of units is *valid* if its units can be put in an order
    in which every input of every unit is in K or an output of an earlier
    unit, and some goal key is in K or an output of a unit of T.  The
    kitchen only grows (Algorithm 2: objects are not used up).
  - A *task tree* is a valid set that is *minimal*: no proper subset is
    valid.  If a goal key is in K the only task tree is the empty set.

Minimality is what section 5.2.1 asks for ("subgoals whose parent is
already solved are not added"): a task tree holds no unit that is not
needed, and a unit that makes two needed objects is in it once.

*Lemma 1 (one unit suffices).* T is minimal iff T - {u} is invalid for
every u in T.  Proof: let T - S be valid for a nonempty S, and let y be
the unit of S that fires last in an executable order of T.  In T - {y}
the units before y fire as in T (none needs y), and every unit after y
is in T - S, which is valid, and so fires too (firing is monotone in the
set of units); a goal key is made since T - S makes one.  So T - {y} is
valid.  Checking a tree is therefore |T| closure computations
(minimal_/2), most of them skipped because the unit is the only maker of
an object the others need.

Success rates (weights.pl): unit u has robot rate r(u) and human rate
h(u) (1.0 without a human profile).  With M human steps (0 =< M =< N-1
for a tree of N units; trees of at most M units do not qualify, and the
empty tree only for M = 0) the M units of T with the lowest robot rates
go to the human (ties: higher human rate first, then lower unit id), and

    P_M(T) = prod_{u robot} r(u) * prod_{u human} h(u).

## The search, and why it is complete

Every method works on the *relevant graph*: the goal keys, the producers
of every needed key that is not in the kitchen, their inputs, and so on
(build_graph_/5), or the graph of the whole FOON, which gives the same
answers (see Speed).  A first pass (Knuth's generalisation of Dijkstra's
algorithm to AND/OR graphs, knuth_/6) marks the *derivable* keys: those
some valid set of units makes.  It stops at once, whatever the cycles:
each key is settled once.  Producers with an input that is not
derivable are dropped; if no goal key is derivable there is no tree.

Trees are generated by a depth-first search over *needs* (a unit and an
input key it needs, or the goal).  A need whose key is in the kitchen is
met.  Otherwise it is met by either

  (a) a unit already chosen that outputs the key and does not depend,
      through the choices made so far, on the needing unit (no cycle), or
  (b) a new producer of the key, whose own inputs become needs.

The unit chosen becomes the key's *supplier*: every later need of the
same key is met by it (or, if that would close a cycle, the branch
fails).  One supplier per object loses nothing, and it spares the
search the exponentially many redundant choices that a choice per need
would make (a shared object needed n times with k makers).  Two more
rules keep the search small without losing a tree:

  - *canonical suppliers* (canonical_/5): when a unit T comes to serve a
    need of unit Cons, no key T outputs may have as supplier a unit that
    depends on Cons (or is Cons), since T, which fires before it, would
    make that key first;
  - *most constrained need first* (select_need_/7): the need with the
    fewest ways to meet it is met next, so that units every completion
    holds are in before the choices, which then see them as case (a).

*Lemma 2 (completeness).* Every task tree T is generated.  Proof: take
an executable order of T and let the supplier of each needed key be the
earliest unit of T that outputs it.  That unit fires before every unit
that needs the key (whatever a unit needs was made before it fires, and
the earliest maker comes first), so one supplier serves all the needs of
the key, these choices never close a cycle, and the search can make
exactly them (case (a) if the supplier is already chosen, (b) if not),
in whatever order the needs are taken.  They pass the canonical rule:
if T serves Cons and outputs a key whose supplier U depends on Cons,
then T fires before Cons, which fires before U, so U would not be the
earliest maker.  Every unit of T is reached from the goal through
suppliers: otherwise the unreached units could be removed, contradicting
minimality.  So the search ends with exactly T.

*Soundness.* Every generated set is valid: each need has a supplier
that does not depend on it, so an order exists (suppliers first; the
order returned is the post-order of the supplier graph from the goal).
Sets that are not minimal are dropped by the check of Lemma 1, and
distinct/2 drops repeats.  Termination: a unit is chosen at most once
and each choice adds one unit, so a branch has at most |units| choices;
FOON's cycles (dirty spoon, clean spoon, dirty spoon) cannot make the
search loop.  So method `all` enumerates exactly the task trees: the
path trees of Algorithm 3, as sets, without repeats.

## Optimal retrieval: branch and bound

Method `optimal` returns a tree with the highest P_M.  The best tree
cannot be found object by object: with a unit shared by two subtrees,
dynamic programming over objects counts it twice, and the M-step rule
depends on the whole tree.  The problem is NP-hard in general (weighted
set cover: the goal unit needs n objects, each unit makes some of them
from the kitchen), so no exact method is polynomial on every FOON.  The
search above is made fast instead by pruning with an admissible bound
(bound_/5), exact by construction:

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

The search starts from greedy's tree (below) as the tree to beat, and a
branch whose bound is at most the best probability found so far is
cut; no cut branch holds a better tree, and by Lemma 2 every other tree
is visited, so the result equals the maximum over all task trees
(tests/test_retrieval.py checks this against an independent exhaustive
enumeration in Python on random FOONs).  Producers are tried best first
(by the dynamic-programming estimate of Knuth's pass), so a good tree
comes first and most branches are cut at once: on the merged FOON-111
sample (548 units, a kitchen of its 302 starting objects) the median goal
takes under 2 ms and the hardest (50-unit trees) about 0.2 s
(benchmarks/RESULTS.md).  Ties keep the first tree found.

## Greedy retrieval: Algorithm 2

Method `greedy` follows Algorithm 2: a queue of subgoals, starting with
the goal; the head's first candidate unit whose inputs are all in the
kitchen is executed and its outputs join the kitchen; otherwise every
candidate's missing inputs join the queue and the head goes back.  Three
fixes: a subgoal is queued once; when an object is made, the subgoals
queued only for it are removed (section 5.2.1); and the search stops
with failure when a whole pass over the queue changes nothing, which
proves that nothing ever will (the next pass would see the same queue
and kitchen).  Each pass either executes a unit (at most |units| times),
queues a new object (at most |objects| times) or stops, so greedy always
terminates: Algorithm 2's "queue stops changing" cannot hang.  The
executed units are then cut to those the goal needs and made minimal.
Greedy finds a tree exactly when one exists (it eventually executes
every unit the relevant graph can fire); as it may take long to find out
that there is none, after 1024 heads it asks the forward pass (Speed) and
fails at once if no goal key can be made.  It explores lazily, without
the relevant graph.  With M human steps greedy's one tree gives
min(M, N-1) steps to the human.

## Missing items

When no tree exists, missing_items/4 searches the same graph with the
*leaf* objects (objects no unit makes; failing that, any object that
cannot be made) allowed as "missing": the candidate trees that miss the
fewest objects, then with the best probability, give the alternatives,
e.g. `[[node('electric kettle', [empty], [])], [node(stove, [off], [])]]`:
"the robot would need an electric kettle or a stove".  Only sets of the
smallest size found are kept (up to three), and the search is a best
effort of at most 400 steps (flag foonlogic_missing_max_steps): an
explanation, not a proof.  It starts from one set read off a Knuth pass
that counts missing objects (polynomial; dp_missing_/7), so it always
has an answer to give and cuts every branch that would miss more.

An explanation never dominates the answer: retrieve_tree/4 gives it its
own budget, option explain_timeout(S) (default a quarter of the
timeout, at most 1 s; `inf`: none), and when it is cut off it returns
`missing(Alternatives, cut_off(S))` with the sets found by then (at
least the Knuth pass's, when that pass finished), never a time-limit
error.  For a kitchen asked again (or a prepared one) the graph of the
search is the kitchen's: every unit of the FOON with the rounds of
leaves and cycle objects made missable, made once (explain_graph_/6),
so that each goal pays for its own search only.

## Limits

Every search is bounded: option `timeout(Seconds)` (default 10; `inf`
for none) and `max_depth(N)` (the most units a tree may have; default
`inf`).  Going past either raises
`error(query_limit(time, Seconds), _)` or `error(query_limit(depth, N), _)`,
never a wrong answer.  The deterministic queries (optimal, greedy,
success_table/4, missing_items/4, retrieve_tree/4) run under
call_with_time_limit/2, which stops them in any phase; the backtracking
method `all` watches the clock itself, and its limit applies to finding
each next tree.

## Speed

Per store and level, an index of every unit's input and output keys and
of the producers and consumers of every key is built on the first query
and kept (level_index_/3); merge.pl's emptying of the store's
level_cache/2 on every load, and store_clear/1, invalidate it.  The index
*interns* the keys: key number I is the I-th key in the standard order of
terms, so that the search compares small integers, never nested terms,
and every order the search sees (assoc traversals, sort ties, the order
of the missing-items candidates) is the order of the keys themselves.
It is built by sorting, never by one look-up per object, and a kitchen
is turned into numbers by merging its sorted keys with the index's.

The last kitchen of each index is kept converted (kitchen_cached_/7),
with the set of keys derivable from it (derivable_/6): one forward pass
over the whole FOON that counts, for each unit, its inputs not yet had
(Dowling and Gallier's linear-time algorithm for Horn clauses), so that
greedy's safety net costs time linear in the FOON.  The graph of the
whole FOON for a kitchen and profiles (whole_graph_/8) is cut to the
units that pass fires before Knuth's pass runs, built once and reused,
so that later queries pay for their search only; a changed profile
(robot_profile_version/2) or a new load makes it anew.  It is built on a
kitchen's second query, or on its first as soon as the goal's own graph
grows past an eighth of the FOON (at least the flag
foonlogic_relevant_min_units, 500 units): on FOONs whose recipes share
many objects a goal's graph spans most of the FOON anyway.  On the
100,000-unit synthetic FOON (benchmarks/RESULTS.md) a first query thus
costs the index, the kitchen and one whole graph.

## Matching hook

Option `matcher(Name)` (default `exact`) lets another module satisfy a
needed object that the kitchen does not hold exactly: for each such
object (not a goal), kitchen_has/6 is called and its first answer makes
the object available through a kitchen item, e.g. a similar one.
*/

:- multifile kitchen_has/6.

:- create_prolog_flag(foonlogic_relevant_min_units, 500, [type(integer), keep(true)]).
:- create_prolog_flag(foonlogic_missing_max_steps, 400, [type(integer), keep(true)]).

%!  kitchen_has(+Matcher, +Level, +Needed, +Kitchen:list, -Have, -Note) is nondet.
%
%   Hook: with option matcher(Matcher) (not `exact`), a needed object
%   Needed (a node(Label, States, Ingredients) of the FOON, cut to
%   Level) that no kitchen item matches exactly is available when this
%   hook gives a kitchen item Have of Kitchen; Note says why (e.g.
%   similarity(0.86)).  task_tree_steps/3 reports it.

:- multifile prolog:error_message//1.

prolog:error_message(query_limit(time, S)) -->
    [ 'task tree search exceeded its time limit of ~w s (option timeout)'-[S] ].
prolog:error_message(query_limit(depth, N)) -->
    [ 'task tree search exceeded its depth limit of ~w units (option max_depth)'-[N] ].

%!  task_tree(+Goal, +Kitchen:list, -Tree) is nondet.
%!  task_tree(+Goal, +Kitchen:list, -Tree, +Options:list) is nondet.
%
%   Tree is a task tree `tree(Units, Probability, Human)` that makes Goal
%   from the objects in Kitchen; on backtracking, every other one (each
%   set of units once).  Goal and the kitchen items are
%   node(Label, States, Ingredients) terms (States and Ingredients sorted
%   or not), node(Label, States), or course(Label, PlainStates,
%   Ingredients, Container) for the course form (kitchen_item_matches/3).
%   Options:
%
%     - level(L): hierarchy level 1, 2 or 3 (default 3);
%     - method(M): `all` (default: every task tree), `optimal` (the
%       best tree, det) or `greedy` (Algorithm 2, det);
%     - robot(P), human(P): profiles of weights.pl (default `none`);
%     - human_steps(M): steps given to the human (default 0);
%     - timeout(S), max_depth(N): limits (default 10 s, `inf`);
%     - matcher(Name): see kitchen_has/6.
%
%   Fails if Goal cannot be made from Kitchen (see missing_items/4).
%
%   @error existence_error(foon_goal, Text) if no FOON object matches Goal.
%   @error existence_error(robot_profile, P) for an unknown profile.
%   @error error(query_limit(time, S), _) or query_limit(depth, N).

task_tree(Goal, Kitchen, Tree) :-
    task_tree(Goal, Kitchen, Tree, []).

task_tree(Goal, Kitchen, Tree, Options) :-
    must_be(list, Options),
    option(method(Method), Options, all),
    must_be(atom, Method),
    (   memberchk(Method, [all, optimal, greedy])
    ->  true
    ;   domain_error(retrieval_method, Method)
    ),
    (   Method == greedy,
        option(matcher(exact), Options, exact)
    ->  Mode = light                    % Algorithm 2 explores lazily
    ;   Mode = full
    ),
    (   Method == all
    ->  prepare_(Goal, Kitchen, Options, Mode, P),
        method_tree_(Method, P, Tree)
    ;   time_limited_(Options, ( prepare_(Goal, Kitchen, Options, Mode, P),
                                 method_tree_(Method, P, Tree) ))
    ).

method_tree_(all, P, Tree) :- enumerate_(P, Tree).
method_tree_(optimal, P, Tree) :- optimal_(P, Tree), !.
method_tree_(greedy, P, Tree) :- greedy_(P, Tree), !.

%!  success_table(+Goal, +Kitchen, -Table:list, +Options) is det.
%
%   Table is `[0-Tree0, 1-Tree1, ...]`: for every number M of human
%   steps for which some task tree has more than M units, the optimal
%   tree with M human steps (Fig. 7.5).  [] if there is no tree.
%   Options as task_tree/4 (method and human_steps are ignored), and
%   max_human_steps(K): stop after M = K (default `inf`).  The last rows
%   of a full table can take long: to show that no tree has more than M
%   units, the search must see every tree.  max_human_steps(best) stops
%   at the length of the best tree without help, minus one.

success_table(Goal, Kitchen, Table, Options) :-
    time_limited_(Options, success_table_(Goal, Kitchen, Table, Options)).

success_table_(Goal, Kitchen, Table, Options) :-
    prepare_(Goal, Kitchen, Options, P0),
    p_graph(P0, G),
    g_info(G, Info),
    assoc_to_keys(Info, Us),
    length(Us, MaxUnits),
    option(max_human_steps(K0), Options, inf),
    (   K0 == inf
    ->  K = MaxUnits
    ;   K0 == best
    ->  (   p_set_m(P0, 0, P00), optimal_(P00, tree(T0, _, _))
        ->  length(T0, N0), K is max(N0 - 1, 0)
        ;   K = 0
        )
    ;   must_be(nonneg, K0),
        K is min(K0, MaxUnits)
    ),
    table_(P0, 0, K, Table).

table_(P0, M, MaxUnits, Table) :-
    table_(P0, M, MaxUnits, none, Table).

% each M starts from the best tree for M-1 as the tree to beat: still a
% task tree, usually near the best, so the bound cuts at once
table_(P0, M, MaxUnits, Seed, Table) :-
    (   M =< MaxUnits,
        p_set_m(P0, M, P),
        optimal_(P, Seed, Tree)
    ->  Table = [M-Tree|Rest],
        M1 is M + 1,
        table_(P0, M1, MaxUnits, Tree, Rest)
    ;   Table = []
    ).

%!  choose_human_steps(+Table, +Options, -M:integer) is semidet.
%
%   M is the number of human steps chosen for a success table of
%   success_table/4 (section 7.3: "the tree whose success rate at some
%   value of M does not significantly improve over the prior value").
%   Precisely, with P(M) the table's probabilities:
%
%     - M is the smallest entry with P(M) >= Target (the plan is likely
%       enough) after which no further delegation pays: for every later
%       entry M', (P(M') - P(M)) / (M' - M) < Epsilon (each extra human
%       step would add less than Epsilon on average);
%     - if no entry reaches Target, M is the smallest entry with the
%       highest P(M).
%
%   Options: epsilon(E) (default 0.2), target(T) (default 0.5) and
%   max_steps(K) (entries above K are ignored: the human's limit).  The
%   defaults give the choices the dissertation makes: M = 1 for Fig. 7.3
%   (80.75%; one more step adds 14.25 points) and M = 4 for Figs. 7.1 and
%   7.2 (68.59%; one more adds 17.1).  Fails for an empty table.

choose_human_steps(Table, Options, M) :-
    option(epsilon(E), Options, 0.2),
    option(target(T), Options, 0.5),
    option(max_steps(K), Options, inf),
    must_be(number, E),
    must_be(number, T),
    findall(Mi-P, ( member(Mi-tree(_, P, _), Table),
                    ( K == inf -> true ; Mi =< K ) ), Ps),
    Ps \== [],
    (   member(M-PM, Ps),
        PM >= T,
        \+ ( member(M2-P2, Ps), M2 > M, (P2 - PM) / (M2 - M) >= E )
    ->  true
    ;   pairs_values(Ps, Vs),
        max_list(Vs, Max),
        once(member(M-Max, Ps))
    ).

%!  missing_items(+Goal, +Kitchen, -Alternatives:list, +Options) is det.
%
%   Alternatives lists, best first, up to three sets of objects (each a
%   list of nodes) that the kitchen lacks for the most promising
%   candidate trees: adding all the objects of any one set makes a task
%   tree possible.  [] if Goal can be made already.  Candidates miss as
%   few objects as possible and then have the highest probability.
%   Options as task_tree/4.

missing_items(Goal, Kitchen, Alternatives, Options) :-
    time_limited_(Options, missing_items_(Goal, Kitchen, Alternatives, Options)).

missing_items_(Goal, Kitchen, Alternatives, Options) :-
    prepare_(Goal, Kitchen, Options, relevant, P),
    (   p_solvable(P)
    ->  Alternatives = []
    ;   missing_(P, top([], 0, none), Alternatives)
    ).

%!  retrieve_tree(+Goal, +Kitchen, +Options, -Result) is det.
%
%   As task_tree/4 with method(optimal) (default) or method(greedy), and
%   says why when there is no tree.  Result is tree(Tree),
%   missing(Alternatives) (as missing_items/4), or human_steps(MaxUnits)
%   when trees exist but none has more than M units (MaxUnits is the
%   size of the largest).  The query is prepared once for all of it.
%   With option explain(false) a failure is missing([]) at once (no search
%   for the missing objects).

retrieve_tree(Goal, Kitchen, Options, Result) :-
    time_limited_(Options, retrieve_tree_(Goal, Kitchen, Options, Result)).

retrieve_tree_(Goal, Kitchen, Options, Result) :-
    option(method(Method), Options, optimal),
    must_be(oneof([optimal, greedy]), Method),
    (   Method == greedy,
        option(matcher(exact), Options, exact)
    ->  prepare_(Goal, Kitchen, Options, light, P1)
    ;   prepare_(Goal, Kitchen, Options, full, P1)
    ),
    (   method_tree_(Method, P1, Tree)
    ->  Result = tree(Tree)
    ;   option(explain(false), Options)
    ->  Result = missing([])
    ;   explain_(Goal, Kitchen, Options, P1, Result)
    ).

% explain_(+Goal, +Kitchen, +Options, +P1, -Result): why there is no tree,
% within the explanation's own budget (explain_budget_/2); cut off, it
% gives what it found so far, missing(Alternatives, cut_off(Seconds)),
% never an error
explain_(Goal, Kitchen, Options, P1, Result) :-
    explain_budget_(Options, Budget),
    Top = top([], 0, none),
    Run = explain_run_(Goal, Kitchen, Options, P1, Top, Result),
    (   Budget == inf
    ->  call(Run)
    ;   catch(call_with_time_limit(Budget, Run, explain),
              time_limit_exceeded(explain),
              cut_off_result_(Top, Budget, Result))
    ).

explain_run_(Goal, Kitchen, Options, P1, Top, Result) :-
    (   P1 = p(_, _, _, _, _, Lim, Items, exact, Index, Robot-Human, LV),
        ground(Items)
    ->  explain_graph_(LV, Index, Robot, Human, Lim, EG),
        p_set_graph(P1, EG, P)
    ;   p_graph(P1, G1), ( G1 == none ; g_whole(G1, true) )
    ->  prepare_(Goal, Kitchen, Options, relevant, P)
    ;   P = P1
    ),
    why_no_tree_(P, Top, Result).

% explain_graph_(+LV, +Index, +Robot, +Human, +Lim, -Graph): the graph the
% missing-items search of every goal of the kitchen shares, built once and
% kept with the kitchen's whole graphs (whole_graph_/6):
%
%     g(Prod, Info, Derivable, AllProd, Bounds, explain(Rounds))
%
% Prod, Derivable and Bounds are the whole graph's; Info holds every unit
% of the FOON (usable or not), AllProd every producer of every key the
% kitchen lacks, and Rounds the rounds of relax_/8 for the whole FOON,
% r(Missable, Relaxed, Derivable, MProd) each: the leaves missable, then
% also the keys on cycles, and so on.  What a goal's explanation needs
% from its own graph is the part of these its keys reach, and none of
% them depends on the goal (relax_/8 stops at the first round that makes
% a goal key; missing_/3 takes the same round), so a no-tree goal costs
% its own search only (it cost a relevant graph and a relax_ over it,
% about the whole FOON when the goal cannot be made).
explain_graph_(LV, Index, Robot, Human, Lim, Graph) :-
    whole_graph_(LV, Index, Robot, Human, Lim, Whole),
    robot_profile_version(Robot, RV),
    robot_profile_version(Human, HV),
    Key = ek(Robot, RV, Human, HV),
    arg(5, LV, Graphs),
    (   member(wg(Key0, Graph0), Graphs),
        Key0 == Key
    ->  Graph = Graph0
    ;   arg(2, LV, Avail),
        Index = ix(Units, IxProd, _, Keys, _),
        findall(U-u(In, Out, R, H),
                ( gen_assoc(U, Units, u(In, Out)),
                  tick_(Lim),
                  unit_rate(Robot, U, R),
                  unit_human_rate(Human, U, H) ), IPairs),
        list_to_assoc(IPairs, Info),
        compound_name_arity(Keys, _, NK),
        findall(K-Us, ( between(1, NK, K),
                        \+ get_assoc(K, Avail, _),
                        arg(K, IxProd, Us) ), APairs),
        list_to_assoc(APairs, AllProd),
        findall(K-1, member(K-[], APairs), Leaves),
        list_to_assoc(Leaves, Missable0),
        Whole = g(Prod, _, Derivable, _, Bounds, _),
        Graph1 = g(Prod, Info, Derivable, AllProd, Bounds, explain(rounds([], Missable0))),
        arg(5, LV, Graphs1),
        nb_setarg(5, LV, [wg(Key, Graph1)|Graphs1]),
        arg(5, LV, [wg(_, Graph)|_])
    ).

% select_round_(+Rounds, +A, +AllProd, +Info, +GKs, -Round): the first
% round of relax_/8 that makes a goal key, or the last; Rounds is
% rounds(Done, Next), the rounds made so far, in order, and the missable
% keys of the next (`none`: no key is left to make missable).  Rounds are
% made when a goal needs them and kept for the kitchen's later goals.
select_round_(Rounds, A, AllProd, Info, GKs, Round) :-
    arg(1, Rounds, Done),
    (   member(Round, Done),
        Round = r(_, Relaxed, Derivable, _),
        member(K, GKs),
        ( get_assoc(K, Relaxed, _) ; get_assoc(K, Derivable, _) )
    ->  true
    ;   arg(2, Rounds, Next),
        Next \== none
    ->  next_round_(Rounds, A, AllProd, Info, Next),
        select_round_(Rounds, A, AllProd, Info, GKs, Round)
    ;   last(Done, Round)
    ).

next_round_(Rounds, A, AllProd, Info, M0) :-
    put_all_(A, M0, Relaxed0),
    knuth_(miss, Relaxed0, AllProd, Info, D0, Unset),
    missing_producers_(AllProd, Info, Relaxed0, D0, MProd0),
    cycle_keys_(Unset, AllProd, Info, New0),
    exclude(pair_in_assoc_(M0), New0, New),
    (   New == []
    ->  Next = none
    ;   foldl([X-V, B0, B]>>put_assoc(X, B0, V, B), New, M0, Next)
    ),
    arg(1, Rounds, Done),
    append(Done, [r(M0, Relaxed0, D0, MProd0)], Done1),
    nb_setarg(1, Rounds, Done1),
    nb_setarg(2, Rounds, Next).

% explain_budget_(+Options, -Seconds): option explain_timeout(S) (`inf`:
% none); by default a quarter of the query's timeout, at most 1 s
explain_budget_(Options, Budget) :-
    (   option(explain_timeout(B0), Options)
    ->  (   B0 == inf -> Budget = inf
        ;   must_be(number, B0), B0 > 0 -> Budget = B0
        ;   domain_error(positive_timeout, B0)
        )
    ;   option(timeout(T), Options, 10),
        (   number(T) -> Budget is min(1.0, T / 4) ; Budget = 1.0 )
    ).

cut_off_result_(Top, Budget, missing(Alts, cut_off(Budget))) :-
    arg(1, Top, Kept),
    (   Kept \== []
    ->  sort_candidates_(Kept, Alts)
    ;   arg(3, Top, Fallback),
        (   Fallback == none -> Alts = [] ; Alts = [Fallback] )
    ).

why_no_tree_(P, Top, Result) :-
    p_m(P, M),
    (   M > 0,
        p_set_m(P, 0, P0),
        optimal_(P0, _)
    ->  p_graph(P, G),
        g_info(G, Info),
        assoc_to_keys(Info, Us),
        length(Us, MaxM),
        table_(P0, 0, MaxM, Table),
        findall(N, ( member(_-tree(Ts, _, _), Table), length(Ts, N) ), Ns),
        max_list(Ns, Max),
        Result = human_steps(Max)
    ;   missing_(P, Top, Alts),
        Result = missing(Alts)
    ).

%!  tree_probability(+Units:list, +Options, +M:integer, -Probability, -Human) is semidet.
%
%   Probability is P_M of the set Units under the profiles of Options;
%   Human the M units given to the human.  Fails if Units has at most
%   M units (except the empty tree with M = 0).

tree_probability(Units, Options, M, Prob, Human) :-
    option(robot(Robot), Options, none),
    option(human(HumanP), Options, none),
    findall(U-(R-H), ( member(U, Units),
                       unit_rate(Robot, U, R),
                       unit_human_rate(HumanP, U, H) ), Pairs),
    list_to_assoc(Pairs, C),
    prob_(C, Units, M, Prob, Human).

%!  task_tree_steps(+Tree, +Options, -Steps:list) is det.
%
%   Steps lists, for the units of Tree in order,
%   `step(Unit, Motion, Performer, Rate, RobotRate)`: Performer is
%   `robot` or `human`, Rate the performer's success rate and RobotRate
%   the robot's.

task_tree_steps(tree(Units, _, Human), Options, Steps) :-
    option(robot(Robot), Options, none),
    option(human(HumanP), Options, none),
    findall(step(U, Motion, Pf, Rate, R),
            ( member(U, Units),
              unit(U, Motion),
              unit_rate(Robot, U, R),
              (   memberchk(U, Human)
              ->  Pf = human, unit_human_rate(HumanP, U, Rate)
              ;   Pf = robot, Rate = R
              )
            ), Steps).

%!  task_tree_goal(+Goal, +Kitchen, +Tree, +Options, -Node) is det.
%
%   Node is the FOON object that Tree makes for Goal: the last output of
%   Tree's units that matches Goal at the level of Options (level(L),
%   default 3); for the empty tree, a FOON object matching Goal that a
%   kitchen item stands for.
%
%   @error existence_error(foon_goal, Text) if no FOON object matches Goal.

task_tree_goal(Goal, Kitchen, tree(Units, _, _), Options, Node) :-
    option(level(Level), Options, 3),
    level_index_(Level, _, Index),
    goal_keys_fast_(Level, Index, Goal, Ids),
    maplist(ix_key_(Index), Ids, Keys),
    reverse(Units, Rev),
    (   member(U, Rev),
        unit_outputs(U, Outs),
        member(Node, Outs),
        node_key(Level, Node, K),
        memberchk(K, Keys)
    ->  true
    ;   goal_keys_(Level, Goal, _, Nodes),
        member(Node, Nodes),
        kitchen_items(Kitchen, Items),
        member(Item, Items),
        item_key_match_(Level, Item, Node)
    ->  true
    ;   goal_keys_(Level, Goal, _, [Node|_])
    ).

%!  tree_substitutions(+Goal, +Kitchen, +Tree, +Options, -Uses:list) is det.
%
%   Uses lists `use(Needed, Have, Note)` for every object a unit of Tree
%   needs that the kitchen lacks and no earlier unit makes, which the
%   matcher of Options (kitchen_has/6) satisfied with the kitchen item
%   Have.  [] with the default matcher `exact`.

tree_substitutions(Goal, Kitchen, tree(Units, _, _), Options, Uses) :-
    option(matcher(Matcher), Options, exact),
    (   Matcher == exact
    ->  Uses = []
    ;   option(level(Level), Options, 3),
        kitchen_items(Kitchen, Items),
        goal_keys_(Level, Goal, GKs, _),
        kitchen_term_keys_(Level, Items, A),
        foldl(unit_uses_(Level, Matcher, Items, A, GKs), Units, []-[], _-Rev),
        reverse(Rev, Uses)
    ).

unit_uses_(Level, Matcher, Items, A, GKs, U, Made0-Uses0, Made-Uses) :-
    unit_keys_(Level, U, input, In),
    foldl(input_use_(Level, Matcher, Items, A, GKs, Made0), In, Uses0, Uses),
    unit_keys_(Level, U, output, Out),
    append(Out, Made0, Made).

input_use_(Level, Matcher, Items, A, GKs, Made, K, Uses0, Uses) :-
    (   ( get_assoc(K, A, _) ; memberchk(K, Made) ; memberchk(K, GKs)
        ; member(use(N0, _, _), Uses0), node_key(Level, N0, K) )
    ->  Uses = Uses0
    ;   key_node_(Level, K, Needed),
        once(kitchen_has(Matcher, Level, Needed, Items, Have, Note))
    ->  Uses = [use(Needed, Have, Note)|Uses0]
    ;   Uses = Uses0
    ).

% -------------------------------------------------------------------
% Kitchens as values
%
% A kitchen state is kitchen(Items, Levels, Uses, Ground): Items the kitchen's
% items in canonical form (item_/2); Levels is levels(LV1, LV2, LV3), the
% argument of a level unbound until the kitchen is matched at it, then
%
%     lv(Gen, Avail, Unmatched, Derivable, Graphs)
%
%   Gen:       the level index it was matched against (a load makes a new
%              index, and the kitchen is matched anew)
%   Avail:     assoc key number -> kitchen, the keys the items stand for
%   Unmatched: the positions (from 0) of the items that stand for no
%              FOON object at the level
%   Derivable: none, or d(Usable, Made) of the forward pass
%   Graphs:    [wg(ProfileKey, Graph)], the whole FOON's graphs for it
%
% Uses is `prepared` for a kitchen of kitchen_prepare/3, whose queries
% all take the whole FOON's graph, or the number of queries asked of it;
% Ground is true if the items are ground.
% The parts are filled in place (nb_setarg/3) as queries need them, so
% that a kitchen is matched, passed over and made into a graph once.
% Prepared kitchens live in global variables, named by their number; a
% plain list is turned into a state once and kept until another list is
% asked (per store), so that many goals asked of one list pay once too.

%!  kitchen_prepare(+Items:list, -Kitchen, +Options:list) is det.
%
%   Kitchen is a prepared kitchen, `foon_kitchen(N)`, accepted wherever a
%   kitchen list is (task_tree/4, success_table/4, missing_items/4,
%   retrieve_tree/4) with the same answers.  Preparing matches the items
%   against the FOON of the current store at level(L) (default 3), makes
%   the forward pass and builds the whole FOON's graph for the profiles
%   robot(R) and human(H) (default `none`); other levels and profiles are
%   prepared by their first query.  A later load into the store makes the
%   kitchen match itself again on its next query.  Options timeout(S)
%   (default 10) bounds the preparation.  kitchen_drop/1 frees it.

kitchen_prepare(Items0, foon_kitchen(N), Options) :-
    must_be(list, Items0),
    must_be(list, Options),
    maplist(item_, Items0, Items),
    option(level(Level), Options, 3),
    must_be(between(1, 3), Level),
    option(robot(Robot), Options, none),
    option(human(Human), Options, none),
    known_profile_(Robot),
    known_profile_(Human),
    flag(foon_retrieval_kitchen, N, N + 1),
    kitchen_var_(N, Var),
    nb_setval(Var, kitchen(Items, levels(_, _, _), prepared, true)),
    time_limited_(Options, prepare_kitchen_(Var, Level, Robot, Human, Options)).

prepare_kitchen_(Var, Level, Robot, Human, Options) :-
    nb_getval(Var, State),
    level_index_(Level, Gen, Index),
    kitchen_level_(State, Level, Gen, Index, LV),
    option(timeout(T), Options, 10),
    limits_(T, inf, Lim),
    whole_graph_(LV, Index, Robot, Human, Lim, Graph),
    g_bounds(Graph, _).                 % the bounds of optimal retrieval, kept with it

kitchen_var_(N, Var) :-
    atom_concat(foon_prepared_kitchen_, N, Var).

%!  kitchen_unmatched(+Kitchen, +Level, -Items:list) is det.
%
%   Items are the items of Kitchen (a prepared kitchen or a list) that
%   stand for no FOON object of the current store at Level, in the order
%   of the kitchen, in canonical form.

kitchen_unmatched(Kitchen, Level, Items) :-
    kitchen_unmatched_positions(Kitchen, Level, Ps),
    kitchen_state_(Kitchen, State),
    arg(1, State, All),
    findall(I, ( member(P, Ps), nth0(P, All, I) ), Items).

%!  kitchen_unmatched_positions(+Kitchen, +Level, -Positions:list) is det.
%
%   As kitchen_unmatched/3, the positions of those items (from 0).

kitchen_unmatched_positions(Kitchen, Level, Ps) :-
    must_be(between(1, 3), Level),
    kitchen_state_(Kitchen, State),
    level_index_(Level, Gen, Index),
    kitchen_level_(State, Level, Gen, Index, LV),
    arg(3, LV, Ps).

%!  kitchen_items(+Kitchen, -Items:list) is det.
%
%   Items are the items of Kitchen in canonical form (node/3, course/4).

kitchen_items(Kitchen, Items) :-
    kitchen_state_(Kitchen, State),
    arg(1, State, Items).

%!  kitchen_drop(+Kitchen) is det.
%
%   Forget a prepared kitchen; using it later is an existence error.

kitchen_drop(foon_kitchen(N)) :-
    must_be(integer, N),
    kitchen_var_(N, Var),
    (   nb_current(Var, _) -> nb_delete(Var) ; true ).

% kitchen_state_(+Kitchen, -State): the state of a prepared kitchen, or of
% a list (made, or the one kept for the last list of the store)
kitchen_state_(foon_kitchen(N), State) :- !,
    must_be(integer, N),
    kitchen_var_(N, Var),
    (   nb_current(Var, State0)
    ->  State = State0
    ;   existence_error(foon_kitchen, foon_kitchen(N))
    ).
kitchen_state_(Kitchen, State) :-
    must_be(list, Kitchen),
    current_store(S),
    atom_concat(foon_list_kitchen_, S, Var),
    (   nb_current(Var, lk(Kitchen0, State0)),
        Kitchen0 == Kitchen
    ->  State = State0
    ;   maplist(item_, Kitchen, Items),
        (   ground(Items) -> Ground = true ; Ground = false ),
        State0 = kitchen(Items, levels(_, _, _), 0, Ground),
        (   ground(Kitchen)
        ->  nb_setval(Var, lk(Kitchen, State0)),
            nb_getval(Var, lk(_, State))
        ;   State = State0
        )
    ).

% kitchen_use_(+State, -Whole): count a query of the kitchen; Whole is
% true when it takes the whole FOON's graph (a prepared kitchen, or a
% list asked again)
kitchen_use_(State, Whole) :-
    arg(3, State, Uses),
    (   Uses == prepared
    ->  Whole = true
    ;   U is Uses + 1,
        nb_setarg(3, State, U),
        (   U >= 2 -> Whole = true ; Whole = false )
    ).

% kitchen_level_(+State, +Level, +Gen, +Index, -LV): the kitchen's level
% state for the index Gen, matched now if it was not yet (or against an
% older index)
kitchen_level_(State, Level, Gen, Index, LV) :-
    arg(2, State, Levels),
    arg(Level, Levels, LV0),
    (   nonvar(LV0),
        arg(1, LV0, Gen0),
        Gen0 == Gen
    ->  LV = LV0
    ;   arg(1, State, Items),
        kitchen_match_(Level, Index, Items, Avail, Unmatched),
        nb_setarg(Level, Levels, lv(Gen, Avail, Unmatched, none, [])),
        arg(Level, Levels, LV)
    ).

% kitchen_match_(+Level, +Index, +Items, -Avail, -Unmatched): the keys the
% items stand for, as numbers of the index (a key no unit mentions stays
% a term), and the positions of the items that stand for none.  Each item
% is looked up in the object table (its label) and the index (its keys,
% by binary search): time proportional to the kitchen, not to kitchen
% times FOON.
kitchen_match_(Level, Index, Items, Avail, Unmatched) :-
    object_table_(T),
    foldl(item_ids_(Level, T, Index), Items, Matches, 0, _),
    findall(I, ( member(m(_, Is, _), Matches), member(I, Is) ), Ids0),
    sort(Ids0, Ids),
    findall(Id-kitchen, member(Id, Ids), Pairs),
    list_to_assoc(Pairs, Avail),
    findall(P, member(m(P, _, none), Matches), Unmatched).

% item_ids_(+Level, +Table, +Index, +Item, -Match, +P0, -P): Match is
% m(P0, Ids, Flag) for the item at position P0: its keys' numbers, and
% Flag `none` if it stands for no FOON object
item_ids_(Level, T, Index, Item, m(P0, Ids, Flag), P0, P) :-
    P is P0 + 1,
    item_keys_(Level, T, Item, Ks, []),
    maplist(ix_id_(Index), Ks, Ids),
    (   member(Id, Ids), integer(Id) -> Flag = some ; Flag = none ).

% -------------------------------------------------------------------
% Preparing a query: the relevant graph
%
% p(Level, GoalKeys, Avail, Graph, M, Lim, Kitchen, Matcher)
%   Avail: assoc Key -> kitchen | subst(Have, Note)
%   Graph: g(Prod, Info, Derivable, AllProd, Bounds, Whole)
%     Prod:      assoc Key -> producers usable in a tree, best first
%     AllProd:   assoc Key -> every producer, by unit id (greedy, missing)
%     Info:      assoc Unit -> u(InKeys, OutKeys, R, H)
%     Derivable: assoc Key -> Value (dynamic-programming estimate)
%   Lim: lim(Deadline, TimeLimit, MaxDepth, Count)
%   Index: the level index of the store (level_index_/3)
%   Robot-Human: the profiles

p_level(p(L, _, _, _, _, _, _, _, _, _, _), L).
p_goal_keys(p(_, G, _, _, _, _, _, _, _, _, _), G).
p_avail(p(_, _, A, _, _, _, _, _, _, _, _), A).
p_graph(p(_, _, _, G, _, _, _, _, _, _, _), G).
p_m(p(_, _, _, _, M, _, _, _, _, _, _), M).
p_lim(p(_, _, _, _, _, L, _, _, _, _, _), L).
p_index(p(_, _, _, _, _, _, _, _, I, _, _), I).
p_profiles(p(_, _, _, _, _, _, _, _, _, R-H, _), R, H).
p_set_m(p(A, B, C, D, _, F, G, H, I, J, K), M, p(A, B, C, D, M, F, G, H, I, J, K)).
p_set_graph(p(A, B, C, _, E, F, G, H, I, J, K), D, p(A, B, C, D, E, F, G, H, I, J, K)).

%     Whole:     true for the cached graph of the whole FOON (whole_graph_/8)
g_prod(g(P, _, _, _, _, _), P).
g_info(g(_, I, _, _, _, _), I).
g_derivable(g(_, _, D, _, _, _), D).
g_all_prod(g(_, _, _, A, _, _), A).
g_whole(g(_, _, _, _, _, W), W).
g_bounds(G, B) :-
    arg(5, G, L),
    (   L = lazy(none, Prod, Info, Avail, Derivable)
    ->  object_bounds_(Prod, Info, Avail, Derivable, B),
        nb_setarg(1, L, B)
    ;   L = lazy(B, _, _, _, _)
    ).

prepare_(Goal, Kitchen, Options, P) :-
    prepare_(Goal, Kitchen, Options, full, P).

% prepare_(+Goal, +Kitchen, +Options, +Mode, -P): Mode full builds the
% relevant graph, or takes the whole FOON's cached graph when the kitchen
% is asked again; relevant always builds the goal's own graph (for the
% missing-items search); light (greedy, which explores lazily) none
prepare_(Goal, Kitchen, Options, Mode,
         p(Level, GoalKeys, Avail, Graph, M, Lim, Items, Matcher, Index, Robot-Human, LV)) :-
    must_be(list, Options),
    option(level(Level), Options, 3),
    must_be(integer, Level),
    (   between(1, 3, Level) -> true ; domain_error(foon_level, Level) ),
    option(robot(Robot), Options, none),
    option(human(Human), Options, none),
    known_profile_(Robot),
    known_profile_(Human),
    option(human_steps(M), Options, 0),
    must_be(nonneg, M),
    option(timeout(T), Options, 10),
    option(max_depth(D), Options, inf),
    (   T == inf -> true
    ;   must_be(number, T), T > 0 -> true
    ;   domain_error(positive_timeout, T)
    ),
    (   D == inf -> true ; must_be(nonneg, D) ),
    option(matcher(Matcher), Options, exact),
    limits_(T, D, Lim),
    kitchen_state_(Kitchen, KS),
    kitchen_use_(KS, Whole),
    arg(1, KS, Items),
    level_index_(Level, Gen, Index),
    goal_keys_fast_(Level, Index, Goal, GoalKeys),
    kitchen_level_(KS, Level, Gen, Index, LV),
    arg(2, LV, Avail0),
    (   Mode == light
    ->  Avail = Avail0,
        Graph = none
    ;   Mode == full,
        Matcher == exact,
        arg(4, KS, true)                % a ground kitchen
    ->  Avail = Avail0,
        (   Whole == true               % a kitchen asked again: the whole FOON once
        ->  whole_graph_(LV, Index, Robot, Human, Lim, Graph)
        ;   relevant_budget_(Index, Budget),
            build_graph_(gctx(Level, Robot, Human, Matcher, Items, GoalKeys, Lim, Index),
                         Budget, Avail0, _, Graph0)
        ->  Graph = Graph0
        ;   % the goal's graph spans much of the FOON: the whole one costs
            % little more, and the kitchen's later queries reuse it
            whole_graph_(LV, Index, Robot, Human, Lim, Graph)
        )
    ;   build_graph_(gctx(Level, Robot, Human, Matcher, Items, GoalKeys, Lim, Index),
                     inf, Avail0, Avail, Graph)
    ).

% relevant_budget_(+Index, -Budget): the most units a goal's own graph
% is built with before the whole FOON's graph is taken instead: an
% eighth of the FOON, at least the flag foonlogic_relevant_min_units
% (500)
relevant_budget_(ix(_, _, N, _, _), Budget) :-
    current_prolog_flag(foonlogic_relevant_min_units, Min),
    Budget is max(Min, N // 8).

% goal_keys_fast_(+Level, +Index, +Goal, -Keys): as goal_keys_/4, as
% numbers of the index (ix_id_/3); a node goal is looked up at once
goal_keys_fast_(Level, Index, Goal, Keys) :-
    item_(Goal, Item),
    (   Item = node(L, Ss, Is),
        node_key(Level, node(L, Ss, Is), K),
        ix_has_key_(Index, K)
    ->  ix_id_(Index, K, Id),
        Keys = [Id]
    ;   goal_keys_(Level, Goal, Keys0, _),
        maplist(ix_id_(Index), Keys0, Keys1),
        sort(Keys1, Keys)
    ).

% lv_derivable_(+LV, +Index, -Usable, -Made): one forward pass over the
% whole FOON from the kitchen of the level state LV (kitchen_level_/5), in
% time linear in its size (Dowling and Gallier's counters for Horn
% clauses): a unit fires when the count of its inputs neither available
% nor made drops to 0, and then makes its outputs.  Usable: the units that
% fire (ordered); Made: the keys they make that the kitchen lacks
% (ordered), exactly the derivable keys.  Kept in LV.
lv_derivable_(LV, Index, Usable, Made) :-
    arg(4, LV, D),
    (   D = d(Usable0, Made0)
    ->  Usable = Usable0, Made = Made0
    ;   arg(2, LV, Avail),
        forward_pass_(Index, Avail, Usable, Made),
        nb_setarg(4, LV, d(Usable, Made))
    ).

% whole_graph_(+LV, +Index, +Robot, +Human, +Lim, -Graph)
%
% The graph of the whole FOON for the kitchen of the level state LV and
% profiles, built once and kept in LV (the last four profile pairs;
% profile changes show in robot_profile_version/2), so that queries after
% the first pay for the search only.  The forward pass (lv_derivable_/4)
% first cuts the FOON to its usable units; Knuth's pass and the
% producers' order then work on those alone, which changes no value (a
% unit with an input that cannot be made never fires in Knuth's pass).
% Equal to the relevant graph of any goal where that graph reaches (the
% search never leaves it), except that it holds no unusable unit, which no
% tree has, and that its AllProd is Prod (only the missing-items search,
% which builds the goal's own graph, needs the unusable producers).
whole_graph_(LV, Index, Robot, Human, Lim, Graph) :-
    robot_profile_version(Robot, RV),
    robot_profile_version(Human, HV),
    Key = wk(Robot, RV, Human, HV),
    arg(5, LV, Graphs),
    (   member(wg(Key0, Graph0), Graphs),
        Key0 == Key
    ->  Graph = Graph0
    ;   arg(2, LV, Avail),
        lv_derivable_(LV, Index, Usable, _),
        Index = ix(Units, _, _, _, _),
        findall(U-u(In, Out, R, H),
                ( member(U, Usable),
                  get_assoc(U, Units, u(In, Out)),
                  tick_(Lim),
                  unit_rate(Robot, U, R),
                  unit_human_rate(Human, U, H) ), IPairs),
        list_to_assoc(IPairs, Info),
        empty_assoc(None),
        knuth_(prob, Avail, None, Info, Derivable, _, UVs),
        % every unit is usable, and Knuth's pass gave its estimate; one
        % sort orders the producers of every key as usable_producers_/5
        findall(K-k(NE, Z, U),
                ( member(U-pv(E, Z), UVs),
                  NE is -E,
                  get_assoc(U, Info, u(_, Out, _, _)),
                  member(K, Out),
                  \+ get_assoc(K, Avail, _) ), KEs0),
        msort(KEs0, KEs),
        group_pairs_by_key(KEs, Groups),
        maplist(producer_units_, Groups, ProdPairs),
        list_to_assoc(ProdPairs, Prod),
        Graph1 = g(Prod, Info, Derivable, Prod,
                   lazy(none, Prod, Info, Avail, Derivable), true),
        take_(3, Graphs, Keep),
        nb_setarg(5, LV, [wg(Key, Graph1)|Keep]),
        arg(5, LV, [wg(_, Graph)|_])    % the kept copy: its bounds are kept too
    ).

producer_units_(K-Es, K-Us) :-
    maplist(arg(3), Es, Us).

% time_limited_(+Options, :Goal): Goal (det) within the timeout of
% Options, whatever it does (the search also watches the clock, but
% building the index or a large graph does not)
time_limited_(Options, Goal) :-
    option(timeout(T), Options, 10),
    (   number(T), T > 0
    ->  catch(call_with_time_limit(T, Goal), time_limit_exceeded,
              throw(error(query_limit(time, T), context(task_tree/4, _))))
    ;   once(Goal)
    ).

known_profile_(none) :- !.
known_profile_(P) :-
    must_be(atom, P),
    (   robot_profile(P) -> true ; existence_error(robot_profile, P) ).

limits_(T, D, lim(Deadline, T, D, 0)) :-
    (   T == inf -> Deadline = inf ; get_time(Now), Deadline is Now + T ).

% tick_(+Lim): count a search step; check the clock every 256 steps

tick_(Lim) :-
    arg(4, Lim, C0),
    C is C0 + 1,
    nb_setarg(4, Lim, C),
    (   C /\ 255 =:= 0
    ->  check_time_(Lim)
    ;   true
    ).

check_time_(Lim) :-
    arg(1, Lim, Deadline),
    (   Deadline == inf
    ->  true
    ;   get_time(Now),
        (   Now > Deadline
        ->  arg(2, Lim, T),
            throw(error(query_limit(time, T), context(task_tree/4, _)))
        ;   true
        )
    ).

reset_deadline_(Lim) :-
    arg(2, Lim, T),
    (   T == inf -> true ; get_time(Now), D is Now + T, nb_setarg(1, Lim, D) ).

depth_ok_(Lim, N) :-
    arg(3, Lim, D),
    (   D == inf -> true
    ;   N =< D -> true
    ;   throw(error(query_limit(depth, D), context(task_tree/4, _)))
    ).

% build_graph_(+Ctx, +Budget, +Avail0, -Avail, -Graph): the goal's
% relevant graph; fails if it would hold more than Budget units (`inf`:
% no limit)

build_graph_(Ctx, Budget, Avail0, Avail, g(Prod, Info, Derivable, AllProd, Bounds, false)) :-
    Ctx = gctx(_, _, _, _, _, GoalKeys, _, _),
    empty_assoc(P0),
    empty_assoc(I0),
    bfs_(GoalKeys, Ctx, budget(Budget), Avail0, Avail, P0, AllProd, I0, Info0),
    Ctx = gctx(_, Robot, Human, _, _, _, _, _),
    assoc_to_list(Info0, IPs0),         % the rates once the graph is known
    maplist(unit_rates_(Robot, Human), IPs0, IPs),
    list_to_assoc(IPs, Info),
    knuth_(prob, Avail, AllProd, Info, Derivable, _),
    usable_producers_(AllProd, Info, Avail, Derivable, Prod),
    Bounds = lazy(none, Prod, Info, Avail, Derivable).   % made when needed

bfs_([], _, _, A, A, P, P, I, I).
bfs_([K|Ks], Ctx, B, A0, A, P0, P, I0, I) :-
    (   ( get_assoc(K, A0, _) ; get_assoc(K, P0, _) )
    ->  bfs_(Ks, Ctx, B, A0, A, P0, P, I0, I)
    ;   substitute_(Ctx, K, A0, A1)
    ->  bfs_(Ks, Ctx, B, A1, A, P0, P, I0, I)
    ;   Ctx = gctx(_, _, _, _, _, _, Lim, Index),
        tick_(Lim),
        ix_producers_(Index, K, Us),
        put_assoc(K, P0, Us, P1),
        foldl(unit_info_(Ctx, B), Us, I0-Ks, I1-Ks1),
        bfs_(Ks1, Ctx, B, A0, A, P1, P, I1, I)
    ).

substitute_(gctx(Level, _, _, Matcher, Items, GoalKeys, _, Index), Id, A0, A) :-
    Matcher \== exact,
    \+ memberchk(Id, GoalKeys),
    ix_key_(Index, Id, K),
    key_node_(Level, K, Needed),
    once(kitchen_has(Matcher, Level, Needed, Items, Have, Note)),
    put_assoc(Id, A0, subst(Have, Note), A).

key_node_(3, N, N).
key_node_(2, L-Ss, node(L, Ss, [])).
key_node_(1, L, node(L, [], [])) :- atom(L).

unit_info_(Ctx, B, U, I0-Ks0, I-Ks) :-
    (   get_assoc(U, I0, _)
    ->  I = I0, Ks = Ks0
    ;   arg(1, B, N0),
        (   N0 == inf -> true ; N0 > 0, N is N0 - 1, nb_setarg(1, B, N) ),
        Ctx = gctx(_, _, _, _, _, _, _, Index),
        ix_unit_(Index, U, In, Out),
        put_assoc(U, I0, u(In, Out), I),
        append(In, Ks0, Ks)
    ).

% unit_rates_(+Robot, +Human, +U-u(In, Out), -U-u(In, Out, R, H))
unit_rates_(Robot, Human, U-u(In, Out), U-u(In, Out, R, H)) :-
    unit_rate(Robot, U, R),
    unit_human_rate(Human, U, H).

unit_keys_(Level, U, Role, Keys) :-
    findall(P-K, ( unit_object(U, Role, P, L, Ss, Is),
                   node_key(Level, node(L, Ss, Is), K) ), Pairs),
    keysort(Pairs, Sorted),
    pairs_values(Sorted, Keys0),
    list_to_set(Keys0, Keys).

usable_producers_(AllProd, Info, Avail, Derivable, Prod) :-
    assoc_to_list(AllProd, Pairs),
    maplist(usable_(Info, Avail, Derivable), Pairs, Pairs1),
    list_to_assoc(Pairs1, Prod).

usable_(Info, Avail, Derivable, K-Us, K-Best) :-
    findall(E-U, ( member(U, Us),
                   get_assoc(U, Info, u(In, _, R, _)),
                   unit_estimate_(In, R, Avail, Derivable, E) ), Pairs),
    sort_by_estimate_(Pairs, Best).

% highest estimate first, then the smallest, then the lowest unit id
sort_by_estimate_(Pairs, Units) :-
    findall(k(NE, Z, U)-U, ( member(pv(E, Z)-U, Pairs), NE is -E ), Keyed),
    msort(Keyed, Sorted),
    pairs_values(Sorted, Units).

unit_estimate_(In, R, Avail, Derivable, E) :-
    foldl(input_value_(Avail, Derivable), In, pv(R, 1), E).

input_value_(Avail, Derivable, K, pv(P0, Z0), V) :-
    (   get_assoc(K, Avail, _) -> V = pv(P0, Z0)
    ;   get_assoc(K, Derivable, pv(X, Z)) -> P is P0 * X, Z1 is Z0 + Z, V = pv(P, Z1)
    ).

% -------------------------------------------------------------------
% knuth_(+Mode, +Avail, +Prod, +Info, -Final, -Unsettled)
%
% Knuth's generalisation of Dijkstra's algorithm to AND/OR graphs.  A
% unit fires when all its inputs that are not available are settled; its
% value is combined from its inputs' values and offered to its outputs.
% Mode prob: value pv(P, Z), P = r * product of the inputs' P, higher
% is better, then Z = 1 + sum of the inputs' Z (a count of units), lower
% is better: the dynamic-programming estimate, counting a shared unit
% once per use, and a size to break its ties (with all rates 1.0 the
% smallest derivation comes first).  Mode miss: value = sum of input
% values, lower is better, with the keys in Avail as leaves of value 0
% (used with missing leaves of value 1).  Both combinations are
% "superior" (no better than any input, in the lexicographic order for
% pv), so the first settled value of a key is its best.  Final maps the
% settled keys (exactly those some valid set of units makes) to their
% values.

%
% The graph is made once into mutable records, so that the pass itself
% looks nothing up: a slot s(Value, Offered, Consumers) per key that some
% unit needs or makes and the kitchen lacks (Value once settled, Offered
% the best priority offered so far, Consumers the records of the units
% that need it), kept in an array indexed by the key's number, and a
% record w(Count, InSlots, OutSlots, Base, Unit, Value) per unit (Count:
% its needed inputs not yet settled; Base: r in Mode prob, the sum of its
% available inputs' numbers in Mode miss; Value once it fires).  Avail is
% first copied into an array too.  Keys are the index's numbers here (every
% key of Info is one).

knuth_(Mode, Avail, Prod, Info, Final, Unsettled) :-
    knuth_(Mode, Avail, Prod, Info, Final, Unsettled, _).

% knuth_(..., -UnitValues): also the value of every unit that fires, as
% U-V pairs by unit id (in Mode prob, the estimate of unit_estimate_/5)
knuth_(Mode, Avail, Prod, Info, Final, Unsettled, UnitValues) :-
    assoc_to_list(Info, UPs),
    pairs_values(UPs, UIs),
    foldl(max_key_, UIs, 0, MaxK),
    functor(Slots, slots, MaxK),
    functor(Had, had, MaxK),            % argument K: Avail's value for key K
    forall(( gen_assoc(K, Avail, X), integer(K), K =< MaxK ), nb_setarg(K, Had, X)),
    foldl(knuth_record_(Mode, Had, Slots), UPs, Ws, Ks0, []),
    sort(Ks0, Ks),
    heap_new(MaxK, Slots, Heap),
    forall(( member(W, Ws), arg(1, W, 0) ), knuth_offer_(Mode, Heap, W)),
    knuth_loop_(Mode, Heap),
    findall(K-V, ( member(K, Ks), arg(K, Slots, S), arg(1, S, V), nonvar(V) ), FPs),
    list_to_assoc(FPs, Final),
    findall(U-V, ( member(W, Ws), arg(5, W, U), arg(6, W, V), nonvar(V) ), UnitValues),
    assoc_to_keys(Prod, PKs),
    exclude(in_assoc_(Final), PKs, Unsettled).

max_key_(u(In, Out, _, _), M0, M) :-
    foldl(max_, In, M0, M1),
    foldl(max_, Out, M1, M).

max_(X, M0, M) :- M is max(M0, X).

% knuth_record_(+Mode, +Avail, +Slots, +UnitInfo, -W, -Keys, ?Tail): the
% unit's record; its consumer links go into the slots of its needed
% inputs (setarg/3, so that all share one record); Keys lists the keys
% whose slots it made
knuth_record_(Mode, Had, Slots, U-u(In, Out, R, _), W, Ks0, Ks) :-
    knuth_inputs_(In, Mode, Had, Slots, InSlots, 0, Sum, Ks0, Ks1),
    length(InSlots, N),
    (   Mode == prob -> Base = R ; Base = Sum ),
    W = w(N, InSlots, OutSlots, Base, U, _Value),
    knuth_outputs_(Out, Had, Slots, OutSlots, Ks1, Ks),
    maplist(add_consumer_(W), InSlots).

add_consumer_(W, S) :-
    arg(3, S, C0),
    setarg(3, S, [W|C0]).

knuth_inputs_([], _, _, _, [], Sum, Sum, Ks, Ks).
knuth_inputs_([K|T], Mode, Had, Slots, Ss, Sum0, Sum, Ks0, Ks) :-
    arg(K, Had, X),
    (   nonvar(X)
    ->  (   Mode == miss, number(X) -> Sum1 is Sum0 + X ; Sum1 = Sum0 ),
        Ss = Ss1, Ks1 = Ks0
    ;   key_slot_(Slots, K, S, Ks0, Ks1),
        Ss = [S|Ss1], Sum1 = Sum0
    ),
    knuth_inputs_(T, Mode, Had, Slots, Ss1, Sum1, Sum, Ks1, Ks).

knuth_outputs_([], _, _, [], Ks, Ks).
knuth_outputs_([K|T], Had, Slots, Ss, Ks0, Ks) :-
    arg(K, Had, X),
    (   nonvar(X)
    ->  Ss = Ss1, Ks1 = Ks0
    ;   key_slot_(Slots, K, S, Ks0, Ks1),
        Ss = [K-S|Ss1]
    ),
    knuth_outputs_(T, Had, Slots, Ss1, Ks1, Ks).

key_slot_(Slots, K, S, Ks0, Ks) :-
    arg(K, Slots, S),
    (   var(S)
    ->  S = s(_, _, []), Ks0 = [K|Ks]
    ;   Ks0 = Ks
    ).

% knuth_offer_(+Mode, +Heap, +W): the unit fires: its value, offered to
% its outputs; a key is queued, or moved up in the queue, only when
% offered better than before (the first settled value of a key is the
% best offered, so no answer changes)
knuth_offer_(Mode, Heap, W) :-
    W = w(_, InSlots, OutSlots, Base, _, _),
    unit_value_(Mode, Base, InSlots, V),
    nb_setarg(6, W, V),
    priority_(Mode, V, Pr),
    forall(member(K-S, OutSlots), offer_key_(Heap, Pr, K, S)).

offer_key_(Heap, Pr, K, S) :-
    arg(1, S, Settled),
    arg(2, S, Offered),
    (   var(Settled),
        ( var(Offered) ; Pr @< Offered )
    ->  nb_setarg(2, S, Pr),
        heap_push(Heap, K)
    ;   true
    ).

in_assoc_(Assoc, K) :-
    get_assoc(K, Assoc, _).

priority_(prob, pv(P, Z), p(NP, Z)) :- NP is -P.
priority_(miss, V, V).

% unit_value_(+Mode, +Base, +InSlots, -V): from the settled values of the
% needed inputs; available ones count 1 (prob) or, in Mode miss, their
% number in Avail (a missing leaf costs 1; the kitchen 0), summed in Base
unit_value_(prob, R, InSlots, V) :-
    foldl(prob_input_, InSlots, pv(R, 1), V).
unit_value_(miss, Sum, InSlots, V) :-
    foldl(miss_input_, InSlots, Sum, V).

prob_input_(S, pv(P0, Z0), pv(P, Z)) :-
    arg(1, S, pv(X, Z1)),
    P is P0 * X,
    Z is Z0 + Z1.

miss_input_(S, V0, V) :-
    arg(1, S, X),
    V is V0 + X.

% value_of_(+Mode, +Priority, -Value): the value a priority stands for
value_of_(prob, p(NP, Z), pv(P, Z)) :- P is -NP.
value_of_(miss, V, V).

knuth_loop_(Mode, Heap) :-
    (   heap_pop(Heap, K)
    ->  heap_slots(Heap, Slots),
        arg(K, Slots, S),
        arg(2, S, Pr),
        value_of_(Mode, Pr, V),
        nb_setarg(1, S, V),
        arg(3, S, Ws),
        forall(member(W, Ws), knuth_fire_(Mode, Heap, W)),
        knuth_loop_(Mode, Heap)
    ;   true
    ).

knuth_fire_(Mode, Heap, W) :-
    arg(1, W, N0),
    N is N0 - 1,
    nb_setarg(1, W, N),
    (   N =:= 0
    ->  knuth_offer_(Mode, Heap, W)
    ;   true
    ).

p_solvable(P) :-
    p_goal_keys(P, GKs),
    p_avail(P, A),
    p_graph(P, G),
    g_derivable(G, D),
    member(K, GKs),
    ( get_assoc(K, A, _) ; get_assoc(K, D, _) ),
    !.

goal_available_(P) :-
    p_goal_keys(P, GKs),
    p_avail(P, A),
    member(K, GKs),
    get_assoc(K, A, _),
    !.

% -------------------------------------------------------------------
% The generator of task trees (see the module documentation)
%
% gen_(+Mode, +P, +Needs, +C0, +S0, +O0, +N0, -C, -S)
%   Needs: need(Consumer, Key) still to meet, first first
%   C: assoc Unit -> R-H, the units chosen
%   S: assoc Consumer -> Suppliers (reversed), the supplier graph
%   O: assoc Key -> Units chosen that output Key
%   N: the number of units chosen
%   Mode: enum, or bb(Best) with Best = best(Probability, Tree)

gen_(_, _, [], C, S, _, _, C, S).
gen_(Mode, P, Needs0, C0, S0, O0, N0, C, S) :-
    Needs0 = [_|_],
    p_graph(P, G00),
    g_prod(G00, Prod00),
    select_need_(P, Prod00, Needs0, C0, O0, Need, Needs),
    Need = need(Cons, K),
    p_avail(P, A),
    O0 = o(Outs, Assign),
    (   get_assoc(K, A, _)
    ->  gen_(Mode, P, Needs, C0, S0, O0, N0, C, S)
    ;   get_assoc(K, Assign, W)                 % the key's supplier serves all
    ->  supplied_by_(S0, Cons, W, S1),
        gen_(Mode, P, Needs, C0, S1, O0, N0, C, S)
    ;   p_lim(P, Lim),
        tick_(Lim),
        bound_ok_(Mode, P, C0, Needs0, Outs),
        (   reuse_output_(P, Need, S0, O0, S1, O1),
            gen_(Mode, P, Needs, C0, S1, O1, N0, C, S)
        ;   p_graph(P, G),
            g_prod(G, Prod),
            N1 is N0 + 1,
            new_producer_(P, Prod, depth(Lim, N1), Need, Needs, C0, S0, O0, C1, S1, O1, Needs1),
            gen_(Mode, P, Needs1, C1, S1, O1, N1, C, S)
        )
    ).

% The three ways to meet need(Cons, K) that gen_/9 and mgen_/12 share:
%
% supplied_by_(+S0, +Cons, +W, -S): W, the key's supplier, serves Cons too
% (if that closes no cycle)
supplied_by_(S0, Cons, W, S) :-
    W \== Cons,
    \+ depends_(S0, W, Cons),
    add_edge_(Cons, W, S0, S).

% reuse_output_(+P, +Need, +S0, +O0, -S, -O) is nondet: a unit W already
% chosen that outputs K becomes its supplier
reuse_output_(P, need(Cons, K), S0, o(Outs, Assign), S, o(Outs, Assign1)) :-
    get_assoc(K, Outs, Ws),
    member(W, Ws),
    supplied_by_(S0, Cons, W, S),
    put_assoc(K, Assign, W, Assign1),
    p_graph(P, G),
    g_info(G, Info),
    canonical_(Info, Assign1, S, Cons, W).

% new_producer_(+P, +Prod, +Check, +Need, +Needs, +C0, +S0, +O0, -C, -S,
% -O, -Needs1) is nondet: a producer U of K from Prod, not chosen yet,
% becomes K's supplier and its inputs new needs; Check is depth(Lim, N)
% (the limit applies to the N units then chosen) or none
new_producer_(P, Prod, Check, need(Cons, K), Needs, C0, S0, o(Outs, Assign), C, S,
              o(Outs1, Assign1), Needs1) :-
    get_assoc(K, Prod, Us),
    member(U, Us),
    \+ get_assoc(U, C0, _),
    (   Check = depth(Lim, N) -> depth_ok_(Lim, N) ; true ),
    p_graph(P, G),
    g_info(G, Info),
    get_assoc(U, Info, u(In, Out, R, H)),
    put_assoc(U, C0, R-H, C),
    add_edge_(Cons, U, S0, S),
    foldl(add_output_(U), Out, Outs, Outs1),
    put_assoc(K, Assign, U, Assign1),
    canonical_(Info, Assign1, S, Cons, U),
    p_avail(P, A),
    exclude(in_assoc_(A), In, NeedKeys),
    findall(need(U, X), member(X, NeedKeys), New),
    append(New, Needs, Needs1).

% canonical_(+Info, +Assign, +S, +Cons, +T): after the edge Cons -> T, no
% key that T outputs has as supplier a unit that depends on Cons (or is
% Cons): T would fire first and make the key, so the supplier would not be
% its earliest maker, and no task tree is built this way (Lemma 2)
canonical_(Info, Assign, S, Cons, T) :-
    get_assoc(T, Info, u(_, Out, _, _)),
    \+ ( member(X, Out),
          get_assoc(X, Assign, U),
          U \== T,
          (   U == Cons
          ->  true
          ;   U \== goal,
              depends_(S, U, Cons)
          ) ).

% select_need_(+P, +Needs, +C, +O, -Need, -Rest): the need to meet next:
% one met already (the kitchen, or its key's supplier) if any, else the
% one with the fewest ways to meet it, the first of those.  Forced needs
% first put in the units that every completion has, so that the choices
% after them see those units as existing suppliers and branch less
select_need_(P, Prod, Needs, C0, o(Outs, Assign), Need, Rest) :-
    p_avail(P, A),
    (   nth0(I, Needs, N), N = need(_, K),
        ( get_assoc(K, A, _) ; get_assoc(K, Assign, _) )
    ->  nth0(I, Needs, Need, Rest)
    ;   findall(W-I, ( nth0(I, Needs, need(_, K)),
                       ways_(K, Prod, Outs, C0, W) ), WIs),
        keysort(WIs, [_-Best|_]),
        nth0(Best, Needs, Need, Rest)
    ),
    !.

ways_(K, Prod, Outs, C0, W) :-
    (   get_assoc(K, Outs, Ws) -> length(Ws, W0) ; W0 = 0 ),
    (   get_assoc(K, Prod, Us) -> true ; Us = [] ),
    aggregate_all(count, ( member(U, Us), \+ get_assoc(U, C0, _) ), W1),
    W is W0 + W1.

add_edge_(Cons, W, S0, S) :-
    (   get_assoc(Cons, S0, L) -> true ; L = [] ),
    put_assoc(Cons, S0, [W|L], S).

add_output_(U, K, O0, O) :-
    (   get_assoc(K, O0, L) -> true ; L = [] ),
    put_assoc(K, O0, [U|L], O).

% depends_(+S, +From, +To): To is reached from From through suppliers
depends_(S, From, To) :-
    empty_assoc(V0),
    reach_(S, [From], To, V0).

reach_(S, [X|Xs], To, V0) :-
    (   X == To
    ->  true
    ;   get_assoc(X, V0, _)
    ->  reach_(S, Xs, To, V0)
    ;   put_assoc(X, V0, t, V1),
        (   get_assoc(X, S, Ys) -> append(Ys, Xs, Zs) ; Zs = Xs ),
        reach_(S, Zs, To, V1)
    ).

% leaf_(+P, +C, +S, -Tree): a complete choice; fails if not minimal or
% not eligible for M human steps

leaf_(P, C, S, tree(Order, Prob, Human)) :-
    assoc_to_keys(C, Units),
    order_(S, Order),
    p_m(P, M),
    prob_(C, Order, M, Prob, Human),
    minimal_(P, Units).

% order_(+S, -Order): post-order of the supplier graph from the goal
order_(S, Order) :-
    empty_assoc(V0),
    post_(goal, S, V0, _, [], Rev),
    reverse(Rev, Order0),
    exclude(==(goal), Order0, Order).

post_(X, S, V0, V, Acc0, Acc) :-
    (   get_assoc(X, V0, _)
    ->  V = V0, Acc = Acc0
    ;   put_assoc(X, V0, t, V1),
        (   get_assoc(X, S, Ys0) -> reverse(Ys0, Ys) ; Ys = [] ),
        foldl(post_step_(S), Ys, V1-Acc0, V-Acc1),
        Acc = [X|Acc1]
    ).

post_step_(S, Y, V0-A0, V-A) :-
    post_(Y, S, V0, V, A0, A).

% prob_(+C, +Units, +M, -Prob, -Human)

prob_(C, Units, M, Prob, Human) :-
    length(Units, N),
    (   N =:= 0
    ->  M =:= 0, Prob = 1.0, Human = []
    ;   M < N,
        findall(k(R, NH, U), ( member(U, Units), get_assoc(U, C, R-H), NH is -H ), Ks),
        msort(Ks, Sorted),
        length(HumanKs, M),
        append(HumanKs, _, Sorted),
        findall(U, member(k(_, _, U), HumanKs), Human0),
        msort(Human0, Human),
        msort(Units, Us),
        foldl(factor_(C, Human), Us, 1.0, Prob)
    ).

factor_(C, Human, U, P0, P) :-
    get_assoc(U, C, R-H),
    (   memberchk(U, Human) -> P is P0 * H ; P is P0 * R ).

% minimal_(+P, +Units): no unit of Units can be left out (Lemma 1)

minimal_(P, Units) :-
    \+ ( member(U, Units),
         removable_(P, U, Units) ).

removable_(P, U, Units) :-
    p_graph(P, G),
    g_info(G, Info),
    p_avail(P, A),
    p_goal_keys(P, GKs),
    subtract(Units, [U], Rest),
    get_assoc(U, Info, u(_, Out, _, _)),
    % quick test: each needed output of U is output by another unit
    forall(( member(K, Out), needed_key_(K, Rest, Info, A, GKs) ),
           ( member(W, Rest), get_assoc(W, Info, u(_, WOut, _, _)), memberchk(K, WOut) )),
    valid_(Rest, Info, A, GKs).

needed_key_(K, Rest, Info, A, GKs) :-
    \+ get_assoc(K, A, _),
    (   memberchk(K, GKs)
    ;   member(W, Rest), get_assoc(W, Info, u(In, _, _, _)), memberchk(K, In)
    ),
    !.

% valid_(+Units, +Info, +Avail, +GoalKeys): the closure fires every unit
% and makes a goal key
valid_(Units, Info, A, GKs) :-
    empty_assoc(Made0),
    closure_(Units, Info, A, Made0, Made, Left),
    Left == [],
    member(K, GKs),
    ( get_assoc(K, A, _) ; get_assoc(K, Made, _) ),
    !.

% passes over the units in their order, each unit firing as soon as its
% inputs are had (a chain in firing order fires in one pass), until a
% pass fires none
closure_(Units, Info, A, Made0, Made, Left) :-
    fire_pass_(Units, Info, A, Made0, Made1, Rest, false, Fired),
    (   Fired == false
    ->  Made = Made1, Left = Rest
    ;   closure_(Rest, Info, A, Made1, Made, Left)
    ).

fire_pass_([], _, _, M, M, [], F, F).
fire_pass_([U|Us], Info, A, M0, M, Rest, F0, F) :-
    (   fires_(Info, A, M0, U)
    ->  made_(Info, U, M0, M1),
        fire_pass_(Us, Info, A, M1, M, Rest, true, F)
    ;   Rest = [U|Rest1],
        fire_pass_(Us, Info, A, M0, M, Rest1, F0, F)
    ).

fires_(Info, A, Made, U) :-
    get_assoc(U, Info, u(In, _, _, _)),
    forall(member(K, In), ( get_assoc(K, A, _) ; get_assoc(K, Made, _) )).

made_(Info, U, M0, M) :-
    get_assoc(U, Info, u(_, Out, _, _)),
    foldl(made_key_, Out, M0, M).

made_key_(K, M0, M) :-
    put_assoc(K, M0, t, M).

% firing order of a valid set: repeatedly the first unit (in list order)
% whose inputs are available
firing_order_(Units, Info, A, Order) :-
    empty_assoc(M0),
    firing_(Units, Info, A, M0, Order).

firing_([], _, _, _, []) :- !.
firing_(Units, Info, A, M0, [U|Order]) :-
    select_first_(Units, Info, A, M0, U, Rest),
    !,
    made_(Info, U, M0, M1),
    firing_(Rest, Info, A, M1, Order).

select_first_([U|Us], Info, A, M, X, Rest) :-
    (   fires_(Info, A, M, U)
    ->  X = U, Rest = Us
    ;   Rest = [U|Rest1],
        select_first_(Us, Info, A, M, X, Rest1)
    ).

% -------------------------------------------------------------------
% Enumeration (method all)

enumerate_(P, Tree) :-
    (   goal_available_(P)
    ->  p_m(P, 0),
        Tree = tree([], 1.0, [])
    ;   p_solvable(P),
        p_goal_keys(P, GKs),
        p_lim(P, Lim),
        empty_assoc(E),
        distinct(Units,
                 ( member(GK, GKs),
                   gen_(enum, P, [need(goal, GK)], E, E, o(E, E), 0, C, S),
                   assoc_to_keys(C, Units),
                   leaf_(P, C, S, Tree)
                 )),
        (   true
        ;   reset_deadline_(Lim),
            fail
        )
    ).

% -------------------------------------------------------------------
% Optimal retrieval: branch and bound

optimal_(P, Tree) :-
    optimal_(P, none, Tree).

% optimal_(+P, +Seed, -Tree): Seed, a task tree or none, is the tree to
% beat; with none, greedy's tree is (a task tree found fast, often good)
optimal_(P, Seed0, Tree) :-
    (   goal_available_(P)
    ->  p_m(P, 0),
        Tree = tree([], 1.0, [])
    ;   p_solvable(P),
        p_goal_keys(P, GKs),
        empty_assoc(E),
        (   Seed0 == none, dp_seed_(P, seed(Us0))
        ->  p_lim(P, Lim0),
            (   p_m(P, 0), arg(3, Lim0, inf)
            ->  Seed = seed(Us0, false)  % made minimal only if it is the answer
            ;   minimise_(P, Us0, Us1),
                length(Us1, GN),
                depth_ok_(Lim0, GN),
                Seed = seed(Us1, true)
            )
        ;   Seed = Seed0
        ),
        seed_best_(P, Seed, Best),
        (   member(GK, GKs),
            gen_(bb(Best), P, [need(goal, GK)], E, E, o(E, E), 0, C, S),
            improving_leaf_(P, C, S, Best),
            fail
        ;   true
        ),
        arg(2, Best, Tree0),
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

seed_best_(P, seed(Units, Minimal), best(Prob, seed(Units, Minimal))) :- !,
    seed_best_(P, tree(Units, _, _), best(Prob, _)).
seed_best_(P, tree(Units, _, _), best(Prob, tree(Units, Prob, Human))) :-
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
seed_best_(_, _, best(-1.0, none)).

improving_leaf_(P, C, S, Best) :-
    order_(S, Order),
    p_m(P, M),
    prob_(C, Order, M, Prob, Human),
    arg(1, Best, B0),
    Prob > B0,
    assoc_to_keys(C, Units),
    minimal_(P, Units),
    nb_setarg(1, Best, Prob),
    nb_setarg(2, Best, tree(Order, Prob, Human)).

bound_ok_(enum, _, _, _, _).
bound_ok_(bb(Best), P, C0, Needs, Outs) :-
    arg(1, Best, B),
    (   B < 0
    ->  true
    ;   p_graph(P, G),
        g_bounds(G, b(_, _, _, Cap)),
        B < Cap,                        % no tree can beat the best robot rate
        bound_(P, C0, Needs, Outs, UB),
        UB > B
    ).

% bound_(+P, +C, +Needs, +O, -UB): Lemma 3
bound_(P, C0, Needs, O0, UB) :-
    assoc_to_list(C0, UCs),
    pairs_values(UCs, RHs),
    p_avail(P, A),
    p_graph(P, G),
    g_prod(G, Prod),
    g_info(G, Info),
    g_bounds(G, b(Bits, Closure, H, _)),
    (   Bits == none -> CB = 0 ; foldl(chosen_bit_(Bits), UCs, 0, CB) ),
    findall(K, ( member(need(_, K), Needs),
                 \+ get_assoc(K, A, _),
                 \+ get_assoc(K, O0, _) ), Ks0),
    sort(Ks0, Ks),
    findall(F-Set, ( member(K, Ks),
                     need_factor_(K, Prod, Info, Bits, Closure, H, CB, F, Set) ), Virt0),
    keysort(Virt0, Virt),
    independent_factors_(Virt, 0, Fs),
    findall(R-1.0, member(R, Fs), VRHs),
    append(RHs, VRHs, All),
    p_m(P, M),
    best_product_(All, M, UB).

chosen_bit_(Bits, U-_, X0, X) :-
    get_assoc(U, Bits, B),
    X is X0 \/ B.

% a need no chosen unit can take part in making is bounded by H; any
% other by its best new producer's rate (one new unit at least)
need_factor_(K, Prod, Info, Bits, Closure, H, CB, F, Set) :-
    (   Closure \== none,
        get_assoc(K, Closure, CK),
        CK /\ CB =:= 0
    ->  get_assoc(K, H, F),
        Set = CK
    ;   ( get_assoc(K, Prod, Us) -> true ; Us = [] ),
        max_rate_(Us, Info, F),
        (   Bits == none
        ->  sort(Us, Set)               % an ordered set of units
        ;   foldl(unit_bit_(Bits), Us, 0, Set)
        )
    ).

unit_bit_(Bits, U, X0, X) :-
    get_assoc(U, Bits, B),
    X is X0 \/ B.

independent_factors_([], _, []).
independent_factors_([F-Set|T], Used, Fs) :-
    (   disjoint_sets_(Set, Used)
    ->  Fs = [F|Fs1],
        union_sets_(Set, Used, Used1)
    ;   Fs = Fs1,
        Used1 = Used
    ),
    independent_factors_(T, Used1, Fs1).

% sets of units are bitsets (integers), or ordered lists on large graphs
disjoint_sets_(A, B) :-
    (   integer(A), integer(B) -> A /\ B =:= 0
    ;   to_ordset_(A, OA), to_ordset_(B, OB), ord_disjoint(OA, OB)
    ).

union_sets_(A, B, U) :-
    (   integer(A), integer(B) -> U is A \/ B
    ;   to_ordset_(A, OA), to_ordset_(B, OB), ord_union(OA, OB, U)
    ).

to_ordset_(0, []) :- !.
to_ordset_(S, S).

% best_product_(+RHs, +M, -P): the product with up to M factors taken
% from the human rate instead of the robot rate, chosen at best
best_product_(RHs, M, P) :-
    findall(k(NG, R, H), ( member(R-H, RHs), gain_(R, H, G), NG is -G ), Ks),
    msort(Ks, Sorted),
    best_product_(Sorted, M, 1.0, P).

best_product_([], _, P, P).
best_product_([k(NG, R, H)|T], M, P0, P) :-
    (   M > 0, NG < -1.0
    ->  P1 is P0 * H, M1 is M - 1
    ;   P1 is P0 * R, M1 = M
    ),
    best_product_(T, M1, P1, P).

gain_(R, H, G) :-
    (   R > 0 -> G is H / R
    ;   H > 0 -> G = 1.0e300
    ;   G = 1.0
    ).

% -------------------------------------------------------------------
% Greedy retrieval: Algorithm 2 with the fixes of the module docs
%
% gq(Queue, Made, Fired, Children, Idle)

greedy_(P, Tree) :-
    (   goal_available_(P)
    ->  Tree = tree([], 1.0, [])
    ;   p_goal_keys(P, GKs),
        empty_assoc(E),
        greedy_loop_(P, GKs, E, [], Fired0),
        reverse(Fired0, Fired),
        p_index(P, Ix),
        p_profiles(P, Robot, HumanP),
        findall(U-u(In, Out, R, H), ( member(U, Fired),
                                      ix_unit_(Ix, U, In, Out),
                                      unit_rate(Robot, U, R),
                                      unit_human_rate(HumanP, U, H) ), IPairs),
        list_to_assoc(IPairs, Info),
        p_set_graph(P, g(none, Info, none, none, none, false), P1),
        p_avail(P, A),
        needed_units_(Fired, Info, A, GKs, Needed),
        minimise_(P1, Needed, Units),
        firing_order_(Units, Info, A, Order),
        length(Order, N),
        p_m(P, M0),
        M is min(M0, max(N - 1, 0)),
        findall(U-(R-H), ( member(U, Order), get_assoc(U, Info, u(_, _, R, H)) ), Pairs),
        list_to_assoc(Pairs, C),
        prob_(C, Order, M, Prob, Human),
        Tree = tree(Order, Prob, Human)
    ).

% greedy_loop_(+P, +GKs, +Made, +Fired, -FiredAtEnd)
%
% The queue is q(Front, Back, Length, Queued): a FIFO queue as two lists
% (Back reversed) with an assoc of its members; an object removed from
% the queue (section 5.2.1) leaves the assoc and is skipped when it comes
% up.  Links is l(Children, Parents): which object queued which.  Idle
% counts the heads taken since the last change; more than Length in a
% row is a whole pass without change.
%
% Greedy fails exactly when no task tree exists, but may take long to
% find out (it executes every unit it can); after 1024 heads it asks the
% forward pass (derivable_/6; with a matcher, the goal's graph) and fails at once if no goal key can
% be made.  This changes no answer.
greedy_loop_(P, GKs, Made, Fired0, Fired) :-
    list_to_queue_(GKs, Q),
    empty_assoc(E),
    greedy_loop_(P, Q, Made, Fired0, l(E, E), 0, Fired).

greedy_loop_(P, Queue, Made, Fired0, Links, Idle, Fired) :-
    p_goal_keys(P, GKs),
    p_avail(P, A),
    p_lim(P, Lim),
    tick_(Lim),
    arg(4, Lim, Count),
    (   member(K, GKs), get_assoc(K, Made, _)
    ->  Fired = Fired0
    ;   (   Count =:= 1024 -> greedy_solvable_(P) ; true ),
        Queue = q(_, _, Len, _),
        Idle =< Len,
        pop_(Queue, H, Q1),
        (   get_assoc(H, Made, _)
        ->  greedy_loop_(P, Q1, Made, Fired0, Links, 0, Fired)
        ;   p_index(P, Ix),
            ix_producers_(Ix, H, Cands),
            (   member(U, Cands),
                ix_unit_(Ix, U, In, Out),
                forall(member(X, In), ( get_assoc(X, A, _) ; get_assoc(X, Made, _) ))
            ->  foldl(made_key_, Out, Made, Made1),
                empty_assoc(R0),
                orphans_(Out, GKs, Links, A, Made1, R0, Q1, Q2),
                greedy_loop_(P, Q2, Made1, [U|Fired0], Links, 0, Fired)
            ;   findall(X, ( member(U, Cands),
                             ix_unit_(Ix, U, In, _),
                             member(X, In),
                             \+ get_assoc(X, A, _),
                             \+ get_assoc(X, Made, _) ), Xs0),
                list_to_set(Xs0, Xs),
                exclude(queued_(H, Q1), Xs, NewXs),
                add_links_(H, Xs, Links, Links1),
                foldl(push_, NewXs, Q1, Q2),
                push_(H, Q2, Q3),
                (   NewXs == [] -> Idle1 is Idle + 1 ; Idle1 = 0 ),
                greedy_loop_(P, Q3, Made, Fired0, Links1, Idle1, Fired)
            )
        )
    ).

greedy_solvable_(P) :-
    p_graph(P, none),
    !,
    P = p(Level, GKs, Avail0, _, _, Lim, Items, Matcher, Index, Robot-Human, LV),
    (   Matcher == exact
    ->  lv_derivable_(LV, Index, _, Made),
        member(K, GKs),
        ( get_assoc(K, Avail0, _) ; ord_memberchk(K, Made) ),
        !
    ;   build_graph_(gctx(Level, Robot, Human, Matcher, Items, GKs, Lim, Index),
                     inf, Avail0, Avail, Graph),
        p_solvable(p(Level, GKs, Avail, Graph, 0, Lim, Items, Matcher, Index, Robot-Human, LV))
    ).
greedy_solvable_(P) :-
    p_solvable(P).

list_to_queue_(Xs, q(Xs, [], N, In)) :-
    length(Xs, N),
    findall(X-t, member(X, Xs), Ps0),
    sort(Ps0, Ps),
    list_to_assoc(Ps, In).

% pop_(+Q0, -X, -Q): the next queued object (removed ones are skipped)
pop_(q([X|F], B, N, In0), Y, Q) :- !,
    (   del_assoc(X, In0, _, In)
    ->  N1 is N - 1,
        Y = X, Q = q(F, B, N1, In)
    ;   pop_(q(F, B, N, In0), Y, Q)
    ).
pop_(q([], B, N, In), X, Q) :-
    B \== [],
    reverse(B, F),
    pop_(q(F, [], N, In), X, Q).

push_(X, q(F, B, N, In0), q(F, [X|B], N1, In)) :-
    N1 is N + 1,
    put_assoc(X, In0, t, In).

unqueue_(X, q(F, B, N, In0), Q) :-
    (   del_assoc(X, In0, _, In)
    ->  N1 is N - 1, Q = q(F, B, N1, In)
    ;   Q = q(F, B, N, In0)
    ).

queued_(H, q(_, _, _, In), X) :-
    (   X == H -> true ; get_assoc(X, In, _) ).

add_links_(H, Xs, l(C0, P0), l(C, P)) :-
    (   get_assoc(H, C0, L0) -> true ; L0 = [] ),
    append(L0, Xs, L1),
    list_to_set(L1, L),
    put_assoc(H, C0, L, C),
    foldl(add_parent_(H), Xs, P0, P).

add_parent_(H, X, P0, P) :-
    (   get_assoc(X, P0, L0) -> true ; L0 = [] ),
    (   memberchk(H, L0) -> P = P0 ; put_assoc(X, P0, [H|L0], P) ).

% section 5.2.1: once objects are made, the queued objects all of whose
% parents are made (or removed) are removed, and so on down
orphans_([], _, _, _, _, _, Q, Q).
orphans_([K|Ks], GKs, Links, A, Made, R0, Q0, Q) :-
    Links = l(Children, Parents),
    (   get_assoc(K, Children, Xs) -> true ; Xs = [] ),
    Q0 = q(_, _, _, In),
    findall(X, ( member(X, Xs),
                 get_assoc(X, In, _),
                 \+ memberchk(X, GKs),
                 get_assoc(X, Parents, Ps),
                 forall(member(Pr, Ps),
                        ( get_assoc(Pr, Made, _) ; get_assoc(Pr, A, _) ; get_assoc(Pr, R0, _) ))
               ), Orphans),
    foldl(unqueue_, Orphans, Q0, Q1),
    foldl(made_key_, Orphans, R0, R1),
    append(Orphans, Ks, Ks1),
    orphans_(Ks1, GKs, Links, A, Made, R1, Q1, Q).

% needed_units_(+Fired, +Info, +A, +GKs, -Needed): the units the goal
% needs, each object taken from the first unit that made it
needed_units_(Fired, Info, A, GKs, Needed) :-
    empty_assoc(F0),
    foldl(first_maker_(Info), Fired, F0, First),
    (   member(K, GKs), get_assoc(K, First, U0) -> true ),
    empty_assoc(V0),
    needed_(First, Info, A, [U0], V0, V),
    include(in_assoc_(V), Fired, Needed).

first_maker_(Info, U, F0, F) :-
    get_assoc(U, Info, u(_, Out, _, _)),
    foldl(first_key_(U), Out, F0, F).

first_key_(U, K, X0, X) :-
    (   get_assoc(K, X0, _) -> X = X0 ; put_assoc(K, X0, U, X) ).



needed_(_, _, _, [], V, V).
needed_(First, Info, A, [U|Us], V0, V) :-
    (   get_assoc(U, V0, _)
    ->  needed_(First, Info, A, Us, V0, V)
    ;   put_assoc(U, V0, t, V1),
        get_assoc(U, Info, u(In, _, _, _)),
        findall(W, ( member(K, In), \+ get_assoc(K, A, _), get_assoc(K, First, W) ), Ws),
        append(Ws, Us, Us1),
        needed_(First, Info, A, Us1, V1, V)
    ).

% minimise_(+P, +Units, -Minimal): leave out redundant units, last first
% (removable_/3's test, with the makers and consumers of every key counted
% once and kept up to date, so that a unit that alone makes a needed key
% is kept without a look at the others)
minimise_(P, Units, Minimal) :-
    p_graph(P, G),
    g_info(G, Info),
    p_avail(P, A),
    p_goal_keys(P, GKs),
    empty_assoc(E),
    foldl(count_unit_(Info, 1), Units, E-E, Counts),
    reverse(Units, Rev),
    foldl(drop_if_redundant_(Info, A, GKs), Rev, Units-Counts, Minimal-_).

drop_if_redundant_(Info, A, GKs, U, Us0-C0, Us-C) :-
    (   get_assoc(U, Info, u(In, Out, _, _)),
        forall(member(K, Out), other_maker_or_unneeded_(K, In, A, GKs, C0)),
        subtract(Us0, [U], Rest),
        valid_(Rest, Info, A, GKs)
    ->  Us = Rest,
        count_unit_(Info, -1, U, C0, C)
    ;   Us = Us0, C = C0
    ).

other_maker_or_unneeded_(K, In, A, GKs, Makers-Consumers) :-
    (   get_assoc(K, A, _)
    ->  true
    ;   get_assoc(K, Makers, NM), NM > 1
    ->  true
    ;   \+ memberchk(K, GKs),
        (   get_assoc(K, Consumers, NC) -> true ; NC = 0 ),
        (   memberchk(K, In) -> NC =:= 1 ; NC =:= 0 )
    ).

count_unit_(Info, D, U, M0-C0, M-C) :-
    get_assoc(U, Info, u(In, Out, _, _)),
    foldl(add_count_(D), Out, M0, M),
    foldl(add_count_(D), In, C0, C).

add_count_(D, K, A0, A) :-
    (   get_assoc(K, A0, N0) -> N is N0 + D ; N = D ),
    put_assoc(K, A0, N, A).

% -------------------------------------------------------------------
% Missing items: the same search with missing leaves allowed
%
% mgen_(+P, +Missable, +Needs, +C0, +S0, +O0, +Miss0, +Top, -C, -Miss)

% missing_(+P, +Top, -Alternatives): Top, top(Kept, Start, Fallback), holds
% the candidates kept so far (and a set read off Knuth's pass), so that an
% explanation cut off by its budget still gives what it found
missing_(P, Top, Alternatives) :-
    p_graph(P, G),
    g_all_prod(G, AllProd),
    g_info(G, Info),
    p_avail(P, A),
    % leaves: needed keys that no unit makes
    p_goal_keys(P, GKs),
    (   g_whole(G, explain(Rounds))     % the kitchen's rounds (explain_graph_/6)
    ->  select_round_(Rounds, A, AllProd, Info, GKs, r(Missable, Relaxed, Derivable, MProd))
    ;   % leaves: needed keys that no unit makes
        assoc_to_list(AllProd, KPs),
        findall(K-1, member(K-[], KPs), Leaves),
        list_to_assoc(Leaves, Missable0),
        relax_(A, AllProd, Info, GKs, Missable0, Missable, Relaxed, Derivable),
        missing_producers_(AllProd, Info, Relaxed, Derivable, MProd)
    ),
    (   dp_missing_(P, MProd, Missable, Relaxed, Derivable, Fallback, Cand)
    ->  nb_setarg(3, Top, Fallback),
        nb_setarg(1, Top, [Cand])       % the set to beat: the search cuts larger ones
    ;   true
    ),
    empty_assoc(E),
    p_lim(P, Lim),
    arg(4, Lim, Start),
    nb_setarg(2, Top, Start),
    catch(( member(GK, GKs),
            mgen_(P, MProd, Missable, [need(goal, GK)], E, E, o(E, E), E, Top, C, S, Miss),
            keep_candidate_(C, S, Miss, Top),
            fail
          ; true
          ),
          error(query_limit(_, _), _),
          true),
    arg(1, Top, Kept),
    (   Kept == [],
        arg(3, Top, Fallback1),
        Fallback1 \== none
    ->  Alternatives = [Fallback1]     % the search's steps ran out first
    ;   sort_candidates_(Kept, Alternatives)
    ).

% dp_missing_(+P, +MProd, +Missable, +Relaxed, +Derivable, -Nodes, -Cand): one set
% of missing objects read off Knuth's pass (Mode miss) in time
% proportional to the tree: from the goal key of the fewest missing
% objects, each needed key is missing (if missable) or takes its first
% producer (the fewest missing objects); checked to make the goal
% (a shared object counted once may make the set smaller than the pass's
% estimate, never invalid; the check guards against ties that close a
% cycle); Cand is it as a candidate of keep_candidate_/4.  Fails if no goal key can be made even with missing objects.
dp_missing_(P, MProd, Missable, Relaxed, Derivable, Nodes, Cand) :-
    p_goal_keys(P, GKs),
    p_avail(P, A),
    p_graph(P, G),
    g_info(G, Info),
    findall(V-K, ( member(K, GKs),
                   ( get_assoc(K, Derivable, V) ; get_assoc(K, Relaxed, V), number(V) ) ),
            VKs0),
    keysort(VKs0, [_-GK|_]),
    empty_assoc(E),
    dp_miss_([goal-GK], MProd, Missable, A, Info, E, E, Units, E, Miss),
    assoc_to_keys(Units, Us),
    assoc_to_list(Miss, MissPairs),
    foldl([K-_, X0, X]>>put_assoc(K, X0, kitchen, X), MissPairs, A, A1),
    valid_(Us, Info, A1, GKs),
    findall(N, ( member(K-Cons, MissPairs), miss_node_(P, Cons, K, N) ), Nodes),
    pairs_keys(MissPairs, Ks),
    length(Ks, NK),
    firing_order_(Us, Info, A1, Order),
    findall(U-(R-H), ( member(U, Us), get_assoc(U, Info, u(_, _, R, H)) ), RHs),
    list_to_assoc(RHs, C),
    prob_(C, Order, 0, Prob, _),
    NProb is -Prob,
    Cand = cand(NK, Ks, NProb, Nodes-Order).

dp_miss_([], _, _, _, _, _, U, U, M, M).
dp_miss_([Cons-K|Ks], MProd, Missable, A, Info, Seen, U0, U, M0, M) :-
    (   ( get_assoc(K, A, _) ; get_assoc(K, Seen, _) )
    ->  dp_miss_(Ks, MProd, Missable, A, Info, Seen, U0, U, M0, M)
    ;   put_assoc(K, Seen, t, Seen1),
        (   get_assoc(K, Missable, _)
        ->  put_assoc(K, M0, Cons, M1),
            dp_miss_(Ks, MProd, Missable, A, Info, Seen1, U0, U, M1, M)
        ;   get_assoc(K, MProd, [W|_]),
            put_assoc(W, U0, t, U1),
            get_assoc(W, Info, u(In, _, _, _)),
            findall(W-I, member(I, In), New),
            append(New, Ks, Ks1),
            dp_miss_(Ks1, MProd, Missable, A, Info, Seen1, U1, U, M0, M)
        )
    ).

% relax_(+A, +AllProd, +Info, +GKs, +Missable0, -Missable, -Relaxed, -Derivable)
%
% Objects that only cycles make (a faucet that is off, made only by
% turning off a faucet that is on) are missing too when the leaves do not
% suffice.  Every key that cannot be made has producers each lacking an
% input that cannot be made, so following those inputs meets a cycle;
% while no goal key can be made, the keys on such cycles become
% missable (the search then takes as few of them as it can).  Each round
% adds at least one key, so this ends.
relax_(A, AllProd, Info, GKs, M0, M, Relaxed, D) :-
    put_all_(A, M0, Relaxed0),
    knuth_(miss, Relaxed0, AllProd, Info, D0, Unset),
    (   ( member(K, GKs), ( get_assoc(K, Relaxed0, _) ; get_assoc(K, D0, _) ) )
    ->  M = M0, Relaxed = Relaxed0, D = D0
    ;   cycle_keys_(Unset, AllProd, Info, New0),
        exclude(pair_in_assoc_(M0), New0, New),   % a round that adds none ends
        (   New == []
        ->  M = M0, Relaxed = Relaxed0, D = D0
        ;   foldl([X-V, B0, B]>>put_assoc(X, B0, V, B), New, M0, M1),
            relax_(A, AllProd, Info, GKs, M1, M, Relaxed, D)
        )
    ).

% cycle_keys_(+Unset, +AllProd, +Info, -New): Key-1 for the keys of Unset
% on a cycle of Unset keys (a key's edges go to its producers' inputs):
% those of a strongly connected component of more than one key, or with
% an edge to itself (one pass, linear; was a reachability search per key)
cycle_keys_(Unset0, AllProd, Info, New) :-
    sort(Unset0, Unset),
    findall(X-Y, ( member(X, Unset),
                   get_assoc(X, AllProd, Us),
                   member(U, Us),
                   get_assoc(U, Info, u(In, _, _, _)),
                   member(Y, In),
                   ord_memberchk(Y, Unset) ), Edges),
    vertices_edges_to_ugraph(Unset, Edges, Graph),
    list_to_assoc(Graph, Succ),
    sccs_(Unset, Succ, SCCs),
    findall(X-1, ( member(C, SCCs),
                   (   C = [_, _|_] -> member(X, C)
                   ;   C = [X], get_assoc(X, Succ, Ns), ord_memberchk(X, Ns)
                   ) ), New0),
    sort(New0, New).

pair_in_assoc_(Assoc, K-_) :-
    get_assoc(K, Assoc, _).

put_all_(A, B0, B) :-
    assoc_to_list(A, Ps),
    foldl([K-V, X0, X]>>put_assoc(K, X0, V, X), Ps, B0, B).

missing_producers_(AllProd, Info, Relaxed, Derivable, MProd) :-
    assoc_to_list(AllProd, Pairs),
    maplist(mproducers_(Info, Relaxed, Derivable), Pairs, Pairs1),
    list_to_assoc(Pairs1, MProd).

mproducers_(Info, Relaxed, Derivable, K-Us, K-Sorted) :-
    findall(E-U, ( member(U, Us),
                   get_assoc(U, Info, u(In, _, _, _)),
                   foldl(miss_value_(Relaxed, Derivable), In, 0, E) ), Pairs),
    keysort(Pairs, S0),
    pairs_values(S0, Sorted).

miss_value_(Relaxed, Derivable, K, V0, V) :-
    (   get_assoc(K, Relaxed, X) -> true
    ;   get_assoc(K, Derivable, X) -> true
    ;   X = 1000
    ),
    (   X == kitchen -> V = V0 ; number(X) -> V is V0 + X ; V = V0 ).

mgen_(_, _, _, [], C, S, _, Miss, _, C, S, Miss).
mgen_(P, MProd, Missable, Needs0, C0, S0, O0, Miss0, Top, C, S, Miss) :-
    Needs0 = [_|_],
    select_need_(P, MProd, Needs0, C0, O0, Need, Needs),
    Need = need(Cons, K),
    p_avail(P, A),
    p_lim(P, Lim),
    tick_(Lim),
    arg(4, Lim, Count),
    arg(2, Top, Start),
    current_prolog_flag(foonlogic_missing_max_steps, MaxSteps),
    Count - Start < MaxSteps,
    O0 = o(_, Assign),
    (   get_assoc(K, A, _)
    ->  mgen_(P, MProd, Missable, Needs, C0, S0, O0, Miss0, Top, C, S, Miss)
    ;   get_assoc(K, Miss0, _)
    ->  mgen_(P, MProd, Missable, Needs, C0, S0, O0, Miss0, Top, C, S, Miss)
    ;   get_assoc(K, Assign, W)
    ->  supplied_by_(S0, Cons, W, S1),
        mgen_(P, MProd, Missable, Needs, C0, S1, O0, Miss0, Top, C, S, Miss)
    ;   reuse_output_(P, Need, S0, O0, S1, O1),
        mgen_(P, MProd, Missable, Needs, C0, S1, O1, Miss0, Top, C, S, Miss)
    ;   get_assoc(K, Missable, _),
        miss_node_(P, Cons, K, Node),
        put_assoc(K, Miss0, Node, Miss1),
        miss_bound_ok_(Miss1, Top),
        mgen_(P, MProd, Missable, Needs, C0, S0, O0, Miss1, Top, C, S, Miss)
    ;   new_producer_(P, MProd, none, Need, Needs, C0, S0, O0, C1, S1, O1, Needs1),
        mgen_(P, MProd, Missable, Needs1, C1, S1, O1, Miss0, Top, C, S, Miss)
    ).

% the object the consumer needs (its level-3 node), or the goal's
miss_node_(P, Cons, Id, Node) :-
    p_level(P, Level),
    p_index(P, Index),
    ix_key_(Index, Id, K),
    (   Cons == goal
    ->  (   Level =:= 3 -> Node = K
        ;   key_node_(Level, K, node(L, _, _)),
            once(( unit_object(_, _, _, L, Ss, Is),
                   node_key(Level, node(L, Ss, Is), K) )),
            Node = node(L, Ss, Is)
        )
    ;   once(( unit_object(Cons, input, _, L, Ss, Is),
               node_key(Level, node(L, Ss, Is), K) )),
        Node = node(L, Ss, Is)
    ).

% once a candidate is kept, only candidates missing no more objects than
% the best one, and no superset of a kept set, are of interest (missing
% sets only grow along a branch)
miss_bound_ok_(Miss, top(Kept, _, _)) :-
    (   Kept == []
    ->  true
    ;   Kept = [cand(Best, _, _, _)|_],
        assoc_to_keys(Miss, Ks),
        length(Ks, N),
        N =< Best,
        \+ ( member(cand(_, Ks0, _, _), Kept), subset_keys_(Ks0, Ks) )
    ).

keep_candidate_(C, S, Miss, Top) :-
    assoc_to_keys(Miss, Ks),
    length(Ks, N),
    arg(1, Top, Kept0),
    (   member(cand(_, Ks0, _, _), Kept0), subset_keys_(Ks0, Ks)
    ->  true                            % an equal or smaller set is kept
    ;   order_(S, Order),
        prob_(C, Order, 0, Prob, _),
        assoc_to_values(Miss, Nodes),
        exclude(cand_superset_(Ks), Kept0, Kept1),
        NProb is -Prob,
        sort_candidates_raw_([cand(N, Ks, NProb, Nodes-Order)|Kept1], Sorted),
        Sorted = [cand(Best, _, _, _)|_],
        include(cand_size_(Best), Sorted, Smallest),
        take_(3, Smallest, Kept),
        nb_setarg(1, Top, Kept)
    ).

cand_size_(N, cand(N, _, _, _)).

cand_superset_(Ks, cand(_, Ks1, _, _)) :-
    subset_keys_(Ks, Ks1).

subset_keys_(Small, Big) :-
    forall(member(K, Small), memberchk(K, Big)).

sort_candidates_raw_(Cands, Sorted) :-
    findall(k(N, NP, Ks)-cand(N, Ks, NP, X), member(cand(N, Ks, NP, X), Cands), Keyed),
    msort(Keyed, S0),
    pairs_values(S0, Sorted).

sort_candidates_(Kept, Alternatives) :-
    sort_candidates_raw_(Kept, Sorted),
    findall(Nodes, member(cand(_, _, _, Nodes-_), Sorted), Alternatives).
