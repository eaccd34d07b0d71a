:- module(foon_generalize_api, []).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(library(lists), [member/2, reverse/2, append/3]).
:- use_module('../core/store').
:- use_module('../core/schema').
:- use_module('../generalize/derived').
:- use_module('../generalize/category').
:- use_module('../generalize/similarity').
:- use_module('../generalize/expansion').
:- use_module('../generalize/degeneralize').
:- use_module('../generalize/gen_retrieval').
:- use_module('../retrieval/api', [task_tree_steps/3, task_tree/4]).
:- use_module('../core/writer', [node_dict/2]).
:- use_module(api_args, [arg_atom/2, arg_atoms/2, arg_option/3]).

/** <module> py_api endpoints for categories, similarity and expansion

The endpoints of section 6 of the dissertation, added to the table of
py_api.pl (py_api:endpoint/3 is multifile).  Each is thin: it converts
the JSON arguments (strings) to atoms and calls the module that holds
the logic.  Similarity scores travel as `[Label1, Label2, Score]` lists.
*/

:- multifile py_api:endpoint/3.

triples_(Ts0, Ts) :-
    maplist([[A0, B0, S], [A, B, S]]>>( arg_atom(A0, A), arg_atom(B0, B) ), Ts0, Ts).

% --- similarity ------------------------------------------------------

py_api:endpoint(similarity_add, Args, N) :-
    arg_atom(Args.source, Src),
    triples_(Args.triples, Ts),
    add_similarities(Src, Ts),
    length(Ts, N).
py_api:endpoint(similarity_clear, Args, true) :-
    arg_atom(Args.source, Src),
    clear_similarities(Src).
py_api:endpoint(similarity_override_add, Args, N) :-
    triples_(Args.triples, Ts),
    transaction(forall(member([A, B, S], Ts), add_override(A, B, S))),
    length(Ts, N).
py_api:endpoint(similarity_overrides_clear, _, true) :-
    clear_overrides.
py_api:endpoint(similarity, Args, S) :-
    arg_atom(Args.source, Src),
    arg_atom(Args.a, A),
    arg_atom(Args.b, B),
    similarity(Src, A, B, S).
py_api:endpoint(similar_labels, Args, Pairs) :-
    arg_atom(Args.source, Src),
    arg_atom(Args.label, L),
    findall(S-[O, S], similar_label(Src, L, Args.threshold, O, S), Pairs0),
    keysort(Pairs0, Asc),
    reverse(Asc, Desc),
    pairs_values(Desc, Pairs).
py_api:endpoint(similarity_count, Args, N) :-
    arg_atom(Args.source, Src),
    similarity_count(Src, N).

% --- categories ------------------------------------------------------

py_api:endpoint(store_labels, _, Labels) :-
    store_labels(Labels).
py_api:endpoint(categories, _, Pairs) :-
    findall([L, C], object_category(L, C), Pairs).
py_api:endpoint(category_parents, _, Pairs) :-
    findall([C, P], category_parent(C, P), Pairs).
py_api:endpoint(label_category, Args, C) :-
    arg_atom(Args.label, L),
    object_category(L, C).
py_api:endpoint(label_in_categories, Args, Cs) :-
    arg_atom(Args.label, L),
    findall(C, in_category(L, C), Cs).
py_api:endpoint(load_categories, Args, true) :-
    arg_atom(Args.path, F),
    load_categories(F).
py_api:endpoint(uncategorised, _, Labels) :-
    findall(L, uncategorised_label(L), Labels).
py_api:endpoint(generalize_store, Args, true) :-
    arg_atom(Args.target, T),
    generalize_store(T).
py_api:endpoint(compression_stats, Args, Stats) :-
    arg_atom(Args.regular, R),
    arg_atom(Args.general, G),
    compression_stats(R, G, Stats).

