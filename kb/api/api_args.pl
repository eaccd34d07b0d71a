:- module(foon_api_args,
          [ arg_atom/2,                 % +Text, -Atom
            arg_atoms/2,                % +Texts, -Atoms
            arg_version/2,              % +Version0, -Version
            arg_option/3,               % +Args, +Key, -Value
            arg_item/2                  % +Dict, -Item
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(error), [must_be/2, domain_error/2]).
:- use_module('../core/writer', [node_dict/2]).

/** <module> Arguments of the py_api endpoints: JSON values to Prolog terms

Python calls the knowledge base with a dict decoded from JSON (py_api.pl):
labels, motions and names arrive as strings, versions as numbers, and an
option the caller left out as `null` or not at all.  The `*_api.pl` files
convert their arguments with these predicates, so every endpoint reads
its arguments the same way.
*/

%!  arg_atom(+Text, -Atom) is det.
%
%   Atom is Text (a string or an atom, as JSON gives it) as an atom.
%
%   @error type_error(text, Text) if Text is neither.

arg_atom(Text, Atom) :-
    must_be(text, Text),
    atom_string(Atom, Text).

%!  arg_atoms(+Texts:list, -Atoms:list(atom)) is det.
%
%   arg_atom/2 of every element.

arg_atoms(Texts, Atoms) :-
    must_be(list, Texts),
    maplist(arg_atom, Texts, Atoms).

%!  arg_version(+Version0, -Version) is det.
%
%   Version is the motion-code version `v1` or `v2` of Version0, which
%   is 1, 2, "v1", "v2" or already an atom.
%
%   @error domain_error(motion_version, Version0) for anything else.

arg_version(V0, V) :-
    (   integer(V0)
    ->  format(atom(V1), "v~d", [V0])
    ;   text_to_atom_(V0, V1)
    ),
    (   memberchk(V1, [v1, v2]) -> V = V1 ; domain_error(motion_version, V0) ).

text_to_atom_(T, A) :- ( atom(T) ; string(T) ), !, atom_string(A, T).
text_to_atom_(T, _) :- domain_error(motion_version, T).

%!  arg_option(+Args:dict, +Key, -Value) is semidet.
%
%   Value is Args.Key when the caller gave it: fails when Key is missing
%   or `null`, so an option the caller left out keeps its default.

arg_option(Args, Key, Value) :-
    get_dict(Key, Args, Value),
    Value \== null.

%!  arg_item(+Dict:dict, -Item) is det.
%
%   Item is the goal or kitchen item of the JSON object Dict: a
%   course(Label, States, Ingredients, Container) item if Dict has a
%   `container` key (null: `none`), else the node of node_dict/2.

arg_item(D, course(L, Ss, Is, C)) :-
    is_dict(D),
    get_dict(container, D, C0), !,
    atom_string(L, D.label),
    (   get_dict(states, D, Ss0) -> true ; Ss0 = [] ),
    (   get_dict(ingredients, D, Is0) -> true ; Is0 = [] ),
    maplist([S, A]>>atom_string(A, S), Ss0, Ss),
    maplist([S, A]>>atom_string(A, S), Is0, Is),
    (   C0 == null -> C = none ; atom_string(C, C0) ).
arg_item(D, Node) :-
    node_dict(Node, D).
