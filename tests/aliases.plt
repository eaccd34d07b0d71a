/*  Tests of kb/analysis/aliases.pl: the motion alias classes of Table 3.2.
    Run: swipl -g run_tests -t halt tests/aliases.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).

:- begin_tests(alias_class).

test(classes_in_table_order,
     As == [pick, place, 'pick-and-place', shake, insert, mix, cook, cut, rotate, press, deform]) :-
    findall(A, alias_class(A), As).
test(mix, Ms == [beat, mix, stir, whisk]) :-
    alias_motions(mix, Ms).
test(insert_rows_merged, Ms == [poke, insert, pierce, 'pick-and-place']) :-
    alias_motions(insert, Ms).
test(throw_in_and_away, [true, true]) :-
    ( motion_alias(place, 'throw in') -> true ; fail ),
    ( motion_alias(place, 'throw away') -> true ; fail ).
test(unknown_class, error(existence_error(motion_alias, stirring))) :-
    alias_motions(stirring, _).
test(not_an_atom, error(type_error(atom, 7))) :-
    alias_motions(7, _).
test(every_class_has_motions) :-
    forall(alias_class(A), ( alias_motions(A, Ms), Ms \== [] )).

:- end_tests(alias_class).

:- begin_tests(label_alias).

test(sprinkle_places_and_shakes, As == [place, shake]) :-
    motion_alias_classes(sprinkle, As).
test(bare_label_matches_qualified, As == [rotate, press]) :-
    motion_alias_classes('turn on', As).
test(qualified_label_exact, As == [rotate]) :-
    motion_alias_classes('turn on (knob)', As).
test(take_out_twice, As == [pick, 'pick-and-place']) :-
    motion_alias_classes('take out', As).
test(not_in_table, As == []) :-
    motion_alias_classes(wash, As).
test(back_and_forth) :-                  % every member of a class maps back to it
    forall(motion_alias(A, M),
           ( motion_alias_classes(M, As), memberchk(A, As) )).
test(enumerate_labels, Ls == [scoop, 'uncover (lid)', uncover, take, 'take out']) :-
    findall(L, label_alias(L, pick), Ls).
test(same_class, all(A == [shake])) :-
    same_alias_class(sprinkle, shake, A).
test(same_class_pour_sprinkle, all(A == [place])) :-
    same_alias_class(pour, sprinkle, A).
test(different_classes, fail) :-
    same_alias_class(pour, chop, _).

:- end_tests(label_alias).
