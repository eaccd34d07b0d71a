:- module(foon_retrieval_kitchen,
          [ kitchen_unmatched/3,        % +Kitchen, +Level, -Items
            kitchen_unmatched_positions/3, % +Kitchen, +Level, -Positions
            kitchen_items/2,            % +Kitchen, -Items
            kitchen_drop/1,             % +Kitchen
            kitchen_new_/2,             % +Items, -Kitchen
            kitchen_state_/2,           % +Kitchen, -State
            kitchen_use_/2,             % !State, -Whole
            kitchen_level_/5,           % !State, +Level, +Gen, +Index, -LV
            lv_derivable_/4             % !LV, +Index, -Usable, -Made
          ]).
:- use_module(library(apply), [maplist/3, foldl/5]).
:- use_module(library(lists), [member/2, nth0/3]).
:- use_module(library(assoc), [list_to_assoc/2]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module('../core/store', [current_store/1]).
:- use_module(index, [level_index_/3, forward_pass_/4, ix_id_/3]).
:- use_module(matching, [item_/2, item_keys_/5, object_table_/1]).

/** <module> Retrieval: kitchens as values

A kitchen state is kitchen(Items, Levels, Uses, Ground): Items the kitchen's
items in canonical form (item_/2); Levels is levels(LV1, LV2, LV3), the
argument of a level unbound until the kitchen is matched at it, then

    lv(Gen, Avail, Unmatched, Derivable, Graphs)

  Gen:       the level index it was matched against (a load makes a new
             index, and the kitchen is matched anew)
  Avail:     assoc key number -> kitchen, the keys the items stand for
  Unmatched: the positions (from 0) of the items that stand for no
             FOON object at the level
  Derivable: none, or d(Usable, Made) of the forward pass
  Graphs:    [wg(ProfileKey, Graph)], the whole FOON's graphs for it

Uses is `prepared` for a kitchen of kitchen_prepare/3, whose queries
all take the whole FOON's graph, or the number of queries asked of it;
Ground is true if the items are ground.
The parts are filled in place (nb_setarg/3) as queries need them, so
that a kitchen is matched, passed over and made into a graph once.
Prepared kitchens live in global variables, named by their number; a
plain list is turned into a state once and kept until another list is
asked (per store), so that many goals asked of one list pay once too.

Loaded through kb/retrieval/api.pl.
*/

% kitchen_new_(+Items, -Kitchen): a new prepared kitchen, foon_kitchen(N),
% of the canonical Items, matched at no level yet
kitchen_new_(Items, foon_kitchen(N)) :-
    flag(foon_retrieval_kitchen, N, N + 1),
    kitchen_var_(N, Var),
    nb_setval(Var, kitchen(Items, levels(_, _, _), prepared, true)).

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
    arg(1, State, All),
    findall(I, ( member(P, Ps), nth0(P, All, I) ), Items).

%!  kitchen_unmatched_positions(+Kitchen, +Level, -Positions:list) is det.
%
%   As kitchen_unmatched/3, the positions of those items (from 0).

kitchen_unmatched_positions(Kitchen, Level, Ps) :-
    must_be(between(1, 3), Level),
    kitchen_state_(Kitchen, State),
    level_index_(Level, Gen, Index),
    kitchen_level_(State, Level, Gen, Index, LV),
    arg(3, LV, Ps).

%!  kitchen_items(+Kitchen, -Items:list) is det.
%
%   Items are the items of Kitchen in canonical form (node/3, course/4).

kitchen_items(Kitchen, Items) :-
    kitchen_state_(Kitchen, State),
    arg(1, State, Items).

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
        State0 = kitchen(Items, levels(_, _, _), 0, Ground),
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
    arg(3, State, Uses),
    (   Uses == prepared
    ->  Whole = true
    ;   U is Uses + 1,
        nb_setarg(3, State, U),
        (   U >= 2 -> Whole = true ; Whole = false )
    ).

% kitchen_level_(+State, +Level, +Gen, +Index, -LV): the kitchen's level
% state for the index Gen, matched now if it was not yet (or against an
% older index)
kitchen_level_(State, Level, Gen, Index, LV) :-
    arg(2, State, Levels),
    arg(Level, Levels, LV0),
    (   nonvar(LV0),
        arg(1, LV0, Gen0),
        Gen0 == Gen
    ->  LV = LV0
    ;   arg(1, State, Items),
        kitchen_match_(Level, Index, Items, Avail, Unmatched),
        nb_setarg(Level, Levels, lv(Gen, Avail, Unmatched, none, [])),
        arg(Level, Levels, LV)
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
    arg(4, LV, D),
    (   D = d(Usable0, Made0)
    ->  Usable = Usable0, Made = Made0
    ;   arg(2, LV, Avail),
        forward_pass_(Index, Avail, Usable, Made),
        nb_setarg(4, LV, d(Usable, Made))
    ).

