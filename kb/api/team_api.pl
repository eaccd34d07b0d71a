:- module(foon_team_api, []).
:- use_module(library(apply), [maplist/3, maplist/4]).
:- use_module(library(lists), [member/2]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module('../core/weights', [unit_duration/3]).
:- use_module('../retrieval/api', [task_tree_goal/5]).
:- use_module('../core/writer', [node_dict/2]).
:- use_module('../core/schema', [unit/2, node_key/3]).
:- use_module('../execution/semantics', [step_effects/4]).
:- use_module('../execution/team').
:- use_module(retrieval_api, [query_args_/4, failure_json_/5, step_json_/3]).

/** <module> py_api endpoints for performers: step durations and teams

The endpoints of foonlogic.schedule and foonlogic.team, added to the
table of py_api.pl (py_api:endpoint/3 is multifile).  Goals, kitchens
(also by `kitchen_id`), options and the JSON of steps and failures are
those of retrieval_api.pl, whose converters are used here so that a team
tree reads like any tree.

  - `unit_durations` {units: [U], profile: P|null} -> [Seconds|null]:
    how long the performer of profile P takes for each unit
    (weights.pl's unit_duration/3; null profile: the FOON's times only),
    null where nothing says.
  - `team_tree` {goal, kitchen | kitchen_id, level, timeout,
    team: [{name, kind, profile|null, max_steps|null}]} -> a tree as
    `retrieve` gives it, each step's `performer` the name of its
    performer and `rates` {Name: Rate} of every performer; `method`
    "team", `team_method` best | budget | enumeration, `human_steps` the
    steps of human performers; a failure has `found` false and `reason`
    `missing` or `limits` (trees exist, but no assignment meets the limits).
  - `step_effect_positions` {level, objects: [Node], steps: [{inputs: [I],
    outputs: [I]}]} -> [{needs: [I], changes: [I], adds: [I]}]: what each
    step does (semantics.pl's step_effects/4), its objects given once in
    `objects` and named by their index there (from 0) so that a long plan
    is sent and answered cheaply (foonlogic.dependencies.state_changes):
    `needs` the inputs it needs, `changes` those it changes, `adds` the
    outputs that come in, each as an index into `objects`.
*/

:- multifile py_api:endpoint/3.

py_api:endpoint(unit_durations, Args, Durations) :-
    (   get_dict(profile, Args, P0), P0 \== null -> atom_string(P, P0) ; P = none ),
    maplist(duration_or_null_(P), Args.units, Durations).

duration_or_null_(P, U, D) :-
    (   unit_duration(P, U, D0) -> D = D0 ; D = null ).

py_api:endpoint(step_effect_positions, Args, Reply) :-
    (   get_dict(level, Args, L), L \== null -> Level = L ; Level = 3 ),
    must_be(oneof([1, 2, 3]), Level),
    maplist(json_node_, Args.objects, Nodes),
    Objects =.. [o|Nodes],
    maplist(step_positions_(Level, Objects), Args.steps, Reply).

step_positions_(Level, Objects, Step, _{needs: Needs, changes: Changes, adds: Adds}) :-
    maplist(object_at_(Objects), Step.inputs, Ins),
    maplist(object_at_(Objects), Step.outputs, Outs),
    step_effects(Level, Ins, Outs, effects(NeedNodes, _, ChangePairs, AddNodes)),
    maplist(change_from_, ChangePairs, ChangeNodes),
    pairs_keys_positions_(Level, Ins, Step.inputs, KIn),
    pairs_keys_positions_(Level, Outs, Step.outputs, KOut),
    maplist(position_of_(Level, KIn), NeedNodes, Needs),
    maplist(position_of_(Level, KIn), ChangeNodes, Changes),
    maplist(position_of_(Level, KOut), AddNodes, Adds).

object_at_(Objects, I, N) :-
    must_be(nonneg, I),
    I1 is I + 1,
    arg(I1, Objects, N).

change_from_(change(In, _), In).

pairs_keys_positions_(Level, Nodes, Positions, Pairs) :-
    maplist(key_position_(Level), Nodes, Positions, Pairs).

key_position_(Level, N, I, K-I) :-
    node_key(Level, N, K).

json_node_(D, N) :-
    node_dict(N, D).

position_of_(Level, Pairs, N, I) :-
    node_key(Level, N, K),
    memberchk(K-I, Pairs).

py_api:endpoint(team_tree, Args, Reply) :-
    query_args_(Args, Goal, Kitchen, Options),
    maplist(performer_arg_, Args.team, Team),
    team_tree(Goal, Kitchen, Team, Result, Options),
    (   Result = team_tree(Units, P, Names, How)
    ->  team_json_(Goal, Kitchen, Team, Units, P, Names, How, Options, Reply)
    ;   Result = missing(Alts)
    ->  failure_json_(Goal, Options, team, missing(Alts), Reply0),
        Reply = Reply0.put(_{team_method: null})
    ;   failure_json_(Goal, Options, team, missing([]), Reply0),
        Reply = Reply0.put(_{reason: limits, team_method: null})
    ).

performer_arg_(D, performer(Name, Kind, Profile, Limit)) :-
    atom_string(Name, D.name),
    (   get_dict(kind, D, K0), K0 \== null -> atom_string(Kind, K0) ; Kind = robot ),
    (   get_dict(profile, D, P0), P0 \== null -> atom_string(Profile, P0) ; Profile = none ),
    (   get_dict(max_steps, D, L0), L0 \== null -> Limit = L0 ; Limit = inf ).

team_json_(Goal, Kitchen, Team, Units, P, Names, How, Options, Reply) :-
    option_level_(Options, Level),
    task_tree_goal(Goal, Kitchen, tree(Units, P, []), Options, GoalNode),
    node_dict(GoalNode, GD),
    maplist(team_step_json_(Team), Units, Names, Steps),
    aggregate_all(count, ( member(N, Names), memberchk(performer(N, human, _, _), Team) ), M),
    Reply = _{found: true, goal: GD, units: Steps, success_probability: P,
              human_steps: M, missing: [], missing_alternatives: [], level: Level,
              method: team, team_method: How, reason: "", substitutions: []}.

option_level_(Options, L) :- ( memberchk(level(L0), Options) -> L = L0 ; L = 3 ).

team_step_json_(Team, U, Name, Step) :-
    team_rates(Team, U, Rates),
    memberchk(Name-R, Rates),
    memberchk(performer(Name, Kind, _, _), Team),
    unit(U, Motion),
    step_json_(none, step(U, Motion, Kind, R, R), Step0),
    dict_pairs(RatesDict, _, Rates),
    (   Kind == human -> HR = R ; HR = null ),
    Step = Step0.put(_{performer: Name, kind: Kind, success_rate: R, robot_rate: R,
                       human_rate: HR, rates: RatesDict}).
