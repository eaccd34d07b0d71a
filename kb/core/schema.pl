:- module(foon_schema,
          [ unit/2,                     % ?Unit, ?Motion
            unit_object/6,              % ?Unit, ?Role, ?Pos, ?Label, ?States, ?Ingredients
            unit_node/4,                % ?Unit, ?Role, ?Pos, ?Node
            unit_inputs/2,              % +Unit, -Nodes
            unit_outputs/2,             % +Unit, -Nodes
            object_flag/4,              % ?Unit, ?Role, ?Pos, ?Flag
            object_goal/3,              % ?Unit, ?Role, ?Pos
            object_recipe/4,            % ?Unit, ?Role, ?Pos, ?Category
            unit_time/3,                % ?Unit, ?Start, ?End
            unit_intervals/2,           % ?Unit, ?Pairs
            load_warning/3,             % ?File, ?Line, ?Reason
            unit_weight/3,              % ?Unit, ?Performer, ?Rate
            unit_starred/1,             % ?Unit
            unit_source/2,              % ?Unit, ?File
            unit_sources/2,             % ?Unit, -Files
            source_url/2,               % ?File, ?Url
            source_file/2,              % ?File, ?Units
            label_id/3,                 % ?Kind, ?Label, ?Id
            node_key/3,                 % +Level, +Node, -Key
            foon_level/1,               % ?Level
            state_label/2,              % +State, -Label
            state_relative/2            % +State, -Related
          ]).
:- use_module(store).

/** <module> The FOON model: units, object nodes and their keys

Accessors over the current store (see store.pl).  A functional unit has an
integer id, one motion label, input and output objects and optional
extras.  An object node is

    node(Label, States, Ingredients)

with States a sorted list of atoms (`whole`) and one-argument terms for a
state with a related object (`in(colander)`, i.e. the annotation
`S in [colander]`), and Ingredients a sorted list of atoms (what a
`{...}` state holds).  Equal nodes are `==`.

The three levels of hierarchy (section 2.4 of the dissertation) identify
an object by node_key/3:

  - level 1: the label only;
  - level 2: label and states (a bowl with eggs and a bowl with eggs and
    milk are one node: "a bowl with ingredients inside");
  - level 3: label, states and ingredients.

A unit is the same unit at a level when its motion label and the
multisets of the level keys of its inputs and of its outputs are equal
(Algorithm 1's three conditions).  Active flags and times take no part.
*/

%!  foon_level(?Level) is nondet.
%
%   Level is a hierarchy level: 1, 2 or 3.

foon_level(1).
foon_level(2).
foon_level(3).

%!  unit(?Unit:integer, ?Motion:atom) is nondet.
%
%   Unit is a functional unit of the current store, with motion Motion.

unit(U, M) :- current_store(S), S:unit(U, M).

%!  unit_object(?Unit, ?Role, ?Pos, ?Label, ?States, ?Ingredients) is nondet.
%
%   The Pos-th object (counting from 1) of Role (`input` or `output`) of
%   Unit has Label, sorted States and sorted Ingredients.

unit_object(U, R, P, L, Ss, Is) :- current_store(S), S:unit_object(U, R, P, L, Ss, Is).

%!  unit_node(?Unit, ?Role, ?Pos, ?Node) is nondet.
%
%   As unit_object/6 with the object as node(Label, States, Ingredients).

unit_node(U, R, P, node(L, Ss, Is)) :- unit_object(U, R, P, L, Ss, Is).

%!  unit_inputs(+Unit, -Nodes:list) is det.
%!  unit_outputs(+Unit, -Nodes:list) is det.
%
%   Nodes are the input (output) objects of Unit in annotated order.

unit_inputs(U, Nodes) :- role_nodes_(U, input, Nodes).
unit_outputs(U, Nodes) :- role_nodes_(U, output, Nodes).

role_nodes_(U, Role, Nodes) :-
    findall(P-node(L, Ss, Is), unit_object(U, Role, P, L, Ss, Is), Pairs),
    keysort(Pairs, Sorted),
    pairs_values_(Sorted, Nodes).

pairs_values_([], []).
pairs_values_([_-V|T], [V|Vs]) :- pairs_values_(T, Vs).

%!  object_flag(?Unit, ?Role, ?Pos, ?Flag) is nondet.
%
%   The object's active (1) or passive (0) flag, where annotated.

