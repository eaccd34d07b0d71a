:- module(foon_retrieval_missing,
          [ missing_/3,                 % +P, !Top, -Alternatives
            explain_graph_/6,           % !LV, +Index, +Robot, +Human, !Lim, -Graph
            cut_off_result_/3,          % +Top, +Budget, -Result
            default_top/1               % -Top
          ]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).
:- use_module(library(apply), [maplist/3, foldl/4, include/3, exclude/3]).
:- use_module(library(lists), [member/2, append/3, last/2]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3, gen_assoc/3,
                               list_to_assoc/2, assoc_to_keys/2, assoc_to_values/2,
                               assoc_to_list/2]).
:- use_module(library(pairs), [pairs_keys/2, pairs_values/2]).
:- use_module(library(ugraphs), [vertices_edges_to_ugraph/3]).
:- use_module(library(ordsets), [ord_memberchk/2]).
:- use_module('../core/schema', [unit_object/6, node_key/3]).
:- use_module('../core/weights', [unit_rate/3, unit_human_rate/3, robot_profile_version/2]).
:- use_module(index, [ix_key_/3]).
:- use_module(matching, [take_/3]).
:- use_module(bounds, [sccs_/3]).
:- use_module(query, [p_level/2, p_graph/2, g_prod/2, g_info/2, g_derivable/2, g_all_prod/2,
                      g_lazy_bounds/2, g_whole/2, make_g/2, p_avail/2, p_lim/2, p_goal_keys/2,
                      p_index/2]).
:- use_module(limits, [tick_/1, lim_count/2]).
:- use_module(kitchen, [lv_avail/2, lv_graphs/2, nb_set_graphs_of_lv/2]).
:- use_module(graph, [whole_graph_/6, key_node_/3]).
:- use_module(knuth, [knuth_/6]).
:- use_module(search, [select_need_/7, supplied_by_/4, reuse_output_/6, new_producer_/12]).
:- use_module(trees, [order_/2, prob_/5, valid_/4, firing_order_/4]).

/** <module> Retrieval: the objects a kitchen lacks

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

retrieve_tree/4 runs this search in a budget of its own (explain.pl);
missing_/3 keeps what it has found in a term Top, so that a search cut
off still gives its sets.  For a kitchen asked again (or a prepared
one) the graph of the search is the kitchen's: every unit of the FOON
with the rounds of leaves and cycle objects made missable, made once
(explain_graph_/6), so that each goal pays for its own search only.

Loaded through kb/retrieval/api.pl.
*/

:- create_prolog_flag(foonlogic_missing_max_steps, 400, [type(integer), keep(true)]).

% What the search has found so far, set in place so that a search cut off
% by its budget (explain.pl) still gives it, and so that branches the
% search backtracks into see the candidates of the others:
% top(Kept, Start, Fallback), Kept the candidates kept (best first),
% Start the step count of the query (limits.pl) when the search began,
% Fallback a set read off Knuth's pass (or none).
:- record top(kept = [], start = 0, fallback = none).

% The rounds of relax_/8 of a kitchen's explanation graph, made when a
% goal needs them and kept with the graph (set in place: the graph is
% kept with the kitchen): rounds(Done, Next), the rounds made so far, in
% order, and the missable keys of the next (`none`: no key is left to
% make missable).
:- record rounds(done = [], next = none).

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
    lv_graphs(LV, Graphs),
    (   member(wg(Key0, Graph0), Graphs),
        Key0 == Key
    ->  Graph = Graph0
    ;   lv_avail(LV, Avail),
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
        g_prod(Whole, Prod),
        g_derivable(Whole, Derivable),
        g_lazy_bounds(Whole, Bounds),
        make_rounds([next(Missable0)], Rounds),
        make_g([prod(Prod), info(Info), derivable(Derivable), all_prod(AllProd),
                lazy_bounds(Bounds), whole(explain(Rounds))], Graph1),
        lv_graphs(LV, Graphs1),
        nb_set_graphs_of_lv([wg(Key, Graph1)|Graphs1], LV),
        lv_graphs(LV, [wg(_, Graph)|_])
    ).

% select_round_(+Rounds, +A, +AllProd, +Info, +GKs, -Round): the first
% round of relax_/8 that makes a goal key, or the last, of the rounds
% record Rounds; rounds are made when a goal needs them and kept for the
% kitchen's later goals.
select_round_(Rounds, A, AllProd, Info, GKs, Round) :-
    rounds_done(Rounds, Done),
    (   member(Round, Done),
        Round = r(_, Relaxed, Derivable, _),
        member(K, GKs),
        ( get_assoc(K, Relaxed, _) ; get_assoc(K, Derivable, _) )
    ->  true
    ;   rounds_next(Rounds, Next),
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
    rounds_done(Rounds, Done),
    append(Done, [r(M0, Relaxed0, D0, MProd0)], Done1),
    nb_set_done_of_rounds(Done1, Rounds),
    nb_set_next_of_rounds(Next, Rounds).

cut_off_result_(Top, Budget, missing(Alts, cut_off(Budget))) :-
    top_kept(Top, Kept),
    (   Kept \== []
    ->  sort_candidates_(Kept, Alts)
    ;   top_fallback(Top, Fallback),
        (   Fallback == none -> Alts = [] ; Alts = [Fallback] )
    ).

% -------------------------------------------------------------------
% Missing items: the same search with missing leaves allowed
%
% mgen_(+P, +Missable, +Needs, +C0, +S0, +O0, +Miss0, +Top, -C, -Miss)

% missing_(+P, !Top, -Alternatives): Top, a top record (default_top/1),
% holds the candidates kept so far (and a set read off Knuth's pass), so
% that an explanation cut off by its budget still gives what it found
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
    ->  nb_set_fallback_of_top(Fallback, Top),
        nb_set_kept_of_top([Cand], Top) % the set to beat: the search cuts larger ones
    ;   true
    ),
    empty_assoc(E),
    p_lim(P, Lim),
    lim_count(Lim, Start),
    nb_set_start_of_top(Start, Top),
    catch(( member(GK, GKs),
            mgen_(P, MProd, Missable, [need(goal, GK)], E, E, o(E, E), E, Top, C, S, Miss),
            keep_candidate_(C, S, Miss, Top),
            fail
          ; true
          ),
          error(query_limit(_, _), _),
          true),
    top_kept(Top, Kept),
    (   Kept == [],
        top_fallback(Top, Fallback1),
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
    lim_count(Lim, Count),
    top_start(Top, Start),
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
miss_bound_ok_(Miss, Top) :-
    top_kept(Top, Kept),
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
    top_kept(Top, Kept0),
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
        nb_set_kept_of_top(Kept, Top)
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
