:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(predicate_options), [current_predicate_option/3]).

/*  Tests of retrieval (kb/retrieval/api.pl and its modules).  Fixture
    FOONs are in tests/fixtures/retrieval/ and kb/examples/ (the
    dissertation's own examples); run with
    swipl -g run_tests -t halt tests/retrieval.plt
*/

:- prolog_load_context(directory, Dir),
   asserta(user:retrieval_test_dir(Dir)).

fixture(Rel) :-
    current_store(S),
    store_clear(S),
    retrieval_test_dir(Dir),
    atomic_list_concat([Dir, '/', Rel], Path),
    load_foon(Path).

examples :- fixture('../kb/examples').

motions(tree(Units, _, _), Motions) :-
    maplist([U, M]>>unit(U, M), Units, Motions).

close_to(X, Y) :- abs(X - Y) =< 1.0e-9 * max(1.0, abs(Y)).

% Fig. 5.1: the kitchen of the orange-juice example
oj_kitchen([node(orange, [whole], []), node(colander, [empty], []),
            node(faucet, [off], []), node('cutting board', [empty, on(surface)], []),
            node(knife, [clean], []), node(squeezer, [clean, on(surface)], []),
            node('drinking glass', [empty], [])]).

halved(node(orange, [halved, on('cutting board')], [])).

mash_kitchen([node(potato, [whole], []), node(faucet, [on], []), node(peeler, [clean], []),
              node(masher, [clean], []), node(pot, [contains, on(stove)], [water]),
              node(fork, [clean], [])]).
mashed(node(potato, [mashed], [])).

tea_kitchen([node(water, [in(bottle)], []), node(kettle, [empty], []), node(stove, [off], []),
             node('tea bag', [in(box)], []), node('tea cup', [empty], []),
             node(sugar, [in(bowl)], []), node(spoon, [clean], [])]).
sweet_tea(node(tea, [sweetened, in('tea cup')], [])).

:- begin_tests(task_tree).

test(orange_halved, all(Ms == [['turn on', 'pick-and-place', wash, 'pick-and-place', cut]])) :-
    examples, oj_kitchen(K), halved(G),
    task_tree(G, K, T),
    motions(T, Ms).
test(executable_order, true) :-
    examples, oj_kitchen(K),
    forall(task_tree(node('orange juice', [in(cup)], []), K, tree(Units, _, _)),
           forall(nth1(I, Units, U),
                  forall(unit_node(U, input, _, N),
                         (   memberchk(N, K)
                         ->  true
                         ;   nth1(J, Units, W), J < I, unit_node(W, output, _, N)
                         ->  true
                         )))).
test(goal_in_kitchen, all(T == [tree([], 1.0, [])])) :-
    examples, halved(G),
    task_tree(G, [G], T).
test(unsolvable, fail) :-
    examples, halved(G),
    task_tree(G, [node(knife, [clean], [])], _).
test(unknown_goal, error(existence_error(foon_goal, 'orange [sliced]'), _)) :-
    examples,
    task_tree(node(orange, [sliced], []), [], _).
test(unknown_label, error(existence_error(foon_goal, cake), _)) :-
    examples,
    task_tree(node(cake, [], []), [], _).
test(bad_kitchen, error(type_error(list, oops))) :-
    examples, halved(G),
    task_tree(G, oops, _).
test(bad_item, error(type_error(kitchen_item, 42))) :-
    examples, halved(G),
    task_tree(G, [42], _).
test(bad_level, error(domain_error(foon_level, 4))) :-
    examples, halved(G),
    task_tree(G, [], _, [level(4)]).
test(bad_method, error(domain_error(retrieval_method, best))) :-
    examples, halved(G),
    task_tree(G, [], _, [method(best)]).
test(unknown_profile, error(existence_error(robot_profile, r2d2))) :-
    examples, halved(G),
    task_tree(G, [], _, [robot(r2d2)]).
test(cycle_dirty_spoon, all(Ms == [[wash, mix]])) :-
    fixture('fixtures/retrieval/cycle.txt'),
    task_tree(node(batter, [in(bowl)], []),
              [node(spoon, [dirty], []), node(faucet, [on], []), node(bowl, [contains], [egg, flour])],
              T),
    motions(T, Ms).
