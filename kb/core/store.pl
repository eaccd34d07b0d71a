:- module(foon_store,
          [ store_create/1,             % +Store
            store_drop/1,               % +Store
            store_clear/1,              % +Store
            store_exists/1,             % ?Store
            current_store/1,            % -Store
            with_store/2,               % +Store, :Goal
            default_store/1,            % -Store
            store_predicate/1           % ?Name/Arity
          ]).

/** <module> Named stores that hold one FOON each

A store is a Prolog module that holds the facts of one universal FOON:
the units read so far, their objects and their provenance.  Several
stores live side by side, so that a regular, an expanded and a
generalized FOON can be compared in one process, and every Python
`KnowledgeBase` owns its own.

The relations below are dynamic in each store.  Nothing outside this
library and `schema.pl` touches a store module directly: the accessors of
`schema.pl` read the *current* store, which is `foon_kb` unless a goal runs
inside with_store/2.

The facts are flat, one relation per predicate, unit id first:

    unit(U, Motion)                              % U is an integer
    unit_object(U, Role, Pos, Label, States, Ingredients)
    object_flag(U, Role, Pos, Flag)              % 0 passive, 1 active
    object_goal(U, Role, Pos)                    % a '!' on the object line
    object_recipe(U, Role, Pos, Category)        % recipe-category number
    unit_time(U, Start, End)                     % atoms as annotated
    unit_intervals(U, Pairs)                     % Start-End pairs, when the
                                                 % time was several intervals
    unit_weight(U, Performer, Rate)              % weighted motion line
    unit_starred(U)                              % 'pour*' in the file
    unit_source(U, File)                         % one per file it is in
    unit_origin(U, File, Line, Via)              % U is at Line of File, as
                                                 % read from the loaded file Via
    unit_key(Level, Sha, Rep)                    % identity of a unit
    unit_class(Level, U, Rep)                    % U is Rep at Level
    source_url(File, Url)                        % '# Source:' lines
    source_file(File, Units)                     % files loaded, in order
    source_hash(File, Sha)                       % their content (SHA-1)
    origin_file(File, Units, Via)                % a file named by the
                                                 % provenance comments of Via
    label_id(Kind, Label, Id)                    % ids for the writer
    label_next(Kind, Id)                         % next free id
    load_warning(File, Line, Reason)             % what loading File warned
                                                 % about (a skipped unit, ...)
    next_unit_id(N)

Role is `input` or `output`; Pos counts from 1 within the role.  States is
a sorted list of atoms (`whole`) and one-argument terms for states with a
related object (`in(colander)`); Ingredients is a sorted list of atoms.
*/

:- meta_predicate with_store(+, 0).

%!  store_predicate(?PI) is nondet.
%
%   PI is Name/Arity of a relation that every store holds.

store_predicate(unit/2).
store_predicate(unit_object/6).
store_predicate(object_flag/4).
store_predicate(object_goal/3).
store_predicate(object_recipe/4).
store_predicate(unit_time/3).
store_predicate(unit_intervals/2).
store_predicate(unit_weight/3).
store_predicate(unit_starred/1).
store_predicate(unit_source/2).
store_predicate(unit_origin/4).
store_predicate(unit_key/3).
store_predicate(unit_class/3).
store_predicate(source_url/2).
store_predicate(source_file/2).
store_predicate(source_hash/2).
store_predicate(origin_file/3).
store_predicate(label_id/3).
store_predicate(label_next/2).
store_predicate(next_unit_id/1).
store_predicate(level_cache/2).
store_predicate(load_warning/3).

:- dynamic store_registered/1.

%!  default_store(-Store) is det.
%
%   Store is `foon_kb`, the store that swipl users and load_foon/1 see
%   outside with_store/2.

default_store(foon_kb).

%!  store_create(+Store:atom) is det.
%
%   Makes Store, an empty store.  Does nothing if it exists already.
%
%   @error type_error(atom, Store) if Store is not an atom.

store_create(Store) :-
    must_be(atom, Store),
    (   store_registered(Store)
    ->  true
    ;   forall(store_predicate(Name/Arity),
               dynamic(Store:Name/Arity)),
        assertz(Store:next_unit_id(1)),
        assertz(store_registered(Store))
    ).

%!  store_exists(?Store) is nondet.
%
%   Store has been made by store_create/1 and not dropped.

store_exists(Store) :-
    store_registered(Store).

%!  store_clear(+Store:atom) is det.
%
%   Removes every fact of Store; the store stays and is empty.
%
%   @error existence_error(foon_store, Store) if Store was never made.

store_clear(Store) :-
    must_be(atom, Store),
    (   store_registered(Store)
    ->  true
    ;   existence_error(foon_store, Store)
    ),
    forall(store_predicate(Name/Arity),
           ( functor(Head, Name, Arity),
             retractall(Store:Head)
           )),
    assertz(Store:next_unit_id(1)).

%!  store_drop(+Store:atom) is det.
%
%   Removes Store and its facts.  Dropping a store that does not exist
%   does nothing.

store_drop(Store) :-
    must_be(atom, Store),
    (   retract(store_registered(Store))
    ->  forall(store_predicate(Name/Arity),
               abolish(Store:Name/Arity))
    ;   true
    ).

%!  current_store(-Store) is det.
%
%   Store is the store the accessors read: the one given to the
%   innermost with_store/2, else the default store (made on first use).

current_store(Store) :-
    (   nb_current(foon_store, Store0),
        Store0 \== []
    ->  Store = Store0
    ;   default_store(Store),
        store_create(Store)
    ).

%!  with_store(+Store:atom, :Goal) is nondet.
%
%   Runs Goal with Store as the current store.  The choice is undone on
%   backtracking into with_store/2 and when the query ends; goals after
%   it in the same conjunction still see Store.
%
%   @error existence_error(foon_store, Store) if Store was never made.

with_store(Store, Goal) :-
    must_be(atom, Store),
    (   store_registered(Store)
    ->  true
    ;   existence_error(foon_store, Store)
    ),
    b_setval(foon_store, Store),
    call(Goal).
