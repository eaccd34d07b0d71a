:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(plunit_support, [in_store/2]).

/*  Tests of kb/execution/semantics.pl.  Fixture FOONs are in tests/fixtures/semantics/;
    run with  swipl -g run_tests -t halt tests/semantics.plt
*/

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, 'fixtures/semantics', F),
   asserta(user:semantics_fixture_dir(F)).

sem(Name, Path) :-
    user:semantics_fixture_dir(D),
    directory_file_path(D, Name, Path).

% in_sem(+Fixture, :Goal): Goal in a fresh store holding the fixture
in_sem(Name, Goal) :-
    sem(Name, Path),
    in_store([Path], Goal).

items(Nodes, Items) :- maplist([N, item(N, 1)]>>true, Nodes, Items).

unit_by(Motion, Out, U) :-
    unit(U, Motion), unit_outputs(U, Outs), memberchk(Out, Outs).

knife_kitchen([node(tomato, [whole], []), node(knife, [clean], []), node(butter, [soft], []),
               node(bread, [plain], []), node(plate, [empty], [])]).
salad_kitchen([node(tomato, [whole], []), node(onion, [whole], []), node(knife, [clean], []),
               node(bowl, [empty], []), node(sink, [on], [])]).

:- begin_tests(step_effects).

test(kept_changed_added) :-
    step_effects(3, [node(tomato, [whole], []), node(knife, [clean], []), node(board, [], [])],
                 [node(tomato, [sliced], []), node(knife, [dirty], []), node(board, [], [])], E),
    E = effects(Needs, Keeps, Changes, Adds),
    assertion(Needs == [node(tomato, [whole], []), node(knife, [clean], []), node(board, [], [])]),
    assertion(Keeps == [node(board, [], [])]),
    assertion(Changes == [change(node(tomato, [whole], []), node(tomato, [sliced], [])),
                          change(node(knife, [clean], []), node(knife, [dirty], []))]),
    assertion(Adds == [node(tomato, [sliced], []), node(knife, [dirty], [])]).

test(vanished_input_kept) :-
    step_effects(3, [node(spoon, [], []), node(tea, [plain], [])],
                 [node(tea, [sweet], [])], effects(_, Keeps, _, _)),
    assertion(Keeps == [node(spoon, [], [])]).

test(level_one_keeps_relabelled_states) :-
    step_effects(1, [node(knife, [clean], [])], [node(knife, [dirty], [])],
                 effects(_, Keeps, Changes, Adds)),
    assertion(Keeps == [node(knife, [clean], [])]),
    assertion(Changes == []), assertion(Adds == []).

test(bad_level, [error(type_error(_, 4))]) :-
    step_effects(4, [], [], _).

:- end_tests(step_effects).

:- begin_tests(state).

test(two_bowls_count) :-
    B = node(bowl, [empty], []),
    kitchen_state(3, [item(B, 1), item(B, 1)], [], S0),
    step_effects(3, [node(egg, [whole], []), B], [node(bowl, [egg], [])], E),
    state_apply(3, S0, E, S1, Added, Removed),
    assertion(Added == [node(bowl, [egg], [])]),
    assertion(Removed == []),
    state_items(S1, Items),
    assertion(memberchk(item(B, 1), Items)),
    state_apply(3, S1, E, S2, _, Removed2),
    assertion(Removed2 == [B]),
    assertion(\+ state_has(3, S2, B)).

test(unlimited_never_runs_out) :-
    W = node(water, [in(faucet)], []),
    kitchen_state(3, [item(W, inf)], [], S0),
    step_effects(3, [W], [node(water, [in(pot)], [])], E),
    state_apply(3, S0, E, S1, _, Removed),
    assertion(Removed == []),
    assertion(state_has(3, S1, W)),
    state_missing(3, S1, E, Missing),
    assertion(Missing == []).

test(course_item_enters_as_the_node_it_stands_for) :-
    N = node(onion, [whole, in(bowl)], []),
    kitchen_state(3, [item(course(onion, [whole], [], bowl), 1)], [N], S),
    assertion(state_has(3, S, N)).

:- end_tests(state).

:- begin_tests(executable_units).