test(cycle_clean_spoon, all(Ms == [[mix]])) :-
    fixture('fixtures/retrieval/cycle.txt'),
    task_tree(node(batter, [in(bowl)], []),
              [node(spoon, [clean], []), node(spoon, [dirty], []), node(faucet, [on], []),
               node(bowl, [contains], [egg, flour])],
              T),
    motions(T, Ms).
test(cycle_no_spoon, fail) :-
    fixture('fixtures/retrieval/cycle.txt'),
    task_tree(node(batter, [in(bowl)], []),
              [node(faucet, [on], []), node(bowl, [contains], [egg, flour])], _).
test(shared_unit_once, set(Ms == [['prep a', 'prep b', combine], ['prep both', combine]])) :-
    fixture('fixtures/retrieval/shared.txt'),
    task_tree(node(dish, [done], []), [node(x, [raw], []), node(y, [raw], []), node(z, [raw], [])], T),
    motions(T, Ms).
test(quoted_label, all(Ms == [[crack]])) :-
    fixture('fixtures/retrieval/quotes.txt'),
    task_tree(node('bowl\'s "best" ).', [contains], [egg]),
              [node('bowl\'s "best" ).', [empty], []), node(egg, [whole], [])], T),
    motions(T, Ms).

:- end_tests(task_tree).

:- begin_tests(optimal).

test(shared_unit_counted_once, Ms == ['prep both', combine]) :-
    fixture('fixtures/retrieval/shared.txt'),
    task_tree(node(dish, [done], []), [node(x, [raw], []), node(y, [raw], []), node(z, [raw], [])],
              T, [method(optimal)]),
    T = tree(_, P, []),
    assertion(close_to(P, 0.6)),
    motions(T, Ms).
test(fig7_3_m0, Ms == [wash, peel, mash]) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    task_tree(G, K, T, [method(optimal)]),
    T = tree(_, P, []),
    assertion(close_to(P, 0.285)),
    motions(T, Ms).
test(fig7_3_m1_tree_changes, Ms == [wash, boil, mash]) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    task_tree(G, K, T, [method(optimal), human_steps(1)]),
    T = tree(_, P, [H]),
    assertion(close_to(P, 0.8075)),
    assertion(unit(H, mash)),
    motions(T, Ms).
test(fig7_3_m2, true(close_to(P, 0.95))) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    task_tree(G, K, tree(_, P, Human), [method(optimal), human_steps(2)]),
    assertion(length(Human, 2)).
test(fig7_3_all, set(P-N == [0.008075-3, 0.28500000000000003-3])) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    task_tree(G, K, tree(Us, P, _)),
    length(Us, N).
test(tea_fig7_1, true(close_to(P, 6.859e-9))) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K), sweet_tea(G),
    task_tree(G, K, tree(Us, P, []), [method(optimal)]),
    assertion(length(Us, 8)).
test(tea_fig7_2, true(close_to(P, 0.6859))) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K), sweet_tea(G),
    task_tree(G, K, tree(_, P, Human), [method(optimal), human_steps(4)]),
    assertion(forall(member(U, Human), ( unit_rate(none, U, R), R =:= 0.01 ))).
test(optimal_is_best_of_all, true) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K0), sweet_tea(G),
    K = [node('electric kettle', [empty], [])|K0],
    forall(between(0, 4, M),
           ( task_tree(G, K, tree(_, P, _), [method(optimal), human_steps(M)]),
             aggregate_all(max(Q), task_tree(G, K, tree(_, Q, _), [human_steps(M)]), Max),
             assertion(close_to(P, Max)) )).
test(no_tree, fail) :-
    fixture('fixtures/retrieval/shared.txt'),
    task_tree(node(dish, [done], []), [node(x, [ripe], [])], _, [method(optimal)]).

test(small_bounds_limit_same_answers, Ps == Qs) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K0), sweet_tea(G),
    K = [node('electric kettle', [empty], [])|K0],
    findall(P, ( between(0, 4, M),
                 task_tree(G, K, tree(_, P, _), [method(optimal), human_steps(M)]) ), Ps),
    current_prolog_flag(foonlogic_bounds_max_units, Old),
    setup_call_cleanup(set_prolog_flag(foonlogic_bounds_max_units, 0),
                       ( fixture('../kb/examples/weighted/tea_fig7_1.txt'),
                         findall(Q, ( between(0, 4, M),
                                      task_tree(G, K, tree(_, Q, _),
                                                [method(optimal), human_steps(M)]) ), Qs) ),
                       set_prolog_flag(foonlogic_bounds_max_units, Old)).

