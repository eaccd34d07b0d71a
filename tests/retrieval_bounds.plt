:- use_module('../kb/foon').
:- use_module('../kb/retrieval/bounds').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(assoc)).

/*  Tests of kb/retrieval/bounds.pl: Tarjan's components, and the object
    bounds of the optimal search (admissible: H of a goal's key is at least
    the probability of its best tree).
*/

:- prolog_load_context(directory, Dir),
   asserta(user:bounds_test_dir(Dir)).

:- begin_tests(sccs).

% successors first: {c} before {a, b}, which d reaches
test(components, Cs == [[c], [a, b], [d]]) :-
    list_to_assoc([a-[b], b-[a, c], c-[], d-[a, d]], Succ),
    sccs_([a, b, c, d], Succ, Cs0),
    maplist(msort, Cs0, Cs).
test(no_edges, Cs == [[x], [y]]) :-
    list_to_assoc([x-[], y-[]], Succ),
    sccs_([x, y], Succ, Cs).
test(one_cycle, [N, C] == [1, [p, q, r]]) :-
    list_to_assoc([p-[q], q-[r], r-[p]], Succ),
    sccs_([p, q, r], Succ, [C0]), length([C0], N), msort(C0, C).

:- end_tests(sccs).

:- begin_tests(object_bounds).

% on the weighted examples with the NAO profile, every goal's bound is at
% least the best tree's probability, and the best robot rate caps all
test(admissible) :-
    current_store(S), store_clear(S),
    bounds_test_dir(Dir),
    atomic_list_concat([Dir, '/../kb/examples/weighted'], W),
    load_foon(W),
    atomic_list_concat([Dir, '/../kb/examples/robots/nao.tsv'], Nao),
    load_robot_profile(Nao, nao),
    findall(N, ( unit_node(_, input, _, N), \+ unit_node(_, output, _, N) ), K0),
    sort(K0, K),
    findall(G, unit_node(_, output, _, G), Gs0), sort(Gs0, Gs),
    Opts = [robot(nao), method(optimal)],
    Gs = [G1|_],
    ignore(task_tree(G1, K, _, Opts)),              % the kitchen's second query
    forall(( member(G, Gs), task_tree(G, K, tree(Us, P, _), Opts), Us \== [] ),
           ( foon_retrieval_graph:prepare_(G, K, Opts, full, PQ),
             foon_retrieval_query:p_graph(PQ, Graph),
             foon_retrieval_bounds:g_bounds(Graph, b(_, _, H, Cap)),
             foon_retrieval_query:p_goal_keys(PQ, GKs),
             assertion(P =< Cap + 1.0e-12),
             (   H == none
             ->  true
             ;   findall(V, ( member(GK, GKs), get_assoc(GK, H, V) ), Vs),
                 max_list(Vs, HV),
                 assertion(P =< HV + 1.0e-12)
             ) )).

:- end_tests(object_bounds).
