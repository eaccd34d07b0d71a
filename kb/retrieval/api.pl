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
            kitchen_prepare/3           % +Items, -Kitchen, +Options
          ]).
:- use_module(library(apply), [maplist/2, maplist/3, foldl/4]).
:- use_module(library(lists), [member/2, append/3, reverse/2, max_list/2]).
:- use_module(library(assoc), [get_assoc/3, list_to_assoc/2, assoc_to_keys/2]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2]).
:- reexport(matching, [kitchen_item_matches/3, goal_nodes/3, nearest_objects/4, node_text/2]).
:- reexport(kitchen, [kitchen_items/2, kitchen_unmatched/3, kitchen_unmatched_positions/3,
                      kitchen_drop/1]).
:- use_module('../core/schema', [unit/2, unit_outputs/2, node_key/3]).
:- use_module('../core/weights', [unit_rate/3, unit_human_rate/3]).
:- use_module(index, [level_index_/3, ix_key_/3]).
:- use_module(matching, [item_/2, item_key_match_/3, goal_keys_/4, kitchen_term_keys_/3]).
:- use_module(limits, [time_limited_/2, limits_/3]).
:- use_module(kitchen, [kitchen_new_/2, kitchen_state_/2, kitchen_level_/5]).
:- use_module(query, [p_graph/2, g_info/2, set_m_of_p/3, p_solvable/1]).
:- use_module(graph, [prepare_/4, prepare_/5, goal_keys_fast_/4, whole_graph_/6,
                      known_profile_/1, key_node_/3, unit_keys_/4]).
:- use_module(bounds, [g_bounds/2]).
:- use_module(trees, [prob_/5]).
:- use_module(search, [enumerate_/2]).
:- use_module(optimal, [optimal_/2, table_/4]).
:- use_module(greedy, [greedy_/2]).
:- use_module(missing, [missing_/3, default_top/1]).
:- use_module(explain, [explain_/5]).
:- use_module('../core/options', [check_option_names/3]).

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

Success rates (weights.pl): unit u has robot rate r(u) and human rate
h(u) (1.0 without a human profile).  With M human steps (0 =< M =< N-1
for a tree of N units; trees of at most M units do not qualify, and the
empty tree only for M = 0) the M units of T with the lowest robot rates
go to the human (ties: higher human rate first, then lower unit id), and

    P_M(T) = prod_{u robot} r(u) * prod_{u human} h(u).

## The modules

This module is the public API; each job is a module of its own in
kb/retrieval/, whose documentation holds its part of the argument:

  - matching.pl: goals and kitchen items matched against the FOON;
  - index.pl: the level index (interned keys) and the forward pass;
  - kitchen.pl: kitchens as values, matched once and kept;
  - limits.pl: the time and depth limits of a query;
  - query.pl: the prepared query and its graph, by name;
  - graph.pl: preparing a query, the relevant graph, the whole graph;
  - knuth.pl and queue.pl: Knuth's pass and its priority queue;
  - trees.pl: valid and minimal sets of units (Lemma 1), their order
    and probability;
  - search.pl: the generator of task trees and method `all`
    (completeness, Lemma 2; soundness);
  - bounds.pl: the bounds of branch and bound (Lemma 3);
  - optimal.pl: method `optimal`, branch and bound;
  - greedy.pl: method `greedy`, Algorithm 2;
  - missing.pl: what the kitchen lacks when there is no tree;
  - explain.pl: retrieve_tree/4's explanation of a failure, in its
    own time budget.

## Limits

Every search is bounded: option `timeout(Seconds)` (default 10; `inf`
for none) and `max_depth(N)` (the most units a tree may have; default
`inf`).  Going past either raises
`error(query_limit(time, Seconds), _)` or `error(query_limit(depth, N), _)`,
never a wrong answer (limits.pl).

## Matching hook

Option `matcher(Name)` (default `exact`) lets another module satisfy a
needed object that the kitchen does not hold exactly: for each such
object (not a goal), kitchen_has/6 is called and its first answer makes
the object available through a kitchen item, e.g. a similar one.
*/

:- multifile kitchen_has/6.

%!  kitchen_has(+Matcher, +Level, +Needed, +Kitchen:list, -Have, -Note) is nondet.
%
%   Hook: with option matcher(Matcher) (not `exact`), a needed object
%   Needed (a node(Label, States, Ingredients) of the FOON, cut to
%   Level) that no kitchen item matches exactly is available when this
%   hook gives a kitchen item Have of Kitchen; Note says why (e.g.
%   similarity(0.86)).  task_tree_steps/3 reports it.

% The options of the queries (library(predicate_options); check_option_names/3
% of core/options.pl makes any other option an error).  One list serves every query: the
% explanation options, which only retrieve_tree/4 uses, are accepted by
% the others too (Python sends one list to each).
:- predicate_options(task_tree/4, 4,
                     [ level(between(1, 3)),
                       method(oneof([all, optimal, greedy])),
                       robot(atom),
                       human(atom),
                       human_steps(nonneg),
                       timeout(retrieval_timeout),
                       max_depth(retrieval_depth),
                       matcher(callable),
                       explain(boolean),
                       explain_timeout(retrieval_timeout)
                     ]).
:- predicate_options(success_table/4, 4,
                     [ max_human_steps(retrieval_human_steps),
                       pass_to(task_tree/4, 4)
                     ]).
