:- module(foon_retrieval_query,
          [ make_p/2,                   % +Fields, -P
            p_level/2,                  % +P, -Level
            p_goal_keys/2,              % +P, -GoalKeys
            p_avail/2,                  % +P, -Avail
            p_graph/2,                  % +P, -Graph
            p_m/2,                      % +P, -HumanSteps
            p_lim/2,                    % +P, -Lim
            p_items/2,                  % +P, -Items
            p_matcher/2,                % +P, -Matcher
            p_index/2,                  % +P, -Index
            p_profiles/2,               % +P, -(Robot-Human)
            p_lv/2,                     % +P, -LV
            set_m_of_p/3,               % +M, +P0, -P
            set_graph_of_p/3,           % +Graph, +P0, -P
            set_p_fields/3,             % +Fields, +P0, -P
            make_g/2,                   % +Fields, -Graph
            g_prod/2,                   % +Graph, -Prod
            g_info/2,                   % +Graph, -Info
            g_derivable/2,              % +Graph, -Derivable
            g_all_prod/2,               % +Graph, -AllProd
            g_lazy_bounds/2,            % +Graph, -Lazy
            g_whole/2,                  % +Graph, -Whole
            p_solvable/1,               % +P
            goal_available_/1           % +P
          ]).
:- use_module(library(lists), [member/2]).
:- use_module(library(assoc), [get_assoc/3]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).

/** <module> Retrieval: a prepared query and its graph

A query prepared by prepare_/5 (graph.pl) is one record, p, and the graph
it searches another, g (library(record)), so that the search modules
(search.pl, optimal.pl, greedy.pl, missing.pl) read their parts by name;
the accessors are plain clauses, as fast as arg/3.  p_solvable/1 and
goal_available_/1 say whether a goal key can be made at all, or is in the
kitchen already.  Loaded through kb/retrieval/api.pl.

    p(Level, GoalKeys, Avail, Graph, M, Lim, Items, Matcher, Index,
      Robot-Human, LV)

  - level: the hierarchy level, 1, 2 or 3;
  - goal_keys: the numbers of the keys the goal matches (index.pl);
  - avail: assoc Key -> kitchen | subst(Have, Note), the keys the kitchen
    holds (or a matcher's substitute);
  - graph: a g record, or `none` (greedy explores without one);
  - m: the number of human steps;
  - lim: the query's limits (limits.pl);
  - items, matcher: the kitchen's items in canonical form, option matcher;
  - index: the level index of the store (level_index_/3);
  - profiles: Robot-Human, the profiles;
  - lv: the kitchen's level state (kitchen.pl).

    g(Prod, Info, Derivable, AllProd, LazyBounds, Whole)

  - prod: assoc Key -> the producers usable in a tree, best first;
  - info: assoc Unit -> u(InKeys, OutKeys, R, H);
  - derivable: assoc Key -> value of Knuth's pass (the
    dynamic-programming estimate), for the derivable keys;
  - all_prod: assoc Key -> every producer, by unit id (greedy, missing);
  - lazy_bounds: the object bounds, made when first asked (g_bounds/2 in
    bounds.pl);
  - whole: true for the kept graph of the whole FOON (whole_graph_/6),
    false for a goal's relevant graph, explain(Rounds) for the kitchen's
    explanation graph (missing.pl).
*/

:- record p(level, goal_keys, avail, graph, m = 0, lim, items, matcher = exact, index,
            profiles, lv).
:- record g(prod, info, derivable, all_prod, lazy_bounds = none, whole = false).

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
