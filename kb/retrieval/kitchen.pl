:- module(foon_retrieval_kitchen,
          [ kitchen_unmatched/3,        % +Kitchen, +Level, -Items
            kitchen_unmatched_positions/3, % +Kitchen, +Level, -Positions
            kitchen_items/2,            % +Kitchen, -Items
            kitchen_drop/1,             % +Kitchen
            kitchen_new_/2,             % +Items, -Kitchen
            kitchen_state_/2,           % +Kitchen, -State
            kitchen_use_/2,             % !State, -Whole
            kitchen_level_/5,           % !State, +Level, +Gen, +Index, -LV
            lv_derivable_/4,            % !LV, +Index, -Usable, -Made
            kstate_items/2,             % +State, -Items
            kstate_ground/2,            % +State, -Ground
            lv_avail/2,                 % +LV, -Avail
            lv_graphs/2,                % +LV, -Graphs
            nb_set_graphs_of_lv/2       % +Graphs, !LV
          ]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).
:- use_module(library(apply), [maplist/3, foldl/5]).
:- use_module(library(lists), [member/2, nth0/3]).
:- use_module(library(assoc), [list_to_assoc/2]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module('../core/store', [current_store/1]).
:- use_module(index, [level_index_/3, forward_pass_/4, ix_id_/3]).
:- use_module(matching, [item_/2, item_keys_/5, object_table_/1]).

/** <module> Retrieval: kitchens as values

A kitchen state is a record (library(record))

    kstate(Items, Levels, Uses, Ground)

  - items: the kitchen's items in canonical form (item_/2);
  - levels: levels(LV1, LV2, LV3), the argument of a level unbound
    until the kitchen is matched at it, then an lv record;
  - uses: `prepared` for a kitchen of kitchen_prepare/3, whose queries
    all take the whole FOON's graph, or the number of queries asked of it;
  - ground: true if the items are ground.

A level state is the record

    lv(Gen, Avail, Unmatched, Forward, Graphs)

  - gen: the level index it was matched against (a load makes a new
    index, and the kitchen is matched anew);
  - avail: assoc key number -> kitchen, the keys the items stand for;
  - unmatched: the positions (from 0) of the items that stand for no
    FOON object at the level;
  - forward: none, or d(Usable, Made) of the forward pass
    (lv_derivable_/4);
  - graphs: [wg(ProfileKey, Graph)], the whole FOON's graphs for it
    (graph.pl) and its explanation graph (missing.pl).

The parts are filled in place (nb_set_..._of_kstate/2,
nb_set_..._of_lv/2, nb_setarg/3 on Levels) as queries need them, so
that a kitchen is matched, passed over and made into a graph once: a
kitchen is a value that outlives the query.  For the same reason the
states live in global variables (nb_setval/2), not in the dynamic
database, whose clauses are copied on every look-up (the parts filled
in place would be lost, and a whole FOON's graph copied for every
query): prepared kitchens under a name made from their number, and the
last plain list asked of each store under the store's name, so that
many goals asked of one list pay once too.

Loaded through kb/retrieval/api.pl.
*/

:- record kstate(items, levels, uses = 0, ground = true).
:- record lv(gen, avail, unmatched, forward = none, graphs = []).

% kitchen_new_(+Items, -Kitchen): a new prepared kitchen, foon_kitchen(N),
% of the canonical Items, matched at no level yet
kitchen_new_(Items, foon_kitchen(N)) :-
    flag(foon_retrieval_kitchen, N, N + 1),
    kitchen_var_(N, Var),
    make_kstate([items(Items), levels(levels(_, _, _)), uses(prepared), ground(true)], State),
    nb_setval(Var, State).

kitchen_var_(N, Var) :-
    atom_concat(foon_prepared_kitchen_, N, Var).

%!  kitchen_unmatched(+Kitchen, +Level, -Items:list) is det.
%
%   Items are the items of Kitchen (a prepared kitchen or a list) that
%   stand for no FOON object of the current store at Level, in the order
%   of the kitchen, in canonical form.

kitchen_unmatched(Kitchen, Level, Items) :-
    kitchen_unmatched_positions(Kitchen, Level, Ps),
    kitchen_state_(Kitchen, State),
    kstate_items(State, All),
    findall(I, ( member(P, Ps), nth0(P, All, I) ), Items).

%!  kitchen_unmatched_positions(+Kitchen, +Level, -Positions:list) is det.
%
%   As kitchen_unmatched/3, the positions of those items (from 0).

kitchen_unmatched_positions(Kitchen, Level, Ps) :-
    must_be(between(1, 3), Level),
    kitchen_state_(Kitchen, State),
    level_index_(Level, Gen, Index),
    kitchen_level_(State, Level, Gen, Index, LV),
    lv_unmatched(LV, Ps).

%!  kitchen_items(+Kitchen, -Items:list) is det.
%
%   Items are the items of Kitchen in canonical form (node/3, course/4).

kitchen_items(Kitchen, Items) :-
    kitchen_state_(Kitchen, State),
    kstate_items(State, Items).

%!  kitchen_drop(+Kitchen) is det.
%
%   Forget a prepared kitchen; using it later is an existence error.

kitchen_drop(foon_kitchen(N)) :-
    must_be(integer, N),
    kitchen_var_(N, Var),
    (   nb_current(Var, _) -> nb_delete(Var) ; true ).

% kitchen_state_(+Kitchen, -State): the state of a prepared kitchen, or of
% a list (made, or the one kept for the last list of the store)
kitchen_state_(foon_kitchen(N), State) :- !,
    must_be(integer, N),
    kitchen_var_(N, Var),
    (   nb_current(Var, State0)
    ->  State = State0
    ;   existence_error(foon_kitchen, foon_kitchen(N))
    ).
kitchen_state_(Kitchen, State) :-
    must_be(list, Kitchen),
    current_store(S),
    atom_concat(foon_list_kitchen_, S, Var),
    (   nb_current(Var, lk(Kitchen0, State0)),
        Kitchen0 == Kitchen
    ->  State = State0
    ;   maplist(item_, Kitchen, Items),
        (   ground(Items) -> Ground = true ; Ground = false ),
        make_kstate([items(Items), levels(levels(_, _, _)), uses(0), ground(Ground)], State0),
        (   ground(Kitchen)
        ->  nb_setval(Var, lk(Kitchen, State0)),
            nb_getval(Var, lk(_, State))
        ;   State = State0
        )
    ).

% kitchen_use_(+State, -Whole): count a query of the kitchen; Whole is
% true when it takes the whole FOON's graph (a prepared kitchen, or a
% list asked again)
kitchen_use_(State, Whole) :-
    kstate_uses(State, Uses),
    (   Uses == prepared
    ->  Whole = true
    ;   U is Uses + 1,
        nb_set_uses_of_kstate(U, State),
        (   U >= 2 -> Whole = true ; Whole = false )
    ).

