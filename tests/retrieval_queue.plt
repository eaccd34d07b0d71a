:- use_module('../kb/retrieval/queue').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(random)).

/*  Tests of kb/retrieval/queue.pl, the priority queue of Knuth's pass:
    a binary heap of key numbers whose priorities are argument 2 of their
    slot records.
*/

% slots(+Priorities, -Slots): key K's slot s(_, Priority_K, _)
slots(Prs, Slots) :-
    findall(s(_, P, []), member(P, Prs), Ss),
    compound_name_arguments(Slots, slots, Ss).

drain(H, Ks) :-
    (   heap_pop(H, K) -> Ks = [K|T], drain(H, T) ; Ks = [] ).

set_priority(Slots, K, P) :-
    arg(K, Slots, S),
    nb_setarg(2, S, P).

:- begin_tests(queue).

test(least_first, Ks == [3, 1, 4, 2]) :-
    slots([2.0, 9.0, 0.5, 3.0], Slots),
    heap_new(4, Slots, H),
    forall(member(K, [1, 2, 3, 4]), heap_push(H, K)),
    drain(H, Ks).
test(empty_pop, fail) :-
    slots([], Slots),
    heap_new(0, Slots, H),
    heap_pop(H, _).
test(size, [S0, S1, S2] == [0, 2, 1]) :-
    slots([1, 2], Slots),
    heap_new(2, Slots, H),
    heap_size(H, S0),
    heap_push(H, 1), heap_push(H, 2),
    heap_size(H, S1),
    heap_pop(H, _),
    heap_size(H, S2).
% a key offered better is moved up in place, not queued twice
test(decrease_key, [Ks, N] == [[3, 1, 2], 3]) :-
    slots([5, 6, 7], Slots),
    heap_new(3, Slots, H),
    forall(member(K, [1, 2, 3]), heap_push(H, K)),
    set_priority(Slots, 3, 1),
    heap_push(H, 3),
    heap_size(H, N),
    drain(H, Ks).
% priorities in the standard order of terms, as Knuth's pass gives them
test(term_priorities, Ks == [2, 3, 1]) :-
    slots([p(-0.5, 3), p(-0.9, 2), p(-0.9, 4)], Slots),
    heap_new(3, Slots, H),
    forall(member(K, [1, 2, 3]), heap_push(H, K)),
    drain(H, Ks).
% random priorities and decrease-keys: the pops come out in order, each
% key once
test(random_against_sort) :-
    set_random(seed(7)),
    forall(between(1, 30, _),
           ( random_between(1, 60, N),
             findall(P, ( between(1, N, _), random_between(0, 1000, P) ), Prs),
             slots(Prs, Slots),
             heap_new(N, Slots, H),
             forall(between(1, N, K), heap_push(H, K)),
             forall(( between(1, N, K), random(0.0, 1.0, X), X < 0.3 ),
                    ( arg(K, Slots, S), arg(2, S, P0), P is P0 - 500,
                      set_priority(Slots, K, P), heap_push(H, K) )),
             drain(H, Ks),
             findall(P-K, ( between(1, N, K), arg(K, Slots, S), arg(2, S, P) ), PKs),
             msort(PKs, Sorted),
             pairs_keys(Sorted, SortedPs),
             maplist([K, P]>>(arg(K, Slots, S), arg(2, S, P)), Ks, Ps),
             assertion(Ps == SortedPs),
             msort(Ks, KsSorted), numlist(1, N, All),
             assertion(KsSorted == All) )).

:- end_tests(queue).
