:- module(foon_retrieval_bounds,
          [ object_bounds_/5,           % +Prod, +Info, +Avail, +Derivable, -Bounds
            g_bounds/2,                 % !Graph, -Bounds
            lazy_bounds_/5,             % +Prod, +Info, +Avail, +Derivable, -Lazy
            make_best/2,                % +Fields, -Best
            best_prob/2,                % +Best, -Probability
            best_tree/2,                % +Best, -Tree
            best_check/2,               % +Best, -Check
            nb_set_prob_of_best/2,      % +Probability, !Best
            nb_set_tree_of_best/2,      % +Tree, !Best
            bound_ok_/5,                % +Mode, +P, +C0, +Needs, +Outs
            best_product_/3,            % +RHs, +M, -P
            max_rate_/3,                % +Units, +Info, -Rho
            sccs_/3                     % +Vertices, +Succ, -SCCs
          ]).
:- use_module(library(apply), [foldl/4, foldl/5, maplist/2, maplist/3]).
:- use_module(library(lists), [member/2, append/2, append/3, reverse/2]).
:- use_module(library(assoc), [get_assoc/3, list_to_assoc/2, assoc_to_keys/2,
                               assoc_to_values/2, assoc_to_list/2]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(library(ordsets), [ord_disjoint/2, ord_union/3]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).
:- use_module(query, [p_graph/2, g_prod/2, g_info/2, g_lazy_bounds/2, p_avail/2, p_m/2]).

/** <module> Retrieval: the bounds of branch and bound (Lemma 3)

What the bound of branch and bound (optimal.pl, Lemma 3) needs.
object_bounds_/5 makes, for a graph of usable units, a bit per unit,
every derivable key's backward closure (the units that could take part
in making it) and H, an upper bound on the probability of any set of
units that makes it, by one pass over the strongly connected components
of the keys' dependency graph (Tarjan's algorithm, sccs_/3, which the
missing-items search also uses to find the objects on cycles); a graph
makes them once, when first asked (g_bounds/2).  bound_ok_/5 is the test
of the search (search.pl) at each choice: with the best probability
found so far, it cuts a branch whose bound B_M(C + D) of Lemma 3 is no
better.  The admissibility arguments are in the comment of
object_bounds_/5 and in optimal.pl's module documentation.  Loaded
through kb/retrieval/api.pl.
*/

:- create_prolog_flag(foonlogic_bounds_max_units, 2000, [type(integer), keep(true)]).

% object_bounds_(+Prod, +Info, +Avail, +Derivable, -Bounds)
%
% Bounds is b(Bits, Closure, H, Cap), made for the usable units only (the
% producers of Prod; every unit of a tree is one): Cap is the best robot
% rate of any, which no tree beats (it has a robot step, and no factor
% exceeds 1); Bits gives every usable unit a bit; Closure
% every derivable key the set (an integer bitset) of the usable units
% that could take part in making it (its backward closure); H every
% derivable key an upper bound on the probability of any set of units
% that makes it:
%
%     H(x) = max over producers u of  r(u) * prod_{i in D(u)} H(i)
%
% with D(u) some of u's needed inputs whose closures (without u) are
% pairwise disjoint.  The units that make those inputs are distinct, and
% each set making i has probability at most H(i), so H(x) bounds the
% best probability V(x) of making x.  Iterating from H = 1 keeps H >= V at
% every step (the recursion is monotone and V satisfies it), so the
% iteration may stop at any round.
%
% Closures and H cost time and space quadratic in the graph; above the
% flag foonlogic_bounds_max_units (2000) usable units they are left out (Bits =
% Closure = H = none) and the bound uses the producers' best rates only.
object_bounds_(Prod, Info, Avail, Derivable, b(Bits, Closure, H, Cap)) :-
    assoc_to_values(Prod, Uss),         % the usable units: no tree has another
    append(Uss, Us0),
    sort(Us0, Us),
    max_rate_(Us, Info, Cap),
    length(Us, NU),
    current_prolog_flag(foonlogic_bounds_max_units, MaxU),
    (   NU > MaxU
    ->  Bits = none, Closure = none, H = none
    ;   numbered_bits_(Us, 0, BitPairs),
        list_to_assoc(BitPairs, Bits),
        % the derivable keys are numbered 1..NK by their order and the
        % work is done in arrays (terms changed in place by setarg/3):
        % a unit's bit, rate and needed inputs (derivable, not in the
        % kitchen) looked up once, not in the assocs at every use.  One
        % pass over the strongly connected components of the keys'
        % dependency graph (a key depends on the needed inputs of its
        % producers), successors first: a component's closure is the
        % union over its keys, and H settles within it (the rounds were
        % over the whole graph, up to 40 and 30 of them)
        assoc_to_keys(Derivable, Ks),
        length(Ks, NK),
        numbered_pairs_(Ks, 1, KPs),
        list_to_assoc(KPs, Pos),
        foldl(unit_data_(Info, Avail, Pos), BitPairs, UDPairs, []),
        list_to_assoc(UDPairs, UD),
        maplist(key_producers_(Prod, UD), Ks, ProdLists),
        PArr =.. [p|ProdLists],
        maplist(producers_successors_, ProdLists, SuccLists),
        SArr =.. [s|SuccLists],
        position_sccs_(NK, SArr, SCCs),
        functor(CArr, c, NK),
        maplist(scc_closure_(PArr, CArr), SCCs),
        functor(HArr, h, NK),
        maplist(scc_h_(PArr, CArr, HArr), SCCs),
        positions_assoc_(Ks, CArr, Closure),
        positions_assoc_(Ks, HArr, H)
    ).

