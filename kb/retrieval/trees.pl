:- module(foon_retrieval_trees,
          [ order_/2,                   % +Suppliers, -Order
            prob_/5,                    % +Chosen, +Units, +M, -Probability, -Human
            minimal_/2,                 % +P, +Units
            minimise_/3,                % +P, +Units, -Minimal
            valid_/4,                   % +Units, +Info, +Avail, +GoalKeys
            fires_/4,                   % +Info, +Avail, +Made, +Unit
            made_/4,                    % +Info, +Unit, +Made0, -Made
            made_key_/3,                % +Key, +Made0, -Made
            firing_order_/4,            % +Units, +Info, +Avail, -Order
            first_key_/4                % +Unit, +Key, +Makers0, -Makers
          ]).
:- use_module(library(apply), [foldl/4, exclude/3]).
:- use_module(library(lists), [member/2, append/3, reverse/2, subtract/3]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3]).
:- use_module(query, [p_graph/2, g_info/2, p_avail/2, p_goal_keys/2]).

/** <module> Retrieval: a set of units as a task tree

What the search modules ask of a set of units: whether it is *valid*
(valid_/4: its closure fires every unit and makes a goal key), whether it
is *minimal* (minimal_/2) or made so (minimise_/3), an executable order
(order_/2 from the supplier graph, firing_order_/4 from the units alone)
and its probability with M human steps (prob_/5).

*Lemma 1 (one unit suffices).* T is minimal iff T - {u} is invalid for
every u in T.  Proof: let T - S be valid for a nonempty S, and let y be
the unit of S that fires last in an executable order of T.  In T - {y}
the units before y fire as in T (none needs y), and every unit after y
is in T - S, which is valid, and so fires too (firing is monotone in the
set of units); a goal key is made since T - S makes one.  So T - {y} is
valid.  Checking a tree is therefore |T| closure computations
(minimal_/2), most of them skipped because the unit is the only maker of
an object the others need.

The M human steps of a tree of N units (0 =< M =< N-1; the empty tree
only for M = 0) are its M units with the lowest robot rates (ties: higher
human rate first, then lower unit id), and P_M(T) is the product of the
robot rates of the others and the human rates of those (prob_/5; the
definition is in kb/retrieval/api.pl).  Loaded through
kb/retrieval/api.pl.
*/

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


first_key_(U, K, X0, X) :-
    (   get_assoc(K, X0, _) -> X = X0 ; put_assoc(K, X0, U, X) ).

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

