:- module(foon_semantics_api,
          [ kitchen_items_json/3,       % +Args, +Kitchen, -Items
            kitchen_items_labels/3,     % +Args, +Items0, -Items
            effects_json/2,             % +Effects, -Dict
            conflict_json/2             % +Conflict, -Dict
          ]).
:- use_module(library(apply), [maplist/3, maplist/4, foldl/4, include/3]).
:- use_module(library(ordsets), [list_to_ord_set/2, ord_memberchk/2, ord_add_element/3,
                                 ord_union/3]).
:- use_module(library(lists), [member/2]).
:- use_module(library(error), [must_be/2]).
:- use_module('../core/schema', [unit/2, node_key/3]).
:- use_module('../core/writer', [node_dict/2]).
:- use_module(api_args, [arg_item/2]).
:- use_module('../execution/semantics').
:- use_module('../core/weights', [unit_rate/3]).

/** <module> py_api endpoints for the execution semantics (semantics.pl)

The simulator (foonlogic.execution.kitchen) and the PDDL export
(foonlogic.pddl) ask these; retrieval's post-pass is in retrieval_api.pl.

  - `unit_effects` `{level, units: [U] | null, robot}`: the effects of
    the given units (null: every unit), as
    `[{unit, motion, rate, needs, keeps, changes: [{from, to}], adds}]`
    (rate: the robot profile's, null robot: the FOON's own);
  - `step_effects` `{level, steps: [{inputs, outputs}]}`: the same for
    steps given by their objects;
  - `kitchen_state` `{level, kitchen, needs, unlimited}`: the state a
    kitchen starts in, `[{object, count, unlimited}]`;
  - `kitchen_nodes` (same arguments): the object each item enters as
    (kitchen_item_node/4), `[{object, unlimited}]`, in order;
  - `pddl_units` `{level, goals, kitchen, unlimited, robot}`: the units
    of a rate above 0 a PDDL task for the goal nodes keeps (backward from the goals, of those the
    ones that can start from the kitchen, of these the ones that still
    lead to a goal) and the kitchen's items as they enter, `{units,
    kitchen: [{object, unlimited}]}`;
  - `state_step` `{level, state, step: {inputs, outputs}}`:
    `{missing, state, added, removed}` (state, added and removed only
    when nothing is missing).

A kitchen item is an object in the canonical or course JSON form; the
key `"unlimited": true` marks one that never runs out; `unlimited`
(a list of labels, optional) marks every item of those labels.  An item
listed twice is two objects.
*/

:- multifile py_api:endpoint/3.

py_api:endpoint(unit_effects, Args, Reply) :-
    level_arg_(Args, Level),
    (   get_dict(units, Args, Us), Us \== null
    ->  true
    ;   findall(U, unit(U, _), Us)
    ),
    (   get_dict(robot, Args, R0), R0 \== null -> atom_string(Robot, R0) ; Robot = none ),
    findall(D, ( member(U, Us), unit_effects(Level, U, E), effects_json(E, D0),
                 unit(U, Motion), unit_rate(Robot, U, Rate),
                 D = D0.put(_{unit: U, motion: Motion, rate: Rate}) ), Reply).
py_api:endpoint(step_effects, Args, Reply) :-
    level_arg_(Args, Level),
    maplist(step_effects_json_(Level), Args.steps, Reply).
py_api:endpoint(kitchen_state, Args, Reply) :-
    level_arg_(Args, Level),
    maplist(json_node_, Args.needs, Needs),
    kitchen_items_json(Args, Args.kitchen, Items),
    kitchen_state(Level, Items, Needs, State),
    state_json_(State, Reply).
py_api:endpoint(kitchen_nodes, Args, Reply) :-
    level_arg_(Args, Level),
    maplist(json_node_, Args.needs, Needs),
    kitchen_items_json(Args, Args.kitchen, Items),
    maplist(item_node_json_(Level, Needs), Items, Reply).
py_api:endpoint(state_step, Args, Reply) :-
    level_arg_(Args, Level),
    json_state_(Level, Args.state, S0),
    maplist(json_node_, Args.step.inputs, Ins),
    maplist(json_node_, Args.step.outputs, Outs),
    step_effects(Level, Ins, Outs, E),
    state_missing(Level, S0, E, Missing),
    maplist(node_dict, Missing, MissingJ),
    (   Missing == []
    ->  state_apply(Level, S0, E, S, Added, Removed),
        state_json_(S, SJ),
        maplist(node_dict, Added, AddedJ),
        maplist(node_dict, Removed, RemovedJ),
        Reply = _{missing: [], state: SJ, added: AddedJ, removed: RemovedJ}
    ;   Reply = _{missing: MissingJ, state: null, added: [], removed: []}
    ).