% unit_data_(+Info, +Avail, +Pos, +Unit-Bit, -Pairs, ?Tail): Unit-ud(Bit,
% Rate, InPos), InPos the positions of its inputs that are derivable and
% not in the kitchen, in the order (and number) of its inputs
unit_data_(Info, Avail, Pos, U-B, [U-ud(B, R, InPos)|T], T) :-
    get_assoc(U, Info, u(In, _, R, _)),
    findall(P, ( member(K, In),
                 \+ get_assoc(K, Avail, _),
                 get_assoc(K, Pos, P) ), InPos).

key_producers_(Prod, UD, K, Ds) :-
    (   get_assoc(K, Prod, Us) -> true ; Us = [] ),
    maplist(unit_datum_(UD), Us, Ds).

unit_datum_(UD, U, D) :-
    get_assoc(U, UD, D).

producers_successors_(Ds, Succ) :-
    findall(P, ( member(ud(_, _, InPos), Ds), member(P, InPos) ), Ps),
    sort(Ps, Succ).

% a component's closure: the bits of its keys' producers and the
% closures of their needed inputs in earlier components (an input in
% the component itself adds nothing its producers do not)
scc_closure_(PArr, CArr, Ms) :-
    foldl(member_closure_(PArr, CArr), Ms, 0, X),
    maplist(set_position_(CArr, X), Ms).

member_closure_(PArr, CArr, K, X0, X) :-
    arg(K, PArr, Ds),
    foldl(producer_closure_(CArr), Ds, X0, X).

producer_closure_(CArr, ud(B, _, InPos), X0, X) :-
    foldl(input_closure_(CArr), InPos, B, BU),
    X is X0 \/ BU.

input_closure_(CArr, P, X0, X) :-
    arg(P, CArr, B),
    (   var(B) -> X = X0 ; X is X0 \/ B ).

set_position_(Arr, V, P) :-
    setarg(P, Arr, V).

scc_h_(PArr, CArr, HArr, Ms) :-
    maplist(set_position_(HArr, 1.0), Ms),
    (   Ms = [_]
    ->  N = 1                           % no cycle through it but a self-loop: 2 rounds
    ;   N = 30
    ),
    h_fix_(N, Ms, PArr, CArr, HArr).

h_fix_(N, Ks, PArr, CArr, HArr) :-
    foldl(h_step_(PArr, CArr, HArr), Ks, false, Changed),
    (   Changed == true, N > 0
    ->  N1 is N - 1,
        h_fix_(N1, Ks, PArr, CArr, HArr)
    ;   true
    ).

% one key's H from the H of its producers' inputs; the keys of a round
% see the values the round already lowered
h_step_(PArr, CArr, HArr, K, Ch0, Ch) :-
    arg(K, PArr, Ds),
    foldl(h_producer_(CArr, HArr), Ds, 0.0, New),
    arg(K, HArr, Old),
    (   New < Old * (1 - 1.0e-12)
    ->  setarg(K, HArr, New), Ch = true
    ;   Ch = Ch0
    ).

