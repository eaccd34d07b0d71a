:- module(foon_levels,
          [ level_unit/2,               % ?Level, ?Unit
            unit_class/3,               % ?Level, ?Unit, ?Rep
            level_object/2,             % +Level, -Object
            level_object_count/2,       % +Level, -Count
            foon_stats/2                % +Level, -Stats
          ]).
:- use_module(library(solution_sequences), [distinct/2]).
:- use_module(library(error), [must_be/2, domain_error/2]).
:- use_module(store).
:- use_module(schema, [unit_object/6, foon_level/1]).

/** <module> The universal FOON seen at each level of hierarchy

Level 3 holds every distinct unit; at levels 2 and 1 units that differ
only in ingredients (or in states and ingredients) collapse into one
class, represented by the first unit loaded of the class.  Motion nodes
are never merged: a level has as many motion nodes as units.  These are
the columns of Table 3.1 of the dissertation.
*/

%!  unit_class(?Level, ?Unit, ?Rep) is nondet.
%
%   At Level, Unit is the same unit as Rep, the first loaded of its class.

unit_class(L, U, Rep) :- current_store(S), S:unit_class(L, U, Rep).

%!  level_unit(?Level, ?Unit) is nondet.
%
%   Unit represents one distinct functional unit at Level.

level_unit(L, U) :- foon_level(L), current_store(S), S:unit_class(L, U, U).

%!  level_object(+Level, -Object) is nondet.
%
%   Object is a distinct object node at Level, as obj(Label) at level 1,
%   obj(Label, States) at level 2 and obj(Label, States, Ingredients) at
%   level 3.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

level_object(Level, Object) :-
    level_(Level),
    distinct(Object,
             ( unit_object(_, _, _, L, Ss, Is),
               object_(Level, L, Ss, Is, Object) )).

object_(1, L, _, _, obj(L)).
object_(2, L, Ss, _, obj(L, Ss)).
object_(3, L, Ss, Is, obj(L, Ss, Is)).

level_(Level) :-
    must_be(integer, Level),
    (   foon_level(Level) -> true ; domain_error(foon_level, Level) ).

%!  level_object_count(+Level, -Count:integer) is det.
%
%   Count is the number of distinct object nodes at Level; cached in the
%   store until the next load.

level_object_count(Level, Count) :-
    level_(Level),
    current_store(S),
    (   S:level_cache(objects(Level), Count0)
    ->  Count = Count0
    ;   findall(O, ( unit_object(_, _, _, L, Ss, Is),
                     object_(Level, L, Ss, Is, O) ), Os),
        sort(Os, Set),                  % faster than distinct/2 on 100k units
        length(Set, Count),
        assertz(S:level_cache(objects(Level), Count))
    ).

%!  foon_stats(+Level, -Stats:dict) is det.
%
%   Stats is `_{level, object_nodes, motion_nodes, total_nodes, units}`
%   for the current store at Level.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

foon_stats(Level, Stats) :-
    level_object_count(Level, Objects),
    current_store(S),
    aggregate_all(count, S:unit_class(Level, U, U), Units),
    Total is Objects + Units,
    Stats = _{level: Level, object_nodes: Objects, motion_nodes: Units,
              total_nodes: Total, units: Units}.
