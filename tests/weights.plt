:- use_module('../kb/foon').
:- use_module(library(plunit)).

/*  Tests of kb/core/weights.pl: robot profiles and the rate of a unit. */

:- prolog_load_context(directory, Dir),
   asserta(user:weights_test_dir(Dir)).

path(Rel, Path) :-
    weights_test_dir(Dir),
    atomic_list_concat([Dir, '/', Rel], Path).

% greedy.txt: grill (weighted 0.5) and toast (weighted 0.9), both with bread
toast_foon :-
    current_store(S),
    store_clear(S),
    forall(robot_profile(P), robot_profile_drop(P)),
    path('fixtures/retrieval/greedy.txt', F),
    load_foon(F).

unit_of(Motion, U) :- unit(U, Motion), !.

profile_file(Lines, File) :-
    tmp_file_stream(text, File, Out),
    forall(member(L, Lines), format(Out, "~w~n", [L])),
    close(Out).

drop_all :- forall(robot_profile(P), robot_profile_drop(P)).

:- begin_tests(robot_profile_file, [cleanup(drop_all)]).

test(bundled_nao, Name == nao) :-
    path('../kb/examples/robots/nao.tsv', F),
    load_robot_profile(F, Name).
test(entries, [R, O, D] == [0.01, 0.85, 0.5]) :-
    path('../kb/examples/robots/nao.tsv', F),
    load_robot_profile(F, nao),
    once(robot_profile_entry(nao, rate(cut, R))),
    once(robot_profile_entry(nao, override(pour, squeezer, O))),
    once(robot_profile_entry(nao, default(D))).
test(named, Ps == [a, b]) :-
    drop_all,
    path('../kb/examples/robots/nao.tsv', F),
    load_robot_profile(F, a),
    load_robot_profile(F, b),
    findall(P, robot_profile(P), Ps).
test(later_line_wins, R == 0.7) :-
    profile_file(["pour\t0.2", "# a comment", "", "pour\t0.7"], F),
    load_robot_profile(F, p),
    robot_profile_entry(p, rate(pour, R)).
test(lower_case, R == 0.3) :-
    profile_file(["Pick-And-Place\t0.3"], F),
    load_robot_profile(F, p),
    robot_profile_entry(p, rate('pick-and-place', R)).
test(bad_rate, error(syntax_error(robot_profile(bad_rate("high"))),
                     robot_profile_source(_, 2, "pour\thigh"))) :-
    profile_file(["stir\t0.9", "pour\thigh"], F),
    load_robot_profile(F, p).
test(rate_out_of_range, error(syntax_error(robot_profile(rate_out_of_range("1.5"))), _)) :-
    profile_file(["stir\t1.5"], F),
    load_robot_profile(F, p).
test(one_field, error(syntax_error(robot_profile(fields(["stir 0.9"]))), _)) :-
    profile_file(["stir 0.9"], F),
    load_robot_profile(F, p).
test(atomic, R == 0.9) :-
    profile_file(["stir\t0.9"], F1),
    load_robot_profile(F1, p),
    profile_file(["stir\t0.1", "bad"], F2),
    catch(load_robot_profile(F2, p), _, true),
    robot_profile_entry(p, rate(stir, R)).
test(missing_file, error(existence_error(source_sink, '/no/such/profile.tsv'))) :-
    load_robot_profile('/no/such/profile.tsv', _).
test(add_entries, [R, D] == [0.4, 0.2]) :-
    robot_profile_add(q, [rate(grill, 0.4), default(0.2)]),
    robot_profile_entry(q, rate(grill, R)),
    robot_profile_entry(q, default(D)).
test(add_bad_rate, error(domain_error(success_rate, 2))) :-
    robot_profile_add(q, [rate(grill, 2)]).

:- end_tests(robot_profile_file).

:- begin_tests(unit_rate, [setup(toast_foon), cleanup(drop_all)]).

test(foon_weights, [G, T] == [0.5, 0.9]) :-
    unit_of(grill, UG), unit_of(toast, UT),
    unit_rate(none, UG, G),
    unit_rate(none, UT, T).
test(motion_rate, R == 0.3) :-
    robot_profile_add(r, [rate(grill, 0.3)]),
    unit_of(grill, U),
    unit_rate(r, U, R).
test(override_lowest_wins, R == 0.1) :-
    robot_profile_add(r, [rate(grill, 0.3), override(grill, bread, 0.2), override(grill, grill, 0.1)]),
    unit_of(grill, U),
    unit_rate(r, U, R).
test(override_other_object, R == 0.3) :-
    robot_profile_add(r, [rate(grill, 0.3), override(grill, cheese, 0.2)]),
    unit_of(grill, U),
    unit_rate(r, U, R).
test(foon_weight_before_default, R == 0.9) :-
    robot_profile_add(r, [default(0.2)]),
    unit_of(toast, U),
    unit_rate(r, U, R).
test(default, R == 0.2) :-
    robot_profile_add(r, [default(0.2)]),
    current_store(S), store_clear(S),
    path('fixtures/retrieval/cycle.txt', F), load_foon(F),
    unit_of(mix, U),
    unit_rate(r, U, R).
