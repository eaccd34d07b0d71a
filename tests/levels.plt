/*  Tests of kb/core/levels.pl: units and object nodes at the three levels of
    hierarchy and the statistics of Table 3.1.
    Run: swipl -g run_tests -t halt tests/levels.plt

    levels_a.txt + levels_b.txt hold, after duplicates are removed:
      U1 bowl{egg,salt} + whisk --mix--> bowl mixed{egg,salt}
      U2 bowl{egg,milk,salt} + whisk --mix--> bowl mixed{egg,milk,salt}  (U1 at level 2)
      U3 mango whole + knife --slice--> mango sliced
      U4 mango peeled + knife --slice--> mango sliced                  (U3 at level 1)
      U5 mango whole + knife --slice--> mango sliced, mango sliced
      U6 mango whole + knife --dice--> mango sliced
    so 6 units at level 3, 5 at level 2 and 4 at level 1; object nodes:
    bowl, whisk, mango, knife at level 1; bowl contains, bowl mixed,
    whisk clean, knife clean, mango whole, peeled, sliced at level 2; and
    the four bowls with their ingredients instead of two at level 3.
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(plunit_support).

both_(Goal) :- in_store(['levels_a.txt', 'levels_b.txt'], Goal).

:- begin_tests(foon_stats).

test(level_1, S =@= _{level: 1, object_nodes: 4, motion_nodes: 4, total_nodes: 8, units: 4}) :-
    both_(foon_stats(1, S)).

test(level_2, S =@= _{level: 2, object_nodes: 7, motion_nodes: 5, total_nodes: 12, units: 5}) :-
    both_(foon_stats(2, S)).

test(level_3, S =@= _{level: 3, object_nodes: 9, motion_nodes: 6, total_nodes: 15, units: 6}) :-
    both_(foon_stats(3, S)).

test(empty_store, S =@= _{level: 2, object_nodes: 0, motion_nodes: 0, total_nodes: 0, units: 0}) :-
    in_store([], foon_stats(2, S)).

test(stats_follow_loads, [N1, N2] == [4, 6]) :-
    fixture('levels_b.txt', B),
    in_store(['levels_a.txt'],
             ( foon_stats(3, S1), N1 = S1.units,
               load_foon(B),
               foon_stats(3, S2), N2 = S2.units )).

test(bad_level, error(domain_error(foon_level, 4))) :-
    both_(foon_stats(4, _)).

test(level_not_integer, error(type_error(integer, one))) :-
    both_(foon_stats(one, _)).

% what must hold for any FOON: fewer details, fewer (or as many) nodes
test(monotone_in_level) :-
    forall(member(Fs, [['levels_a.txt', 'levels_b.txt'], ['orange_juice.txt'],
                       ['extras.txt', 'label_dialect.txt', 'quoted.txt']]),
           in_store(Fs, ( foon_stats(1, S1), foon_stats(2, S2), foon_stats(3, S3),
                          S1.units =< S2.units, S2.units =< S3.units,
                          S1.object_nodes =< S2.object_nodes,
                          S2.object_nodes =< S3.object_nodes,
                          forall(member(S, [S1, S2, S3]),
                                 ( S.motion_nodes =:= S.units,
                                   S.total_nodes =:= S.object_nodes + S.units )) ))).

:- end_tests(foon_stats).

:- begin_tests(level_unit).

test(representatives, all(L-Us == [1-[1, 3, 5, 6], 2-[1, 3, 4, 5, 6], 3-[1, 2, 3, 4, 5, 6]])) :-
    member(L, [1, 2, 3]),
    both_(findall(U, level_unit(L, U), Us)).

test(unit_class, all(C == [c(1, 2, 1), c(1, 4, 3), c(2, 2, 1)])) :-
    both_(findall(c(L, U, R), ( unit_class(L, U, R), U \== R ), Cs0)),
    msort(Cs0, Cs),
    member(C, Cs).

test(every_unit_has_a_class_at_every_level) :-
    both_(forall(( unit(U, _), member(L, [1, 2, 3]) ),
                 ( aggregate_all(count, unit_class(L, U, _), 1) ))).

test(class_members_are_equal_at_their_level) :-
    both_(forall(( unit_class(L, U, Rep) ),
                 ( unit_level_term(L, U, T), unit_level_term(L, Rep, T) ))).

test(representatives_differ_at_their_level) :-
    in_store(['levels_a.txt', 'levels_b.txt', 'orange_juice.txt', 'extras.txt'],
             forall(member(L, [1, 2, 3]),
                    ( level_terms(L, Ts), sort(Ts, Set), length(Ts, N), length(Set, N) ))).

:- end_tests(level_unit).

:- begin_tests(level_object).

test(level_1, Os == [obj(bowl), obj(knife), obj(mango), obj(whisk)]) :-
    both_(findall(O, level_object(1, O), Os0)),
    msort(Os0, Os).

test(level_2, Os == [obj(bowl, [contains]), obj(bowl, [mixed]), obj(knife, [clean]),
                     obj(mango, [peeled]), obj(mango, [sliced]), obj(mango, [whole]),
                     obj(whisk, [clean])]) :-
    both_(findall(O, level_object(2, O), Os0)),
    msort(Os0, Os).

test(level_3_bowls, Bowls == [obj(bowl, [contains], [egg, milk, salt]),
                              obj(bowl, [contains], [egg, salt]),
                              obj(bowl, [mixed], [egg, milk, salt]),
                              obj(bowl, [mixed], [egg, salt])]) :-
    both_(findall(O, ( level_object(3, O), O = obj(bowl, _, _) ), Bs)),
    msort(Bs, Bowls).

test(counts_agree_with_enumeration) :-
    in_store(['orange_juice.txt', 'extras.txt', 'levels_a.txt'],
             forall(member(L, [1, 2, 3]),
                    ( aggregate_all(count, level_object(L, _), N),
                      level_object_count(L, N) ))).

test(related_object_is_part_of_the_state, N == 2) :-
    % 'orange sliced, on [cutting board]' and 'wheat flour in [cup]'
    % differ from the same labels with other related objects at level 2
    in_store(['label_dialect.txt'],
             aggregate_all(count, level_object(2, obj('wheat flour', _)), N)).

test(bad_level, error(domain_error(foon_level, 0))) :-
    both_(level_object(0, _)).

:- end_tests(level_object).

:- begin_tests(node_key).

test(keys, [K1, K2, K3] == [bowl, bowl-[mixed], node(bowl, [mixed], [egg])]) :-
    N = node(bowl, [mixed], [egg]),
    node_key(1, N, K1), node_key(2, N, K2), node_key(3, N, K3).

test(bad_level, error(domain_error(foon_level, 7))) :-
    node_key(7, node(bowl, [], []), _).

:- end_tests(node_key).
