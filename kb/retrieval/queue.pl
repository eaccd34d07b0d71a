:- module(foon_retrieval_queue,
          [ heap_new/3,                 % +Capacity, +Slots, -Heap
            heap_push/2,                % !Heap, +Key
            heap_pop/2,                 % !Heap, -Key
            heap_size/2,                % +Heap, -Size
            heap_slots/2                % +Heap, -Slots
          ]).

/** <module> The priority queue of Knuth's pass (retrieval)

A binary heap of *key numbers* 1..Capacity in an array, with each key's
place in it, so that a key offered a better priority is moved up where it
is (decrease-key) instead of being queued again.  The priorities are not
in the heap: key K's priority is argument 2 of argument K of the Slots
term given to heap_new/3 (Knuth's pass keeps a record s(Value, Offered,
Consumers) per key there and updates Offered before heap_push/2), and they
are compared in the standard order of terms, least first.

    heap(Size, Keys, Places, Slots)
      Keys:   keys(K1, ..., Kcap), the heap array, 1..Size in use
      Places: places(P1, ..., Pcap), key K's index in Keys (0 or unbound:
              not in the heap)

All updates are nb_setarg/3 on these arrays: a push or a pop allocates
nothing and costs O(log Size).

*Why not library(heaps).*  SWI-Prolog's library(heaps) is a persistent
pairing heap: every add_to_heap/4 and get_from_heap/4 builds new terms
(garbage on every step of a pass over 100,000 keys), the priority is
stored with the element (so a key offered better is a second entry, and
stale entries must be skipped when popped), and it has no decrease-key
(delete_from_heap/4 searches the whole heap).  Knuth's pass offers keys
better many times before settling them; a decrease-key in place, with the
priority read from the key's own record, is what keeps the pass
O(E log V) without allocation (benchmarks/RESULTS.md, the 100k-unit FOON).
*/

%!  heap_new(+Capacity:nonneg, +Slots, -Heap) is det.
%
%   Heap is an empty heap for the keys 1..Capacity, whose priorities are
%   argument 2 of the arguments of Slots.

%!  heap_push(!Heap, +Key:positive_integer) is det.
%
%   Queue Key, or move it up if it is queued already (its priority, in its
%   slot, was lowered).  A key whose priority was raised is not moved down.

%!  heap_pop(!Heap, -Key) is semidet.
%
%   Key is the key of least priority, taken out; fails on an empty heap.

%!  heap_size(+Heap, -Size) is det.

%!  heap_slots(+Heap, -Slots) is det.
%
%   The Slots term the heap reads the priorities from.

heap_size(heap(N, _, _, _), N).

heap_slots(heap(_, _, _, Slots), Slots).


heap_new(Cap, Slots, heap(0, Keys, Places, Slots)) :-
    functor(Keys, keys, Cap),
    functor(Places, places, Cap).

heap_push(Heap, K) :-
    Heap = heap(N0, Keys, Places, Slots),
    arg(K, Places, I0),
    (   integer(I0), I0 > 0
    ->  I = I0
    ;   I is N0 + 1,
        nb_setarg(1, Heap, I)
    ),
    heap_priority_(Slots, K, Pr),
    sift_up_(I, K, Pr, Keys, Places, Slots).

heap_priority_(Slots, K, Pr) :-
    arg(K, Slots, S),
    arg(2, S, Pr).

sift_up_(I, K, Pr, Keys, Places, Slots) :-
    (   I > 1,
        Up is I >> 1,
        arg(Up, Keys, UK),
        heap_priority_(Slots, UK, UPr),
        Pr @< UPr
    ->  nb_setarg(I, Keys, UK),
        nb_setarg(UK, Places, I),
        sift_up_(Up, K, Pr, Keys, Places, Slots)
    ;   nb_setarg(I, Keys, K),
        nb_setarg(K, Places, I)
    ).

% heap_pop(+Heap, -K): the key of least priority, taken out; fails if
% there is none
heap_pop(Heap, K) :-
    Heap = heap(N, Keys, Places, Slots),
    N > 0,
    arg(1, Keys, K),
    nb_setarg(K, Places, 0),
    N1 is N - 1,
    nb_setarg(1, Heap, N1),
    (   N1 > 0
    ->  arg(N, Keys, Last),
        heap_priority_(Slots, Last, LPr),
        sift_down_(1, Last, LPr, N1, Keys, Places, Slots)
    ;   true
    ).

sift_down_(I, K, Pr, N, Keys, Places, Slots) :-
    L is I << 1,
    (   L =< N
    ->  R is L + 1,
        arg(L, Keys, LK),
        heap_priority_(Slots, LK, LPr),
        (   R =< N,
            arg(R, Keys, RK),
            heap_priority_(Slots, RK, RPr),
            RPr @< LPr
        ->  C = R, CK = RK, CPr = RPr
        ;   C = L, CK = LK, CPr = LPr
        ),
        (   CPr @< Pr
        ->  nb_setarg(I, Keys, CK),
            nb_setarg(CK, Places, I),
            sift_down_(C, K, Pr, N, Keys, Places, Slots)
        ;   nb_setarg(I, Keys, K),
            nb_setarg(K, Places, I)
        )
    ;   nb_setarg(I, Keys, K),
        nb_setarg(K, Places, I)
    ).

