:- module(foon_retrieval_query,
          [ p_level/2,                  % +P, -Level
            p_goal_keys/2,              % +P, -GoalKeys
            p_avail/2,                  % +P, -Avail
            p_graph/2,                  % +P, -Graph
            p_m/2,                      % +P, -HumanSteps
            p_lim/2,                    % +P, -Lim
            p_index/2,                  % +P, -Index
            p_profiles/3,               % +P, -Robot, -Human
            p_set_m/3,                  % +P0, +M, -P
            p_set_graph/3,              % +P0, +Graph, -P
            g_prod/2,                   % +Graph, -Prod
            g_info/2,                   % +Graph, -Info
            g_derivable/2,              % +Graph, -Derivable
            g_all_prod/2,               % +Graph, -AllProd
            g_whole/2,                  % +Graph, -Whole
            p_solvable/1,               % +P
            goal_available_/1           % +P
          ]).
:- use_module(library(lists), [member/2]).
:- use_module(library(assoc), [get_assoc/3]).

/** <module> Retrieval: a prepared query and its graph

A query prepared by prepare_/5 (graph.pl) is one term, p/11, and the graph
it searches another, g/6; this module names their parts, so that the
search modules (search.pl, optimal.pl, greedy.pl, missing.pl) read them by
name.  p_solvable/1 and goal_available_/1 say whether a goal key can be
made at all, or is in the kitchen already.  Loaded through
kb/retrieval/api.pl.
*/

% The query term, made by prepare_/5 (graph.pl):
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

