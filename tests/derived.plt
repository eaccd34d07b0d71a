/*  Tests of kb/generalize/derived.pl: the identity of unit terms (unit_term_key/2),
    by which expansion and generalization trace units to their origins.
    Run: swipl -g run_tests -t halt tests/derived.plt
*/
:- use_module('../kb/generalize/derived').
:- use_module(library(plunit)).

:- begin_tests(unit_term_key).

knife_(Flags, obj(knife, [clean], [], Flags)).
orange_(States, obj(orange, States, [], [])).

test(order_and_flags_do_not_matter, K1 == K2) :-
    knife_([flag(1)], Knife1), knife_([], Knife2),
    orange_([whole, on(board)], O1), orange_([on(board), whole], O2),
    orange_([halved], H),
    unit_term_key(unit(cut, [O1, Knife1], [H], [time('0:01', '0:02')]), K1),
    unit_term_key(unit(cut, [Knife2, O2], [H], []), K2).

test(states_matter, [true(K1 \== K2)]) :-
    orange_([whole], W), orange_([peeled], P), orange_([halved], H),
    unit_term_key(unit(cut, [W], [H], []), K1),
    unit_term_key(unit(cut, [P], [H], []), K2).

test(inputs_are_not_outputs, [true(K1 \== K2)]) :-
    orange_([whole], W), orange_([halved], H),
    unit_term_key(unit(cut, [W], [H], []), K1),
    unit_term_key(unit(cut, [H], [W], []), K2).

:- end_tests(unit_term_key).
