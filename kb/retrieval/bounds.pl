:- module(foon_retrieval_bounds,
          [ object_bounds_/5,           % +Prod, +Info, +Avail, +Derivable, -Bounds
            g_bounds/2,                 % !Graph, -Bounds
            lazy_bounds_/5,             % +Prod, +Info, +Avail, +Derivable, -Lazy
            make_best/2,                % +Fields, -Best
            best_prob/2,                % +Best, -Probability
            best_tree/2,                % +Best, -Tree
            nb_set_prob_of_best/2,      % +Probability, !Best
            nb_set_tree_of_best/2,      % +Tree, !Best
            bound_ok_/5,                % +Mode, +P, +C0, +Needs, +Outs
            max_rate_/3,                % +Units, +Info, -Rho
            sccs_/3                     % +Vertices, +Succ, -SCCs
          ]).
:- use_module(library(apply), [foldl/4]).
:- use_module(library(lists), [member/2, append/2, append/3, reverse/2]).
:- use_module(library(assoc), [empty_assoc/1, get_assoc/3, put_assoc/4, gen_assoc/3,
                               list_to_assoc/2, assoc_to_keys/2, assoc_to_values/2,
                               assoc_to_list/2]).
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
        % one pass over the strongly connected components of the keys'
        % dependency graph (a key depends on the inputs of its producers),
        % successors first: a component's closure is the union over its
        % keys, and H settles within it (the rounds were over the whole
        % graph, up to 40 and 30 of them)
        assoc_to_keys(Derivable, Ks),
        foldl(key_successors_(Prod, Info, Avail, Derivable), Ks, SuccPairs, []),
        list_to_assoc(SuccPairs, Succ),
        sccs_(Ks, Succ, SCCs),
        empty_assoc(E),
        foldl(scc_closure_(Prod, Info, Avail, Bits), SCCs, E, Closure),
        foldl(scc_h_(Prod, Info, Avail, Bits, Closure), SCCs, E, H)
    ).

key_successors_(Prod, Info, Avail, Derivable, K, [K-Is|T], T) :-
    (   get_assoc(K, Prod, Us) -> true ; Us = [] ),
    findall(I, ( member(U, Us),
                 get_assoc(U, Info, u(In, _, _, _)),
                 member(I, In),
                 \+ get_assoc(I, Avail, _),
                 get_assoc(I, Derivable, _) ), Is0),
    sort(Is0, Is).

scc_closure_(Prod, Info, Avail, Bits, Ms, C0, C) :-
    foldl(member_closure_(Prod, Info, Avail, Bits, C0), Ms, 0, X),
    foldl(put_value_(X), Ms, C0, C).

member_closure_(Prod, Info, Avail, Bits, C, K, X0, X) :-
    (   get_assoc(K, Prod, Us) -> true ; Us = [] ),
    foldl(producer_closure_(Info, Avail, Bits, C), Us, X0, X).

put_value_(V, K, A0, A) :-
    put_assoc(K, A0, V, A).

scc_h_(Prod, Info, Avail, Bits, Closure, Ms, H0, H) :-
    foldl(put_value_(1.0), Ms, H0, H1),
    (   Ms = [_]
    ->  N = 1                           % no cycle through it but a self-loop: 2 rounds
    ;   N = 30
    ),
    h_fix_(N, Ms, Prod, Info, Avail, Bits, Closure, H1, H).

% sccs_(+Vertices, +Succ, -SCCs): Tarjan's strongly connected components
% of the graph Succ (assoc vertex -> successors), each a list, every
% component after the components it reaches (successors first)
sccs_(Vs, Succ, SCCs) :-
    T = tarjan(0, [], []),              % counter, stack, components (setarg/3)
    empty_assoc(E),
    foldl(scc_visit_(Succ, T), Vs, E-E, _),
    arg(3, T, Rev),
    reverse(Rev, SCCs).

% the state of the vertices: Index-Low, assocs vertex -> number, and the
% stack membership as Low's entry being on(L)
scc_visit_(Succ, T, V, S0, S) :-
    S0 = Index0-_,
    (   get_assoc(V, Index0, _) -> S = S0 ; scc_strong_(V, Succ, T, S0, S) ).

