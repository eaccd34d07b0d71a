:- use_module('../kb/foon').
:- use_module(library(plunit)).

/*  Tests of kb/execution/team.pl: the most probable tree and assignment for a team. */

:- prolog_load_context(directory, Dir),
   asserta(user:team_test_dir(Dir)).

potato_foon :-
    current_store(S),
    store_clear(S),
    forall(robot_profile(P), robot_profile_drop(P)),
    team_test_dir(Dir),
    atomic_list_concat([Dir, '/../kb/examples/weighted/mashed_potato_fig7_3.txt'], F),
    load_foon(F),
    robot_profile_add(a, [rate(wash, 0.9), rate(peel, 0.2), rate(mash, 0.3), rate(boil, 0.9)]),
    robot_profile_add(b, [rate(wash, 0.5), rate(peel, 0.9), rate(mash, 0.95), rate(boil, 0.1)]).

kitchen([node(potato, [whole], []), node(faucet, [on], []), node(peeler, [clean], []),
         node(masher, [clean], []), node(pot, [contains, on(stove)], [water]),
         node(fork, [clean], [])]).

goal(node(potato, [mashed], [])).

motions(Units, Ms) :- maplist([U, M]>>unit(U, M), Units, Ms).

:- begin_tests(team_tree, [setup(potato_foon)]).

test(no_limits_best_performer_per_step, [Ms, Names, P] =@= [[wash, peel, mash], [ra, rb, rb], P]) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(ra, robot, a, inf), performer(rb, robot, b, inf)],
              team_tree(Us, P, Names, best), []),
    motions(Us, Ms),
    abs(P - 0.9 * 0.9 * 0.95) < 1e-9.
test(human_budget, [Names, How] == [[ra, human, rb], budget]) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(ra, robot, a, inf), performer(rb, robot, b, inf),
                     performer(human, human, none, 1)],
              team_tree(_, P, Names, How), []),
    abs(P - 0.9 * 0.95) < 1e-9.
test(robot_limits_enumerate, [Ms, Names] == [[wash, boil, mash], [ra, ra, rb]]) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(ra, robot, a, 2), performer(rb, robot, b, 1)],
              team_tree(Us, _, Names, enumeration), []),
    motions(Us, Ms).
test(limits_that_do_not_bind, [Ms, Names, How] == [[wash, peel, mash], [ra, rb, rb], bound]) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(ra, robot, a, inf), performer(rb, robot, b, 2)],
              team_tree(Us, P, Names, How), []),
    motions(Us, Ms),
    abs(P - 0.9 * 0.9 * 0.95) < 1e-9.
test(infeasible_limits, R == no_assignment) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(ra, robot, a, 1), performer(rb, robot, b, 1)], R, []).
test(missing, R = missing([_|_])) :-
    goal(G),
    team_tree(G, [], [performer(ra, robot, a, inf)], R, []).
test(bad_team, error(domain_error(team, _))) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(x, robot, a, inf), performer(x, robot, b, inf)], _, []).
test(bad_performer, error(type_error(team_performer, performer(x, cyborg, a, inf)))) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(x, cyborg, a, inf)], _, []).
test(unknown_profile, error(existence_error(robot_profile, nobody))) :-
    goal(G), kitchen(K),
    team_tree(G, K, [performer(x, robot, nobody, inf)], _, []).

:- end_tests(team_tree).

:- begin_tests(team_assignment, [setup(potato_foon)]).

test(caps_respected, [Names, P] == [[ra, rb, ra], P]) :-
    unit(W, wash), unit(Pe, peel), unit(M, mash), !,
    team_assignment([performer(ra, robot, a, inf), performer(rb, robot, b, 1)],
                    [W, Pe, M], Names, P),
    abs(P - 0.9 * 0.9 * 0.3) < 1e-9.
test(human_takes_at_most_n_minus_1, Names == [human, ra]) :-
    unit(W, wash), unit(Pe, peel), !,
    team_assignment([performer(ra, robot, a, inf), performer(human, human, none, 5)],
                    [Pe, W], Names, _).
test(no_assignment, fail) :-
    unit(W, wash), unit(Pe, peel), !,
    team_assignment([performer(ra, robot, a, 1)], [W, Pe], _, _).

:- end_tests(team_assignment).

:- begin_tests(best_of_profile, [setup(potato_foon)]).

test(max_of_members, R == 0.9) :-
    robot_profile_best_of(ab, [robot(a), robot(b)]),
    unit(U, peel), !,
    unit_rate(ab, U, R).
test(same_members_no_new_version, V1 == V2) :-
    robot_profile_best_of(ab, [robot(a), robot(b)]),
    robot_profile_version(ab, V1),
    robot_profile_best_of(ab, [robot(a), robot(b)]),
    robot_profile_version(ab, V2).
test(human_member, R == 1.0) :-
    robot_profile_best_of(ah, [robot(a), human(none)]),
    unit(U, peel), !,
    unit_rate(ah, U, R).
test(bad_member, error(type_error(best_of_member, foo(a)))) :-
    robot_profile_best_of(x, [foo(a)]).
test(empty, error(domain_error(best_of_members, []))) :-
    robot_profile_best_of(x, []).

:- end_tests(best_of_profile).
