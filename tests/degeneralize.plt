/*  Tests of kb/generalize/degeneralize.pl: concrete kitchen objects for the category
    slots of a task tree found in FOON-GEN.
    Run: swipl -g run_tests -t halt tests/degeneralize.plt
*/
:- use_module('../kb/foon').
:- use_module('../kb/generalize/degeneralize').
:- use_module(library(plunit)).
:- use_module(library(lists)).

:- dynamic dg_test_dir_/1.
:- prolog_load_context(directory, Dir),
   retractall(dg_test_dir_(_)),
   assertz(dg_test_dir_(Dir)).

dg_gen_(Reg, Gen, Rel) :-
    dg_test_dir_(Dir),
    directory_file_path(Dir, Rel, File),
    store_create(Reg),
    store_clear(Reg),
    with_store(Reg, ( load_foon(File), generalize_store(Gen) )).

dg_drop_(Stores) :- forall(member(S, Stores), store_drop(S)).

dg_salad_units_(Us) :-
    with_store(dg_gen, ( unit(U1, chop), unit(U2, 'pick-and-place'), unit(U3, mix) )),
    Us = [U1, U2, U3].

dg_kitchen_(Veg, [node(Veg, [whole, on('cutting board')], []),
               node(knife, [clean], []),
               node(bowl, [contains], [cucumber, tomato]),
               node(spoon, [clean], [])]).

dg_goal_(node(salad, [mixed, in(bowl)], [])).

:- begin_tests(degeneralize_salad,
               [ setup(dg_gen_(dg_reg, dg_gen, '../kb/examples/kale_salad.txt')),
                 cleanup(dg_drop_([dg_reg, dg_gen]))
               ]).

test(lettuce_fills_the_leafy_slot, L == lettuce) :-
    dg_salad_units_(Us), dg_kitchen_(lettuce, K), dg_goal_(G),
    with_store(dg_gen, once(degeneralize(Us, G, K, Fills, _))),
    memberchk(fill(node('leafy vegetables', [whole, on('work surfaces')], []), L, kitchen), Fills).
test(only_kitchen_objects) :-
    dg_salad_units_(Us), dg_kitchen_(lettuce, K), dg_goal_(G),
    with_store(dg_gen, once(degeneralize(Us, G, K, Fills, _))),
    forall(member(fill(_, L, kitchen), Fills), memberchk(node(L, _, _), K)).
test(goal_slot, L == salad) :-
    dg_salad_units_(Us), dg_kitchen_(lettuce, K), dg_goal_(G),
    with_store(dg_gen, once(degeneralize(Us, G, K, Fills, _))),
    memberchk(fill(node(salads, _, _), L, goal), Fills).
test(concrete_steps, Last == [node(spoon, [dirty], []), node(salad, [mixed, in(bowl)], [])]) :-
    dg_salad_units_(Us), dg_kitchen_(lettuce, K), dg_goal_(G),
    with_store(dg_gen, once(degeneralize(Us, G, K, _, Steps))),
    Steps = [step(_, chop, _, [_, node(lettuce, [chopped, on('cutting board')], [])]),
             step(_, 'pick-and-place', _, [node(bowl, [contains], [cucumber, lettuce, tomato])]),
             step(_, mix, _, Last)].
test(refused_without_a_leafy_vegetable, fail) :-
    dg_salad_units_(Us), dg_kitchen_(carrot, K), dg_goal_(G),
    with_store(dg_gen, degeneralize(Us, G, K, _, _)).
test(refused_in_wrong_states, fail) :-
    dg_salad_units_(Us), dg_goal_(G),
    K = [node(lettuce, [chopped], []), node(knife, [clean], []),
         node(bowl, [contains], [cucumber, tomato]), node(spoon, [clean], [])],
    with_store(dg_gen, degeneralize(Us, G, K, _, _)).
test(each_candidate_on_backtracking, all(L == [kale, lettuce])) :-
    dg_salad_units_(Us), dg_goal_(G),
    K = [node(kale, [whole, on('cutting board')], []),
         node(lettuce, [whole, on('cutting board')], []),
         node(knife, [clean], []), node(bowl, [contains], [cucumber, tomato]),
         node(spoon, [clean], [])],
    with_store(dg_gen, degeneralize(Us, G, K, Fills, _)),
    memberchk(fill(node('leafy vegetables', [whole, _], []), L, kitchen), Fills).
test(not_generalized, error(existence_error(generalized_store, dg_reg))) :-
    with_store(dg_reg, degeneralize([1], node(salad, [], []), [], _, _)).

:- end_tests(degeneralize_salad).

:- begin_tests(degeneralize_knowledge,
               [ setup(dg_gen_(dg_oj, dg_oj_gen, '../kb/examples/orange_juice_squeezing.txt')),
                 cleanup(dg_drop_([dg_oj, dg_oj_gen]))
               ]).

test(made_on_the_way, [L-J == 'orange juice'-['orange juice'], nondet]) :-
    with_store(dg_oj_gen, unit(U, squeeze)),
    K = [node(squeezer, [clean, on(surface)], []), node(orange, [halved, on('cutting board')], [])],
    Goal = node(squeezer, [contains, on(surface)], ['orange juice']),
    with_store(dg_oj_gen, degeneralize([U], Goal, K, Fills, [step(_, _, _, Outs)])),
    memberchk(fill(node(beverages, [in('food preparation tools')], []), L, knowledge), Fills),
    memberchk(node(squeezer, [contains, on(surface)], J), Outs).

:- end_tests(degeneralize_knowledge).
