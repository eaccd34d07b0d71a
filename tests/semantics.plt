:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(plunit_support, [in_store/2]).
:- use_module(library(http/json), [atom_json_dict/3]).
:- use_module(library(yall)).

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

test(indexed_items_same_state_as_scanned) :-
    Needs = [node(onion, [whole, in(bowl)], []), node(knife, [clean], []),
             node(salt, [granulated], []), node(tomato, [chopped], [])],
    Items = [item(course('Knife', [clean], [], none), 2),
             item(course(onion, [whole], [], bowl), 1),
             item(course(onion, [whole], [], pot), 1),       % stands for no need
             item(node(salt, [granulated], []), inf),
             item(course(tomato, [chopped], [], none), 1),
             item(course(onion, [whole], [], bowl), inf)],
    kitchen_state(3, [], [], S0),
    forall(member(Level, [1, 2, 3]),
           (   state_add_needed_items(Level, Items, Needs, S0, Scanned),
               course_index(Level, Items, Index),
               state_add_indexed_items(Level, Index, Needs, S0, Indexed),
               assoc_to_list(Scanned, L1), assoc_to_list(Indexed, L2),
               assertion(L1 == L2)
           )).

test(course_supply_counts_every_item_that_stands_for_a_node) :-
    Items = [item(course(knife, [clean], [], none), 2),
             item(course(knife, [clean], [], none), 1),
             item(course(knife, [dirty], [], none), 5),
             item(course(bowl, [empty], [], none), inf)],
    course_index(3, Items, Index),
    course_supply(3, Index, node(knife, [clean], []), Knives),
    course_supply(3, Index, node(bowl, [empty], []), Bowls),
    course_supply(3, Index, node(spoon, [clean], []), Spoons),
    assertion(Knives == 3),
    assertion(Bowls == inf),
    assertion(Spoons == 0).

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

% three cuts, one knife: two washes; one repair is not enough, and the
% counts say so before any order is searched
test(two_restoring_units_added) :-
    in_sem('restore3.txt', (
        unit_by(cut, node(tomato, [sliced], []), C1),
        unit_by(cut, node(onion, [sliced], []), C2),
        unit_by(cut, node(cucumber, [sliced], []), C3),
        unit_by(mix, node(salad, [mixed], []), Mix),
        unit_by(wash, node(knife, [clean], []), Wash),
        Items = [item(node(cucumber, [whole], []), 1)|Items0],
        salad_kitchen(K), items(K, Items0),
        Goal = [node(salad, [mixed], [])],
        executable_units([C1, C2, C3, Mix], Items, Goal, [], R2),
        executable_units([C1, C2, C3, Mix], Items, Goal, [max_repairs(1)], R1) )),
    assertion(R2 == repaired([C1, Wash, C2, Wash, C3, Mix], [Wash, Wash])),
    assertion(R1 = conflict(conflict(_, _, node(knife, [clean], []), _, _, _))).

test(order_counts_deficit) :-
    in_sem('restore3.txt', (
        unit_by(cut, node(tomato, [sliced], []), C1),
        unit_by(cut, node(onion, [sliced], []), C2),
        unit_by(wash, node(knife, [clean], []), Wash),
        maplist([U, s(U, E)]>>unit_effects(3, U, E), [C1, C2, Wash], [S1, S2, SW]),
        salad_kitchen(K), items(K, Items),
        kitchen_state(3, Items, [], S0),
        order_counts(3, [S1, S2], S0, [], Two),
        order_deficit(Two, D2),
        order_counts_add(3, SW, Two, Washed),
        order_deficit(Washed, DW),
        order_counts(3, [S1, S2, SW], S0, [], All),
        order_deficit(All, DA),
        order_counts(3, [S1], S0, [node(salad, [mixed], [])], NoGoal),
        order_deficit(NoGoal, DG) )),
    assertion(D2 == 1),                 % one knife [clean] short
    assertion(DW == 0),
    assertion(DA == 0),                 % the same counts as adding one step
    assertion(DG == 1).                 % no step makes the salad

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

salad_units_(C1, C2, Mix) :-
    unit_by(cut, node(tomato, [sliced], []), C1),
    unit_by(cut, node(onion, [sliced], []), C2),
    unit_by(mix, node(salad, [mixed], []), Mix).

:- begin_tests(search_check).

test(dead_when_no_unit_brings_it_in) :-
    in_sem('impossible.txt', (
        salad_units_(C1, C2, _),
        salad_kitchen(K), items(K, Items),
        exec_context(Items, [node(salad, [mixed], [])], [], Ctx),
        list_to_assoc([C1-x, C2-x], Both),
        list_to_assoc([C1-x], One),
        ( search_check(Ctx, dead(Both)) -> BothDead = true ; BothDead = false ),
        ( search_check(Ctx, dead(One)) -> OneDead = true ; OneDead = false ) )),
    assertion(BothDead == true),
    assertion(OneDead == false).