:- end_tests(optimal).

:- begin_tests(greedy).

test(first_available_unit, Ms == [grill]) :-
    fixture('fixtures/retrieval/greedy.txt'),
    task_tree(node(bread, [toasted], []),
              [node(bread, [sliced], []), node(grill, [on], []), node(toaster, [on], [])],
              T, [method(greedy)]),
    motions(T, Ms).
test(optimal_differs, Ms == [toast]) :-
    fixture('fixtures/retrieval/greedy.txt'),
    task_tree(node(bread, [toasted], []),
              [node(bread, [sliced], []), node(grill, [on], []), node(toaster, [on], [])],
              T, [method(optimal)]),
    motions(T, Ms).
test(orange_juice, Ms == ['turn on', 'pick-and-place', wash, 'pick-and-place', cut, squeeze, pour]) :-
    examples, oj_kitchen(K),
    task_tree(node('orange juice', [in(cup)], []), K, T, [method(greedy)]),
    motions(T, Ms).
test(no_subgoals_of_solved_parents, Ms == [wash, mix]) :-
    fixture('fixtures/retrieval/cycle.txt'),
    task_tree(node(batter, [in(bowl)], []),
              [node(spoon, [dirty], []), node(faucet, [on], []), node(bowl, [contains], [egg, flour])],
              T, [method(greedy)]),
    motions(T, Ms).
test(terminates_without_tree, fail) :-
    fixture('fixtures/retrieval/cycle.txt'),
    task_tree(node(batter, [in(bowl)], []), [node(faucet, [on], [])], _, [method(greedy)]).
test(human_steps_capped, N == 6) :-
    examples, oj_kitchen(K),
    task_tree(node('orange juice', [in(cup)], []), K, tree(_, _, Human),
              [method(greedy), human_steps(10)]),
    length(Human, N).

:- end_tests(greedy).

:- begin_tests(success_table).

test(fig7_3, Ps == [0.285, 0.8075, 0.95]) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    success_table(G, K, Table, []),
    findall(P, ( member(_-tree(_, P0, _), Table), P is round(P0 * 1.0e6) / 1.0e6 ), Ps).
test(fig7_3_choice, M == 1) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    success_table(G, K, Table, []),
    choose_human_steps(Table, [], M).
test(fig7_3_small_epsilon, M == 2) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    success_table(G, K, Table, []),
    choose_human_steps(Table, [epsilon(0.1)], M).
test(tea_choice, M == 4) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K), sweet_tea(G),
    success_table(G, K, Table, []),
    assertion(length(Table, 8)),
    choose_human_steps(Table, [], M).
test(tea_max_steps, M == 2) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K), sweet_tea(G),
    success_table(G, K, Table, []),
    choose_human_steps(Table, [max_steps(2)], M).
test(too_many_human_steps, fail) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mash_kitchen(K), mashed(G),
    task_tree(G, K, _, [method(optimal), human_steps(3)]).
test(no_tree_empty_table, Table == []) :-
    fixture('../kb/examples/weighted/mashed_potato_fig7_3.txt'),
    mashed(G),
    success_table(G, [], Table, []).

:- end_tests(success_table).

:- begin_tests(levels).

egg_kitchen([node(bowl, [contains], [egg, milk]), node(salt, [granulated], []),
             node(whisk, [clean], [])]).

test(level3, fail) :-
    fixture('fixtures/retrieval/levels.txt'),
    egg_kitchen(K),
    task_tree(node('egg mixture', [whisked, in(bowl)], []), K, _, [level(3)]).
test(level2_ignores_ingredients, all(Ms == [[whisk]])) :-
    fixture('fixtures/retrieval/levels.txt'),
    egg_kitchen(K),
    task_tree(node('egg mixture', [whisked, in(bowl)], []), K, T, [level(2)]),
    motions(T, Ms).
test(level1_labels_only, all(Ms == [[whisk]])) :-
    fixture('fixtures/retrieval/levels.txt'),
    task_tree(node('egg mixture', [], []), [node(bowl, [], []), node(whisk, [], [])], T, [level(1)]),
    motions(T, Ms).
