:- module(foon_retrieval_index,
          [ level_index_/3,             % +Level, -Gen, -Index
            forward_pass_/4,            % +Index, +Avail, -Usable, -Made
            ix_has_key_/2,              % +Index, +Key
            ix_id_/3,                   % +Index, +Key, -Id
            ix_key_/3,                  % +Index, +Id, -Key
            ix_producers_/3,            % +Index, +Id, -Units
            ix_unit_/4,                 % +Index, +Unit, -In, -Out
            ix_most_new_outputs_/2      % +Index, -N
          ]).
:- use_module(library(apply), [foldl/4]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(lists), [list_to_set/2]).
:- use_module(library(assoc), [get_assoc/3, gen_assoc/3, max_assoc/3, list_to_assoc/2,
                               assoc_to_list/2]).
:- use_module('../core/store').
:- use_module('../core/schema', [unit_object/6, node_key/3]).
:- use_module('../core/levels', [level_unit/2]).

/** <module> Retrieval: the level index and the forward pass

Per store and level, an index of every unit's input and output keys and
of the producers and consumers of every key, built by sorting on the
first query and kept until the store changes (level_index_/3); keys are
interned (key number I is the I-th key in the standard order of terms).
forward_pass_/4 is the linear-time derivability pass over it (Dowling and
Gallier's counters for Horn clauses).

merge.pl's emptying of the store's level_cache/2 on every load, and
store_clear/1, invalidate the index.  As the keys are interned, the
search compares small integers, never nested terms, and every order the
search sees (assoc traversals, sort ties, the order of the missing-items
candidates) is the order of the keys themselves.  The index is built by
sorting, never by one look-up per object, and a kitchen is turned into
numbers by merging its sorted keys with the index's.  How the kitchen and
the whole FOON's graph are kept is in kb/retrieval/graph.pl ("Speed").
Loaded through kb/retrieval/api.pl.
*/

% -------------------------------------------------------------------
% The level index: per store and level, every unit's input and output
% keys, the producers and the consumers of every key.  Keys are interned:
% key number I is the I-th key in the standard order of terms, so that
% comparing numbers compares keys (assoc orders, msort ties and the
% missing-items candidates come out as they would with the keys
% themselves); a key no unit mentions stays the term itself.  Built once
% and kept in a global variable; a marker in the store's level_cache/2
% relation, which merge.pl empties whenever a file is loaded (and
% store_clear/1 too), says whether it is still valid.
%
% ix(Units, Prod, NU, Keys, Cons)
%   Units:  assoc Unit -> u(InKeys, OutKeys)   (inputs in position order,
%           each once; outputs sorted)
%   Prod:   prod(Us1, ..., Usn): key number -> its producers, by unit id
%   NU:     the number of units
%   Keys:   keys(K1, ..., Kn), key number -> key term, in standard order
%           (looked up by binary search: ix_id_/3)
%   Cons:   cons(Us1, ..., Usn): key number -> the units with it as input

:- dynamic index_gen_/3.                % Store, Level, GlobalVariable

level_index_(Level, Gen, Index) :-
    current_store(S),
    (   S:level_cache(retrieval_index(Level), Gen),
        nb_current(Gen, Index0)
    ->  Index = Index0
    ;   build_index_(Level, Index),
        (   S:level_cache(retrieval_index(Level), Gen)
        ->  true
        ;   forall(retract(index_gen_(S, Level, Old)),
                   forget_index_(Old)),
            gensym(foon_retrieval_index_, Gen),
            assertz(index_gen_(S, Level, Gen)),
            assertz(S:level_cache(retrieval_index(Level), Gen))
        ),
        nb_setval(Gen, Index)
    ).

% build_index_(+Level, -Index): one pass over the objects of the level's
% units; the keys are numbered by sorting, never looked up one by one
build_index_(Level, ix(Units, Prod, NU, Keys, Cons)) :-
    findall(K-o(U, Role, P),
            ( level_unit(Level, U),
              unit_object(U, Role, P, L, Ss, Is),
              node_key(Level, node(L, Ss, Is), K) ),
            Occ0),
    keysort(Occ0, Occ),
    number_keys_(Occ, none, 0, KeyList, Numbered),
    compound_name_arguments(Keys, keys, KeyList),
    key_lists_(Numbered, Prods, Conss),         % Numbered is in key order
    compound_name_arguments(Prod, prod, Prods),
    compound_name_arguments(Cons, cons, Conss),
    msort(Numbered, ByUnit),            % o(U, Role, P, Key), grouped by unit
    index_units_(ByUnit, UPairs),
    length(UPairs, NU),
    list_to_assoc(UPairs, Units).

% key_lists_(+Numbered, -Prods, -Conss): for every key number in order
% (each has an object), its producers and its consumers, sorted
key_lists_([], [], []).
key_lists_([O|Os], [Ps|PT], [Cs|CT]) :-
    arg(4, O, N),
    role_run_([O|Os], 4, N, 1, Cs0, Ps0, Rest),
    sort(Ps0, Ps),
    sort(Cs0, Cs),
    key_lists_(Rest, PT, CT).

% role_run_(+Os, +G, +Value, +I, -Ins, -Outs, -Rest): the leading
% o(Unit, Role, Pos, Key) terms whose argument G is Value, their argument
% I split by role (inputs, outputs); Rest the terms after them
role_run_([O|Os], G, V, I, Ins, Outs, Rest) :-
    arg(G, O, V0),
    V0 == V,
    !,
    arg(I, O, X),
    arg(2, O, Role),
    (   Role == input
    ->  Ins = [X|Ins1], Outs = Outs1
    ;   Ins = Ins1, Outs = [X|Outs1]
    ),
    role_run_(Os, G, V, I, Ins1, Outs1, Rest).
