:- module(foon_retrieval_knuth,
          [ knuth_/6,                   % +Mode, +Avail, +Prod, +Info, -Final, -Unsettled
            knuth_/7,                   % +Mode, +Avail, +Prod, +Info, -Final, -Unsettled, -UnitValues
            in_assoc_/2                 % +Assoc, +Key
          ]).
:- use_module(library(apply), [maplist/2, foldl/4, foldl/5, exclude/3]).
:- use_module(library(lists), [member/2]).
:- use_module(library(assoc), [gen_assoc/3, list_to_assoc/2, assoc_to_list/2,
                               assoc_to_keys/2, get_assoc/3]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(queue, [heap_new/3, heap_push/2, heap_pop/2, heap_slots/2]).

/** <module> Retrieval: Knuth's pass over an AND/OR graph

knuth_/6 is Knuth's generalisation of Dijkstra's algorithm to AND/OR
graphs ("A generalization of Dijkstra's algorithm", 1977), the first pass
of every retrieval method: it marks the *derivable* keys (those some
valid set of units makes) and gives each a value, in Mode `prob` the
dynamic-programming estimate of its best probability and size (the order
in which the search tries producers, and the seed of branch and bound),
in Mode `miss` the fewest missing objects that make it (the seed of the
missing-items search).  It stops at once, whatever the cycles: each key
is settled once.  The priority queue is queue.pl's.  Loaded through
kb/retrieval/api.pl.
*/

% -------------------------------------------------------------------
% knuth_(+Mode, +Avail, +Prod, +Info, -Final, -Unsettled)
%
% Knuth's generalisation of Dijkstra's algorithm to AND/OR graphs.  A
% unit fires when all its inputs that are not available are settled; its
% value is combined from its inputs' values and offered to its outputs.
% Mode prob: value pv(P, Z), P = r * product of the inputs' P, higher
% is better, then Z = 1 + sum of the inputs' Z (a count of units), lower
% is better: the dynamic-programming estimate, counting a shared unit
% once per use, and a size to break its ties (with all rates 1.0 the
% smallest derivation comes first).  Mode miss: value = sum of input
% values, lower is better, with the keys in Avail as leaves of value 0
% (used with missing leaves of value 1).  Both combinations are
% "superior" (no better than any input, in the lexicographic order for
% pv), so the first settled value of a key is its best.  Final maps the
% settled keys (exactly those some valid set of units makes) to their
% values.

%
% The graph is made once into mutable records, so that the pass itself
% looks nothing up: a slot s(Value, Offered, Consumers) per key that some
% unit needs or makes and the kitchen lacks (Value once settled, Offered
% the best priority offered so far, Consumers the records of the units
% that need it), kept in an array indexed by the key's number, and a
% record w(Count, InSlots, OutSlots, Base, Unit, Value) per unit (Count:
% its needed inputs not yet settled; Base: r in Mode prob, the sum of its
% available inputs' numbers in Mode miss; Value once it fires).  Avail is
% first copied into an array too.  Keys are the index's numbers here (every
% key of Info is one).

knuth_(Mode, Avail, Prod, Info, Final, Unsettled) :-
    knuth_(Mode, Avail, Prod, Info, Final, Unsettled, _).

% knuth_(..., -UnitValues): also the value of every unit that fires, as
% U-V pairs by unit id (in Mode prob, the estimate of unit_estimate_/5)
knuth_(Mode, Avail, Prod, Info, Final, Unsettled, UnitValues) :-
    assoc_to_list(Info, UPs),
    pairs_values(UPs, UIs),
    foldl(max_key_, UIs, 0, MaxK),
    functor(Slots, slots, MaxK),
    functor(Had, had, MaxK),            % argument K: Avail's value for key K
    forall(( gen_assoc(K, Avail, X), integer(K), K =< MaxK ), nb_setarg(K, Had, X)),
    foldl(knuth_record_(Mode, Had, Slots), UPs, Ws, Ks0, []),
    sort(Ks0, Ks),
    heap_new(MaxK, Slots, Heap),
    forall(( member(W, Ws), arg(1, W, 0) ), knuth_offer_(Mode, Heap, W)),
    knuth_loop_(Mode, Heap),
    findall(K-V, ( member(K, Ks), arg(K, Slots, S), arg(1, S, V), nonvar(V) ), FPs),
    list_to_assoc(FPs, Final),
    findall(U-V, ( member(W, Ws), arg(5, W, U), arg(6, W, V), nonvar(V) ), UnitValues),
    assoc_to_keys(Prod, PKs),
    exclude(in_assoc_(Final), PKs, Unsettled).

max_key_(u(In, Out, _, _), M0, M) :-
    foldl(max_, In, M0, M1),
    foldl(max_, Out, M1, M).

max_(X, M0, M) :- M is max(M0, X).

% knuth_record_(+Mode, +Avail, +Slots, +UnitInfo, -W, -Keys, ?Tail): the
% unit's record; its consumer links go into the slots of its needed
% inputs (setarg/3, so that all share one record); Keys lists the keys
% whose slots it made
knuth_record_(Mode, Had, Slots, U-u(In, Out, R, _), W, Ks0, Ks) :-
    knuth_inputs_(In, Mode, Had, Slots, InSlots, 0, Sum, Ks0, Ks1),
    length(InSlots, N),
    (   Mode == prob -> Base = R ; Base = Sum ),
    W = w(N, InSlots, OutSlots, Base, U, _Value),
    knuth_outputs_(Out, Had, Slots, OutSlots, Ks1, Ks),
    maplist(add_consumer_(W), InSlots).

add_consumer_(W, S) :-
    arg(3, S, C0),
    setarg(3, S, [W|C0]).

knuth_inputs_([], _, _, _, [], Sum, Sum, Ks, Ks).
knuth_inputs_([K|T], Mode, Had, Slots, Ss, Sum0, Sum, Ks0, Ks) :-
    arg(K, Had, X),
    (   nonvar(X)
    ->  (   Mode == miss, number(X) -> Sum1 is Sum0 + X ; Sum1 = Sum0 ),
        Ss = Ss1, Ks1 = Ks0
    ;   key_slot_(Slots, K, S, Ks0, Ks1),
        Ss = [S|Ss1], Sum1 = Sum0
    ),
    knuth_inputs_(T, Mode, Had, Slots, Ss1, Sum1, Sum, Ks1, Ks).

knuth_outputs_([], _, _, [], Ks, Ks).
knuth_outputs_([K|T], Had, Slots, Ss, Ks0, Ks) :-
    arg(K, Had, X),
    (   nonvar(X)
    ->  Ss = Ss1, Ks1 = Ks0
    ;   key_slot_(Slots, K, S, Ks0, Ks1),
        Ss = [K-S|Ss1]
    ),
    knuth_outputs_(T, Had, Slots, Ss1, Ks1, Ks).

key_slot_(Slots, K, S, Ks0, Ks) :-
    arg(K, Slots, S),
    (   var(S)
    ->  S = s(_, _, []), Ks0 = [K|Ks]
    ;   Ks0 = Ks
    ).

% knuth_offer_(+Mode, +Heap, +W): the unit fires: its value, offered to
% its outputs; a key is queued, or moved up in the queue, only when
% offered better than before (the first settled value of a key is the
% best offered, so no answer changes)
knuth_offer_(Mode, Heap, W) :-
    W = w(_, InSlots, OutSlots, Base, _, _),
    unit_value_(Mode, Base, InSlots, V),
    nb_setarg(6, W, V),
    priority_(Mode, V, Pr),
    forall(member(K-S, OutSlots), offer_key_(Heap, Pr, K, S)).

offer_key_(Heap, Pr, K, S) :-
    arg(1, S, Settled),
    arg(2, S, Offered),
    (   var(Settled),
        ( var(Offered) ; Pr @< Offered )
    ->  nb_setarg(2, S, Pr),
        heap_push(Heap, K)
    ;   true
    ).

in_assoc_(Assoc, K) :-
    get_assoc(K, Assoc, _).

priority_(prob, pv(P, Z), p(NP, Z)) :- NP is -P.
priority_(miss, V, V).

% unit_value_(+Mode, +Base, +InSlots, -V): from the settled values of the
% needed inputs; available ones count 1 (prob) or, in Mode miss, their
% number in Avail (a missing leaf costs 1; the kitchen 0), summed in Base
unit_value_(prob, R, InSlots, V) :-
    foldl(prob_input_, InSlots, pv(R, 1), V).
unit_value_(miss, Sum, InSlots, V) :-
    foldl(miss_input_, InSlots, Sum, V).

prob_input_(S, pv(P0, Z0), pv(P, Z)) :-
    arg(1, S, pv(X, Z1)),
    P is P0 * X,
    Z is Z0 + Z1.

miss_input_(S, V0, V) :-
    arg(1, S, X),
    V is V0 + X.

% value_of_(+Mode, +Priority, -Value): the value a priority stands for
value_of_(prob, p(NP, Z), pv(P, Z)) :- P is -NP.
value_of_(miss, V, V).

knuth_loop_(Mode, Heap) :-
    (   heap_pop(Heap, K)
    ->  heap_slots(Heap, Slots),
        arg(K, Slots, S),
        arg(2, S, Pr),
        value_of_(Mode, Pr, V),
        nb_setarg(1, S, V),
        arg(3, S, Ws),
        forall(member(W, Ws), knuth_fire_(Mode, Heap, W)),
        knuth_loop_(Mode, Heap)
    ;   true
    ).

knuth_fire_(Mode, Heap, W) :-
    arg(1, W, N0),
    N is N0 - 1,
    nb_setarg(1, W, N),
    (   N =:= 0
    ->  knuth_offer_(Mode, Heap, W)
    ;   true
    ).