test(level1_goal_states_ignored, all(Ms == [[whisk]])) :-
    fixture('fixtures/retrieval/levels.txt'),
    task_tree(node('egg mixture', [sliced], []),
              [node(bowl, [empty], []), node(egg, [whole], []), node(salt, [granulated], []),
               node(whisk, [clean], [])], T, [level(1)]),
    motions(T, Ms).

:- end_tests(levels).

:- begin_tests(course_form).

test(container, true) :-
    kitchen_item_matches(3, course(orange, [whole], [], colander), node(orange, [whole, in(colander)], [])).
test(ingredients_state, true) :-
    kitchen_item_matches(3, course(colander, [], [orange], none), node(colander, [contains], [orange])).
test(lower_case_label, true) :-
    kitchen_item_matches(3, course('Orange', [whole], [], none), node(orange, [whole], [])).
test(wrong_container, fail) :-
    kitchen_item_matches(3, course(orange, [whole], [], bowl), node(orange, [whole, in(colander)], [])).
test(container_required, fail) :-
    kitchen_item_matches(3, course(orange, [whole], [], none), node(orange, [whole, in(colander)], [])).
test(level2_ingredients_ignored, true) :-
    kitchen_item_matches(2, course(bowl, [], [egg], none), node(bowl, [contains], [egg, salt])).
test(level3_ingredients, fail) :-
    kitchen_item_matches(3, course(bowl, [], [egg], none), node(bowl, [contains], [egg, salt])).
test(course_kitchen_same_tree, Ts == Expected) :-
    examples, oj_kitchen(K), halved(G),
    findall(T, task_tree(G, K, T), Expected),
    Course = [course(orange, [whole], [], none), course(colander, [empty], [], none),
              course(faucet, [off], [], none), course('cutting board', [empty], [], surface),
              course(knife, [clean], [], none), course(squeezer, [clean], [], surface)],
    findall(T, task_tree(course(orange, [halved], [], 'cutting board'), Course, T), Ts).

:- end_tests(course_form).

:- begin_tests(missing_items).

test(stove_or_electric_kettle,
     Alts == [[node('electric kettle', [empty], [])], [node(stove, [off], [])]]) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K0), sweet_tea(G),
    exclude(==(node(stove, [off], [])), K0, K),
    missing_items(G, K, Alts, []).
test(cycle_needs_a_spoon, Alts == [[node(spoon, [clean], [])], [node(spoon, [dirty], [])]]) :-
    fixture('fixtures/retrieval/cycle.txt'),
    missing_items(node(batter, [in(bowl)], []),
                  [node(faucet, [on], []), node(bowl, [contains], [egg, flour])], Alts, []).
test(solvable, Alts == []) :-
    examples, oj_kitchen(K), halved(G),
    missing_items(G, K, Alts, []).
test(empty_kitchen_leaves, true) :-
    examples, halved(G),
    missing_items(G, [], [Alt|_], []),
    oj_kitchen(K),
    assertion(forall(member(N, Alt), ( memberchk(N, K) ; N = node(faucet, [off], []) ))),
    assertion(memberchk(node(knife, [clean], []), Alt)).

:- end_tests(missing_items).

:- begin_tests(limits).

binary_goal(node('part 12', [ready], [])).
binary_kitchen([node('part 0', [ready], [])]).

test(count_all_trees, N == 4096) :-
    fixture('fixtures/retrieval/binary.txt'),
    binary_goal(G), binary_kitchen(K),
    aggregate_all(count, task_tree(G, K, _, [timeout(inf)]), N).
test(time_limit, error(query_limit(time, 1.0e-6), _)) :-
    fixture('fixtures/retrieval/binary.txt'),
    binary_goal(G), binary_kitchen(K),
    aggregate_all(count, task_tree(G, K, _, [timeout(1.0e-6)]), _).
test(depth_limit, error(query_limit(depth, 5), _)) :-
    fixture('fixtures/retrieval/binary.txt'),
    binary_goal(G), binary_kitchen(K),
    task_tree(G, K, _, [method(optimal), max_depth(5)]).
