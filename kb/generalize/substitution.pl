:- module(foon_substitution,
          [ substitute_node/4,           % +Needed, +Have, +Options, -Substitutions
            kitchen_substitute/5,        % +Needed, +Kitchen, +Options, -Have, -Substitutions
            substitution_options/2       % +Options0, -Options
          ]).
:- use_module(library(apply), [maplist/3, maplist/4, foldl/4]).
:- use_module(library(lists), [member/2, select/3, append/3]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2]).
:- use_module(similarity, [similarity/4, similarity_source/1]).
:- use_module(category, [object_category/2]).

/** <module> Substitution at query time

Instead of materialising an expanded FOON (expansion.pl), retrieval can
let a needed object be satisfied by a similar object the kitchen holds:
the recipe wants kale, the kitchen has lettuce, and lettuce is 0.86
similar to kale, so the robot uses lettuce.  Nothing is added to the
knowledge base; the answer records "used lettuce for kale (0.86)".

A kitchen node Have stands for a needed node Needed when

  - their labels are equal or substitutable,
  - they have the same state labels, and the related objects of those
    states are equal or substitutable (`in [bowl]` for `in [pot]`),
  - their ingredients match one to one, each pair equal or
    substitutable,
  - and at least one pair differs (an exact match is no substitution).

Two labels are substitutable when their similarity (similarity.pl, from
the source of the options) is at least the threshold, or, with option
`category(true)`, when they are in one category (category.pl).  Because
Have is in the kitchen with exactly those states, its states are
plausible for it: the state-validity check of expansion is given here.

Options: threshold(T) (default 0.9), source(Src) (default
similarity_source/1), category(Bool) (default false), similarity(Bool)
(default true: with false only categories substitute).
*/

%!  substitution_options(+Options0:list, -Options:list) is det.
%
%   Options0 checked and completed with the defaults.
%
%   @error domain_error(similarity_threshold, T) unless 0 =< T =< 1.

substitution_options(Options0, Options) :-
    must_be(list, Options0),
    option(threshold(T), Options0, 0.9),
    must_be(number, T),
    (   T >= 0, T =< 1 -> true ; domain_error(similarity_threshold, T) ),
    (   option(source(Src), Options0) -> must_be(atom, Src) ; similarity_source(Src) ),
    option(category(C), Options0, false),
    must_be(boolean, C),
    option(similarity(S), Options0, true),
    must_be(boolean, S),
    Options = [threshold(T), source(Src), category(C), similarity(S)].

%!  substitute_node(+Needed, +Have, +Options, -Substitutions:list) is semidet.
%
%   Have can stand for Needed (both node(Label, States, Ingredients)) by
%   Substitutions, a non-empty list of `sub(Original, Used, Why)` where
%   Why is the similarity score or category(Category).  Options must come
%   from substitution_options/2.

substitute_node(node(L0, Ss0, Is0), node(L1, Ss1, Is1), Options, Subs) :-
    once(( label_match_(L0, L1, Options, Subs0, Subs1),
           states_match_(Ss0, Ss1, Options, Subs1, Subs2),
           ingredients_match_(Is0, Is1, Options, Subs2, []) )),
    Subs0 \== [],
    sort(Subs0, Subs).

% label_match_(+Needed, +Have, +Options, -Subs0, ?Subs): difference list
label_match_(L, L, _, Subs, Subs) :- !.
label_match_(L0, L1, Options, [sub(L0, L1, Why)|Subs], Subs) :-
    substitutable_(L0, L1, Options, Why).

substitutable_(L0, L1, Options, S) :-
    option(similarity(true), Options),
    option(source(Src), Options),
    option(threshold(T), Options),
    similarity(Src, L0, L1, S),
    S >= T,
    !.
substitutable_(L0, L1, Options, category(C)) :-
    option(category(true), Options),
    object_category(L0, C),
    object_category(L1, C).

states_match_([], [], _, Subs, Subs).
states_match_([S0|Ss0], Ss1, Options, Subs0, Subs) :-
    select(S1, Ss1, Rest1),
    state_match_(S0, S1, Options, Subs0, Subs1),
    !,
    states_match_(Ss0, Rest1, Options, Subs1, Subs).

state_match_(S, S, _, Subs, Subs) :- !.
state_match_(S0, S1, Options, Subs0, Subs) :-
    compound(S0),
    compound(S1),
    compound_name_arguments(S0, N, [R0]),
    compound_name_arguments(S1, N, [R1]),
    label_match_(R0, R1, Options, Subs0, Subs).

ingredients_match_([], [], _, Subs, Subs).
ingredients_match_([I0|Is0], Is1, Options, Subs0, Subs) :-
    (   select(I0, Is1, Rest1)
    ->  ingredients_match_(Is0, Rest1, Options, Subs0, Subs)
    ;   select(I1, Is1, Rest1),
        \+ memberchk(I1, Is0),
        label_match_(I0, I1, Options, Subs0, Subs1),
        ingredients_match_(Is0, Rest1, Options, Subs1, Subs)
    ).

%!  kitchen_substitute(+Needed, +Kitchen:list, +Options, -Have, -Substitutions)
%!      is nondet.
%
%   Have, a node of Kitchen, stands for Needed by Substitutions (see
%   substitute_node/4).  The best substitutes come first: by the lowest
%   score among the substitutions (a category match counts as 0), then
%   in kitchen order.

kitchen_substitute(Needed, Kitchen, Options0, Have, Subs) :-
    substitution_options(Options0, Options),
    findall(Key-(H-S),
            ( member(H, Kitchen),
              substitute_node(Needed, H, Options, S),
              worst_(S, W),
              Key is -W ),
            Pairs),
    keysort(Pairs, Sorted),
    member(_-(Have-Subs), Sorted).

worst_(Subs, W) :-
    foldl([sub(_, _, Why), A0, A]>>( number(Why) -> A is min(A0, Why) ; A = 0 ), Subs, 1, W).