object_flag(U, R, P, F) :- current_store(S), S:object_flag(U, R, P, F).

%!  object_goal(?Unit, ?Role, ?Pos) is nondet.
%
%   The object line was marked with `!`, the intended goal.

object_goal(U, R, P) :- current_store(S), S:object_goal(U, R, P).

%!  object_recipe(?Unit, ?Role, ?Pos, ?Category) is nondet.
%
%   The object line carried the recipe-category number Category.

object_recipe(U, R, P, C) :- current_store(S), S:object_recipe(U, R, P, C).

%!  unit_time(?Unit, ?Start, ?End) is nondet.
%
%   Start and End are the annotated time stamps (atoms such as '0:29' or
%   'Assumed').

unit_time(U, A, B) :- current_store(S), S:unit_time(U, A, B).

%!  unit_intervals(?Unit, ?Pairs:list) is nondet.
%
%   The unit's time was annotated as several intervals
%   (`<0:26-0:31,0:33-0:35>`): Pairs lists them as Start-End atoms;
%   unit_time/3 gives the start of the first and the end of the last.

unit_intervals(U, Ps) :- current_store(S), S:unit_intervals(U, Ps).

%!  load_warning(?File, ?Line, ?Reason) is nondet.
%
%   Loading File warned about Reason at Line (0: the file as a whole):
%   a degenerate unit skipped, a file that looks cut off, a folder entry
%   that is not a regular file.  foon_reason_message/2 says it in words.
%   A file's warnings go when it is reloaded.

load_warning(F, L, R) :- current_store(S), S:load_warning(F, L, R).

%!  unit_weight(?Unit, ?Performer, ?Rate:float) is nondet.
%
%   The unit's motion line gave Performer and success Rate (0..1).

unit_weight(U, P, R) :- current_store(S), S:unit_weight(U, P, R).

%!  unit_starred(?Unit) is nondet.
%
%   The annotator marked Unit's motion with a trailing `*`.

unit_starred(U) :- current_store(S), S:unit_starred(U).

%!  unit_source(?Unit, ?File) is nondet.
%
%   Unit was read from File (one fact per file that holds it).

unit_source(U, F) :- current_store(S), S:unit_source(U, F).

%!  unit_sources(+Unit, -Files:list(atom)) is det.
%!  unit_sources(-Unit, -Files:list(atom)) is nondet.
%
%   Files lists every file Unit was read from, in load order.  With Unit
%   unbound, enumerates the units, each with its files.

unit_sources(U, Files) :-
    (   var(U)
    ->  unit(U, _)
    ;   true
    ),
    findall(F, unit_source(U, F), Files).

%!  source_url(?File, ?Url) is nondet.
%
%   File named Url in a `# Source:` line.

source_url(F, Url) :- current_store(S), S:source_url(F, Url).

%!  source_file(?File, ?Units:integer) is nondet.
%
%   File was loaded and held Units units (duplicates included).

source_file(F, N) :- current_store(S), S:source_file(F, N).

%!  label_id(?Kind, ?Label, ?Id:integer) is nondet.
%
%   Kind is `object`, `state` or `motion`; Id is the stable id the writer
%   gives Label.

label_id(K, L, I) :- current_store(S), S:label_id(K, L, I).

%!  node_key(+Level:integer, +Node, -Key) is det.
%
%   Key identifies Node at Level: `Label` at level 1, `Label-States` at
%   level 2, Node itself at level 3.
%
%   @error domain_error(foon_level, Level) for a level other than 1-3.

node_key(1, node(L, _, _), Key) => Key = L.
node_key(2, node(L, Ss, _), Key) => Key = L-Ss.
node_key(3, Node, Key) => Key = Node.
node_key(Level, _, _) => domain_error(foon_level, Level).

%!  state_label(+State, -Label:atom) is det.
%!  state_relative(+State, -Related:atom) is semidet.
%
%   A state is an atom, or Label(Related) for a state with a related
%   object; state_relative/2 fails for a plain state.

state_label(State, Label) :-
    (   atom(State) -> Label = State ; compound_name_arity(State, Label, 1) ).

state_relative(State, Rel) :-
    compound(State),
    compound_name_arguments(State, _, [Rel]).