test(assumed_one, R == 1.0) :-
    robot_profile_add(r, []),
    current_store(S), store_clear(S),
    path('fixtures/retrieval/cycle.txt', F), load_foon(F),
    unit_of(mix, U),
    unit_rate(r, U, R).
test(source, Src == override(grill, 0.1)) :-
    toast_foon,
    robot_profile_add(r, [override(grill, grill, 0.1)]),
    unit_of(grill, U),
    unit_rate_source(r, U, Src).
test(human_default_one, H == 1.0) :-
    toast_foon,
    unit_of(grill, U),
    unit_human_rate(none, U, H).
test(human_ignores_foon_weights, H == 0.6) :-
    robot_profile_add(h, [default(0.6)]),
    unit_of(grill, U),
    unit_human_rate(h, U, H).
test(profiles_coexist, [A, B] == [0.3, 0.8]) :-
    robot_profile_add(r1, [rate(grill, 0.3)]),
    robot_profile_add(r2, [rate(grill, 0.8)]),
    unit_of(grill, U),
    unit_rate(r1, U, A),
    unit_rate(r2, U, B).
test(profiles_per_store, Ps == []) :-
    robot_profile_add(r1, [rate(grill, 0.3)]),
    store_create(other_store),
    with_store(other_store, findall(P, robot_profile(P), Ps)).
test(unknown_profile, error(existence_error(robot_profile, nobody))) :-
    unit_of(grill, U),
    unit_rate(nobody, U, _).
test(unknown_unit, error(existence_error(foon_unit, 999))) :-
    unit_rate(none, 999, _).
test(retrieval_uses_profile, Ms == [grill]) :-
    toast_foon,
    robot_profile_add(weak_toaster, [rate(toast, 0.1), rate(grill, 0.8)]),
    task_tree(node(bread, [toasted], []),
              [node(bread, [sliced], []), node(grill, [on], []), node(toaster, [on], [])],
              tree(Us, _, _), [method(optimal), robot(weak_toaster)]),
    maplist([X, M]>>unit(X, M), Us, Ms).

:- end_tests(unit_rate).

% timed.txt-like FOON written on the fly: one unit with times, one without
timed_foon :-
    current_store(S),
    store_clear(S),
    drop_all,
    profile_file(["O\tbread", "S\tsliced", "O\tgrill", "S\ton",
                  "M\tgrill\t0:50\t1:05", "O\tbread", "S\ttoasted", "//",
                  "O\tbread", "S\tsliced", "O\ttoaster", "S\ton",
                  "M\ttoast\tAssumed\tAssumed", "O\tbread", "S\ttoasted", "//"], F0),
    file_name_extension(F0, txt, F),
    rename_file(F0, F),
    load_foon(F).

:- begin_tests(unit_duration, [setup(timed_foon), cleanup(drop_all)]).

test(header_and_columns, Es == [rate(grill, 0.9), duration(grill, 12.0),
                                override(grill, bread, 0.5), duration(grill, bread, 30.0),
                                duration(toast, 8.0), default(0.5),
                                default_duration(20.0)]) :-
    profile_file(["# a timed profile", "motion\trate\tduration", "grill\t0.9\t12",
                  "grill\tbread\t0.5\t30", "toast\t-\t8", "*\t0.5\t20"], F),
    load_robot_profile(F, p),
    findall(E, robot_profile_entry(p, E), Es).
test(without_header_three_fields_are_an_override, Es == [override(grill, '0.9', 0.5)]) :-
    profile_file(["grill\t0.9\t0.5"], F),
    load_robot_profile(F, p),
    findall(E, robot_profile_entry(p, E), Es).
test(bad_duration, error(syntax_error(robot_profile(bad_duration("soon"))),
                         robot_profile_source(_, 2, _))) :-
    profile_file(["motion\trate\tduration", "grill\t0.9\tsoon"], F),
    load_robot_profile(F, p).
test(too_many_fields, error(syntax_error(robot_profile(duration_fields(_))), _)) :-
    profile_file(["motion\trate\tduration", "grill\ta\tb\tc\td"], F),
    load_robot_profile(F, p).
test(foon_times, D == 15.0) :-
    unit_of(grill, U),
    unit_duration(none, U, D).
test(assumed_times_give_none, fail) :-
    unit_of(toast, U),
    unit_duration(none, U, _).
test(profile_motion_before_foon, D == 12.0) :-
    robot_profile_add(p, [duration(grill, 12)]),
    unit_of(grill, U),
    unit_duration(p, U, D).
test(slowest_override, S == override(bread, 30.0)) :-
    robot_profile_add(p, [duration(grill, 12), duration(grill, bread, 30),
                          duration(grill, grill, 3)]),
    unit_of(grill, U),
    unit_duration_source(p, U, S).
test(foon_before_default, [A, B] == [15.0, 20.0]) :-
    robot_profile_add(p, [default_duration(20)]),
    unit_of(grill, G), unit_duration(p, G, A),
    unit_of(toast, T), unit_duration(p, T, B).
test(durations_do_not_change_rates, R == 0.4) :-
    robot_profile_add(p, [duration(grill, 12), rate(grill, 0.4)]),
    unit_of(grill, U),
    unit_rate(p, U, R).
test(bad_entry, error(domain_error(duration, -1))) :-
    robot_profile_add(p, [duration(grill, -1)]).

:- end_tests(unit_duration).
