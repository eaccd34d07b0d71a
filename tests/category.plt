/*  Tests of kb/generalize/category.pl: membership, the category hierarchy, generalized
    nodes and units, compression of a small fixture and its statistics.
    Run: swipl -g run_tests -t halt tests/category.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).

% the folder of this file, noted while it loads
:- dynamic cat_test_dir_/1.
:- prolog_load_context(directory, Dir),
   retractall(cat_test_dir_(_)),
   assertz(cat_test_dir_(Dir)).

cat_fixture_(File) :-
    cat_test_dir_(Dir),
    directory_file_path(Dir, 'fixtures/generalize/greens_and_sweets.txt', File).

cat_examples_(Dir) :-
    cat_test_dir_(TDir),
    directory_file_path(TDir, '../kb/examples', Dir).

cat_load_fixture_(S) :-
    store_create(S),
    store_clear(S),
    cat_fixture_(F),
    with_store(S, load_foon(F)).

cat_drop_(S) :- store_drop(S).

cat_tmp_facts_(Facts, File) :-
    tmp_file_stream(text, File, Out),
    forall(member(F, Facts), format(Out, "~q.~n", [F])),
    close(Out).

:- begin_tests(category_membership).

test(direct, C == 'leafy vegetables') :-
    object_category(lettuce, C).
test(hierarchy, set(C == [foods, 'leafy vegetables', produce, vegetables])) :-
    in_category(kale, C).
test(not_member, fail) :-
    in_category(knife, vegetables).
test(same_category, C == 'leafy vegetables') :-
    same_category(kale, lettuce, C).
test(same_label_is_not_a_pair, fail) :-
    same_category(kale, kale, _).
test(at_most_one_category) :-
    forall(object_category(L, C1),
           \+ ( object_category(L, C2), C2 \== C1 )).
test(named_categories) :-
    forall(member(C, [spices, 'open containers', condiments, vegetables,
                      'leafy vegetables', 'root vegetables', cutlery,
                      'eating utensils', fruits, meats, dairy, liquids,
                      cookware, appliances]),
           category(C)).
test(no_category_is_a_label) :-
    forall(object_category(_, C), \+ object_category(C, _)).
test(no_label_of_examples_left_out, Ls == []) :-
    cat_examples_(Dir),
    directory_file_path(Dir, weighted, Weighted),
    store_create(cat_examples),
    store_clear(cat_examples),
    with_store(cat_examples, ( load_foon(Dir), load_foon(Weighted),
                               findall(L, uncategorised_label(L), Ls) )),
    store_drop(cat_examples).

:- end_tests(category_membership).

:- begin_tests(category_files, [cleanup(reset_categories)]).

test(conflict, [error(permission_error(categorise, foon_label, lettuce)),
                setup(cat_tmp_facts_([object_category(lettuce, fruits)], F)),
                cleanup(delete_file(F))]) :-
    load_categories(F).
test(same_again_adds_nothing, [N1 == N0,
                               setup(cat_tmp_facts_([object_category(lettuce, 'leafy vegetables')], F)),
                               cleanup(delete_file(F))]) :-
    aggregate_all(count, object_category(_, _), N0),
    load_categories(F),
    aggregate_all(count, object_category(_, _), N1).
test(cycle_terminates, [set(A == [ca, cb]),
                        setup(cat_tmp_facts_([category_parent(ca, cb), category_parent(cb, ca)], F)),
                        cleanup(delete_file(F))]) :-
    load_categories(F),
    category_ancestor(ca, A).
test(new_member, [C == 'leafy vegetables',
                  setup(cat_tmp_facts_([object_category(arugula, 'leafy vegetables')], F)),
                  cleanup(delete_file(F))]) :-
    load_categories(F),
    once(same_category(arugula, kale, C)).
test(missing_file, error(existence_error(source_sink, 'no/such/file.pl'))) :-
    load_categories('no/such/file.pl').
test(bad_fact, [error(type_error(category_fact, oops)),
                setup(cat_tmp_facts_([oops], F)),
                cleanup(delete_file(F))]) :-
    load_categories(F).

:- end_tests(category_files).

:- begin_tests(generalize_node).

test(label_and_relative, G == node('leafy vegetables', [whole, on('work surfaces')], [])) :-
    generalize_node(node(lettuce, [whole, on('cutting board')], []), G).
test(ingredients_merge, G == node('open containers', [contains], [spices])) :-
    generalize_node(node(bowl, [contains], [salt, 'black pepper']), G).
test(uncategorised_stays, G == node(zorblax, [whole], [])) :-
    generalize_node(node(zorblax, [whole], []), G).

:- end_tests(generalize_node).

:- begin_tests(compression, [setup(cat_load_fixture_(cat_reg)),
                             cleanup((cat_drop_(cat_reg), cat_drop_(cat_gen)))]).

test(units_merge, N == 4) :-
    with_store(cat_reg, generalize_store(cat_gen)),
    with_store(cat_gen, aggregate_all(count, unit(_, _), N)).
test(origins, Origins == [1, 2]) :-
    with_store(cat_reg, generalize_store(cat_gen)),
    with_store(cat_gen,
               ( unit(G, chop),
                 findall(R, gen_unit_origin(G, R), Origins0) )),
    msort(Origins0, Origins).
test(generalized_unit, Ins == [obj(cutlery, [clean], [], [flag(1)]),
                               obj('leafy vegetables', [whole, on('work surfaces')], [], [flag(0)])]) :-
    with_store(cat_reg, generalized_unit(2, unit(chop, Ins, _, _))).
test(stats, [R3-G3-Unc == 5-4-[]]) :-
    with_store(cat_reg, generalize_store(cat_gen)),
    compression_stats(cat_reg, cat_gen, S),
    R3 = S.levels.'3'.regular.units,
    G3 = S.levels.'3'.general.units,
    Unc = S.uncategorised.
test(fewer_labels) :-
    with_store(cat_reg, generalize_store(cat_gen)),
    compression_stats(cat_reg, cat_gen, S),
    S.general_labels < S.regular_labels.
test(into_itself, error(permission_error(generalize, foon_store, cat_reg))) :-
    with_store(cat_reg, generalize_store(cat_reg)).
test(uncategorised, [Ls == [zorblax],
                     setup(( store_create(cat_unc), store_clear(cat_unc) )),
                     cleanup(store_drop(cat_unc))]) :-
    Unit = unit(stir, [obj(zorblax, [whole], [], []), obj(spoon, [clean], [], [])],
                [obj(zorblax, [stirred], [], [])], []),
    with_store(cat_unc, ( commit_parsed(t, foon([Unit], []), _),
                          findall(L, uncategorised_label(L), Ls) )).

:- end_tests(compression).
