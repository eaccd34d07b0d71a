/*  Tests of kb/generalize/substitution.pl: a kitchen object standing for a needed one.
    Run: swipl -g run_tests -t halt tests/substitution.plt
*/
:- use_module('../kb/foon').
:- use_module('../kb/generalize/substitution').
:- use_module(library(plunit)).
:- use_module(library(lists)).

sub_scores_ :-
    add_similarities(t_sub, [[kale, lettuce, 0.86], [bowl, pot, 0.88],
                             [tomato, cucumber, 0.9], [kale, spinach, 0.8]]).
sub_unscores_ :- clear_similarities(t_sub).

sub_opts_(T, [threshold(T), source(t_sub)]).

% The overrides are global to the Prolog process (Python may have put the
% user's there): each unit saves them, starts without any and restores them.
sub_save_overrides_ :-
    findall(X-Y-S, ( similarity_override(X, Y, S), X @< Y ), Saved),
    nb_setval(saved_overrides, Saved),
    clear_overrides.

sub_restore_overrides_ :-
    clear_overrides,
    nb_getval(saved_overrides, Saved),
    forall(member(X-Y-S, Saved), add_override(X, Y, S)).

:- begin_tests(substitute_node, [setup((sub_save_overrides_, sub_scores_)), cleanup((sub_unscores_, sub_restore_overrides_))]).

test(label, S == [sub(kale, lettuce, 0.86)]) :-
    sub_opts_(0.85, O0), substitution_options(O0, O),
    substitute_node(node(kale, [whole], []), node(lettuce, [whole], []), O, S).
test(below_threshold, fail) :-
    sub_opts_(0.9, O0), substitution_options(O0, O),
    substitute_node(node(kale, [whole], []), node(lettuce, [whole], []), O, _).
test(states_must_agree, fail) :-
    sub_opts_(0.5, O0), substitution_options(O0, O),
    substitute_node(node(kale, [whole], []), node(lettuce, [chopped], []), O, _).
test(exact_is_no_substitution, fail) :-
    sub_opts_(0.5, O0), substitution_options(O0, O),
    substitute_node(node(kale, [whole], []), node(kale, [whole], []), O, _).
test(related_object, S == [sub(bowl, pot, 0.88)]) :-
    sub_opts_(0.85, O0), substitution_options(O0, O),
    substitute_node(node(kale, [chopped, in(bowl)], []), node(kale, [chopped, in(pot)], []), O, S).
test(ingredients, S == [sub(kale, lettuce, 0.86)]) :-
    sub_opts_(0.85, O0), substitution_options(O0, O),
    substitute_node(node(bowl, [contains], [cucumber, kale, tomato]),
                    node(bowl, [contains], [cucumber, lettuce, tomato]), O, S).
test(ingredient_counts_differ, fail) :-
    sub_opts_(0.5, O0), substitution_options(O0, O),
    substitute_node(node(bowl, [contains], [kale, tomato]),
                    node(bowl, [contains], [lettuce]), O, _).
test(category, S == [sub(kale, escarole, category('leafy vegetables'))]) :-
    substitution_options([threshold(0.99), source(t_sub), category(true)], O),
    substitute_node(node(kale, [whole], []), node(escarole, [whole], []), O, S).
test(category_off, fail) :-
    sub_opts_(0.5, O0), substitution_options(O0, O),
    substitute_node(node(kale, [whole], []), node(escarole, [whole], []), O, _).
test(bad_threshold, error(domain_error(similarity_threshold, -1))) :-
    substitution_options([threshold(-1)], _).

:- end_tests(substitute_node).

:- begin_tests(kitchen_substitute, [setup((sub_save_overrides_, sub_scores_)), cleanup((sub_unscores_, sub_restore_overrides_))]).

test(best_first, all(H == [lettuce, spinach])) :-
    kitchen_substitute(node(kale, [whole], []),
                       [node(knife, [clean], []), node(spinach, [whole], []),
                        node(lettuce, [whole], [])],
                       [threshold(0.75), source(t_sub)], node(H, _, _), _).
test(none, fail) :-
    kitchen_substitute(node(kale, [whole], []), [node(knife, [clean], [])],
                       [threshold(0.5), source(t_sub)], _, _).

:- end_tests(kitchen_substitute).