py_api:endpoint(pddl_units, Args, _{units: Units, kitchen: Entered}) :-
    % the units a PDDL task for the goal nodes needs (foonlogic.pddl): backward
    % from the goals through what units bring in, of those the ones that can
    % start from the kitchen (forward, nothing used up), and of these the ones
    % that still lead to a goal; with the kitchen's items as they enter
    level_arg_(Args, Level),
    maplist(json_node_, Args.goals, Goals),
    kitchen_items_json(Args, Args.kitchen, Items),
    (   get_dict(robot, Args, R0), R0 \== null -> atom_string(Robot, R0) ; Robot = none ),
    findall(U-E, ( unit(U, _), unit_rate(Robot, U, Rate), Rate > 0,
                   unit_effects(Level, U, E) ), All),
    maplist(node_key(Level), Goals, GK0),
    sort(GK0, GoalKeys),
    backward_(All, Level, GoalKeys, Back),
    findall(N, ( member(_-effects(Ns, _, _, _), Back), member(N, Ns) ), Needs),
    maplist(item_node_json_(Level, Needs), Items, Entered),
    findall(K, ( member(item(I, _), Items), kitchen_item_node(Level, I, Needs, Node),
                 node_key(Level, Node, K) ), Have0),
    sort(Have0, Have),
    forward_(Back, Level, Have, Fired),
    backward_(Fired, Level, GoalKeys, Relevant),
    findall(U, member(U-_, Relevant), Units).

% backward_(+Pairs, +Level, +Keys, -Chosen): the units (U-Effects, in the
% order of Pairs) that bring in a wanted key, Keys wanted first and the
% needs of each unit chosen then
backward_(Pairs, Level, Keys, Chosen) :-
    list_to_ord_set(Keys, W0),
    backward_fix_(Pairs, Level, W0, [], Us),
    include(pair_in_(Us), Pairs, Chosen).

backward_fix_(Pairs, Level, W0, Us0, Us) :-
    foldl(back_step_(Level), Pairs, W0-Us0, W-Us1),
    (   Us1 == Us0 -> Us = Us0 ; backward_fix_(Pairs, Level, W, Us1, Us) ).

back_step_(Level, U-effects(Needs, _, _, Adds), W0-Us0, W-Us) :-
    (   \+ ord_memberchk(U, Us0),
        member(A, Adds), node_key(Level, A, K), ord_memberchk(K, W0)
    ->  ord_add_element(Us0, U, Us),
        maplist(node_key(Level), Needs, NKs0),
        list_to_ord_set(NKs0, NKs),
        ord_union(W0, NKs, W)
    ;   W = W0, Us = Us0
    ).

pair_in_(Us, U-_) :- ord_memberchk(U, Us).

% forward_(+Pairs, +Level, +Have, -Fired): the units that can ever start
% from the keys Have, nothing used up
forward_(Pairs, Level, Have0, Fired) :-
    list_to_ord_set(Have0, H0),
    forward_fix_(Pairs, Level, H0, [], Us),
    include(pair_in_(Us), Pairs, Fired).

forward_fix_(Pairs, Level, H0, Us0, Us) :-
    foldl(fore_step_(Level), Pairs, H0-Us0, H-Us1),
    (   Us1 == Us0 -> Us = Us0 ; forward_fix_(Pairs, Level, H, Us1, Us) ).

fore_step_(Level, U-effects(Needs, _, _, Adds), H0-Us0, H-Us) :-
    (   \+ ord_memberchk(U, Us0),
        forall(member(N, Needs), ( node_key(Level, N, K), ord_memberchk(K, H0) ))
    ->  ord_add_element(Us0, U, Us),
        maplist(node_key(Level), Adds, AKs0),
        list_to_ord_set(AKs0, AKs),
        ord_union(H0, AKs, H)
    ;   H = H0, Us = Us0
    ).

%!  kitchen_items_json(+Args:dict, +Kitchen:list, -Items:list) is det.
%
%   Items, `item(Term, Count)` for kitchen_state/4, from the kitchen's
%   JSON objects: Count is `inf` for an object with `"unlimited": true`
%   or whose label is in `Args.unlimited`, else 1.