py_api:endpoint(degeneralize, Args, _{fills: Fills, steps: Steps}) :-
    node_dict(Goal, Args.goal),
    maplist(node_dict, Kitchen, Args.kitchen),
    degeneralize(Args.units, Goal, Kitchen, Fills0, Steps0),
    maplist([fill(S, L, H), _{slot: D, label: L, how: H}]>>node_dict(S, D), Fills0, Fills),
    maplist([step(U, M, Is, Os), _{unit: U, motion: M, inputs: IDs, outputs: ODs}]>>
            ( maplist(node_dict, Is, IDs), maplist(node_dict, Os, ODs) ),
            Steps0, Steps).

% --- retrieval with substitution, and on FOON-GEN ---------------------

py_api:endpoint(retrieve_substitute, Args, Reply) :-
    node_dict(Goal, Args.goal),
    maplist(node_dict, Kitchen, Args.kitchen),
    retrieval_options_(Args, ROpts),
    findall(O, substitution_option_(Args, O), SOpts),
    append(SOpts, ROpts, Options),
    (   once(substitute_tree(Goal, Kitchen, Options, Tree, Subs0))
    ->  findall(_{original: A, used: B, score: Sc, category: C},
                ( member(sub(A, B, Why), Subs0), why_(Why, Sc, C) ), Subs),
        findall(A-B, member(sub(A, B, _), Subs0), Map),
        tree_reply_(Tree, ROpts, Map, R0),
        Reply = R0.put(substitutions, Subs)
    ;   Reply = _{found: false}
    ).
py_api:endpoint(retrieve_generalized, Args, Reply) :-
    node_dict(Goal, Args.goal),
    maplist(node_dict, Kitchen, Args.kitchen),
    retrieval_options_(Args, ROpts0),
    (   arg_option(Args, max_trees, MT) -> ROpts = [max_trees(MT)|ROpts0] ; ROpts = ROpts0 ),
    (   once(generalized_tree(Goal, Kitchen, ROpts, Tree, Fills0, Steps0))
    ->  Tree = tree(Units, P, Human),
        task_tree_steps(Tree, ROpts0, Rates),
        maplist([fill(S, L, H), _{slot: D, label: L, how: H}]>>node_dict(S, D), Fills0, Fills),
        maplist(concrete_step_json_(Rates), Steps0, Steps),
        Reply = _{found: true, units: Units, probability: P, human: Human,
                  steps: Steps, fills: Fills}
    ;   Reply = _{found: false}
    ).

% One retrieval of the random-search experiment (section 6.4), timed in
% Prolog: mode reg (plain task_tree/4, also used on FOON-EXP), sub
% (substitution at query time) or gen (FOON-GEN with degeneralization).
% A search that runs past its limit counts as no tree, as in the
% dissertation.
py_api:endpoint(experiment_retrieve, Args, _{found: Found, ms: Ms, units: N, limit: Lim}) :-
    node_dict(Goal, Args.goal),
    maplist(node_dict, Kitchen, Args.kitchen),
    retrieval_options_(Args, ROpts),
    findall(O, substitution_option_(Args, O), SOpts),
    arg_atom(Args.mode, Mode),
    get_time(T0),
    catch(( experiment_goal_(Mode, Goal, Kitchen, ROpts, SOpts, Units)
          ->  Found = true, length(Units, N)
          ;   Found = false, N = 0
          ),
          error(query_limit(_, _), _),
          ( Found = false, N = 0, Lim = true )),
    get_time(T1),
    (   var(Lim) -> Lim = false ; true ),
    Ms is (T1 - T0) * 1000.

experiment_goal_(reg, Goal, Kitchen, ROpts, _, Units) :-
    task_tree(Goal, Kitchen, tree(Units, _, _), ROpts), !.
experiment_goal_(sub, Goal, Kitchen, ROpts, SOpts, Units) :-
    append(SOpts, ROpts, Options),
    substitute_tree(Goal, Kitchen, Options, tree(Units, _, _), _), !.
experiment_goal_(gen, Goal, Kitchen, ROpts, _, Units) :-
    generalized_tree(Goal, Kitchen, ROpts, tree(Units, _, _), _, _), !.

why_(Why, Sc, C) :-
    (   number(Why) -> Sc = Why, C = null ; Why = category(C), Sc = null ).

