:- module(foon_expansion,
          [ expand_store/2,             % +Target, +Options
            expansion_begin/3,          % +Target, +Options, -Units
            expansion_step/4,           % +Target, +From, +To, -New
            expansion_end/1,            % +Target
            expanded_unit/4,            % +Unit, +Options, -Term, -Substitutions
            label_substitute/4,         % +Label, +Options, -Substitute, -Score
            plausible_states/3,         % +Label, +StateLabels, +Options
            expansion_origin/3          % ?Unit, ?Origin, ?Substitutions
          ]).
:- use_module(library(apply), [maplist/3, maplist/2, include/3, exclude/3]).
:- use_module(library(lists), [member/2, append/3, subtract/3, nth0/3]).
:- use_module(library(ordsets), [ord_subset/2, ord_memberchk/2, ord_union/3]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, permission_error/3,
                               existence_error/2]).
:- use_module('../core/store').
:- use_module('../core/schema').
:- use_module(derived, [unit_term/2, map_unit_term/3, commit_terms/2, store_labels/1,
                        label_states/2, unit_term_key/2]).
:- use_module(similarity, [similar_label/5, similarity_source/1]).
:- use_module(category, [object_category/2]).

/** <module> FOON expansion (FOON-EXP)

Section 6.2 of the dissertation makes new functional units by copying a
unit with an object replaced by a similar one: knowing how to chop kale
and that lettuce is similar to kale (score at least the threshold), the
expanded FOON also knows how to chop lettuce (Fig. 6.1).

A substitute must be plausible in the states the unit gives it (section
6.6.2: honey and sugar are similar, but honey cannot be granulated).  The
states each label is observed with in the regular FOON are its plausible
states; a new unit is made only if every object that takes the substitute
has states all plausible for it.  A substitute never seen in the FOON
has no observed states: it is allowed (option `unseen(allow)`, the
default) or refused (`unseen(reject)`).

Options (for every predicate that takes Options):

  - threshold(T): the least similarity of a substitute (required, 0..1);
  - source(Src): the similarity source (default: similarity_source/1);
  - vocabulary(Labels): the labels that may substitute (default: the
    labels of the store and of the category file); a kitchen's labels are
    added this way so that they can stand in for known ones;
  - unseen(allow|reject): see above;
  - combine(Bool): with `true`, every combination of substitutes of the
    unit's labels makes a unit (the dissertation's full expansion, which
    blows up); by default one label is substituted per new unit.

Labels substitute everywhere in the unit: as object labels, ingredients
and related objects.  A substitute that the unit already mentions is not
used (it would merge two objects into one).  The expanded FOON holds the
regular units and the new ones, committed through merge.pl, so
duplicates merge; new units are recorded under the file `foon-exp`.
*/

:- dynamic exp_session_/3, exp_observed_/3, exp_origin_/4.

%!  expand_store(+Target:atom, +Options:list) is det.
%
%   Makes Target the FOON-EXP of the current store (Target is emptied
%   first).  The same as expansion_begin/3, one expansion_step/4 over all
%   units and expansion_end/1.

expand_store(Target, Options) :-
    expansion_begin(Target, Options, N),
    expansion_step(Target, 0, N, _),
    expansion_end(Target).

%!  expansion_begin(+Target, +Options, -Units:integer) is det.
%
%   Starts expanding the current store into Target: empties Target,
%   copies the regular units into it and notes the observed states of
%   every label.  Units is the number of regular units, to be expanded
%   by expansion_step/4 calls (so that a caller can show progress).
%
%   @error permission_error(expand, foon_store, Target) if Target is the
%          current store.
%   @error existence_error(option, threshold) without threshold(T).