h_producer_(CArr, HArr, ud(UB, R, InPos), V0, V) :-
    findall(HV-Set, ( member(P, InPos),
                      arg(P, HArr, HV),
                      nonvar(HV),
                      arg(P, CArr, Set0),
                      Set is Set0 /\ \ UB ), Pairs),
    keysort(Pairs, Sorted),
    independent_product_(Sorted, 0, R, VU),
    V is max(V0, VU).

positions_assoc_(Ks, Arr, Assoc) :-
    foldl(position_pair_(Arr), Ks, KVs, 1, _),
    list_to_assoc(KVs, Assoc).

position_pair_(Arr, K, K-V, I, I1) :-
    arg(I, Arr, V),
    I1 is I + 1.

% sccs_(+Vertices, +Succ, -SCCs): Tarjan's strongly connected components
% of the graph Succ (assoc vertex -> successors), each a list, every
% component after the components it reaches (successors first).
% Vertices are distinct and only successors among them count.  The
% vertices are numbered by their position and the search's state is
% kept in arrays (terms changed in place by setarg/3), not in assocs:
% 1,739 keys of the 2,400-unit benchmark FOON took 66 ms with assocs.
sccs_(Vs, Succ, SCCs) :-
    length(Vs, N),
    numbered_pairs_(Vs, 1, VPs),
    list_to_assoc(VPs, Pos),
    maplist(successor_positions_(Succ, Pos), Vs, SuccLists),
    SArr =.. [s|SuccLists],
    position_sccs_(N, SArr, PosSCCs),
    VArr =.. [v|Vs],
    maplist(maplist(position_vertex_(VArr)), PosSCCs, SCCs).

% position_sccs_(+N, +SArr, -SCCs): sccs_/3 of the vertices 1..N, whose
% successors are the lists of positions in the array SArr (s/N)
position_sccs_(N, SArr, SCCs) :-
    functor(Ix, ix, N),                 % a vertex's number, unbound: not visited
    functor(Low, low, N),
    functor(On, on, N),                 % true while on the stack
    T = tarjan(0, [], []),              % counter, stack, components
    A = t(SArr, Ix, Low, On, T),
    forall_positions_(1, N, A),
    arg(3, T, Rev),
    reverse(Rev, SCCs).

numbered_pairs_([], _, []).
numbered_pairs_([V|Vs], I, [V-I|Ps]) :-
    I1 is I + 1,
    numbered_pairs_(Vs, I1, Ps).

successor_positions_(Succ, Pos, V, Ps) :-
    (   get_assoc(V, Succ, Ws) -> true ; Ws = [] ),
    findall(P, ( member(W, Ws), get_assoc(W, Pos, P) ), Ps).

position_vertex_(VArr, P, V) :-
    arg(P, VArr, V).

forall_positions_(I, N, _) :- I > N, !.
forall_positions_(I, N, A) :-
    A = t(_, Ix, _, _, _),
    arg(I, Ix, X),
    ( var(X) -> scc_strong_(I, A) ; true ),
    I1 is I + 1,
    forall_positions_(I1, N, A).

scc_strong_(V, A) :-
    A = t(SArr, Ix, Low, On, T),
    arg(1, T, N0),
    N is N0 + 1,
    setarg(1, T, N),
    setarg(V, Ix, N),
    setarg(V, Low, N),
    setarg(V, On, true),
    arg(2, T, Stack0),
    setarg(2, T, [V|Stack0]),
    arg(V, SArr, Ws),
    scc_edges_(Ws, V, A),
    arg(V, Low, LV),
    (   LV =:= N
    ->  arg(2, T, Stack),
        scc_pop_(Stack, V, On, Comp, Rest),
        setarg(2, T, Rest),
        arg(3, T, Comps),
        setarg(3, T, [Comp|Comps])
    ;   true
    ).

