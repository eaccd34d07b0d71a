:- module(foon_retrieval_graph,
          [ prepare_/4,                 % +Goal, +Kitchen, +Options, -P
            prepare_/5,                 % +Goal, +Kitchen, +Options, +Mode, -P
            goal_keys_fast_/4,          % +Level, +Index, +Goal, -Keys
            whole_graph_/6,             % !LV, +Index, +Robot, +Human, !Lim, -Graph
            build_graph_/5,             % +Ctx, +Budget, +Avail0, -Avail, -Graph
            known_profile_/1,           % +Profile
            key_node_/3,                % +Level, +Key, -Node
            unit_keys_/4                % +Level, +Unit, +Role, -Keys
          ]).
:- use_module(library(apply), [maplist/3, foldl/4]).
:- use_module(library(lists), [member/2, append/3, list_to_set/2]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3, list_to_assoc/2,
                               assoc_to_list/2]).
:- use_module(library(pairs), [pairs_values/2, group_pairs_by_key/2]).
:- use_module(library(option), [option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2]).
:- use_module('../core/schema', [unit_object/6, node_key/3]).
:- use_module('../core/weights', [unit_rate/3, unit_human_rate/3, robot_profile/1,
                             robot_profile_version/2]).
:- use_module(index, [level_index_/3, ix_has_key_/2, ix_id_/3, ix_key_/3, ix_producers_/3,
                      ix_unit_/4]).
:- use_module(matching, [item_/2, goal_keys_/4, take_/3]).
:- use_module(limits, [limits_/3, tick_/1]).
:- use_module(kitchen, [kitchen_state_/2, kitchen_use_/2, kitchen_level_/5, lv_derivable_/4,
                        kstate_items/2, kstate_ground/2, lv_avail/2, lv_graphs/2,
                        nb_set_graphs_of_lv/2]).
:- use_module(knuth, [knuth_/6, knuth_/7]).
:- use_module(query, [make_p/2, p_level/2, p_goal_keys/2, p_lim/2, p_items/2, p_matcher/2,
                      p_index/2, p_profiles/2, make_g/2]).
:- use_module(bounds, [lazy_bounds_/5]).

/** <module> Retrieval: preparing a query, the relevant graph and the whole graph

prepare_/5 turns a goal, a kitchen and the options into the query term
p/11 (query.pl) with the graph its search works on:

  - the *relevant graph* (build_graph_/5): the goal keys, the producers
    of every needed key that is not in the kitchen, their inputs, and so
    on, or
  - the graph of the whole FOON (whole_graph_/6), which gives the same
    answers.

Knuth's pass (knuth.pl) then marks the derivable keys, and producers
with an input that is not derivable are dropped; the rest are ordered
best first by their dynamic-programming estimate.

## Speed

The last kitchen of each level index is kept converted (kitchen.pl), with
the set of keys derivable from it (lv_derivable_/4): one forward pass
over the whole FOON that counts, for each unit, its inputs not yet had
(Dowling and Gallier's linear-time algorithm for Horn clauses), so that
greedy's safety net costs time linear in the FOON.  The graph of the
whole FOON for a kitchen and profiles (whole_graph_/6) is cut to the
units that pass fires before Knuth's pass runs, built once and reused,
so that later queries pay for their search only; a changed profile
(robot_profile_version/2) or a new load makes it anew.  It is built on a
kitchen's second query, or on its first as soon as the goal's own graph
grows past an eighth of the FOON (at least the flag
foonlogic_relevant_min_units, 500 units): on FOONs whose recipes share
many objects a goal's graph spans most of the FOON anyway.  On the
100,000-unit synthetic FOON (benchmarks/RESULTS.md) a first query thus
costs the index, the kitchen and one whole graph.

With option matcher(Name) (not `exact`), a needed object the kitchen
lacks may be satisfied by the hook foon_retrieval:kitchen_has/6
(kb/retrieval/api.pl) while the relevant graph is built (substitute_/4).
Loaded through kb/retrieval/api.pl.
*/

:- multifile foon_retrieval:kitchen_has/6.

:- create_prolog_flag(foonlogic_relevant_min_units, 500, [type(integer), keep(true)]).

prepare_(Goal, Kitchen, Options, P) :-
    prepare_(Goal, Kitchen, Options, full, P).

