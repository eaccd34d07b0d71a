:- module(foon_aliases,
          [ motion_alias/2,             % ?Alias, ?Motion
            alias_class/1,              % ?Alias
            alias_motions/2,            % +Alias, -Motions
            label_alias/2,              % ?Label, ?Alias
            motion_alias_classes/2,     % +Label, -Aliases
            same_alias_class/3          % +Label1, +Label2, -Alias
          ]).
:- use_module(library(lists), [member/2]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(solution_sequences), [distinct/2]).

/** <module> Motion aliases (Table 3.2)

Many motion labels overlap in function: scooping is the picking half of
a pick-and-place, pouring and sprinkling its placing half, and `put
inside`, `remove` or `take out` are pick-and-place again.  Table 3.2 of
the dissertation lists such alias classes ("super" classes of motion
verbs); kb/data/motion_aliases.pl holds them as motion_alias/2 facts.
This module queries them both ways: from an alias class to the motions
it covers and from a motion label to the classes that cover it.

A label of the table may carry a qualifier ('turn on (knob)', 'uncover
(lid)'); a bare label matches it, so `turn on` belongs to both `rotate`
(a knob) and `press` (a button), which is the ambiguity the table was
drawn up to show.  A label can be in several classes (`sprinkle` is in
`place` and `shake`).
*/

:- include('../data/motion_aliases.pl').

%!  motion_alias(?Alias, ?Motion) is nondet.
%
%   Motion, as written in Table 3.2, is one of the equivalent motion
%   types of alias class Alias; in table order.

%!  alias_class(?Alias) is nondet.
%
%   Alias is an alias class of Table 3.2, each once, in table order.

alias_class(Alias) :-
    distinct(Alias, motion_alias(Alias, _)).

%!  alias_motions(+Alias, -Motions:list(atom)) is det.
%
%   Motions are the motion types of class Alias, in table order.
%
%   @error existence_error(motion_alias, Alias) if Alias is no class.

alias_motions(Alias, Motions) :-
    must_be(atom, Alias),
    findall(M, motion_alias(Alias, M), Motions),
    (   Motions == []
    ->  existence_error(motion_alias, Alias)
    ;   true
    ).

%!  label_alias(?Label, ?Alias) is nondet.
%
%   Alias class Alias covers motion label Label: Label is one of its
%   motion types as written, or that type without its qualifier
%   (`turn on` for 'turn on (knob)').

label_alias(Label, Alias) :-
    (   nonvar(Label)
    ->  must_be(atom, Label),
        distinct(Alias, ( motion_alias(Alias, M), label_matches_(Label, M) ))
    ;   distinct(Label-Alias, ( motion_alias(Alias, M),
                                ( Label = M ; base_(M, Label), Label \== M ) ))
    ).

label_matches_(Label, Label) :- !.
label_matches_(Label, M) :- base_(M, Label).

base_(M, Base) :-
    sub_atom(M, B, _, _, ' ('),
    !,
    sub_atom(M, 0, B, _, Base).

%!  motion_alias_classes(+Label, -Aliases:list(atom)) is det.
%
%   Aliases are the alias classes that cover Label (label_alias/2), in
%   table order; [] for a label the table does not mention.

motion_alias_classes(Label, Aliases) :-
    must_be(atom, Label),
    findall(A, label_alias(Label, A), Aliases).

%!  same_alias_class(+Label1, +Label2, -Alias) is nondet.
%
%   Labels Label1 and Label2 are both covered by alias class Alias:
%   Table 3.2 regards them as the same kind of motion.

same_alias_class(L1, L2, Alias) :-
    label_alias(L1, Alias),
    label_alias(L2, Alias).