test(bad_timeout, error(domain_error(positive_timeout, 0), _)) :-
    fixture('fixtures/retrieval/binary.txt'),
    binary_goal(G), binary_kitchen(K),
    task_tree(G, K, _, [timeout(0)]).

:- end_tests(limits).

% the options the endpoints of kb/retrieval_api.pl send to every query
% (query_args_/4), and success_table's own
python_options([level(3), human_steps(0), robot(none), human(none), timeout(inf),
                max_depth(inf), method(optimal), explain(true), explain_timeout(inf)]).

:- begin_tests(options).

test(unknown_option,
     throws(error(domain_error(task_tree_option, timout(5)),
                  context(task_tree/4, _)))) :-
    examples, oj_kitchen(K), halved(G),
    task_tree(G, K, _, [timout(5)]).
test(unknown_option_table,
     throws(error(domain_error(success_table_option, max_human_step(1)),
                  context(success_table/4, _)))) :-
    examples, oj_kitchen(K), halved(G),
    success_table(G, K, _, [max_human_step(1)]).
test(table_option_elsewhere, error(domain_error(task_tree_option, max_human_steps(1)))) :-
    examples, oj_kitchen(K), halved(G),
    task_tree(G, K, _, [method(optimal), max_human_steps(1)]).
test(not_name_value, error(domain_error(missing_items_option, verbose))) :-
    examples, oj_kitchen(K), halved(G),
    missing_items(G, K, _, [verbose]).
test(unknown_option_retrieve, error(domain_error(retrieve_tree_option, bogus(1)))) :-
    examples, oj_kitchen(K), halved(G),
    retrieve_tree(G, K, [method(optimal), explain(false), bogus(1)], _).
test(unknown_option_prepare, error(domain_error(kitchen_prepare_option, method(optimal)))) :-
    examples, oj_kitchen(K),
    kitchen_prepare(K, _, [level(3), method(optimal)]).
test(unbound_option, error(instantiation_error)) :-
    examples, oj_kitchen(K), halved(G),
    task_tree(G, K, _, [_]).
test(bad_options, error(type_error(list, fast))) :-
    examples, oj_kitchen(K), halved(G),
    task_tree(G, K, _, fast).
test(name_equals_value, T1 == T2) :-
    examples, oj_kitchen(K), halved(G),
    task_tree(G, K, T1, [method = optimal, level = 3]),
    task_tree(G, K, T2, [method(optimal), level(3)]).
test(python_options) :-
    examples, oj_kitchen(K), halved(G), python_options(Opts),
    once(task_tree(G, K, _, [method(all)|Opts])),
    retrieve_tree(G, K, Opts, tree(_)),
    success_table(G, K, [_|_], [max_human_steps(best)|Opts]),
    missing_items(G, K, [], Opts),
    kitchen_prepare(K, Kitchen, [level(3), robot(none), human(none), timeout(inf)]),
    kitchen_drop(Kitchen).
% the declarations are library(predicate_options)'s, pass_to/2 included
test(declared, Names == [explain, explain_timeout, human, human_steps, level, matcher,
                         max_depth, method, robot, timeout]) :-
    findall(N, ( current_predicate_option(foon_retrieval:task_tree/4, 4, O),
                 functor(O, N, 1) ), Ns),
    sort(Ns, Names),
    once(current_predicate_option(foon_retrieval:success_table/4, 4, level(_))),
    once(current_predicate_option(foon_retrieval:success_table/4, 4, max_human_steps(_))),
    once(current_predicate_option(foon_retrieval:retrieve_tree/4, 3, explain(_))),
    \+ current_predicate_option(foon_retrieval:task_tree/4, 4, max_human_steps(_)).

:- end_tests(options).

:- begin_tests(substitution_hook).

:- multifile foon_retrieval:kitchen_has/6.
foon_retrieval:kitchen_has(test_swap, _, node(kale, Ss, Is), Items, node(lettuce, Ss, Is), similar) :-
    memberchk(node(lettuce, Ss, Is), Items).

salad_kitchen([node(knife, [clean], []), node(lettuce, [whole, on('cutting board')], []),
               node(bowl, [contains], [cucumber, tomato]), node(spoon, [clean], [])]).

test(exact_fails, fail) :-
    examples, salad_kitchen(K),
    task_tree(node(salad, [mixed, in(bowl)], []), K, _, [method(optimal)]).
