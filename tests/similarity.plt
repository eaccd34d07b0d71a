/*  Tests of kb/generalize/similarity.pl: the rules over cached scores and overrides.
    Run: swipl -g run_tests -t halt tests/similarity.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).

sim_cache_ :-
    add_similarities(t_src, [[kale, lettuce, 0.86], [onion, scallion, 0.94],
                             [knife, scissors, 0.92], [kale, scissors, 0.36],
                             s(honey, sugar, 0.9)]).

sim_uncache_ :-
    clear_similarities(t_src),
    clear_overrides.

% The overrides are global to the Prolog process (Python may have put the
% user's there): each unit saves them, starts without any and restores them.
sim_save_overrides_ :-
    findall(X-Y-S, ( similarity_override(X, Y, S), X @< Y ), Saved),
    nb_setval(saved_overrides, Saved),
    clear_overrides.

sim_restore_overrides_ :-
    clear_overrides,
    nb_getval(saved_overrides, Saved),
    forall(member(X-Y-S, Saved), add_override(X, Y, S)).

:- begin_tests(similarity, [setup((sim_save_overrides_, sim_cache_)), cleanup((sim_uncache_, sim_restore_overrides_))]).

test(cached, S == 0.86) :-
    similarity(t_src, kale, lettuce, S).
test(symmetric) :-
    forall(member(X-Y, [kale-lettuce, onion-scallion, knife-scissors, kale-scissors,
                        honey-sugar, kale-zorblax]),
           ( similarity(t_src, X, Y, S1),
             similarity(t_src, Y, X, S2),
             S1 == S2 )).
test(itself, S == 1.0) :-
    similarity(t_src, zorblax, zorblax, S).
test(itself_every_label) :-
    forall(member(L, [kale, lettuce, 'cutting board']), similarity(t_src, L, L, 1.0)).
test(unknown_is_zero, S == 0.0) :-
    similarity(t_src, kale, zorblax, S).
test(other_source_is_zero, S == 0.0) :-
    similarity(t_other, kale, lettuce, S).
test(override_wins, [S-S2 == 0.1-0.1, cleanup(clear_overrides)]) :-
    add_override(lettuce, kale, 0.1),
    similarity(t_src, kale, lettuce, S),
    similarity(t_src, lettuce, kale, S2).
test(override_for_unknown, [S == 0.8, cleanup(clear_overrides)]) :-
    add_override('corn starch', flour, 0.8),
    similarity(t_other, flour, 'corn starch', S).
test(overrides_source, [S1-S2 == 0.0-0.7, cleanup(clear_overrides)]) :-
    add_override(salt, 'sea salt', 0.7),
    similarity(overrides, kale, lettuce, S1),
    similarity(overrides, salt, 'sea salt', S2).
test(replace_score, [S == 0.5, cleanup(add_similarity(t_src, kale, lettuce, 0.86))]) :-
    add_similarity(t_src, lettuce, kale, 0.5),
    similarity(t_src, kale, lettuce, S).
test(replace_score_once, [N-S1-S2-C == 5-0.5-0.5-1,
                          cleanup(add_similarity(t_src, kale, lettuce, 0.86))]) :-
    add_similarity(t_src, lettuce, kale, 0.5),
    add_similarity(t_src, kale, lettuce, 0.5),      % the same score again: no second fact
    similarity_count(t_src, N),
    similarity(t_src, kale, lettuce, S1),
    similarity(t_src, lettuce, kale, S2),
    aggregate_all(count, similar_label(t_src, kale, 0.0, lettuce, _), C).
test(count, N == 5) :-
    similarity_count(t_src, N).
test(current_source, [S == 0.94, cleanup(set_similarity_source(Old))]) :-
    similarity_source(Old),
    set_similarity_source(t_src),
    similarity(scallion, onion, S).
test(bad_score, error(domain_error(similarity_score, 1.5))) :-
    add_similarity(t_src, a, b, 1.5).
test(bad_label, error(type_error(atom, "kale"))) :-
    similarity(t_src, "kale", lettuce, _).

:- end_tests(similarity).

:- begin_tests(similar_label, [setup((sim_save_overrides_, sim_cache_)), cleanup((sim_uncache_, sim_restore_overrides_))]).

test(above_threshold, all(Y-S == [lettuce-0.86])) :-
    similar_label(t_src, kale, 0.8, Y, S).
test(low_threshold, set(Y == [lettuce, scissors])) :-
    similar_label(t_src, kale, 0.0, Y, _).
test(from_either_side, all(Y == [kale])) :-
    similar_label(t_src, lettuce, 0.5, Y, _).
test(override_replaces_score, [all(Y-S == [scissors-0.36]), cleanup(clear_overrides)]) :-
    add_override(kale, lettuce, 0.2),
    similar_label(t_src, kale, 0.3, Y, S).
test(bad_threshold, error(domain_error(similarity_threshold, 2))) :-
    similar_label(t_src, kale, 2, _, _).

:- end_tests(similar_label).