expansion_begin(Target, Options0, N) :-
    must_be(atom, Target),
    must_be(list, Options0),
    current_store(Source),
    (   Source == Target -> permission_error(expand, foon_store, Target) ; true ),
    options_(Options0, Options),
    store_create(Target),
    store_clear(Target),
    retractall(exp_session_(Target, _, _)),
    retractall(exp_observed_(Target, _, _)),
    retractall(exp_origin_(Target, _, _, _)),
    forall(label_states(L, SLs), assertz(exp_observed_(Target, L, SLs))),
    findall(U, unit(U, _), Units),
    length(Units, N),
    findall(File-Term, ( member(U, Units),
                         once(unit_source(U, File)),
                         unit_term(U, Term) ), Regular),
    commit_terms(Target, Regular),
    forall(( member(_-T0, Regular), unit_term_key(T0, K0),
             \+ exp_origin_(Target, K0, _, _) ),
           assertz(exp_origin_(Target, K0, regular, []))),
    assertz(exp_session_(Target, Source, Options-Units)).

options_(Options0, Options) :-
    (   option(threshold(T), Options0)
    ->  must_be(number, T),
        (   T >= 0, T =< 1 -> true ; domain_error(similarity_threshold, T) )
    ;   existence_error(option, threshold)
    ),
    (   option(source(Src), Options0) -> must_be(atom, Src) ; similarity_source(Src) ),
    (   option(vocabulary(V0), Options0)
    ->  must_be(list(atom), V0),
        sort(V0, V1)
    ;   V1 = []
    ),
    store_labels(Ls),
    findall(L, object_category(L, _), Cs0),
    sort(Cs0, Cs),
    ord_union(Ls, Cs, V2),
    ord_union(V1, V2, V),
    option(unseen(Unseen), Options0, allow),
    must_be(oneof([allow, reject]), Unseen),
    option(combine(Combine), Options0, false),
    must_be(boolean, Combine),
    Options = [threshold(T), source(Src), vocabulary_set(V), unseen(Unseen),
               combine(Combine)].

%!  expansion_step(+Target, +From:integer, +To:integer, -New:integer) is det.
%
%   Expands the regular units From .. To-1 (counting from 0 in unit
%   order) into Target; New is the number of units Target did not hold.
%
%   @error existence_error(expansion, Target) if expansion_begin/3 was
%          not called for Target.

expansion_step(Target, From, To, New) :-
    must_be(integer, From),
    must_be(integer, To),
    (   exp_session_(Target, Source, Options-Units)
    ->  true
    ;   existence_error(expansion, Target)
    ),
    Options1 = [observed(Target)|Options],
    findall(U, ( between(From, To, I), I < To, nth0(I, Units, U) ), Slice),
    with_store(Source,
               findall(T-(U-Subs),
                       ( member(U, Slice),
                         expanded_unit_(U, Options1, T, Subs) ),
                       Made)),
    findall('foon-exp'-T, member(T-_, Made), FileTerms),
    with_store(Target, aggregate_all(count, unit(_, _), Before)),
    with_store(Source, commit_terms(Target, FileTerms)),
    with_store(Target, aggregate_all(count, unit(_, _), After)),
    New is After - Before,
    forall(member(T-(U-Subs), Made),
           ( unit_term_key(T, Key),
             (   exp_origin_(Target, Key, _, _)
             ->  true
             ;   assertz(exp_origin_(Target, Key, U, Subs))
             ) )).

%!  expansion_end(+Target) is det.
%
%   Ends the expansion of Target: forgets the session (the origins of
%   the new units stay, see expansion_origin/3).

expansion_end(Target) :-
    retractall(exp_session_(Target, _, _)),
    retractall(exp_observed_(Target, _, _)).

%!  expanded_unit(+Unit, +Options, -Term, -Substitutions) is nondet.
%
%   Term is a new unit made from Unit of the current store by the
%   substitutions Substitutions, a list of `sub(Label, Substitute,
%   Score)`; the view of FOON-EXP before merging.  Plausible states are
%   those of the current store.

expanded_unit(U, Options0, Term, Subs) :-
    must_be(integer, U),
    options_(Options0, Options),
    expanded_unit_(U, Options, Term, Subs).