test(matcher_substitutes, Uses == [use(node(kale, [whole, on('cutting board')], []),
                                       node(lettuce, [whole, on('cutting board')], []), similar)]) :-
    examples, salad_kitchen(K),
    Opts = [method(optimal), matcher(test_swap)],
    task_tree(node(salad, [mixed, in(bowl)], []), K, T, Opts),
    motions(T, Ms),
    assertion(Ms == [chop, 'pick-and-place', mix]),
    tree_substitutions(node(salad, [mixed, in(bowl)], []), K, T, Opts, Uses).

:- end_tests(substitution_hook).

:- begin_tests(caches, [cleanup(forall(robot_profile(P), robot_profile_drop(P)))]).

toast_kitchen([node(bread, [sliced], []), node(grill, [on], []), node(toaster, [on], [])]).

test(repeat_queries_agree, Ts == [T1, T1, T1]) :-
    fixture('../kb/examples/weighted/tea_fig7_1.txt'),
    tea_kitchen(K), sweet_tea(G),
    task_tree(G, K, T1, [method(optimal), human_steps(4)]),
    findall(T, ( between(1, 3, _),
                 task_tree(G, K, T, [method(optimal), human_steps(4)]) ), Ts).
test(profile_change_seen, [M1, M2] == [[toast], [grill]]) :-
    fixture('fixtures/retrieval/greedy.txt'),
    toast_kitchen(K),
    robot_profile_add(r, [rate(toast, 0.9), rate(grill, 0.5)]),
    forall(between(1, 3, _), task_tree(node(bread, [toasted], []), K, _, [method(optimal), robot(r)])),
    task_tree(node(bread, [toasted], []), K, tree(U1, _, _), [method(optimal), robot(r)]),
    robot_profile_add(r, [rate(toast, 0.1), rate(grill, 0.5)]),
    task_tree(node(bread, [toasted], []), K, tree(U2, _, _), [method(optimal), robot(r)]),
    maplist([X, Y]>>unit(X, Y), U1, M1),
    maplist([X, Y]>>unit(X, Y), U2, M2).
test(new_load_seen, Ms == [toast, spread]) :-
    fixture('fixtures/retrieval/greedy.txt'),
    K = [node(bread, [sliced], []), node(toaster, [on], []), node(butter, [soft], [])],
    forall(between(1, 3, _), task_tree(node(bread, [toasted], []), K, _, [method(optimal)])),
    retrieval_test_dir(Dir),
    atomic_list_concat([Dir, '/fixtures/retrieval/butter.txt'], F),
    load_foon(F),
    task_tree(node(bread, [buttered], []), K, tree(Us, _, _), [method(optimal)]),
    maplist([X, Y]>>unit(X, Y), Us, Ms).

:- end_tests(caches).

:- begin_tests(index, [cleanup(set_prolog_flag(foonlogic_relevant_min_units, 500))]).

% the level index numbers the keys in the standard order of terms, so
% that numbers compare as the keys do
test(keys_numbered_in_order, Keys == Sorted) :-
    examples,
    foon_retrieval_index:level_index_(3, _, Index),
    arg(4, Index, KeysTerm),
    compound_name_arguments(KeysTerm, _, Keys),
    findall(N, unit_node(_, _, _, N), Ns),
    sort(Ns, Sorted).
test(level_two_keys, Keys == Sorted) :-
    examples,
    foon_retrieval_index:level_index_(2, _, Index),
    arg(4, Index, KeysTerm),
    compound_name_arguments(KeysTerm, _, Keys),
    findall(L-Ss, unit_node(_, _, _, node(L, Ss, _)), Ks),
    sort(Ks, Sorted).
test(ids_round_trip, Back == [node(pan, [hot], []) | Keys]) :-
    examples,
    foon_retrieval_index:level_index_(3, _, Index),
    findall(N, unit_node(_, _, _, N), Ns),
    sort(Ns, Keys),
    maplist(foon_retrieval_index:ix_id_(Index), [node(pan, [hot], [])|Keys], Ids),
    Ids = [Unknown|Numbers],
    assertion(Unknown == node(pan, [hot], [])),    % no unit mentions it
    assertion(forall(member(I, Numbers), integer(I))),
    maplist(foon_retrieval_index:ix_key_(Index), Ids, Back).
