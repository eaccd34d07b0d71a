:- module(foon_similarity,
          [ similarity/3,               % +Label1, +Label2, -Score
            similarity/4,               % +Source, +Label1, +Label2, -Score
            similar_label/4,            % +Label, +Threshold, -Other, -Score
            similar_label/5,            % +Source, +Label, +Threshold, -Other, -Score
            similarity_source/1,        % -Source
            set_similarity_source/1,    % +Source
            add_similarity/4,           % +Source, +Label1, +Label2, +Score
            add_similarities/2,         % +Source, +Triples
            clear_similarities/1,       % +Source
            add_override/3,             % +Label1, +Label2, +Score
            clear_overrides/0,
            similarity_override/3,      % ?Label1, ?Label2, ?Score
            similarity_count/2          % ?Source, -Count
          ]).
:- use_module(library(apply), [maplist/2]).
:- use_module(library(error), [must_be/2, domain_error/2, type_error/2]).
:- use_module(library(lists), [member/2]).

/** <module> Object similarity as cached facts

The similarity of two object labels (section 6.1 of the dissertation) is
a score between 0 and 1.  The scores come from a *source* computed
outside Prolog (WordNet's Wu-Palmer measure, GloVe word vectors; see
foonlogic/similarity/) and are cached here as facts, so that expansion
and query-time substitution never call Python in their inner loop.  A
user's overrides win over every source: they give scores for the labels
no source knows ('corn starch', 'protein powder').

The rules, for any source:

  - a label is 1 with itself;
  - an override for the pair, in either order, wins;
  - else the cached score of the source for the pair, in either order;
  - else 0: an unknown label, or a pair the source never scored.

The source named `overrides` has no cached scores: only the overrides
(and 1 for a label with itself).  Scores are kept in both orders, so
similar_label/5 finds the neighbours of a label through the index.
*/

:- dynamic sim_fact_/4, override_/3, current_source_/1.

current_source_(wordnet).

%!  similarity(+Label1:atom, +Label2:atom, -Score:float) is det.
%!  similarity(+Source:atom, +Label1:atom, +Label2:atom, -Score:float) is det.
%
%   Score is the similarity of Label1 and Label2 from Source (the current
%   source for similarity/3), following the rules of this module: 1 for
%   a label with itself, an override wins, 0 for what Source never
%   scored.  Symmetric.
%
%   @error type_error(atom, X) if a label or the source is not an atom.

similarity(X, Y, S) :-
    similarity_source(Src),
    similarity(Src, X, Y, S).

similarity(Src, X, Y, S) :-
    must_be(atom, Src),
    must_be(atom, X),
    must_be(atom, Y),
    (   X == Y
    ->  S = 1.0
    ;   override_(X, Y, S0)
    ->  S = S0
    ;   sim_fact_(Src, X, Y, S0)
    ->  S = S0
    ;   S = 0.0
    ).

%!  similar_label(+Label, +Threshold, -Other, -Score) is nondet.
%!  similar_label(+Source, +Label, +Threshold, -Other, -Score) is nondet.
%
%   Other is a label other than Label whose similarity/4 with Label is
%   at least Threshold (from Source, the current source for the first
%   form).  Only labels with a cached score or an override are found, so
%   a Threshold of 0 does not enumerate the world.  Each Other once.
%
%   @error domain_error(similarity_threshold, T) unless 0 =< T =< 1.

similar_label(X, T, Y, S) :-
    similarity_source(Src),
    similar_label(Src, X, T, Y, S).

similar_label(Src, X, T, Y, S) :-
    must_be(atom, Src),
    must_be(atom, X),
    threshold_(T),
    (   override_(X, Y, S)
    ;   sim_fact_(Src, X, Y, S),
        \+ override_(X, Y, _)
    ),
    Y \== X,
    S >= T.

threshold_(T) :-
    must_be(number, T),
    (   T >= 0, T =< 1 -> true ; domain_error(similarity_threshold, T) ).

%!  similarity_source(-Source:atom) is det.
%!  set_similarity_source(+Source:atom) is det.
%
%   The source similarity/3 and similar_label/4 use; `wordnet` at first.

similarity_source(S) :- current_source_(S), !.

set_similarity_source(S) :-
    must_be(atom, S),
    retractall(current_source_(_)),
    assertz(current_source_(S)).

%!  add_similarity(+Source, +Label1, +Label2, +Score) is det.
%
%   Caches Score for the pair under Source (in both orders), replacing
%   an older score.  A pair of equal labels is ignored (it is always 1).
%
%   @error domain_error(similarity_score, Score) unless 0 =< Score =< 1.

add_similarity(Src, X, Y, S0) :-
    must_be(atom, Src),
    must_be(atom, X),
    must_be(atom, Y),
    score_(S0, S),
    (   X == Y
    ->  true
    ;   sim_fact_(Src, X, Y, Old)
    ->  (   Old =:= S
        ->  true
        ;   retractall(sim_fact_(Src, X, Y, _)),
            retractall(sim_fact_(Src, Y, X, _)),
            assertz(sim_fact_(Src, X, Y, S)),
            assertz(sim_fact_(Src, Y, X, S))
        )
    ;   assertz(sim_fact_(Src, X, Y, S)),   % new pair: nothing to retract
        assertz(sim_fact_(Src, Y, X, S))
    ).

score_(S0, S) :-
    must_be(number, S0),
    (   S0 >= 0, S0 =< 1 -> S is float(S0) ; domain_error(similarity_score, S0) ).

%!  add_similarities(+Source, +Triples:list) is det.
%
%   Caches every `[Label1, Label2, Score]` (or `s(Label1, Label2, Score)`)
%   of Triples under Source, as add_similarity/4 does, in one transaction.

add_similarities(Src, Triples) :-
    must_be(list, Triples),
    transaction(maplist(add_triple_(Src), Triples)).

add_triple_(Src, [X, Y, S]) :- !, add_similarity(Src, X, Y, S).
add_triple_(Src, s(X, Y, S)) :- !, add_similarity(Src, X, Y, S).
add_triple_(_, T) :- type_error(similarity_triple, T).

%!  clear_similarities(+Source) is det.
%
%   Forgets the cached scores of Source (all sources if unbound).

clear_similarities(Src) :-
    retractall(sim_fact_(Src, _, _, _)).

%!  add_override(+Label1, +Label2, +Score) is det.
%!  clear_overrides is det.
%!  similarity_override(?Label1, ?Label2, ?Score) is nondet.
%
%   A user's score for a pair; it wins over every source.  Stored in both
%   orders; similarity_override/3 gives each pair in both orders.

add_override(X, Y, S0) :-
    must_be(atom, X),
    must_be(atom, Y),
    score_(S0, S),
    (   X == Y
    ->  true
    ;   retractall(override_(X, Y, _)),
        retractall(override_(Y, X, _)),
        assertz(override_(X, Y, S)),
        assertz(override_(Y, X, S))
    ).

clear_overrides :-
    retractall(override_(_, _, _)).

similarity_override(X, Y, S) :- override_(X, Y, S).

%!  similarity_count(?Source, -Count:integer) is det.
%
%   Count is the number of pairs cached for Source.

similarity_count(Src, N) :-
    aggregate_all(count, sim_fact_(Src, _, _, _), N2),
    N is N2 // 2.
