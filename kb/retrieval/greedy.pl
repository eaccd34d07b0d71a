:- module(foon_retrieval_greedy,
          [ greedy_/2                   % +P, -Tree
          ]).
:- use_module(library(apply), [foldl/4, include/3, exclude/3]).
:- use_module(library(lists), [member/2, append/3, reverse/2, list_to_set/2]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3, del_assoc/4,
                               list_to_assoc/2]).
:- use_module(library(ordsets), [ord_memberchk/2]).
:- use_module('../core/weights', [unit_rate/3, unit_human_rate/3]).
:- use_module(index, [ix_producers_/3, ix_unit_/4]).
:- use_module(query, [p_graph/2, p_avail/2, p_lim/2, p_m/2, p_goal_keys/2, p_index/2,
                      p_profiles/2, p_matcher/2, p_lv/2, set_graph_of_p/3, set_p_fields/3,
                      make_g/2, p_solvable/1, goal_available_/1]).
:- use_module(limits, [tick_/1, lim_count/2]).
:- use_module(kitchen, [lv_derivable_/4]).
:- use_module(graph, [build_graph_/5]).
:- use_module(knuth, [in_assoc_/2]).
:- use_module(trees, [prob_/5, minimise_/3, made_key_/3, firing_order_/4, first_key_/4]).

/** <module> Retrieval: greedy retrieval, Algorithm 2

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
that there is none, after 1024 heads it asks the forward pass (kitchen.pl,
lv_derivable_/4) and
fails at once if no goal key can be made.  It explores lazily, without
the relevant graph.  With M human steps greedy's one tree gives
min(M, N-1) steps to the human.

Loaded through kb/retrieval/api.pl.
*/

% -------------------------------------------------------------------
% Greedy retrieval: Algorithm 2 with the fixes of the module docs

greedy_(P, Tree) :-
    (   goal_available_(P)
    ->  Tree = tree([], 1.0, [])
    ;   p_goal_keys(P, GKs),
        empty_assoc(E),
        greedy_loop_(P, GKs, E, [], Fired0),
        reverse(Fired0, Fired),
        p_index(P, Ix),
        p_profiles(P, Robot-HumanP),
        findall(U-u(In, Out, R, H), ( member(U, Fired),
                                      ix_unit_(Ix, U, In, Out),
                                      unit_rate(Robot, U, R),
                                      unit_human_rate(HumanP, U, H) ), IPairs),
        list_to_assoc(IPairs, Info),
        make_g([prod(none), info(Info), derivable(none), all_prod(none)], G1),
        set_graph_of_p(G1, P, P1),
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
    lim_count(Lim, Count),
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
    p_goal_keys(P, GKs),
    p_avail(P, Avail0),
    (   p_matcher(P, exact)
    ->  p_lv(P, LV),
        p_index(P, Index),
        lv_derivable_(LV, Index, _, Made),
        member(K, GKs),
        ( get_assoc(K, Avail0, _) ; ord_memberchk(K, Made) ),
        !
    ;   build_graph_(P, inf, Avail0, Avail, Graph),
        set_p_fields([avail(Avail), graph(Graph), m(0)], P, P1),
        p_solvable(P1)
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