% kitchen_level_(+State, +Level, +Gen, +Index, -LV): the kitchen's level
% state for the index Gen, matched now if it was not yet (or against an
% older index); Levels is an array by level (arg/3, nb_setarg/3)
kitchen_level_(State, Level, Gen, Index, LV) :-
    kstate_levels(State, Levels),
    arg(Level, Levels, LV0),
    (   nonvar(LV0),
        lv_gen(LV0, Gen0),
        Gen0 == Gen
    ->  LV = LV0
    ;   kstate_items(State, Items),
        kitchen_match_(Level, Index, Items, Avail, Unmatched),
        make_lv([gen(Gen), avail(Avail), unmatched(Unmatched)], LV1),
        nb_setarg(Level, Levels, LV1),
        arg(Level, Levels, LV)          % the kept copy
    ).

% kitchen_match_(+Level, +Index, +Items, -Avail, -Unmatched): the keys the
% items stand for, as numbers of the index (a key no unit mentions stays
% a term), and the positions of the items that stand for none.  Each item
% is looked up in the object table (its label) and the index (its keys,
% by binary search): time proportional to the kitchen, not to kitchen
% times FOON.
kitchen_match_(Level, Index, Items, Avail, Unmatched) :-
    object_table_(T),
    foldl(item_ids_(Level, T, Index), Items, Matches, 0, _),
    findall(I, ( member(m(_, Is, _), Matches), member(I, Is) ), Ids0),
    sort(Ids0, Ids),
    findall(Id-kitchen, member(Id, Ids), Pairs),
    list_to_assoc(Pairs, Avail),
    findall(P, member(m(P, _, none), Matches), Unmatched).

% item_ids_(+Level, +Table, +Index, +Item, -Match, +P0, -P): Match is
% m(P0, Ids, Flag) for the item at position P0: its keys' numbers, and
% Flag `none` if it stands for no FOON object
item_ids_(Level, T, Index, Item, m(P0, Ids, Flag), P0, P) :-
    P is P0 + 1,
    item_keys_(Level, T, Item, Ks, []),
    maplist(ix_id_(Index), Ks, Ids),
    (   member(Id, Ids), integer(Id) -> Flag = some ; Flag = none ).

% lv_derivable_(+LV, +Index, -Usable, -Made): one forward pass over the
% whole FOON from the kitchen of the level state LV (kitchen_level_/5), in
% time linear in its size (Dowling and Gallier's counters for Horn
% clauses): a unit fires when the count of its inputs neither available
% nor made drops to 0, and then makes its outputs.  Usable: the units that
% fire (ordered); Made: the keys they make that the kitchen lacks
% (ordered), exactly the derivable keys.  Kept in LV.
lv_derivable_(LV, Index, Usable, Made) :-
    lv_forward(LV, D),
    (   D = d(Usable0, Made0)
    ->  Usable = Usable0, Made = Made0
    ;   lv_avail(LV, Avail),
        forward_pass_(Index, Avail, Usable, Made),
        nb_set_forward_of_lv(d(Usable, Made), LV)
    ).