expanded_unit_(U, Options, Term, Subs) :-
    unit_term(U, Term0),
    term_labels_(Term0, Labels),
    option(combine(Combine), Options),
    (   Combine == true
    ->  combination_(Labels, Labels, Options, Subs),
        Subs \== []
    ;   member(L, Labels),
        label_substitute_(L, Options, L2, S),
        \+ ord_memberchk(L2, Labels),
        Subs = [sub(L, L2, S)]
    ),
    map_unit_term(subst_(Subs), Term0, Term),
    plausible_term_(Term, Subs, Options).

combination_([], _, _, []).
combination_([L|Ls], Labels, Options, Subs) :-
    (   Subs = Subs1
    ;   label_substitute_(L, Options, L2, S),
        \+ ord_memberchk(L2, Labels),
        Subs = [sub(L, L2, S)|Subs1]
    ),
    combination_(Ls, Labels, Options, Subs1),
    distinct_substitutes_(Subs).

distinct_substitutes_(Subs) :-
    findall(L2, member(sub(_, L2, _), Subs), L2s),
    sort(L2s, Set),
    length(L2s, N),
    length(Set, N).

subst_(Subs, L0, L) :-
    (   memberchk(sub(L0, L1, _), Subs) -> L = L1 ; L = L0 ).

term_labels_(unit(_, Ins, Outs, _), Labels) :-
    append(Ins, Outs, Objs),
    findall(L, ( member(obj(L0, Ss, Is, _), Objs),
                 (   L = L0
                 ;   member(L, Is)
                 ;   member(St, Ss), compound(St), arg(1, St, L)
                 ) ), Ls),
    sort(Ls, Labels).

%!  label_substitute(+Label, +Options, -Substitute, -Score) is nondet.
%
%   Substitute, a label of the vocabulary other than Label, is at least
%   threshold-similar to Label.

label_substitute(L, Options0, L2, S) :-
    options_(Options0, Options),
    label_substitute_(L, Options, L2, S).

label_substitute_(L, Options, L2, S) :-
    option(threshold(T), Options),
    option(source(Src), Options),
    option(vocabulary_set(V), Options),
    similar_label(Src, L, T, L2, S),
    ord_memberchk(L2, V).

plausible_term_(unit(_, Ins, Outs, _), Subs, Options) :-
    forall(( member(sub(_, L2, _), Subs),
             ( member(obj(L2, Ss, _, _), Ins) ; member(obj(L2, Ss, _, _), Outs) ) ),
           ( findall(SL, ( member(St, Ss), state_label(St, SL) ), SLs0),
             sort(SLs0, SLs),
             plausible_states_(L2, SLs, Options) )).

%!  plausible_states(+Label, +StateLabels:list(atom), +Options) is semidet.
%
%   Every state label of StateLabels has been observed for Label in the
%   current store (or Label was never observed and Options allow unseen
%   labels).

plausible_states(L, SLs0, Options0) :-
    options_(Options0, Options),
    sort(SLs0, SLs),
    plausible_states_(L, SLs, Options).

plausible_states_(L, SLs, Options) :-
    (   option(observed(Target), Options)
    ->  (   exp_observed_(Target, L, Seen) -> Known = true ; Known = false )
    ;   (   label_states(L, Seen) -> Known = true ; Known = false )
    ),
    (   Known == true
    ->  ord_subset(SLs, Seen)
    ;   option(unseen(allow), Options)
    ).

%!  expansion_origin(?Unit, ?Origin, ?Substitutions) is nondet.
%
%   In the current store, made by expand_store/2, Unit is a new unit made
%   from unit Origin of the regular store by Substitutions (a list of
%   `sub(Label, Substitute, Score)`).

expansion_origin(U, Origin, Subs) :-
    current_store(Target),
    (   integer(U)
    ->  unit_term(U, T),
        unit_term_key(T, Key),
        exp_origin_(Target, Key, Origin, Subs),
        Subs \== []
    ;   exp_origin_(Target, Key, Origin, Subs),
        Subs \== [],
        unit(U, _),
        unit_term(U, T),
        unit_term_key(T, Key)
    ).
