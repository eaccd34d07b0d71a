/*  Tests of kb/generalize/gen_retrieval.pl: retrieval with substitution at query time
    (the kitchen_has/6 hook of retrieval.pl) and retrieval on FOON-GEN.
    Run: swipl -g run_tests -t halt tests/gen_retrieval.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).

:- dynamic gr_test_dir_/1.
:- prolog_load_context(directory, Dir),
   retractall(gr_test_dir_(_)),
   assertz(gr_test_dir_(Dir)).

gr_setup_ :-
    gr_test_dir_(Dir),
    directory_file_path(Dir, '../kb/examples/kale_salad.txt', F),
    store_create(gr_reg),
    store_clear(gr_reg),
    with_store(gr_reg, ( load_foon(F), generalize_store(gr_gen) )),
    add_similarities(t_gr, [[kale, lettuce, 0.86]]).

gr_cleanup_ :-
    store_drop(gr_reg),
    store_drop(gr_gen),
    clear_similarities(t_gr).

gr_kitchen_(Veg, [node(Veg, [whole, on('cutting board')], []), node(knife, [clean], []),
               node(bowl, [contains], [cucumber, tomato]), node(spoon, [clean], [])]).

gr_goal_(node(salad, [mixed, in(bowl)], [])).

% The overrides are global to the Prolog process (Python may have put the
% user's there): each unit saves them, starts without any and restores them.
gr_save_overrides_ :-
    findall(X-Y-S, ( similarity_override(X, Y, S), X @< Y ), Saved),
    nb_setval(saved_overrides, Saved),
    clear_overrides.

gr_restore_overrides_ :-
    clear_overrides,
    nb_getval(saved_overrides, Saved),
    forall(member(X-Y-S, Saved), add_override(X, Y, S)).

:- begin_tests(substitute_tree, [setup((gr_save_overrides_, gr_setup_)), cleanup((gr_cleanup_, gr_restore_overrides_))]).

test(regular_fails, fail) :-
    gr_kitchen_(lettuce, K), gr_goal_(G),
    with_store(gr_reg, task_tree(G, K, _, [method(optimal)])).
test(lettuce_for_kale, Subs == [sub(kale, lettuce, 0.86)]) :-
    gr_kitchen_(lettuce, K), gr_goal_(G),
    with_store(gr_reg, substitute_tree(G, K, [method(optimal), threshold(0.85), source(t_gr)], _, Subs)).
test(threshold_too_high, fail) :-
    gr_kitchen_(lettuce, K), gr_goal_(G),
    with_store(gr_reg, substitute_tree(G, K, [method(optimal), threshold(0.9), source(t_gr)], _, _)).
test(category, Subs == [sub(kale, escarole, category('leafy vegetables'))]) :-
    gr_kitchen_(escarole, K), gr_goal_(G),
    with_store(gr_reg, substitute_tree(G, K, [method(greedy), threshold(0.99), source(t_gr),
                                               category(true)], _, Subs)).
test(exact_needs_none, Subs == []) :-
    gr_kitchen_(kale, K), gr_goal_(G),
    with_store(gr_reg, substitute_tree(G, K, [method(optimal), threshold(0.85), source(t_gr)], _, Subs)).
test(kb_unchanged, N == 3) :-
    gr_kitchen_(lettuce, K), gr_goal_(G),
    with_store(gr_reg, ( substitute_tree(G, K, [method(optimal), threshold(0.85), source(t_gr)], _, _),
                         aggregate_all(count, unit(_, _), N) )).

:- end_tests(substitute_tree).

:- begin_tests(generalized_tree, [setup((gr_save_overrides_, gr_setup_)), cleanup((gr_cleanup_, gr_restore_overrides_))]).

test(filled, L == lettuce) :-
    gr_kitchen_(lettuce, K), gr_goal_(G),
    with_store(gr_gen, once(generalized_tree(G, K, [], _, Fills, _))),
    memberchk(fill(node('leafy vegetables', [whole, _], []), L, kitchen), Fills).
test(rejected, fail) :-
    gr_kitchen_(carrot, K), gr_goal_(G),
    with_store(gr_gen, generalized_tree(G, K, [], _, _, _)).
test(all_method, nondet) :-
    gr_kitchen_(lettuce, K), gr_goal_(G),
    with_store(gr_gen, generalized_tree(G, K, [method(all)], tree([_, _, _], _, _), _, _)).

:- end_tests(generalized_tree).