% prepare_(+Goal, +Kitchen, +Options, +Mode, -P): Mode full builds the
% relevant graph, or takes the whole FOON's cached graph when the kitchen
% is asked again; relevant always builds the goal's own graph (for the
% missing-items search); light (greedy, which explores lazily) none
prepare_(Goal, Kitchen, Options, Mode, P) :-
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
    kstate_items(KS, Items),
    level_index_(Level, Gen, Index),
    goal_keys_fast_(Level, Index, Goal, GoalKeys),
    kitchen_level_(KS, Level, Gen, Index, LV),
    lv_avail(LV, Avail0),
    % Avail and Graph are bound below, the graph built from P's other parts
    make_p([level(Level), goal_keys(GoalKeys), avail(Avail), graph(Graph), m(M), lim(Lim),
            items(Items), matcher(Matcher), index(Index), profiles(Robot-Human), lv(LV)], P),
    (   Mode == light
    ->  Avail = Avail0,
        Graph = none
    ;   Mode == full,
        Matcher == exact,
        kstate_ground(KS, true)         % a ground kitchen
    ->  Avail = Avail0,
        (   Whole == true               % a kitchen asked again: the whole FOON once
        ->  whole_graph_(LV, Index, Robot, Human, Lim, Graph)
        ;   relevant_budget_(Index, Budget),
            build_graph_(P, Budget, Avail0, _, Graph0)
        ->  Graph = Graph0
        ;   % the goal's graph spans much of the FOON: the whole one costs
            % little more, and the kitchen's later queries reuse it
            whole_graph_(LV, Index, Robot, Human, Lim, Graph)
        )
    ;   build_graph_(P, inf, Avail0, Avail, Graph)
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
    lv_graphs(LV, Graphs),
    (   member(wg(Key0, Graph0), Graphs),
        Key0 == Key
    ->  Graph = Graph0
    ;   lv_avail(LV, Avail),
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
        lazy_bounds_(Prod, Info, Avail, Derivable, Lazy),
        make_g([prod(Prod), info(Info), derivable(Derivable), all_prod(Prod),
                lazy_bounds(Lazy), whole(true)], Graph1),
        take_(3, Graphs, Keep),
        nb_set_graphs_of_lv([wg(Key, Graph1)|Keep], LV),
        lv_graphs(LV, [wg(_, Graph)|_]) % the kept copy: its bounds are kept too
    ).

producer_units_(K-Es, K-Us) :-
    maplist(arg(3), Es, Us).

known_profile_(none) :- !.
known_profile_(P) :-
    must_be(atom, P),
    (   robot_profile(P) -> true ; existence_error(robot_profile, P) ).

% build_graph_(+P, +Budget, +Avail0, -Avail, -Graph): the relevant graph of
% the goal of the query P (its level, goal keys, profiles, matcher,
% kitchen items, limits and index; not its graph, which may be unbound);
% fails if it would hold more than Budget units (`inf`: no limit)

build_graph_(P, Budget, Avail0, Avail, Graph) :-
    p_goal_keys(P, GoalKeys),
    empty_assoc(Pr0),
    empty_assoc(I0),
    bfs_(GoalKeys, P, Budget, Avail0, Avail, Pr0, AllProd, I0, Info0),
    p_profiles(P, Robot-Human),
    assoc_to_list(Info0, IPs0),         % the rates once the graph is known
    maplist(unit_rates_(Robot, Human), IPs0, IPs),
    list_to_assoc(IPs, Info),
    knuth_(prob, Avail, AllProd, Info, Derivable, _),
    usable_producers_(AllProd, Info, Avail, Derivable, Prod),
    lazy_bounds_(Prod, Info, Avail, Derivable, Lazy),   % made when needed
    make_g([prod(Prod), info(Info), derivable(Derivable), all_prod(AllProd),
            lazy_bounds(Lazy), whole(false)], Graph).

% bfs_(+Keys, +P, +Budget, +A0, -A, +Pr0, -Pr, +I0, -I): the producers (Pr)
% and units (I) the keys need, breadth first; Budget, the units the graph
% may still take (inf: any number), threaded through
bfs_([], _, _, A, A, Pr, Pr, I, I).
bfs_([K|Ks], P, B0, A0, A, Pr0, Pr, I0, I) :-
    (   ( get_assoc(K, A0, _) ; get_assoc(K, Pr0, _) )
    ->  bfs_(Ks, P, B0, A0, A, Pr0, Pr, I0, I)
    ;   substitute_(P, K, A0, A1)
    ->  bfs_(Ks, P, B0, A1, A, Pr0, Pr, I0, I)
    ;   p_lim(P, Lim),
        tick_(Lim),
        p_index(P, Index),
        ix_producers_(Index, K, Us),
        put_assoc(K, Pr0, Us, Pr1),
        foldl(unit_info_(Index), Us, s(I0, Ks, B0), s(I1, Ks1, B1)),
        bfs_(Ks1, P, B1, A0, A, Pr1, Pr, I1, I)
    ).

substitute_(P, Id, A0, A) :-
    p_matcher(P, Matcher),
    Matcher \== exact,
    p_goal_keys(P, GoalKeys),
    \+ memberchk(Id, GoalKeys),
    p_index(P, Index),
    ix_key_(Index, Id, K),
    p_level(P, Level),
    key_node_(Level, K, Needed),
    p_items(P, Items),
    once(foon_retrieval:kitchen_has(Matcher, Level, Needed, Items, Have, Note)),
    put_assoc(Id, A0, subst(Have, Note), A).

key_node_(3, N, N).
key_node_(2, L-Ss, node(L, Ss, [])).
key_node_(1, L, node(L, [], [])) :- atom(L).

unit_info_(Index, U, s(I0, Ks0, B0), s(I, Ks, B)) :-
    (   get_assoc(U, I0, _)
    ->  I = I0, Ks = Ks0, B = B0
    ;   (   B0 == inf -> B = inf ; B0 > 0, B is B0 - 1 ),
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