% a course kitchen: a course item can stand for the knife of either cut,
% but one knife is still one knife, and two course knives are two
test(dead_with_course_items_counts_what_they_can_bring) :-
    in_sem('impossible.txt', (
        salad_units_(C1, C2, _),
        Course = [item(course(tomato, [whole], [], none), 1),
                  item(course(onion, [whole], [], none), 1),
                  item(course(bowl, [empty], [], none), 1)],
        list_to_assoc([C1-x, C2-x], Both),
        exec_context([item(course(knife, [clean], [], none), 1)|Course],
                     [node(salad, [mixed], [])], [], One),
        exec_context([item(course(knife, [clean], [], none), 2)|Course],
                     [node(salad, [mixed], [])], [], Two),
        ( search_check(One, dead(Both)) -> OneDead = true ; OneDead = false ),
        ( search_check(Two, dead(Both)) -> TwoDead = true ; TwoDead = false ) )),
    assertion(OneDead == true),
    assertion(TwoDead == false).

test(not_dead_when_a_unit_restores) :-
    in_sem('restore.txt', (
        salad_units_(C1, C2, _),
        salad_kitchen(K), items(K, Items),
        exec_context(Items, [node(salad, [mixed], [])], [], Ctx),
        list_to_assoc([C1-x, C2-x], Both),
        ( search_check(Ctx, dead(Both)) -> Dead = true ; Dead = false ) )),
    assertion(Dead == false).

test(values) :-
    in_sem('restore.txt', (
        salad_units_(C1, C2, Mix),
        salad_kitchen(K), items(K, Items),
        exec_context(Items, [node(salad, [mixed], [])], [], Ctx),
        search_check(Ctx, value([C1, C2, Mix], 0, 1.0, V)),
        context_units(Ctx, [C1, C2, Mix], R),
        exec_context(Items, [node(salad, [mixed], [])], [repair(false)], Ctx2),
        ( search_check(Ctx2, value([C1, C2, Mix], 0, 1.0, _)) -> Counted = true
        ; Counted = false ) )),
    assertion(V =:= 1.0),
    assertion(R = repaired(_, [_])),
    assertion(Counted == false).

test(optimal_counts_only_trees_that_execute) :-
    G = node(salad, [mixed], []),
    in_sem('alternative.txt', (
        salad_kitchen(K), items(K, Items),
        unit_by(tear, node(onion, [sliced], []), Tear),
        exec_context(Items, [G], [repair(false)], Ctx),
        Check = foon_executable:search_check(Ctx),
        task_tree(G, K, tree(Us, _, _), [method(optimal), semantics(Check)]),
        findall(T, task_tree(G, K, tree(T, _, _), [method(all)]), All) )),
    assertion(memberchk(Tear, Us)),
    assertion(length(All, 2)).

:- end_tests(search_check).

% Retrieval's answer when the optimal search under the semantics is cut off
% (optimal.pl: flag foonlogic_semantics_search_limit, 0 cuts it off at once):
% the grow-only optimum through the post-pass, with a note, never an error.
:- begin_tests(semantics_cut_off).

node_json_(L-Ss, _{label: L, states: Ss, ingredients: []}).

% retrieve_reply_(+Fixture, +Goal, +Kitchen, +Limit, -Value): the retrieve
% endpoint's value in a fresh store holding Fixture, the flag set to Limit
retrieve_reply_(Fixture, Goal, Kitchen, Limit, Value) :-
    sem(Fixture, Path),
    gensym(semantics_cut_off_store_, S),
    atom_json_dict(Load, _{path: Path, strict: false}, []),
    py_api:solve(S, load_file, Load, _),
    node_json_(Goal, G),
    maplist(node_json_, Kitchen, K),
    atom_json_dict(Args, _{goal: G, kitchen: K, method: "optimal", explain: false,
                           executable: true, timeout: 10.0}, []),
    current_prolog_flag(foonlogic_semantics_search_limit, L0),
    setup_call_cleanup(set_prolog_flag(foonlogic_semantics_search_limit, Limit),
                       py_api:solve(S, retrieve, Args, Reply),
                       ( set_prolog_flag(foonlogic_semantics_search_limit, L0),
                         foon_store:store_drop(S) )),
    atom_json_dict(Reply, D, [value_string_as(string)]),
    assertion(D.ok == true),
    Value = D.value.

knife_items_([tomato-[whole], knife-[clean], butter-[soft], bread-[plain], plate-[empty]]).

test(not_cut_off_no_note) :-
    knife_items_(K),
    retrieve_reply_('knife.txt', sandwich-[assembled], K, 10.0, V),
    assertion(V.found == true),
    assertion(\+ get_dict(note, V, _)).

test(cut_off_tree_with_note) :-
    knife_items_(K),
    retrieve_reply_('knife.txt', sandwich-[assembled], K, 10.0, V0),
    retrieve_reply_('knife.txt', sandwich-[assembled], K, 0.0, V),
    assertion(V.found == true),
    assertion(sub_string(V.note, _, _, _, "cut off after 0.0 s")),
    maplist([U, Id]>>get_dict(unit, U, Id), V0.units, Ids0),
    maplist([U, Id]>>get_dict(unit, U, Id), V.units, Ids),
    msort(Ids0, S0), msort(Ids, S1),
    assertion(S0 == S1),                % the same tree, the spread before the cut
    assertion(Ids == [2, 1, 3]).

test(cut_off_conflict_with_note) :-
    retrieve_reply_('impossible.txt', salad-[mixed],
                    [tomato-[whole], onion-[whole], knife-[clean], bowl-[empty]], 0.0, V),
    assertion(V.found == false),
    assertion(V.reason == "conflict"),
    assertion(sub_string(V.note, _, _, _, "cut off")).

:- end_tests(semantics_cut_off).