retrieval_options_(Args, Options) :-
    findall(O, retrieval_option_(Args, O), Options).

retrieval_option_(Args, method(M)) :-
    (   arg_option(Args, method, M0) -> arg_atom(M0, M) ; M = optimal ).
retrieval_option_(Args, level(L)) :- arg_option(Args, level, L).
retrieval_option_(Args, timeout(T)) :- arg_option(Args, timeout, T).
retrieval_option_(Args, robot(R)) :- arg_option(Args, robot, R0), arg_atom(R0, R).
retrieval_option_(Args, human_steps(M)) :- arg_option(Args, human_steps, M).

substitution_option_(Args, threshold(T)) :- arg_option(Args, threshold, T).
substitution_option_(Args, source(S)) :- arg_option(Args, source, S0), arg_atom(S0, S).
substitution_option_(Args, category(C)) :- arg_option(Args, category, C).
substitution_option_(Args, similarity(C)) :- arg_option(Args, similarity, C).

tree_reply_(Tree, ROpts, Map, _{found: true, units: Units, probability: P, human: Human,
                                 steps: Steps}) :-
    Tree = tree(Units, P, Human),
    task_tree_steps(Tree, ROpts, Rates),
    findall(step(U, M, Is, Os),
            ( member(U, Units), unit(U, M),
              unit_inputs(U, Is0), unit_outputs(U, Os0),
              maplist(rename_node_(Map), Is0, Is),
              maplist(rename_node_(Map), Os0, Os) ),
            Steps0),
    maplist(concrete_step_json_(Rates), Steps0, Steps).

rename_node_(Map, node(L0, Ss0, Is0), node(L, Ss, Is)) :-
    rename_(Map, L0, L),
    maplist(rename_state_(Map), Ss0, Ss1),
    sort(Ss1, Ss),
    maplist(rename_(Map), Is0, Is1),
    sort(Is1, Is).

rename_state_(Map, S0, S) :-
    (   compound(S0)
    ->  compound_name_arguments(S0, N, [R0]),
        rename_(Map, R0, R),
        compound_name_arguments(S, N, [R])
    ;   S = S0
    ).

rename_(Map, L0, L) :- ( memberchk(L0-L1, Map) -> L = L1 ; L = L0 ).

concrete_step_json_(Rates, step(U, M, Is, Os),
                    _{unit: U, motion: M, inputs: IDs, outputs: ODs,
                      success_rate: R, performer: Pf}) :-
    maplist(node_dict, Is, IDs),
    maplist(node_dict, Os, ODs),
    (   memberchk(step(U, _, Pf, R, _), Rates) -> true ; Pf = robot, R = 1.0 ).

% --- expansion -------------------------------------------------------

py_api:endpoint(expansion_begin, Args, N) :-
    arg_atom(Args.target, T),
    expansion_options_(Args, Options),
    expansion_begin(T, Options, N).
py_api:endpoint(expansion_step, Args, New) :-
    arg_atom(Args.target, T),
    expansion_step(T, Args.from, Args.to, New).
py_api:endpoint(expansion_end, Args, true) :-
    arg_atom(Args.target, T),
    expansion_end(T).
py_api:endpoint(expansion_origins, _, Rows) :-
    findall(_{unit: U, origin: O, substitutions: Subs},
            ( unit(U, _),
              expansion_origin(U, O, Subs0),
              findall([A, B, S], member(sub(A, B, S), Subs0), Subs) ),
            Rows).

expansion_options_(Args, Options) :-
    T = Args.threshold,
    findall(O, expansion_option_(Args, O), Options0),
    Options = [threshold(T)|Options0].

expansion_option_(Args, source(Src)) :-
    arg_option(Args, source, S), arg_atom(S, Src).
expansion_option_(Args, vocabulary(V)) :-
    arg_option(Args, vocabulary, V0), arg_atoms(V0, V).
expansion_option_(Args, unseen(U)) :-
    arg_option(Args, unseen, U0), arg_atom(U0, U).
expansion_option_(Args, combine(C)) :-
    arg_option(Args, combine, C).