kitchen_items_json(Args, Kitchen, Items) :-
    maplist(kitchen_item_json_, Kitchen, Items0),
    kitchen_items_labels(Args, Items0, Items).

kitchen_item_json_(D, item(Item, Count)) :-
    arg_item(D, Item),
    (   get_dict(unlimited, D, true) -> Count = inf ; Count = 1 ).

%!  kitchen_items_labels(+Args:dict, +Items0:list, -Items:list) is det.
%
%   Items0 with every item whose label (in lower case) is in
%   `Args.unlimited` made unlimited.

kitchen_items_labels(Args, Items0, Items) :-
    unlimited_labels_(Args, Labels),
    (   Labels == []
    ->  Items = Items0
    ;   maplist(item_by_label_(Labels), Items0, Items)
    ).

item_by_label_(Labels, item(Item, C0), item(Item, C)) :-
    arg(1, Item, Label),
    downcase_atom(Label, Lower),
    (   memberchk(Lower, Labels) -> C = inf ; C = C0 ).

unlimited_labels_(Args, Labels) :-
    (   get_dict(unlimited, Args, Ls), is_list(Ls)
    ->  maplist(lower_atom_, Ls, Labels)
    ;   Labels = []
    ).

%!  effects_json(+Effects, -Dict:dict) is det.

effects_json(effects(Needs, Keeps, Changes, Adds),
             _{needs: NJ, keeps: KJ, changes: CJ, adds: AJ}) :-
    maplist(node_dict, Needs, NJ),
    maplist(node_dict, Keeps, KJ),
    maplist(change_json_, Changes, CJ),
    maplist(node_dict, Adds, AJ).

change_json_(change(F, T), _{from: FJ, to: TJ}) :-
    node_dict(F, FJ),
    node_dict(T, TJ).

item_node_json_(Level, Needs, item(I, C), _{object: NJ, unlimited: U}) :-
    kitchen_item_node(Level, I, Needs, N),
    node_dict(N, NJ),
    (   C == inf -> U = true ; U = false ).

lower_atom_(S, A) :-
    atom_string(A0, S),
    downcase_atom(A0, A).

%!  conflict_json(+Conflict, -Dict:dict) is det.
%
%   `{text, step, unit, needs, by_step, by_unit, into}` (order_conflict/5).

conflict_json(C, D) :-
    conflict_text(C, Text),
    (   C = conflict(I, Id, X, J, IdJ, Into)
    ->  node_dict(X, XJ),
        ( Into == none -> IJ = null ; node_dict(Into, IJ) ),
        ( IdJ == none -> IdJJ = null ; IdJJ = IdJ ),
        D = _{text: Text, step: I, unit: Id, needs: XJ, by_step: J, by_unit: IdJJ, into: IJ}
    ;   C = goal_gone(J, IdJ, Node),
        ( Node == none -> NJ = null ; node_dict(Node, NJ) ),
        ( IdJ == none -> IdJJ = null ; IdJJ = IdJ ),
        D = _{text: Text, step: null, unit: null, needs: NJ, by_step: J, by_unit: IdJJ,
              into: null}
    ).

step_effects_json_(Level, S, D) :-
    get_dict(inputs, S, InsJ),
    get_dict(outputs, S, OutsJ),
    maplist(json_node_, InsJ, Ins),
    maplist(json_node_, OutsJ, Outs),
    step_effects(Level, Ins, Outs, E),
    effects_json(E, D).

state_json_(State, Reply) :-
    state_items(State, Items),
    maplist(state_item_json_, Items, Reply).

state_item_json_(item(N, C), _{object: NJ, count: CJ, unlimited: U}) :-
    node_dict(N, NJ),
    (   C == inf -> CJ = null, U = true ; CJ = C, U = false ).

json_state_(Level, Js, State) :-
    maplist(json_state_item_, Js, Items),
    kitchen_state(Level, Items, [], State).     % node items enter as themselves

json_state_item_(J, item(N, C)) :-
    get_dict(object, J, O),
    node_dict(N, O),
    (   get_dict(unlimited, J, true)
    ->  C = inf
    ;   get_dict(count, J, C),
        must_be(positive_integer, C)
    ).

json_node_(D, N) :- node_dict(N, D).

level_arg_(Args, Level) :-
    (   get_dict(level, Args, L), L \== null -> Level = L ; Level = 3 ),
    must_be(oneof([1, 2, 3]), Level).