:- predicate_options(missing_items/4, 4, [ pass_to(task_tree/4, 4) ]).
:- predicate_options(retrieve_tree/4, 3, [ pass_to(task_tree/4, 4) ]).
:- predicate_options(kitchen_prepare/3, 3,
                     [ level(between(1, 3)),
                       robot(atom),
                       human(atom),
                       timeout(retrieval_timeout)
                     ]).

:- multifile error:has_type/2.          % the types of the declarations above

error:has_type(retrieval_timeout, X) :-        % seconds, or inf: none
    (   X == inf -> true ; number(X), X > 0 ).
error:has_type(retrieval_depth, X) :-          % units, or inf: any number
    (   X == inf -> true ; integer(X), X >= 0 ).
error:has_type(retrieval_human_steps, X) :-    % a number, inf or best
    (   X == inf -> true ; X == best -> true ; integer(X), X >= 0 ).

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
%     - timeout(S), max_depth(N): limits (default 10 s, `inf`; S a
%       positive number of seconds or `inf`, N a number of units or
%       `inf`);
%     - matcher(Name): see kitchen_has/6 (default `exact`);
%     - explain(Bool), explain_timeout(S): as retrieve_tree/4, without
%       effect here (accepted so that one option list serves every
%       retrieval query).
%
%   An option may also be written Name = Value.  Fails if Goal cannot be
%   made from Kitchen (see missing_items/4).
%
%   @error domain_error(retrieval_option, Option) for an option not
%          listed here (options.pl).
%   @error existence_error(foon_goal, Text) if no FOON object matches Goal.
%   @error existence_error(robot_profile, P) for an unknown profile.
%   @error domain_error(foon_level, L), domain_error(retrieval_method, M),
%          domain_error(positive_timeout, S) for a bad value.
%   @error error(query_limit(time, S), _) or query_limit(depth, N).

task_tree(Goal, Kitchen, Tree) :-
    task_tree(Goal, Kitchen, Tree, []).

task_tree(Goal, Kitchen, Tree, Options) :-
    check_option_names(task_tree/4, 4, Options),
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
%
%   @error domain_error(retrieval_option, Option) for any other option.
%   @error as task_tree/4.

success_table(Goal, Kitchen, Table, Options) :-
    check_option_names(success_table/4, 4, Options),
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
    ->  (   set_m_of_p(0, P0, P00), optimal_(P00, tree(T0, _, _))
        ->  length(T0, N0), K is max(N0 - 1, 0)
        ;   K = 0
        )
    ;   must_be(nonneg, K0),
        K is min(K0, MaxUnits)
    ),
    table_(P0, 0, K, Table).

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
%   Options as task_tree/4 (method and human_steps are ignored).
%
%   @error domain_error(retrieval_option, Option) for any other option.
%   @error as task_tree/4.

missing_items(Goal, Kitchen, Alternatives, Options) :-
    check_option_names(missing_items/4, 4, Options),
    time_limited_(Options, missing_items_(Goal, Kitchen, Alternatives, Options)).

missing_items_(Goal, Kitchen, Alternatives, Options) :-
    prepare_(Goal, Kitchen, Options, relevant, P),
    (   p_solvable(P)
    ->  Alternatives = []
    ;   default_top(Top),
        missing_(P, Top, Alternatives)
    ).

%!  retrieve_tree(+Goal, +Kitchen, +Options, -Result) is det.
%
%   As task_tree/4 with method(optimal) (default) or method(greedy), and
%   says why when there is no tree.  Result is tree(Tree),
%   missing(Alternatives) (as missing_items/4), or human_steps(MaxUnits)
%   when trees exist but none has more than M units (MaxUnits is the
%   size of the largest).  The query is prepared once for all of it.
%   Options as task_tree/4 (method `all` excepted), and
%
%     - explain(Bool): with `false` a failure is missing([]) at once (no
%       search for the missing objects; default `true`);
%     - explain_timeout(S): the explanation's own time budget (default a
%       quarter of the timeout, at most 1 s; `inf`: none); cut off, the
%       result is missing(Alternatives, cut_off(S)) with the sets found
%       by then.
%
%   @error domain_error(retrieval_option, Option) for any other option.
%   @error as task_tree/4.

retrieve_tree(Goal, Kitchen, Options, Result) :-
    check_option_names(retrieve_tree/4, 3, Options),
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
%
%   @error domain_error(retrieval_option, Option) for an option other
%          than level/1, robot/1, human/1 and timeout/1.
%   @error existence_error(robot_profile, P) for an unknown profile.

kitchen_prepare(Items0, Kitchen, Options) :-
    must_be(list, Items0),
    check_option_names(kitchen_prepare/3, 3, Options),
    maplist(item_, Items0, Items),
    option(level(Level), Options, 3),
    must_be(between(1, 3), Level),
    option(robot(Robot), Options, none),
    option(human(Human), Options, none),
    known_profile_(Robot),
    known_profile_(Human),
    kitchen_new_(Items, Kitchen),
    time_limited_(Options, prepare_kitchen_(Kitchen, Level, Robot, Human, Options)).

prepare_kitchen_(Kitchen, Level, Robot, Human, Options) :-
    kitchen_state_(Kitchen, State),
    level_index_(Level, Gen, Index),
    kitchen_level_(State, Level, Gen, Index, LV),
    option(timeout(T), Options, 10),
    limits_(T, inf, Lim),
    whole_graph_(LV, Index, Robot, Human, Lim, Graph),
    g_bounds(Graph, _).                 % the bounds of optimal retrieval, kept with it
