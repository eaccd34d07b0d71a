:- module(foon_derived,
          [ unit_term/2,                % +Unit, -Term
            map_unit_term/3,            % :Map, +Term0, -Term
            commit_terms/2,             % +Target, +FileTerms
            store_labels/1,             % -Labels
            label_states/2,             % ?Label, -StateLabels
            unit_term_key/2             % +Term, -Key
          ]).
:- use_module(library(apply), [maplist/3, foldl/4]).
:- use_module(library(lists), [member/2]).
:- use_module(library(pairs), [pairs_keys_values/3, group_pairs_by_key/2]).
:- use_module(library(error), [must_be/2]).
:- use_module('../core/store').
:- use_module('../core/schema').
:- use_module('../core/merge', [commit_parsed/3]).

/** <module> Building derived FOONs in other stores

An expanded or a generalized FOON is a FOON of its own, made from the
units of another.  This module turns the units of the current store back
into the `foon(Units, Urls)` terms of reader.pl, so that a derived FOON
is committed with commit_parsed/3 of merge.pl, exactly as a file is:
Algorithm 1's deduplication and the level classes stay correct in the
derived store.

A unit term is `unit(Motion, Inputs, Outputs, Extras)` and an object
term `obj(Label, States, Ingredients, Extras)`, as read_foon/2 makes them.
*/

:- meta_predicate map_unit_term(2, +, -).

%!  unit_term_key(+Term, -Key:atom) is det.
%
%   Key identifies the unit term Term at level 3: its motion and its
%   input and output objects (label, states, ingredients), in any order
%   and whatever their flags, as a SHA-1 hash.  Two terms of one unit
%   written differently have the same key.

unit_term_key(unit(M, Ins, Outs, _), Key) :-
    maplist(obj_node_, Ins, InNodes0),
    maplist(obj_node_, Outs, OutNodes0),
    msort(InNodes0, InNodes),
    msort(OutNodes0, OutNodes),
    variant_sha1(k(M, InNodes, OutNodes), Key).

obj_node_(obj(L, Ss0, Is0, _), node(L, Ss, Is)) :-
    sort(Ss0, Ss),
    sort(Is0, Is).

%!  unit_term(+Unit:integer, -Term) is det.
%
%   Term is Unit of the current store as a reader.pl unit term, with its
%   time, weight, star, flags, goal marks and recipe categories.

unit_term(U, unit(Motion, Inputs, Outputs, X)) :-
    must_be(integer, U),
    unit(U, Motion),
    findall(E, unit_extra_(U, E), X),
    role_terms_(U, input, Inputs),
    role_terms_(U, output, Outputs).

unit_extra_(U, time(A, B)) :- unit_time(U, A, B).
unit_extra_(U, intervals(Ps)) :- unit_intervals(U, Ps).
unit_extra_(U, weight(P, R)) :- unit_weight(U, P, R).
unit_extra_(U, starred) :- unit_starred(U).

role_terms_(U, Role, Terms) :-
    findall(P-obj(L, Ss, Is, X),
            ( unit_object(U, Role, P, L, Ss, Is),
              findall(E, object_extra_(U, Role, P, E), X)
            ), Pairs0),
    keysort(Pairs0, Pairs),
    pairs_keys_values(Pairs, _, Terms).

object_extra_(U, R, P, flag(F)) :- object_flag(U, R, P, F).
object_extra_(U, R, P, goal) :- object_goal(U, R, P).
object_extra_(U, R, P, recipe(C)) :- object_recipe(U, R, P, C).

%!  map_unit_term(:Map, +Term0, -Term) is det.
%
%   Term is unit term Term0 with every object label, ingredient and
%   related object L replaced by L2 where call(Map, L, L2).  States and
%   ingredients are sorted and made sets again, so two ingredients that
%   map to one label become one.

map_unit_term(Map, unit(M, Ins0, Outs0, X), unit(M, Ins, Outs, X)) :-
    maplist(map_obj_(Map), Ins0, Ins),
    maplist(map_obj_(Map), Outs0, Outs).

map_obj_(Map, obj(L0, Ss0, Is0, X), obj(L, Ss, Is, X)) :-
    call(Map, L0, L),
    maplist(map_state_(Map), Ss0, Ss1),
    sort(Ss1, Ss),
    maplist(Map, Is0, Is1),
    sort(Is1, Is).

map_state_(Map, St0, St) :-
    (   compound(St0)
    ->  compound_name_arguments(St0, N, [R0]),
        call(Map, R0, R),
        compound_name_arguments(St, N, [R])
    ;   St = St0
    ).

%!  commit_terms(+Target:atom, +FileTerms:list) is det.
%
%   Commits into store Target (made if needed) the unit terms of
%   FileTerms, a list of `File-Term` pairs, file by file in the order
%   the files first appear, with the source URLs the current store knows
%   for each file.  Duplicate units are merged as load_foon/1 merges them.

commit_terms(Target, FileTerms) :-
    must_be(atom, Target),
    must_be(list, FileTerms),
    store_create(Target),
    files_in_order_(FileTerms, Files),
    findall(F-Urls, ( member(F, Files), findall(Url, source_url(F, Url), Urls) ), FileUrls),
    group_ordered_(Files, FileTerms, Groups),
    forall(member(F-Terms, Groups),
           ( memberchk(F-Urls, FileUrls),
             with_store(Target, commit_parsed(F, foon(Terms, Urls), _))
           )).

files_in_order_(FileTerms, Files) :-
    foldl([F-_, S0, S]>>( memberchk(F, S0) -> S = S0 ; S = [F|S0] ), FileTerms, [], Rev),
    reverse_(Rev, [], Files).

reverse_([], A, A).
reverse_([H|T], A, R) :- reverse_(T, [H|A], R).

group_ordered_(Files, FileTerms, Groups) :-
    msort_stable_(FileTerms, Sorted),
    group_pairs_by_key(Sorted, Grouped),
    findall(F-Ts, ( member(F, Files), memberchk(F-Ts, Grouped) ), Groups).

% keep the order of the terms of one file (keysort is stable)
msort_stable_(Pairs, Sorted) :- keysort(Pairs, Sorted).

%!  store_labels(-Labels:list(atom)) is det.
%
%   Labels is the sorted set of every label the current store mentions:
%   object labels, ingredients and related objects of states.

store_labels(Labels) :-
    findall(L, mentioned_label_(L), Ls),
    sort(Ls, Labels).

mentioned_label_(L) :- unit_object(_, _, _, L, _, _).
mentioned_label_(L) :- unit_object(_, _, _, _, _, Is), member(L, Is).
mentioned_label_(L) :-
    unit_object(_, _, _, _, Ss, _),
    member(S, Ss),
    state_relative(S, L).

%!  label_states(?Label, -StateLabels:list(atom)) is nondet.
%
%   StateLabels is the sorted set of state labels (`whole`, `in`, ...)
%   that objects labelled Label have anywhere in the current store; one
%   solution per object label the store holds.

label_states(Label, States) :-
    (   atom(Label)
    ->  Labels = [Label]
    ;   findall(L, unit_object(_, _, _, L, _, _), Ls), sort(Ls, Labels)
    ),
    member(Label, Labels),
    findall(SL, ( unit_object(_, _, _, Label, Ss, _),
                  member(S, Ss),
                  state_label(S, SL) ), SLs),
    SLs \== [],
    sort(SLs, States).
