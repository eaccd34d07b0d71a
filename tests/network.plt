/*  Tests of kb/analysis/network.pl: the one-mode projection and the frequencies.
    Run: swipl -g run_tests -t halt tests/network.plt

    tests/fixtures/analysis/salad.txt holds
      U1 knife clean, onion whole --slice--> knife dirty, onion sliced
      U2 onion sliced, bowl empty --pick-and-place--> bowl contains{onion}
      U3 spoon clean, bowl contains{onion} --stir--> spoon dirty, bowl mixed{onion}
      U4 onion sliced, bowl empty --pick-and-place--> bowl contains{onion,salt}
    U4 is U2 at levels 1 and 2.  At level 1 the projection is
      knife -> onion, onion -> knife, onion -> bowl, spoon -> bowl, bowl -> spoon
    (the self-loops knife -> knife, onion -> onion, bowl -> bowl, spoon ->
    spoon that units give are dropped).
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(plunit_support).

:- dynamic network_salad_file_/1.
:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, 'fixtures/analysis/salad.txt', F),
   retractall(network_salad_file_(_)),
   assertz(network_salad_file_(F)).

network_salad_(Goal) :-
    network_salad_file_(F),
    in_store([F], Goal).

network_node_(L, node(L, [], [])).

:- begin_tests(level_node).

test(level_1, N == node(bowl, [], [])) :-
    level_node(1, node(bowl, [contains], [egg]), N).
test(level_2, N == node(bowl, [contains], [])) :-
    level_node(2, node(bowl, [contains], [egg]), N).
test(level_3, N == node(bowl, [contains], [egg])) :-
    level_node(3, node(bowl, [contains], [egg]), N).
test(bad_level, error(domain_error(foon_level, 4))) :-
    level_node(4, node(bowl, [], []), _).

:- end_tests(level_node).

:- begin_tests(projection).

test(level_1_edges, Edges == [B-S, K-O, O-B, O-K, S-B]) :-
    maplist(network_node_, [bowl, knife, onion, spoon], [B, K, O, S]),
    network_salad_(projection(1, _, Edges)).
test(level_1_nodes, Nodes == [B, K, O, S]) :-
    maplist(network_node_, [bowl, knife, onion, spoon], [B, K, O, S]),
    network_salad_(projection(1, Nodes, _)).
test(no_self_loops) :-
    network_salad_(forall(member(L, [1, 2, 3]),
                  ( projection(L, _, Es), forall(member(F-T, Es), F \== T) ))).
test(level_2_counts, [N, E] == [9, 10]) :-
    network_salad_(( projection(2, Ns, Es), length(Ns, N), length(Es, E) )).
test(level_3_counts, [N, E] == [10, 12]) :-
    network_salad_(( projection(3, Ns, Es), length(Ns, N), length(Es, E) )).
test(level_3_keeps_ingredients) :-
    network_salad_(projection_edge(3, node(bowl, [empty], []), node(bowl, [contains], [onion, salt]))).
test(edge_once, Es == [node(a, [], [])-node(b, [], [])]) :-   % two units, one edge
    text_file("O\ta\nM\tcut\nO\tb\n//\nO\ta\nM\tslice\nO\tb\n//\n", F),
    in_store([F], projection(1, _, Es)).
test(bad_level, error(domain_error(foon_level, 0))) :-
    network_salad_(projection(0, _, _)).
test(bad_level_type, error(type_error(integer, one))) :-
    network_salad_(projection(one, _, _)).
test(empty_store, [Ns, Es] == [[], []]) :-
    in_store([], projection(1, Ns, Es)).

:- end_tests(projection).

:- begin_tests(frequency).

test(motions_level_1, [C, T] == [['pick-and-place'-1, slice-1, stir-1], 3]) :-
    network_salad_(motion_counts(1, C, T)).
test(motions_level_3, [C, T] == [['pick-and-place'-2, slice-1, stir-1], 4]) :-
    network_salad_(motion_counts(3, C, T)).
test(objects_level_1, [Rows, U] == [[counts(B, 2, 2, 2), counts(O, 2, 2, 1),
                                     counts(K, 1, 1, 1), counts(S, 1, 1, 1)], 3]) :-
    maplist(network_node_, [bowl, knife, onion, spoon], [B, K, O, S]),
    network_salad_(object_counts(1, Rows, U)).
test(objects_level_3_bowls, N == 4) :-
    network_salad_(( object_counts(3, Rows, _),
             aggregate_all(count, member(counts(node(bowl, _, _), _, _, _), Rows), N) )).
test(states_level_1, [C, O] == [[clean-2, contains-2, dirty-2, sliced-2,
                                 empty-1, mixed-1, whole-1], 11]) :-
    network_salad_(state_counts(1, C, O)).
test(states_sum_no_more_than_labels) :-
    network_salad_(( state_counts(3, C, O),
             forall(member(_-N, C), N =< O) )).
test(empty_store, [C, T] == [[], 0]) :-
    in_store([], motion_counts(1, C, T)).

:- end_tests(frequency).