% the forward pass makes exactly the keys that Knuth's pass settles
test(forward_pass_agrees_with_knuth) :-
    examples,
    forall(member(Kitchen0, [oj, mash, tea, none]),
           ( kitchen_named(Kitchen0, K),
             kitchen_lv(K, Ix, LV),
             arg(2, LV, Avail),
             foon_retrieval_kitchen:lv_derivable_(LV, Ix, Usable, Made),
             arg(1, Ix, Units),
             findall(U-u(In, Out, 1.0, 1.0), gen_assoc(U, Units, u(In, Out)), Ps),
             list_to_assoc(Ps, Info),
             empty_assoc(E),
             foon_retrieval_knuth:knuth_(prob, Avail, E, Info, Final, _),
             assoc_to_keys(Final, Settled),
             assertion(Made == Settled),
             findall(U, ( member(U-u(In, _, _, _), Ps),
                          forall(member(X, In), ( get_assoc(X, Avail, _) ; memberchk(X, Made) )) ),
                     Fire),
             assertion(Usable == Fire) )).
% a goal's first query builds the whole FOON's graph when the goal's own
% graph grows past the budget; the answers are the same
test(budget_switch_same_answers, With == Without) :-
    examples,
    set_prolog_flag(foonlogic_relevant_min_units, 1000000),
    index_answers(Without),
    set_prolog_flag(foonlogic_relevant_min_units, 0),
    index_answers(With).

:- end_tests(index).

kitchen_named(oj, K) :- oj_kitchen(K).
kitchen_named(mash, K) :- mash_kitchen(K).
kitchen_named(tea, K) :- tea_kitchen(K).
kitchen_named(none, []).

% every output object of the examples as goal, each query with a kitchen
% other than the last one (a first query)
index_answers(Answers) :-
    findall(G, unit_node(_, output, _, G), Gs0),
    sort(Gs0, Gs),
    oj_kitchen(K1), mash_kitchen(K2), tea_kitchen(K3),
    append([K1, K2, K3], K),
    reverse(K, KR),
    findall(G-M-R, ( member(G, Gs), member(M, [0, 1]),
                     member(Kit, [K, KR]),
                     retrieve_tree(G, Kit, [human_steps(M)], R) ), Answers).

:- begin_tests(caches_kitchen).

% the derivability pass and the whole graph are kept per kitchen: a
% changed kitchen is seen, by greedy (which asks the forward pass) and
% optimal alike, however often each was asked
test(kitchen_change_seen, Found == [no, yes, no]) :-
    fixture('fixtures/retrieval/greedy.txt'),
    Toast = node(bread, [toasted], []),
    Lacking = [node(grill, [on], []), node(toaster, [on], [])],
    Having = [node(bread, [sliced], [])|Lacking],
    findall(F, ( member(K, [Lacking, Having, Lacking]),
                 findall(M, ( between(1, 3, _), member(M, [greedy, optimal]),
                              task_tree(Toast, K, _, [method(M)]) ), Ms),
                 (   Ms == [] -> F = no
                 ;   length(Ms, 6) -> F = yes
                 ;   F = mixed(Ms)
                 ) ),
            Found).
% loading more FOON makes a new index, so the kept derivability pass and
% graphs of the same kitchen are made anew
test(new_load_seen, [Before, After, Ms] == [[], [node(bread, [buttered], []), node(bread, [toasted], [])],
                                            [toast, spread]]) :-
    fixture('fixtures/retrieval/butter.txt'),
    K = [node(bread, [sliced], []), node(toaster, [on], []), node(butter, [soft], [])],
    Goal = node(bread, [buttered], []),
    forall(( between(1, 3, _), member(M, [greedy, optimal]) ),
           \+ task_tree(Goal, K, _, [method(M)])),
    made_keys(K, Before),
    retrieval_test_dir(Dir),
    atomic_list_concat([Dir, '/fixtures/retrieval/greedy.txt'], F),
    load_foon(F),
    made_keys(K, After),
    task_tree(Goal, K, tree(Us, _, _), [method(greedy)]),
    maplist([X, Y]>>unit(X, Y), Us, Ms).

:- end_tests(caches_kitchen).