role_run_(Rest, _, _, _, [], [], Rest).

% number_keys_(+SortedOcc, +Prev, +N, -Keys, -Numbered)
number_keys_([], _, _, [], []).
number_keys_([K-o(U, R, P)|T], Prev, N0, Keys, [o(U, R, P, N)|Ns]) :-
    (   K == Prev
    ->  N = N0, Keys = Keys1
    ;   N is N0 + 1, Keys = [K|Keys1]
    ),
    number_keys_(T, K, N, Keys1, Ns).

index_units_([], []).
index_units_([O|Os], [U-u(In, Out)|Ps]) :-
    O = o(U, _, _, _),
    role_run_([O|Os], 1, U, 4, In0, Out0, Rest),
    list_to_set(In0, In),
    sort(Out0, Out),
    index_units_(Rest, Ps).



forward_pass_(ix(Units, _, _, Keys, Cons), Avail, Usable, Made) :-
    functor(Keys, _, NK),
    functor(Have, have, NK),            % argument K bound: key K available or made
    forall(( gen_assoc(K, Avail, _), integer(K) ), nb_setarg(K, Have, a)),
    (   max_assoc(Units, MaxU, _) -> true ; MaxU = 0 ),
    functor(Wait, wait, MaxU),          % argument U: U's inputs not yet had
    assoc_to_list(Units, UPairs),
    foldl(fp_init_(Have, Wait), UPairs, Ready, []),
    fp_loop_(Ready, Units, Cons, Have, Wait, Fired, [], Made0, []),
    sort(Fired, Usable),
    sort(Made0, Made).

fp_init_(Have, Wait, U-u(In, _), R0, R) :-
    fp_missing_(In, Have, 0, N),
    nb_setarg(U, Wait, N),
    (   N =:= 0 -> R0 = [U|R] ; R0 = R ).

fp_missing_([], _, N, N).
fp_missing_([K|Ks], Have, N0, N) :-
    arg(K, Have, H),
    (   var(H) -> N1 is N0 + 1 ; N1 = N0 ),
    fp_missing_(Ks, Have, N1, N).

% fp_loop_(+Ready, ...): fire the ready units; Fired and Made are
% difference lists
fp_loop_([], _, _, _, _, F, F, M, M).
fp_loop_([U|Us], Units, Cons, Have, Wait, [U|F0], F, M0, M) :-
    get_assoc(U, Units, u(_, Out)),
    fp_outputs_(Out, Cons, Have, Wait, Us, Us1, M0, M1),
    fp_loop_(Us1, Units, Cons, Have, Wait, F0, F, M1, M).

fp_outputs_([], _, _, _, R, R, M, M).
fp_outputs_([K|Ks], Cons, Have, Wait, R0, R, M0, M) :-
    arg(K, Have, H),
    (   var(H)
    ->  nb_setarg(K, Have, m),
        M0 = [K|M1],
        arg(K, Cons, Cs),
        fp_consumers_(Cs, Wait, R0, R1)
    ;   M1 = M0, R1 = R0
    ),
    fp_outputs_(Ks, Cons, Have, Wait, R1, R, M1, M).

fp_consumers_([], _, R, R).
fp_consumers_([C|Cs], Wait, R0, R) :-
    arg(C, Wait, N0),
    N is N0 - 1,
    nb_setarg(C, Wait, N),
    (   N =:= 0 -> R1 = [C|R0] ; R1 = R0 ),
    fp_consumers_(Cs, Wait, R1, R).


forget_index_(Gen) :-
    (   nb_current(Gen, _) -> nb_delete(Gen) ; true ).

ix_has_key_(Index, K) :-
    ix_id_(Index, K, Id),
    integer(Id).

% ix_id_(+Index, +Key, -Id): the number of a key (the key itself if no
% unit mentions it), by binary search; ix_key_(+Index, +Id, -Key) the
% other way
ix_id_(ix(_, _, _, Keys, _), K, Id) :-
    functor(Keys, _, N),
    (   key_search_(Keys, K, 1, N, I) -> Id = I ; Id = K ).

key_search_(Keys, K, Lo, Hi, I) :-
    Lo =< Hi,
    Mid is (Lo + Hi) >> 1,
    arg(Mid, Keys, X),
    compare(O, K, X),
    (   O == (=)
    ->  I = Mid
    ;   O == (<)
    ->  Hi1 is Mid - 1,
        key_search_(Keys, K, Lo, Hi1, I)
    ;   Lo1 is Mid + 1,
        key_search_(Keys, K, Lo1, Hi, I)
    ).

ix_key_(ix(_, _, _, Keys, _), Id, K) :-
    (   integer(Id) -> arg(Id, Keys, K) ; K = Id ).

ix_producers_(ix(_, Prod, _, _, _), K, Us) :-
    (   integer(K) -> arg(K, Prod, Us) ; Us = [] ).

ix_unit_(ix(Units, _, _, _, _), U, In, Out) :-
    get_assoc(U, Units, u(In, Out)).

% ix_most_new_outputs_(+Index, -N): the most output keys of one unit that
% are none of its input keys (the keys a step of it adds)
ix_most_new_outputs_(ix(Units, _, _, _, _), N) :-
    (   aggregate_all(max(C), ( gen_assoc(_, Units, u(In, Out)),
                                new_outputs_(Out, In, 0, C) ), N0)
    ->  N = N0
    ;   N = 0                                   % no unit
    ).

new_outputs_([], _, C, C).
new_outputs_([K|Ks], In, C0, C) :-
    ( memberchk(K, In) -> C1 = C0 ; C1 is C0 + 1 ),
    new_outputs_(Ks, In, C1, C).
