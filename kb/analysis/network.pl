:- module(foon_network,
          [ level_node/3,               % +Level, +Node, -LevelNode
            projection_edge/3,          % +Level, ?From, ?To
            projection/3,               % +Level, -Nodes, -Edges
            motion_counts/3,            % +Level, -Counts, -Total
            object_counts/3,            % +Level, -Rows, -Units
            state_counts/3              % +Level, -Counts, -Occurrences
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(lists), [member/2]).
:- use_module(library(pairs), [pairs_keys_values/3, pairs_values/2]).
:- use_module(library(error), [must_be/2, domain_error/2]).
:- use_module(library(solution_sequences), [distinct/2]).
:- use_module('../core/schema', [unit/2, unit_node/4, foon_level/1, state_label/2]).
:- use_module('../core/levels', [level_unit/2]).

/** <module> The data of network analysis: one-mode projection and frequencies

Chapter 3 of the dissertation analyses a universal FOON as a network.
For object centrality (section 3.2, Fig. 3.1) the bipartite network of
objects and motions becomes a *one-mode projection*: the motion nodes go
and every input object of a functional unit points straight at every
output object of the same unit.  This module gives that projection at
each hierarchy level (objects identified as node_key/3 says), and the
counts of section 3.3: how often each motion, object and state occurs.
The numbers (centralities, shares, plots) are computed in Python, in
foonlogic/analysis/.

Only the units that are distinct at the level count (level_unit/2), so a
level-1 count is a count of level-1 motion nodes, as in Table 3.1.  The
projection is a simple directed graph: an edge is there once however
many units give it, and an object that is both input and output of a
unit (a bowl that holds more afterwards, at level 1) gives no edge to
itself.
*/

%!  level_node(+Level, +Node, -LevelNode) is det.
%
%   LevelNode is Node with what Level ignores emptied: node(Label, [],
%   []) at level 1, node(Label, States, []) at level 2, Node at level 3.
%   Two nodes are one object at Level iff their LevelNodes are ==.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

level_node(1, node(L, _, _), N) => N = node(L, [], []).
level_node(2, node(L, Ss, _), N) => N = node(L, Ss, []).
level_node(3, Node, N) => N = Node.
level_node(Level, _, _) => domain_error(foon_level, Level).

level_(Level) :-
    must_be(integer, Level),
    (   foon_level(Level) -> true ; domain_error(foon_level, Level) ).

%!  projection_edge(+Level, ?From, ?To) is nondet.
%
%   The one-mode projection at Level has an edge From -> To: some unit
%   distinct at Level has From among its inputs and To among its
%   outputs, and From \== To.  Each edge is given once.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

projection_edge(Level, From, To) :-
    level_(Level),
    distinct(From-To, unit_edge_(Level, From, To)).

%!  projection(+Level, -Nodes:list, -Edges:list) is det.
%
%   Nodes are the objects of the units distinct at Level (as level
%   nodes, level_node/3) in standard order, isolated ones included;
%   Edges are the projection's edges as From-To pairs, sorted.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

projection(Level, Nodes, Edges) :-
    level_(Level),
    findall(N, ( level_unit(Level, U),
                 unit_node(U, _, _, N0),
                 level_node(Level, N0, N) ), Nodes0),
    sort(Nodes0, Nodes),
    findall(F-T, unit_edge_(Level, F, T), Edges0),   % findall + sort beats distinct/2
    sort(Edges0, Edges).

unit_edge_(Level, From, To) :-
    level_unit(Level, U),
    unit_node(U, input, _, In),
    level_node(Level, In, From),
    unit_node(U, output, _, Out),
    level_node(Level, Out, To),
    From \== To.

%!  motion_counts(+Level, -Counts:list(pair), -Total:integer) is det.
%
%   Counts lists Motion-Count for every motion label of the units
%   distinct at Level, most frequent first (ties by label); Total is the
%   number of motion nodes at Level, the sum of the counts.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

motion_counts(Level, Counts, Total) :-
    level_(Level),
    findall(M, ( level_unit(Level, U), unit(U, M) ), Ms),
    length(Ms, Total),
    tally_(Ms, Counts).

% tally_(+Items, -Counts): Item-Count pairs, most frequent first, ties sorted
tally_(Items, Counts) :-
    msort(Items, Sorted),
    clumped(Sorted, Pairs),                     % Item-Count, items ascending
    findall(K-P, ( member(P, Pairs), P = _-N, K is -N ), Keyed),
    keysort(Keyed, ByCount),                    % stable: ties keep item order
    pairs_values(ByCount, Counts).

%!  object_counts(+Level, -Rows:list, -Units:integer) is det.
%
%   Rows lists counts(Node, InUnits, AsInput, AsOutput) for every object
%   (level node) of the units distinct at Level: the number of those
%   units that use it at all, as an input and as an output; most used
%   first (ties in standard order of the nodes).  Units is the number of
%   units distinct at Level.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

object_counts(Level, Rows, Units) :-
    level_(Level),
    aggregate_all(count, level_unit(Level, _), Units),
    findall(N-(U-Role),
            distinct(N-(U-Role),
                     ( level_unit(Level, U),
                       unit_node(U, Role, _, N0),
                       level_node(Level, N0, N) )),
            Uses0),
    msort(Uses0, Uses),
    group_uses_(Uses, Rows0),
    findall(K-counts(N, T, I, O), ( member(counts(N, T, I, O), Rows0), K is -T ), Keyed),
    keysort(Keyed, Sorted),                     % stable: nodes stay in order
    pairs_keys_values(Sorted, _, Rows).

group_uses_([], []).
group_uses_(Uses, [counts(N, T, I, O)|Rows]) :-
    Uses = [N-_|_],
    take_node_(Uses, N, Mine, Rest),
    findall(U, member(U-_, Mine), Us0),
    sort(Us0, Us),
    length(Us, T),
    aggregate_all(count, member(_-input, Mine), I),
    aggregate_all(count, member(_-output, Mine), O),
    group_uses_(Rest, Rows).

take_node_([N0-X|T], N, [X|Xs], Rest) :- N0 == N, !, take_node_(T, N, Xs, Rest).
take_node_(Rest, _, [], Rest).

%!  state_counts(+Level, -Counts:list(pair), -Occurrences:integer) is det.
%
%   Counts lists StateLabel-Count: in how many object occurrences (an
%   object of a unit distinct at Level, as input or output) a state with
%   that label is found, most frequent first (ties by label).  A state
%   with a related object counts under its label (`in [bowl]` as `in`).
%   Occurrences is the number of object occurrences.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

state_counts(Level, Counts, Occurrences) :-
    level_(Level),
    findall(Ss, ( level_unit(Level, U), unit_node(U, _, _, node(_, Ss, _)) ), Occ),
    length(Occ, Occurrences),
    findall(L, ( member(Ss, Occ),
                 maplist(state_label, Ss, Ls0),
                 sort(Ls0, Ls),
                 member(L, Ls) ), Labels),
    tally_(Labels, Counts).