% the keys the forward pass finds derivable from kitchen K (as terms)
made_keys(K, Keys) :-
    kitchen_lv(K, Ix, LV),
    foon_retrieval_kitchen:lv_derivable_(LV, Ix, _, Made),
    maplist(foon_retrieval_index:ix_key_(Ix), Made, Keys).

% the level-3 index and the state of kitchen K at level 3
kitchen_lv(K, Ix, LV) :-
    foon_retrieval_index:level_index_(3, Gen, Ix),
    foon_retrieval_kitchen:kitchen_state_(K, State),
    foon_retrieval_kitchen:kitchen_level_(State, 3, Gen, Ix, LV).

:- begin_tests(prepared_kitchen).

% a prepared kitchen gives the answers of the list it was made from, for
% every output object of the examples, with and without human steps
test(same_answers_as_list, Prepared == Listed) :-
    examples,
    oj_kitchen(K1), mash_kitchen(K2), tea_kitchen(K3),
    append([K1, K2, K3], K),
    kitchen_prepare(K, PK, [robot(none)]),
    findall(G, unit_node(_, output, _, G), Gs0),
    sort(Gs0, Gs),
    findall(G-M-R, ( member(G, Gs), member(M, [0, 1]),
                     retrieve_tree(G, K, [human_steps(M)], R) ), Listed),
    findall(G-M-R, ( member(G, Gs), member(M, [0, 1]),
                     retrieve_tree(G, PK, [human_steps(M)], R) ), Prepared),
    kitchen_drop(PK).
test(all_trees_same, Prepared == Listed) :-
    examples, oj_kitchen(K), halved(G),
    kitchen_prepare(K, PK, []),
    findall(T, task_tree(G, K, T), Listed),
    findall(T, task_tree(G, PK, T), Prepared),
    kitchen_drop(PK).
test(unmatched_items, [Us, Ps] == [[node(zester, [], []), course(colander, [dry], [], none)], [1, 3]]) :-
    examples,
    K = [node(orange, [whole], []), node(zester, [], []),
         course(orange, [whole], [], none), course(colander, [dry], [], none)],
    kitchen_prepare(K, PK, []),
    kitchen_unmatched(PK, 3, Us),
    kitchen_unmatched_positions(PK, 3, Ps),
    kitchen_drop(PK).
test(unmatched_by_level, Us == [node(zester, [], [])]) :-
    examples,
    kitchen_prepare([node(orange, [peeled, sideways], []), node(zester, [], [])], PK, []),
    kitchen_unmatched(PK, 1, Us),
    kitchen_drop(PK).
test(dropped, error(existence_error(foon_kitchen, _))) :-
    examples, oj_kitchen(K), halved(G),
    kitchen_prepare(K, PK, []),
    kitchen_drop(PK),
    task_tree(G, PK, _, [method(optimal)]).
test(bad_item, error(type_error(kitchen_item, 42))) :-
    examples,
    kitchen_prepare([42], _, []).
% the course signatures give exactly the objects kitchen_item_matches/3
% accepts, for course items made from every object of the examples
test(course_signatures_agree) :-
    examples,
    findall(N, unit_node(_, _, _, N), Ns0), sort(Ns0, Ns),
    findall(C, ( member(node(L, Ss, Is), Ns), course_variant(node(L, Ss, Is), C) ), Cs0),
    sort(Cs0, Cs),
    foon_retrieval_matching:object_table_(T),
    forall(( member(Level, [1, 2, 3]), member(C, Cs) ),
           ( foon_retrieval_matching:item_keys_(Level, T, C, Fast0, []), sort(Fast0, Fast),
             findall(K, ( member(N, Ns), kitchen_item_matches(Level, C, N),
                          node_key(Level, N, K) ), Slow0), sort(Slow0, Slow),
             assertion(Fast == Slow) )).

:- end_tests(prepared_kitchen).

% course items an object may be written as (and near misses)
course_variant(node(L, Ss, Is), course(Lo, Plain, Is, C)) :-
    downcase_atom(L, Lo),
    include(atom, Ss, Plain0),
    findall(R, ( member(S, Ss), foon_schema:state_relative(S, R) ), Rs),
    (   Plain = Plain0 ; Plain0 = [_|Plain] ; Plain = [extra|Plain0] ),
    (   Rs == [] -> C = none ; member(C, Rs) ; C = none ).