test(knife_orderable) :-
    in_sem('knife.txt', (
        unit_by(cut, node(tomato, [sliced], []), Cut),
        unit_by(spread, node(bread, [buttered], []), Spread),
        unit_by(assemble, node(sandwich, [assembled], []), Asm),
        knife_kitchen(K), items(K, Items),
        executable_units([Cut, Spread, Asm], Items, [node(sandwich, [assembled], [])], [], R),
        % the given order stalls; the conflict names the knife
        maplist([U, s(U, E)]>>unit_effects(3, U, E), [Cut, Spread, Asm], Steps),
        kitchen_state(3, Items, [], S0),
        order_conflict(3, Steps, S0, [], C),
        conflict_text(C, Text) )),
    assertion(R == ordered([Spread, Cut, Asm])),
    assertion(C = conflict(2, Spread, node(knife, [clean], []), 1, Cut, node(knife, [dirty], []))),
    assertion(sub_string(Text, _, _, _, "needs knife [clean], which step 1")).

test(restoring_unit_added) :-
    in_sem('restore.txt', (
        unit_by(cut, node(tomato, [sliced], []), C1),
        unit_by(cut, node(onion, [sliced], []), C2),
        unit_by(mix, node(salad, [mixed], []), Mix),
        unit_by(wash, node(knife, [clean], []), Wash),
        salad_kitchen(K), items(K, Items),
        executable_units([C1, C2, Mix], Items, [node(salad, [mixed], [])], [], R) )),
    assertion(R == repaired([C1, Wash, C2, Mix], [Wash])).

test(no_repair_asked) :-
    in_sem('restore.txt', (
        unit_by(cut, node(tomato, [sliced], []), C1),
        unit_by(cut, node(onion, [sliced], []), C2),
        unit_by(mix, node(salad, [mixed], []), Mix),
        salad_kitchen(K), items(K, Items),
        executable_units([C1, C2, Mix], Items, [], [repair(false)], R) )),
    assertion(R = conflict(conflict(2, C2, node(knife, [clean], []), 1, C1, _))).

test(impossible_conflict) :-
    in_sem('impossible.txt', (
        unit_by(cut, node(tomato, [sliced], []), C1),
        unit_by(cut, node(onion, [sliced], []), C2),
        unit_by(mix, node(salad, [mixed], []), Mix),
        salad_kitchen(K), items(K, Items),
        executable_units([C1, C2, Mix], Items, [], [], R),
        R = conflict(C), conflict_text(C, Text) )),
    assertion(C = conflict(2, C2, node(knife, [clean], []), 1, C1, node(knife, [dirty], []))),
    assertion(sub_string(Text, _, _, _, "changes into knife [dirty]")).

test(unlimited_water) :-
    in_sem('unlimited.txt', (
        findall(U, unit(U, fill), [F1, F2]),
        unit_by(cook, node(noodles, [cooked], []), Cook),
        W = node(water, ['in faucet'], []),
        Rest = [node(pot, [empty], []), node(kettle, [empty], []), node(noodles, [dry], [])],
        items(Rest, RestItems),
        executable_units([F1, F2, Cook], [item(W, 1)|RestItems], [], [], Limited),
        executable_units([F1, F2, Cook], [item(W, inf)|RestItems], [], [], Unlimited) )),
    assertion(Limited = conflict(conflict(2, _, W, 1, _, _))),
    assertion(Unlimited == ordered([F1, F2, Cook])).

test(two_bowls) :-
    in_sem('bowls.txt', (
        unit(Crack, crack), unit(Pour, pour), unit(Mix, mix),
        Base = [node(egg, [whole], []), node(flour, [dry], [])],
        B = node(bowl, [empty], []),
        items([B|Base], One),
        items([B, B|Base], Two),
        executable_units([Crack, Pour, Mix], One, [], [], R1),
        executable_units([Crack, Pour, Mix], Two, [], [], R2) )),
    assertion(R1 = conflict(conflict(2, Pour, B, 1, Crack, _))),
    assertion(R2 == ordered([Crack, Pour, Mix])).

test(empty_tree_is_ordered) :-
    executable_units([], [item(course(orange, [whole], [], bowl), 1)],
                     [node(orange, [whole, in(bowl)], [])], [], R),
    assertion(R == ordered([])).

:- end_tests(executable_units).

:- begin_tests(steps_probability).

test(repeated_unit_each_step_counts) :-
    in_sem('restore.txt', (
        unit_by(wash, node(knife, [clean], []), Wash),
        steps_probability([Wash, Wash], [], 1, P, Pfs) )),
    assertion(P =:= 1.0),
    assertion(Pfs == [human, robot]).

test(too_many_human_steps, [fail]) :-
    in_sem('restore.txt', (
        unit_by(wash, node(knife, [clean], []), Wash),
        steps_probability([Wash], [], 1, _, _) )).

:- end_tests(steps_probability).
