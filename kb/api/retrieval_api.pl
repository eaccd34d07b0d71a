:- module(foon_retrieval_api,
          [ query_args_/4,              % +Args, -Goal, -Kitchen, -Options
            failure_json_/5,            % +Goal, +Options, +Method, +Result, -Reply
            step_json_/3                % +HumanProfile, +Step, -Dict
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(lists), [member/2, append/3, select/3, max_list/2]).
:- use_module(library(option), [option/3]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(time), [call_with_time_limit/2]).
:- use_module('../core/store').
:- use_module(api_args, [arg_item/2]).
:- use_module('../core/schema', [unit/2, unit_inputs/2, unit_outputs/2, unit_node/4, object_flag/4]).
:- use_module('../core/writer', [node_dict/2]).
:- use_module('../core/weights').
:- use_module('../retrieval/api').
:- use_module('../retrieval/optimal', [semantics_cut_off/1, semantics_cut_off_reset/0]).
:- use_module('../retrieval/index', [level_index_/3]).
:- use_module('../retrieval/matching', [goal_keys_/4]).
:- use_module('../execution/executable', [exec_context/4, context_units/3, steps_probability/5]).
:- use_module(semantics_api, [kitchen_items_json/3, kitchen_items_labels/3, conflict_json/2]).

/** <module> py_api endpoints for task-tree retrieval and robot profiles

The endpoints of chapters 5 and 7, added to the table of py_api.pl
(py_api:endpoint/3 is multifile).  Each converts the JSON arguments and
calls retrieval (kb/retrieval/api.pl) or weights.pl.

Arguments: `goal` is an object in the canonical JSON form
`{"label", "states", "ingredients"}` or the course form (with a
`container` key); `kitchen` a list of such objects; `level`, `method`,
`robot`, `human` (null: none), `human_steps`, `timeout` (seconds, null:
none) and `max_depth` (null: none).  A tree comes back as

    {"found": true, "goal": Object, "units": [Step], "success_probability": P,
     "human_steps": M, "missing": [], "missing_alternatives": [],
     "level": L, "method": Method, "reason": "", "substitutions": [Use]}
    Step = {"unit": U, "motion": str, "inputs": [Object], "outputs": [Object],
            "success_rate": R, "robot_rate": R0, "human_rate": RH,
            "performer": "robot" | "human", "active": [Object]}

where `human_rate` is the human's rate for the unit (the `human`
profile's, 1.0 without one) and `active` lists the unit's objects in
motion (flag 1 on their `O` line), inputs first, then outputs that are
not also inputs; empty without flags.  A failure comes with `found` false,
the missing objects (flattened, and as alternative sets) and a
`reason`: `missing` (the kitchen lacks objects) or `human_steps` (every
tree has at most `max_units` units, too few for M human steps).
*/

:- multifile py_api:endpoint/3.

% --- robot profiles ---------------------------------------------------

py_api:endpoint(load_profile, Args, Reply) :-
    atom_string(Path, Args.path),
    (   get_dict(profile, Args, N0), N0 \== null -> atom_string(Name, N0) ; true ),
    catch(( load_robot_profile(Path, Name),
            Reply = _{name: Name} ),
          error(syntax_error(robot_profile(Reason)), robot_profile_source(F, L, T)),
          ( profile_reason_message(Reason, Msg),
            Reply = _{syntax_error: _{path: F, line: L, text: T, reason: Msg}} )).
py_api:endpoint(profiles, _, Profiles) :-
    findall(_{name: N, source: Src, entries: Es},
            ( robot_profile(N),
              ( robot_profile_source(N, Src) -> true ; Src = null ),
              findall(E, ( robot_profile_entry(N, E0), entry_json_(E0, E) ), Es) ),
            Profiles).
py_api:endpoint(drop_profile, Args, true) :-
    atom_string(Name, Args.profile),
    robot_profile_drop(Name).
py_api:endpoint(unit_rate, Args, _{rate: R, human_rate: H, source: Src}) :-
    profile_arg_(Args, robot, P),
    profile_arg_(Args, human, HP),
    U = Args.unit,
    unit_rate(P, U, R),
    unit_human_rate(HP, U, H),
    unit_rate_source(P, U, Src0),
    format(string(Src), "~q", [Src0]).

entry_json_(rate(M, R), _{motion: M, object: null, rate: R}).
entry_json_(override(M, O, R), _{motion: M, object: O, rate: R}).
entry_json_(default(R), _{motion: "*", object: null, rate: R}).

% --- retrieval --------------------------------------------------------

py_api:endpoint(retrieve, Args, Reply) :-
    query_args_(Args, Goal, Kitchen, Options0),
    option(method(Method), Options0, optimal),
    get_time(T0),
    semantics_options_(Args, Goal, Options0, Ctx, Options),
    semantics_cut_off_reset,
    retrieve_tree(Goal, Kitchen, Options, Result),
    (   Result = tree(Tree)
    ->  within_timeout_(Options, T0,
                        executable_json_(Ctx, Goal, Kitchen, Tree, Options, Method, Reply0)),
        cut_off_note_(Reply0, Reply)
    ;   failure_json_(Goal, Options, Method, Result, Reply)
    ).
py_api:endpoint(units_tree, Args, Reply) :-
    % a plan made elsewhere (a PDDL planner): its units as a task tree,
    % the M-human-steps rule applied (semantics:steps_probability/5);
    % `"post_pass": true`: a task tree (a set of units, in an order valid
    % when nothing is used up) through the post-pass, as retrieve does
    get_dict(post_pass, Args, true), !,
    query_args_(Args, Goal, Kitchen, Options0),
    option(method(Method), Options0, optimal),
    Units = Args.units,
    must_be(list(integer), Units),
    option(human_steps(M), Options0, 0),
    semantics_options_(Args.put(executable, true), Goal, Options0, Ctx, Options),
    (   tree_probability(Units, Options, M, P, Human)
    ->  executable_json_(Ctx, Goal, Kitchen, tree(Units, P, Human), Options, Method, Reply)
    ;   length(Units, N),
        failure_json_(Goal, Options, Method, human_steps(N), Reply)
    ).
py_api:endpoint(units_tree, Args, Reply) :-
    query_args_(Args, Goal, Kitchen, Options),
    option(method(Method), Options, optimal),
    option(human_steps(M), Options, 0),
    Units = Args.units,
    must_be(list(integer), Units),
    (   steps_probability(Units, Options, M, P, Performers)
    ->  option(robot(Robot), Options, none),
        option(human(HumanP), Options, none),
        maplist(position_step_(Robot, HumanP), Units, Performers, Steps),
        tree_json_steps_(Goal, Kitchen, tree(Units, P, []), Steps, M, Options, Method, Reply)
    ;   length(Units, N),
        failure_json_(Goal, Options, Method, human_steps(N), Reply)
    ).
py_api:endpoint(task_trees, Args, Reply) :-
    % every tree, through the post-pass: those that execute (ordered or
    % repaired); a tree that conflicts is left out
    query_args_(Args, Goal, Kitchen, Options0),
    semantics_options_(Args, Goal, [method(all)|Options0], Ctx, Options),
    task_tree(Goal, Kitchen, Tree, Options),
    (   Ctx == none
    ->  tree_json_(Goal, Kitchen, Tree, Options, all, Reply)
    ;   Tree = tree(Units, P, Human),
        context_units(Ctx, Units, R),
        R \= conflict(_),
        executable_reply_(R, Goal, Kitchen, Units, P, Human, Options, all, Reply)
    ).
py_api:endpoint(success_table, Args, Reply) :-
    query_args_(Args, Goal, Kitchen, Options0),
    (   get_dict(max_human_steps, Args, K0), K0 \== null
    ->  ( K0 == "best" -> K = best ; K = K0 ),
        Options1 = [max_human_steps(K)|Options0]
    ;   Options1 = Options0
    ),
    get_time(T0),
    semantics_options_(Args, Goal, Options1, Ctx, Options),
    semantics_cut_off_reset,
    success_table(Goal, Kitchen, Table, Options),
    within_timeout_(Options, T0,
                    findall(D, ( member(M-Tree, Table),
                                 executable_json_(Ctx, Goal, Kitchen, Tree,
                                                  [human_steps(M)|Options], optimal, D) ),
                            Reply0)),
    maplist(cut_off_note_, Reply0, Reply).
py_api:endpoint(missing_items, Args, Reply) :-
    query_args_(Args, Goal, Kitchen, Options),
    missing_items(Goal, Kitchen, Alts, Options),
    maplist(maplist(node_dict), Alts, Reply).
py_api:endpoint(goal_nearest, Args, _{text: Text, nearest: Near}) :-
    arg_item(Args.goal, Goal),
    option_arg_(Args, level, 3, Level),
    goal_text_(Goal, Text),
    nearest_objects(Goal, Level, 5, Near).
py_api:endpoint(goal_nodes, Args, Nodes) :-
    arg_item(Args.goal, Goal),
    option_arg_(Args, level, 3, Level),
    goal_nodes(Goal, Level, Nodes0),
    maplist(node_dict, Nodes0, Nodes).

goal_text_(node(L, Ss, Is), T) :- !, node_text(node(L, Ss, Is), T).
goal_text_(course(L, Ss, Is, C), T) :-
    (   C == none -> Ss1 = Ss ; append(Ss, [in(C)], Ss1) ),
    node_text(node(L, Ss1, Is), T).

query_args_(Args, Goal, Kitchen, Options) :-
    arg_item(Args.goal, Goal),
    kitchen_arg_(Args, Kitchen),
    option_arg_(Args, level, 3, Level),
    option_arg_(Args, human_steps, 0, M),
    profile_arg_(Args, robot, Robot),
    profile_arg_(Args, human, Human),
    option_arg_(Args, timeout, inf, T),
    option_arg_(Args, max_depth, inf, D),
    (   get_dict(method, Args, M0), M0 \== null -> atom_string(Method, M0) ; Method = optimal ),
    (   get_dict(explain, Args, false) -> Explain = false ; Explain = true ),
    (   get_dict(explain_timeout, Args, ET0), ET0 \== null
    ->  ( ET0 == "inf" -> ET = inf ; ET = ET0 ),
        Extra = [explain_timeout(ET)]
    ;   Extra = []
    ),
    Options = [level(Level), human_steps(M), robot(Robot), human(Human),
               timeout(T), max_depth(D), method(Method), explain(Explain)|Extra].

% Kitchens are sent once: `kitchen_put` keeps the items under an id (a
% digest of their JSON, made by Python) in the current store, and queries
% then name the id in `kitchen_id` instead of sending `kitchen`.  The
% last 16 kitchens of each store are kept.
:- dynamic kitchen_slot_/3.            % Store, Id, GlobalVariable

py_api:endpoint(kitchen_put, Args, true) :-
    atom_string(Id, Args.id),
    kitchen_items_json(_{}, Args.kitchen, Items),
    current_store(S),
    (   retract(kitchen_slot_(S, Id, Var0)) -> true ; gensym(foon_kitchen_, Var0) ),
    nb_setval(Var0, Items),
    assertz(kitchen_slot_(S, Id, Var0)),
    aggregate_all(count, kitchen_slot_(S, _, _), N),
    (   N > 16, kitchen_slot_(S, OldId, OldVar), OldId \== Id
    ->  retract(kitchen_slot_(S, OldId, OldVar)),
        nb_delete(OldVar)
    ;   true
    ).

kitchen_arg_(Args, Kitchen) :-
    (   prepared_arg_(Args, Handle)
    ->  Kitchen = Handle                    % a prepared kitchen (kitchen_prepare/3)
    ;   kitchen_counted_(Args, Items),
        maplist(arg(1), Items, Kitchen)
    ).

prepared_arg_(Args, Handle) :-
    get_dict(kitchen_id, Args, Id0),
    Id0 \== null,
    atom_string(Id, Id0),
    current_store(S),
    prepared_kitchen_(S, Id, Handle).

% kitchen_counted_(+Args, -Items): the kitchen as item(Term, Count) terms
% (semantics.pl; Count inf for an unlimited item)
kitchen_counted_(Args, Items) :-
    kitchen_counted_(Args, Items, _).

% kitchen_counted_(+Args, -Items, -Key): Key names a kitchen kept under an
% id (prepared, or sent once), `none` for one sent with the query; the
% items of a kept kitchen are read from its global variable, not copied
kitchen_counted_(Args, Items, Key) :-
    (   get_dict(kitchen_id, Args, Id0), Id0 \== null
    ->  atom_string(Id, Id0),
        current_store(S),
        (   prepared_counted_(S, Id, Var)          % a prepared kitchen: as it was sent
        ->  nb_getval(Var, Items), Key = Var
        ;   kitchen_slot_(S, Id, Var), nb_current(Var, Items0)
        ->  Items = Items0, Key = Var
        ;   existence_error(kitchen_id, Id)
        )
    ;   kitchen_items_json(_{}, Args.kitchen, Items),
        Key = none
    ).

% Prepared kitchens (KnowledgeBase.kitchen): `kitchen_prepare` matches
% the items against the store's FOON and builds their graph once
% (kitchen_prepare/3), and replies with an id that queries name in
% `kitchen_id`, and the positions of the items that stand for no FOON
% object; `kitchen_drop` forgets kitchens by id.
:- dynamic prepared_kitchen_/3.        % Store, Id, foon_kitchen(N)
:- dynamic prepared_counted_/3.        % Store, Id, GlobalVariable: [item(Term, Count)] (semantics.pl)

py_api:endpoint(kitchen_prepare, Args, _{id: Id, unmatched: Unmatched}) :-
    maplist(arg_item, Args.kitchen, Items),
    option_arg_(Args, level, 3, Level),
    profile_arg_(Args, robot, Robot),
    profile_arg_(Args, human, Human),
    option_arg_(Args, timeout, inf, T),
    kitchen_prepare(Items, Handle, [level(Level), robot(Robot), human(Human), timeout(T)]),
    Handle = foon_kitchen(N),
    format(atom(Id), 'prepared-~w', [N]),
    current_store(S),
    assertz(prepared_kitchen_(S, Id, Handle)),
    kitchen_items_json(_{}, Args.kitchen, Counted),   % counts and "unlimited", for the post-pass
    gensym(foon_prepared_items_, Var),
    nb_setval(Var, Counted),
    assertz(prepared_counted_(S, Id, Var)),
    kitchen_unmatched_positions(Handle, Level, Unmatched).
py_api:endpoint(kitchen_unmatched, Args, Unmatched) :-
    kitchen_arg_(Args, Kitchen),
    option_arg_(Args, level, 3, Level),
    kitchen_unmatched_positions(Kitchen, Level, Unmatched).
py_api:endpoint(kitchen_drop, Args, true) :-
    current_store(S),
    forall(( member(Id0, Args.ids), atom_string(Id, Id0),
             retract(prepared_kitchen_(S, Id, Handle)) ),
           ( forall(retract(prepared_counted_(S, Id, Var)), nb_delete(Var)),
             kitchen_drop(Handle) )).

% within_timeout_(+Options, +Start, :Goal): Goal (the post-pass) in what is
% left of the query's timeout(T) since Start, so that the post-pass's
% order search, bounded by its own node budget (semantics.pl), still never
% takes a query past its limit: the same query_limit(time, T) error as
% the search's.
within_timeout_(Options, T0, Goal) :-
    option(timeout(T), Options, 10),
    (   number(T), T > 0
    ->  get_time(Now),
        Left is max(0.001, T - (Now - T0)),
        catch(call_with_time_limit(Left, Goal), time_limit_exceeded,
              throw(error(query_limit(time, T), context(task_tree/4, _))))
    ;   once(Goal)
    ).

% cut_off_note_(+Reply0, -Reply): with a note when the optimal search
% under the semantics was cut off (optimal.pl: the tree is the best of the
% search without it, through the post-pass)
cut_off_note_(Reply0, Reply) :-
    (   semantics_cut_off(S)
    ->  format(string(Note), "the search for the best tree that executes was cut off after ~w s \c
                              (flag foonlogic_semantics_search_limit): this is the best tree of \c
                              the search that lets the kitchen only grow, ordered or repaired \c
                              where it could be, not proven the best that executes", [S]),
        Reply = Reply0.put(note, Note)
    ;   Reply = Reply0
    ).

% semantics_options_(+Args, +Goal, +Options0, -Ctx, -Options): the
% post-pass of executable.pl for a query: Ctx its context (exec_context/4:
% the counted kitchen, the goal's keys, repair), and Options0 with
% semantics(search_check(Ctx)), with which the optimal search counts only
% trees that execute (retrieval's option semantics/1); `"executable":
% false` in Args: Ctx none, the trees as the search finds them
semantics_options_(Args, _, Options, none, Options) :-
    get_dict(executable, Args, false), !.
semantics_options_(Args, Goal, Options0, Ctx,
                   [semantics(foon_executable:search_check(Ctx))|Options0]) :-
    option(level(Level), Options0, 3),
    goal_keys_(Level, Goal, GoalKeys, _),
    kitchen_counted_(Args, Items0, Key0),
    kitchen_items_labels(Args, Items0, Items),
    (   get_dict(repair, Args, false) -> Repair = false ; Repair = true ),
    (   Key0 == none
    ->  KeyOpt = []
    ;   get_dict(unlimited, Args, Ls), Ls \== null
    ->  KeyOpt = [kitchen_key(Key0-Ls)]
    ;   KeyOpt = [kitchen_key(Key0)]
    ),
    append(KeyOpt, [repair(Repair)|Options0], CtxOptions),
    exec_context(Items, GoalKeys, CtxOptions, Ctx).

% executable_json_(+Ctx, +Goal, +Kitchen, +Tree, +Options, +Method, -Reply):
% the post-pass on a tree retrieval found: its units in an order that
% executes, repaired with restoring units, or the conflict (Ctx none: the
% tree as found)
executable_json_(none, Goal, Kitchen, Tree, Options, Method, Reply) :- !,
    tree_json_(Goal, Kitchen, Tree, Options, Method, Reply).
executable_json_(Ctx, Goal, Kitchen, Tree, Options, Method, Reply) :-
    Tree = tree(Units, P, Human),
    context_units(Ctx, Units, R),
    executable_reply_(R, Goal, Kitchen, Units, P, Human, Options, Method, Reply).

executable_reply_(ordered(Ids), Goal, Kitchen, Units, P, Human, Options, Method, Reply) :-
    ( Ids == Units -> Order = as_found ; Order = reordered ),
    tree_json_(Goal, Kitchen, tree(Ids, P, Human), Options, Method, Reply0),
    Reply = Reply0.put(_{order: Order, restoring_units: []}).
executable_reply_(repaired(Ids, Added), Goal, Kitchen, _, _, _, Options, Method, Reply) :-
    option(human_steps(M), Options, 0),
    steps_probability(Ids, Options, M, P, Performers),
    option(robot(Robot), Options, none),
    option(human(HumanP), Options, none),
    maplist(position_step_(Robot, HumanP), Ids, Performers, Steps),
    tree_json_steps_(Goal, Kitchen, tree(Ids, P, []), Steps, M, Options, Method, Reply0),
    Reply = Reply0.put(_{order: repaired, restoring_units: Added}).
executable_reply_(conflict(C), Goal, _, Units, _, _, Options, Method, Reply) :-
    conflict_json(C, CJ),
    option(level(Level), Options, 3),
    option(human_steps(M), Options, 0),
    goal_nodes(Goal, Level, [Node|_]),
    node_dict(Node, GD0),
    goal_dict_(Goal, GD0, GD),
    Reply = _{found: false, goal: GD, units: [], success_probability: 0.0,
              human_steps: M, missing: [], missing_alternatives: [],
              level: Level, method: Method, reason: conflict, conflict: CJ,
              conflict_units: Units, substitutions: []}.

position_step_(Robot, HumanP, U, Pf, step(U, Motion, Pf, Rate, R)) :-
    unit(U, Motion),
    unit_rate(Robot, U, R),
    (   Pf == human -> unit_human_rate(HumanP, U, Rate) ; Rate = R ).

option_arg_(Args, Key, Default, Value) :-
    (   get_dict(Key, Args, V), V \== null -> Value = V ; Value = Default ).

profile_arg_(Args, Key, P) :-
    (   get_dict(Key, Args, V), V \== null -> atom_string(P, V) ; P = none ).

tree_json_(Goal, Kitchen, Tree, Options, Method, Reply) :-
    Tree = tree(_, _, Human),
    task_tree_steps(Tree, Options, Steps),
    length(Human, M),
    tree_json_steps_(Goal, Kitchen, Tree, Steps, M, Options, Method, Reply).

tree_json_steps_(Goal, Kitchen, Tree, Steps, M, Options, Method, Reply) :-
    Tree = tree(_, P, _),
    option(level(Level), Options, 3),
    task_tree_goal(Goal, Kitchen, Tree, Options, GoalNode),
    node_dict(GoalNode, GD),
    option(human(HumanProfile), Options, none),
    maplist(step_json_(HumanProfile), Steps, Units),
    tree_substitutions(Goal, Kitchen, Tree, Options, Uses),
    maplist(use_json_, Uses, Subs),
    Reply = _{found: true, goal: GD, units: Units, success_probability: P,
              human_steps: M, missing: [], missing_alternatives: [],
              level: Level, method: Method, reason: "", substitutions: Subs}.

step_json_(HP, step(U, Motion, Pf, Rate, R), _{unit: U, motion: Motion, inputs: Ins,
                                                outputs: Outs, success_rate: Rate,
                                                robot_rate: R, human_rate: H,
                                                performer: Pf, active: Act}) :-
    unit_parts_(U, Ins, Outs, Act),
    unit_human_rate(HP, U, H).

% unit_parts_(+U, -Ins, -Outs, -Act): the JSON of a unit's objects, made
% once per unit and load (a warm query's tree costs its search, not the
% conversion of the same units again); kept per store until its level
% index changes (a load)
:- dynamic unit_parts_cache_/5, unit_parts_gen_/2.   % Store, U, ...; Store, Gen

unit_parts_(U, Ins, Outs, Act) :-
    current_store(S),
    level_index_(3, Gen, _),
    (   unit_parts_gen_(S, Gen0), Gen0 == Gen
    ->  true
    ;   retractall(unit_parts_cache_(S, _, _, _, _)),
        retractall(unit_parts_gen_(S, _)),
        assertz(unit_parts_gen_(S, Gen))
    ),
    (   unit_parts_cache_(S, U, Ins0, Outs0, Act0)
    ->  Ins = Ins0, Outs = Outs0, Act = Act0
    ;   unit_inputs(U, In), maplist(node_dict, In, Ins),
        unit_outputs(U, Out), maplist(node_dict, Out, Outs),
        active_nodes_(U, Active),
        maplist(node_dict, Active, Act),
        assertz(unit_parts_cache_(S, U, Ins, Outs, Act))
    ).

% the objects of unit U in motion: inputs, then outputs that are no input
active_nodes_(U, Nodes) :-
    findall(N, ( object_flag(U, input, Pos, 1), unit_node(U, input, Pos, N) ), Ins),
    unit_inputs(U, All),
    findall(N, ( object_flag(U, output, Pos, 1), unit_node(U, output, Pos, N),
                 \+ ( member(I, All), I == N ) ), Outs),
    append(Ins, Outs, Ns),
    list_to_set_(Ns, Nodes).

use_json_(use(Needed, Have, Note), _{needed: N, have: H, note: NoteText}) :-
    node_dict(Needed, N),
    (   Have = node(_, _, _) -> node_dict(Have, H) ; format(string(H), "~q", [Have]) ),
    format(string(NoteText), "~q", [Note]).

failure_json_(Goal, Options, Method, Result, Reply) :-
    option(level(Level), Options, 3),
    option(human_steps(M), Options, 0),
    (   Level =:= 3, Goal = node(L, Ss0, Is0)
    ->  sort(Ss0, Ss), sort(Is0, Is),   % the one FOON object it matches (it was found)
        Node = node(L, Ss, Is)
    ;   goal_nodes(Goal, Level, [Node|_])
    ),
    node_dict(Node, GD0),
    goal_dict_(Goal, GD0, GD),
    (   Result = human_steps(Max)
    ->  Reason = human_steps, Alts = [], Flat = [], Note = ""
    ;   (   Result = missing(Alts0, cut_off(S))
        ->  format(string(Note), "the search for what the kitchen lacks was cut off after \c
                                  ~w s (its share of the time limit): the sets given are \c
                                  what it found by then, perhaps not the smallest", [S])
        ;   Result = missing(Alts0), Note = ""
        ),
        maplist(maplist(node_dict), Alts0, Alts),
        flatten_alts_(Alts0, Flat1),
        maplist(node_dict, Flat1, Flat),
        Reason = missing, Max = null
    ),
    Reply = _{found: false, goal: GD, units: [], success_probability: 0.0,
              human_steps: M, missing: Flat, missing_alternatives: Alts,
              level: Level, method: Method, reason: Reason, max_units: Max,
              substitutions: [], note: Note}.

% the goal as asked (canonical) for a node, the matched FOON object for a
% course-form goal
goal_dict_(node(L, Ss, Is), _, D) :- !, node_dict(node(L, Ss, Is), D).
goal_dict_(_, D, D).

flatten_alts_(Alts, Flat) :-
    findall(N, ( member(A, Alts), member(N, A) ), Ns),
    list_to_set_(Ns, Flat).

list_to_set_([], []).
list_to_set_([X|Xs], [X|Ys]) :-
    exclude_eq_(Xs, X, Xs1),
    list_to_set_(Xs1, Ys).

exclude_eq_([], _, []).
exclude_eq_([Y|Ys], X, Zs) :-
    (   Y == X -> Zs = Zs1 ; Zs = [Y|Zs1] ),
    exclude_eq_(Ys, X, Zs1).