scc_strong_(V, Succ, T, Index0-Low0, S) :-
    arg(1, T, N0),
    N is N0 + 1,
    setarg(1, T, N),
    arg(2, T, Stack0),
    setarg(2, T, [V|Stack0]),
    put_assoc(V, Index0, N, Index1),
    put_assoc(V, Low0, on(N), Low1),
    (   get_assoc(V, Succ, Ws) -> true ; Ws = [] ),
    foldl(scc_edge_(V, Succ, T), Ws, Index1-Low1, Index2-Low2),
    get_assoc(V, Low2, on(LV)),
    (   LV =:= N
    ->  arg(2, T, Stack),
        scc_pop_(Stack, V, Comp, Rest, Low2, Low3),
        setarg(2, T, Rest),
        arg(3, T, Comps),
        setarg(3, T, [Comp|Comps]),
        S = Index2-Low3
    ;   S = Index2-Low2
    ).

scc_edge_(V, Succ, T, W, S0, S) :-
    S0 = Index0-_,
    (   get_assoc(W, Index0, _)
    ->  S0 = _-Low0,
        get_assoc(W, Low0, LW0),
        (   LW0 = on(_)
        ->  get_assoc(W, Index0, IW),
            lower_(V, IW, Low0, Low),
            S = Index0-Low
        ;   S = S0
        )
    ;   scc_strong_(W, Succ, T, S0, S1),
        S1 = Index1-Low1,
        get_assoc(W, Low1, LW),
        (   LW = on(L) -> lower_(V, L, Low1, Low) ; Low = Low1 ),
        S = Index1-Low
    ).

lower_(V, X, Low0, Low) :-
    get_assoc(V, Low0, on(L0)),
    (   X < L0 -> put_assoc(V, Low0, on(X), Low) ; Low = Low0 ).

% pop the stack down to V: the component; its vertices leave the stack
scc_pop_([X|Xs], V, [X|Comp], Rest, Low0, Low) :-
    get_assoc(X, Low0, on(L)),
    put_assoc(X, Low0, off(L), Low1),
    (   X == V
    ->  Comp = [], Rest = Xs, Low = Low1
    ;   scc_pop_(Xs, V, Comp, Rest, Low1, Low)
    ).

numbered_bits_([], _, []).
numbered_bits_([U|Us], I, [U-B|Ps]) :-
    B is 1 << I,
    I1 is I + 1,
    numbered_bits_(Us, I1, Ps).

producer_closure_(Info, Avail, Bits, C, U, X0, X) :-
    get_assoc(U, Bits, B),
    get_assoc(U, Info, u(In, _, _, _)),
    foldl(input_closure_(Avail, C), In, B, BU),
    X is X0 \/ BU.

input_closure_(Avail, C, K, X0, X) :-
    (   get_assoc(K, Avail, _) -> X = X0
    ;   get_assoc(K, C, B) -> X is X0 \/ B
    ;   X = X0
    ).

h_fix_(N, Ks, Prod, Info, Avail, Bits, Closure, H0, H) :-
    foldl(h_step_(Prod, Info, Avail, Bits, Closure), Ks, H0-false, H1-Changed),
    (   Changed == true, N > 0
    ->  N1 is N - 1,
        h_fix_(N1, Ks, Prod, Info, Avail, Bits, Closure, H1, H)
    ;   H = H1
    ).

h_step_(Prod, Info, Avail, Bits, Closure, K, H0-Ch0, H-Ch) :-
    (   get_assoc(K, Prod, Us) -> true ; Us = [] ),
    foldl(h_producer_(Info, Avail, Bits, Closure, H0), Us, 0.0, New),
    get_assoc(K, H0, Old),
    (   New < Old * (1 - 1.0e-12)
    ->  put_assoc(K, H0, New, H), Ch = true
    ;   H = H0, Ch = Ch0
    ).

h_producer_(Info, Avail, Bits, Closure, H, U, V0, V) :-
    get_assoc(U, Info, u(In, _, R, _)),
    get_assoc(U, Bits, UB),
    findall(HV-Set, ( member(K, In),
                      \+ get_assoc(K, Avail, _),
                      get_assoc(K, H, HV),
                      get_assoc(K, Closure, Set0),
                      Set is Set0 /\ \ UB ), Pairs),
    keysort(Pairs, Sorted),
    independent_product_(Sorted, 0, R, VU),
    V is max(V0, VU).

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
% (-1.0 before any): best(Probability, Tree), set in place
% (nb_set_prob_of_best/2, nb_set_tree_of_best/2) because the search finds
% it in one branch and backtracks into the others, which must see it.
:- record best(prob = -1.0, tree = none).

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