scc_edges_([], _, _).
scc_edges_([W|Ws], V, A) :-
    A = t(_, Ix, Low, On, _),
    arg(W, Ix, IW),
    (   var(IW)
    ->  scc_strong_(W, A),
        arg(W, Low, LW),
        (   arg(W, On, O), O == true -> scc_lower_(V, LW, Low) ; true )
    ;   arg(W, On, O), O == true
    ->  scc_lower_(V, IW, Low)
    ;   true
    ),
    scc_edges_(Ws, V, A).

scc_lower_(V, X, Low) :-
    arg(V, Low, L0),
    (   X < L0 -> setarg(V, Low, X) ; true ).

% pop the stack down to V: the component; its vertices leave the stack
scc_pop_([X|Xs], V, On, [X|Comp], Rest) :-
    setarg(X, On, false),
    (   X == V
    ->  Comp = [], Rest = Xs
    ;   scc_pop_(Xs, V, On, Comp, Rest)
    ).

numbered_bits_([], _, []).
numbered_bits_([U|Us], I, [U-B|Ps]) :-
    B is 1 << I,
    I1 is I + 1,
    numbered_bits_(Us, I1, Ps).

% multiply, smallest first, the factors whose sets are disjoint from those
% taken so far
independent_product_([], _, P, P).
independent_product_([F-Set|T], Used, P0, P) :-
    (   Set /\ Used =:= 0
    ->  P1 is P0 * F,
        Used1 is Used \/ Set
    ;   P1 = P0,
        Used1 = Used
    ),
    independent_product_(T, Used1, P1, P).

% max_rate_(+Units, +Info, -Rho): the best robot rate among Units (0.0 for none)
max_rate_([], _, 0.0).
max_rate_([U|Us], Info, Rho) :-
    foldl(max_rate_step_(Info), [U|Us], 0.0, Rho).

max_rate_step_(Info, X, R0, R) :-
    get_assoc(X, Info, u(_, _, RX, _)),
    R is max(R0, RX).

% -------------------------------------------------------------------
% The bounds of a graph and of a partial choice

% The object bounds of a graph are made when first asked and kept in it
% (a graph kept with its kitchen serves many queries): its lazy_bounds
% part (query.pl) is a record lazy(Bounds, Prod, Info, Avail, Derivable),
% Bounds `none` until made, then set in place (nb_set_bounds_of_lazy/2,
% nb_setarg/3 underneath: the graph is shared by the queries that keep it).
:- record lazy(bounds = none, prod, info, avail, derivable).

% lazy_bounds_(+Prod, +Info, +Avail, +Derivable, -Lazy): the bounds of a
% graph, not made yet
lazy_bounds_(Prod, Info, Avail, Derivable, Lazy) :-
    make_lazy([prod(Prod), info(Info), avail(Avail), derivable(Derivable)], Lazy).

% g_bounds(!Graph, -Bounds): the object bounds of Graph (object_bounds_/5)
g_bounds(G, B) :-
    g_lazy_bounds(G, L),
    lazy_bounds(L, B0),
    (   B0 == none
    ->  lazy_prod(L, Prod),
        lazy_info(L, Info),
        lazy_avail(L, Avail),
        lazy_derivable(L, Derivable),
        object_bounds_(Prod, Info, Avail, Derivable, B),
        nb_set_bounds_of_lazy(B, L)
    ;   B = B0
    ).

% The best tree so far of branch and bound (optimal.pl), the bound to beat
% (-1.0 before any): best(Value, Tree, Check), Value and Tree set in place
% (nb_set_prob_of_best/2, nb_set_tree_of_best/2) because the search finds
% it in one branch and backtracks into the others, which must see it;
% Check is none or sem(G), the execution semantics of optimal.pl's Lemma 4.
:- record best(prob = -1.0, tree = none, check = none).

bound_ok_(enum, _, _, _, _).
bound_ok_(bb(Best), P, C0, Needs, Outs) :-
    best_prob(Best, B),
    (   B < 0
    ->  true
    ;   p_graph(P, G),
        g_bounds(G, b(_, _, _, Cap)),
        B < Cap,                        % no tree can beat the best robot rate
        bound_(P, C0, Needs, Outs, UB),
        UB > B
    ),
    (   best_check(Best, sem(Check))    % under the semantics (optimal.pl, Lemma 4)
    ->  \+ call(Check, dead(C0))        % some tree holding C0 may execute
    ;   true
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
