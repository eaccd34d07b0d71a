/*  Tests of kb/generalize/expansion.pl: FOON-EXP with the state-validity check.
    Run: swipl -g run_tests -t halt tests/expansion.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).

:- dynamic exp_test_dir_/1.
:- prolog_load_context(directory, Dir),
   retractall(exp_test_dir_(_)),
   assertz(exp_test_dir_(Dir)).

exp_file_(Rel, File) :-
    exp_test_dir_(Dir),
    directory_file_path(Dir, Rel, File).

exp_setup_(Store, Rel) :-
    store_create(Store),
    store_clear(Store),
    exp_file_(Rel, F),
    with_store(Store, load_foon(F)),
    add_similarities(t_exp, [[kale, lettuce, 0.86], [kale, spinach, 0.8],
                             [honey, sugar, 0.9], [tomato, cucumber, 0.9],
                             [knife, scissors, 0.92]]).

exp_cleanup_(Stores) :-
    forall(member(S, Stores), store_drop(S)),
    clear_similarities(t_exp).

exp_units_(Store, N) :- with_store(Store, aggregate_all(count, unit(_, _), N)).

exp_has_node_(Store, Label, States) :-
    with_store(Store, ( unit_object(_, _, _, Label, Ss, _),
                        findall(SL, ( member(St, Ss), state_label(St, SL) ), SLs),
                        msort(SLs, States) )).

% The overrides are global to the Prolog process (Python may have put the
% user's there): each unit saves them, starts without any and restores them.
exp_save_overrides_ :-
    findall(X-Y-S, ( similarity_override(X, Y, S), X @< Y ), Saved),
    nb_setval(saved_overrides, Saved),
    clear_overrides.

exp_restore_overrides_ :-
    clear_overrides,
    nb_getval(saved_overrides, Saved),
    forall(member(X-Y-S, Saved), add_override(X, Y, S)).

:- begin_tests(expansion_kale_salad,
               [ setup((exp_save_overrides_, exp_setup_(exp_reg, '../kb/examples/kale_salad.txt'))),
                 cleanup((exp_cleanup_([exp_reg, exp_out]), exp_restore_overrides_))
               ]).

test(new_units, N == 7) :-
    % 3 regular units, 3 with lettuce for kale, 1 with scissors for the knife
    with_store(exp_reg, expand_store(exp_out, [threshold(0.85), source(t_exp)])),
    exp_units_(exp_out, N).
test(lettuce_chopped, nondet) :-
    with_store(exp_reg, expand_store(exp_out, [threshold(0.85), source(t_exp)])),
    exp_has_node_(exp_out, lettuce, [chopped, on]).
test(salad_from_lettuce, nondet) :-
    with_store(exp_reg, expand_store(exp_out, [threshold(0.85), source(t_exp)])),
    with_store(exp_out, ( unit(U, mix),
                          unit_object(U, input, _, bowl, _, Is) )),
    memberchk(lettuce, Is).
test(grows_as_threshold_falls, true((N95 < N85, N85 < N75))) :-
    findall(N, ( member(T, [0.95, 0.85, 0.75]),
                 with_store(exp_reg, expand_store(exp_out, [threshold(T), source(t_exp)])),
                 exp_units_(exp_out, N) ),
            [N95, N85, N75]).
test(origins, all(O-Subs == [1-[sub(kale, lettuce, 0.86)],
                             1-[sub(knife, scissors, 0.92)],
                             2-[sub(kale, lettuce, 0.86)],
                             3-[sub(kale, lettuce, 0.86)]])) :-
    with_store(exp_reg, expand_store(exp_out, [threshold(0.85), source(t_exp)])),
    with_store(exp_out, expansion_origin(_, O, Subs)).
test(no_merge_of_two_objects) :-
    % tomato -> cucumber would make a bowl of {cucumber, cucumber}
    with_store(exp_reg, expand_store(exp_out, [threshold(0.85), source(t_exp)])),
    \+ with_store(exp_out, expansion_origin(_, _, [sub(tomato, cucumber, _)])).
test(unseen_rejected, N == 4) :-
    % only the mix unit, where kale is an ingredient (ingredients have no states)
    with_store(exp_reg, expand_store(exp_out, [threshold(0.85), source(t_exp), unseen(reject)])),
    exp_units_(exp_out, N).
test(no_threshold, error(existence_error(option, threshold))) :-
    with_store(exp_reg, expand_store(exp_out, [source(t_exp)])).
test(bad_threshold, error(domain_error(similarity_threshold, 1.5))) :-
    with_store(exp_reg, expand_store(exp_out, [threshold(1.5)])).
test(into_itself, error(permission_error(expand, foon_store, exp_reg))) :-
    with_store(exp_reg, expand_store(exp_reg, [threshold(0.9)])).

:- end_tests(expansion_kale_salad).

:- begin_tests(expansion_states,
               [ setup((exp_save_overrides_, exp_setup_(exp_sw, 'fixtures/generalize/greens_and_sweets.txt'))),
                 cleanup((exp_cleanup_([exp_sw, exp_sw_out]), exp_restore_overrides_))
               ]).

test(no_granulated_honey) :-
    with_store(exp_sw, expand_store(exp_sw_out, [threshold(0.85), source(t_exp)])),
    \+ exp_has_node_(exp_sw_out, honey, [granulated, in]).
test(sugar_in_a_jar, nondet) :-
    with_store(exp_sw, expand_store(exp_sw_out, [threshold(0.85), source(t_exp)])),
    exp_has_node_(exp_sw_out, sugar, [in]),
    with_store(exp_sw_out, unit_object(_, _, _, sugar, [in(jar)], _)).
test(plausible, [true]) :-
    with_store(exp_sw, ( plausible_states(sugar, [granulated], [threshold(0.5)]),
                         \+ plausible_states(honey, [granulated], [threshold(0.5)]),
                         plausible_states(spinach, [anything], [threshold(0.5)]),
                         \+ plausible_states(spinach, [anything], [threshold(0.5), unseen(reject)]) )).
test(substitutes, all(L-S == [lettuce-0.86, spinach-0.8])) :-
    with_store(exp_sw, label_substitute(kale, [threshold(0.8), source(t_exp),
                                               vocabulary([spinach])], L, S)).
test(combine_makes_more, true(N1 < N2)) :-
    with_store(exp_sw, expand_store(exp_sw_out, [threshold(0.79), source(t_exp)])),
    exp_units_(exp_sw_out, N1),
    add_similarity(t_exp, 'cutting board', plate, 0.8),
    with_store(exp_sw, expand_store(exp_sw_out, [threshold(0.79), source(t_exp), combine(true)])),
    exp_units_(exp_sw_out, N2).

:- end_tests(expansion_states).
