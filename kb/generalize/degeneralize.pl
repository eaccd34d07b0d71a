:- module(foon_degeneralize,
          [ degeneralize/5              % +Units, +Goal, +Kitchen, -Fills, -Steps
          ]).
:- use_module(library(apply), [maplist/3, maplist/2, foldl/4, include/3, exclude/3]).
:- use_module(library(lists), [member/2, append/3, subtract/3, last/2, list_to_set/2]).
:- use_module(library(pairs), [pairs_keys_values/3, pairs_values/2]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module('../core/store').
:- use_module('../core/schema').
:- use_module(category, [category/1, object_category/2, generalize_label/2, generalize_node/2,
                         gen_unit_origin/2, gen_source_store/2]).

/** <module> Degeneralization: concrete objects for a generalized task tree

A task tree found in a generalized FOON (FOON-GEN, category.pl) names
categories: "chop a leafy vegetable on a work surface with cutlery".  A
robot needs objects.  Section 6.6.1 of the dissertation leaves open how
to map the categories back to "exact object instances found in the
environment"; this module answers it:

  1. Slots.  Every object node of the tree whose label is a category is
     a slot; the same node produced by one unit and consumed by a later
     one is one slot.  Within a unit, the single input and the single
     output of one category are the same physical object (lettuce whole
     -> lettuce chopped), so their slots are joined into one class.
  2. Domains.  A slot the tree takes from the kitchen (an input no
     earlier unit makes) can only be filled by a kitchen object whose
     generalized node is the slot; the goal's slot only by the goal's
     label.  A class's domain is the intersection of its members'
     domains.  A class with neither (an intermediate product such as a
     sauce) is filled from knowledge: the labels the regular units the
     generalized unit came from had there.
  3. A tree some of whose classes have an empty domain is rejected (the
     kitchen lacks an object of the category in the needed states);
     otherwise each class takes a label, and on backtracking the others.
  4. The concrete steps follow in tree order: kitchen objects enter as
     they are; each output gets its class's label, its ingredients of a
     category become the unit's concrete inputs (or their ingredients) of
     that category, and its related objects the unit's concrete object of
     that category, falling back to the regular units' labels.

Fills is the answer to "which object filled which slot": a list of
`fill(Slot, Label, How)` with Slot the generalized node, How one of
`kitchen` (taken from the kitchen), `goal` (the goal itself) and
`knowledge` (made on the way, named after the regular FOON).
*/

%!  degeneralize(+Units:list(integer), +Goal, +Kitchen:list, -Fills:list, -Steps:list)
%!      is nondet.
%
%   Units is a task tree of the current store, a generalized FOON made by
%   generalize_store/1, in executable order; Goal and Kitchen are
%   concrete nodes `node(Label, States, Ingredients)`.  Fills says which
%   concrete label fills each category slot (see the module doc), Steps
%   is the tree with concrete objects, `step(Unit, Motion, Inputs,
%   Outputs)` per unit.  Fails if some slot the kitchen must fill has no
%   kitchen object; backtracking gives other fillings.
%
%   @error existence_error(generalized_store, Store) if the current
%          store was not made by generalize_store/1.

degeneralize(Units, Goal, Kitchen, Fills, Steps) :-
    must_be(list(integer), Units),
    must_be(list, Kitchen),
    current_store(G),
    (   gen_source_store(G, _) -> true ; existence_error(generalized_store, G) ),
    maplist(unit_io_, Units, IOs),
    slots_(IOs, Slots),
    classes_(IOs, Slots, Classes),
    generalize_node(Goal, GGoal),
    produced_(IOs, Produced),
    maplist(class_domain_(IOs, Produced, GGoal, Goal, Kitchen), Classes, Domains),
    \+ memberchk(_-[], Domains),
    maplist(choose_, Domains, Chosen),
    findall(fill(Slot, L, How),
            ( member(Class-(L-How), Chosen), member(Slot, Class) ),
            Fills0),
    sort(Fills0, Fills),
    concrete_steps_(IOs, Produced, Fills, Kitchen, Goal, GGoal, Steps).

choose_(Class-Domain, Class-(L-How)) :-
    member(L-How, Domain).

% unit_io_(+U, -io(U, Motion, Inputs, Outputs))
unit_io_(U, io(U, M, Ins, Outs)) :-
    (   unit(U, M) -> true ; existence_error(foon_unit, U) ),
    unit_inputs(U, Ins),
    unit_outputs(U, Outs).

is_slot_(node(L, _, _)) :- category(L).

slots_(IOs, Slots) :-
    findall(N, ( member(io(_, _, Ins, Outs), IOs),
                 ( member(N, Ins) ; member(N, Outs) ),
                 is_slot_(N) ), Ns),
    sort(Ns, Slots).

% classes_: union of slots joined within a unit (single input and single
% output of one category label)
classes_(IOs, Slots, Classes) :-
    findall(A-B, ( member(io(_, _, Ins, Outs), IOs),
                   member(A, Ins), is_slot_(A), A = node(C, _, _),
                   include(label_is_(C), Ins, [_]),
                   include(label_is_(C), Outs, [B]),
                   A \== B ), Links),
    findall([S], member(S, Slots), Singletons),
    foldl(link_, Links, Slots-Singletons, _-Classes0),
    maplist(msort, Classes0, Classes1),
    sort(Classes1, Classes).

label_is_(C, node(C, _, _)).

% classes as a list of lists; start with singletons, merge on links
link_(A-B, Slots-Cs0, Slots-Cs) :-
    class_of_(A, Cs0, CA, Rest0),
    (   memberchk(B, CA)
    ->  Cs = Cs0
    ;   class_of_(B, Rest0, CB, Rest1),
        append(CA, CB, CAB),
        Cs = [CAB|Rest1]
    ).

class_of_(X, Cs0, C, Rest) :-
    (   select_class_(X, Cs0, C0, Rest0)
    ->  C = C0, Rest = Rest0
    ;   C = [X], Rest = Cs0
    ).

select_class_(X, [C|Cs], C, Cs) :- memberchk(X, C), !.
select_class_(X, [C|Cs], Found, [C|Rest]) :- select_class_(X, Cs, Found, Rest).

produced_(IOs, Produced) :-
    findall(N, ( member(io(_, _, _, Outs), IOs), member(N, Outs) ), Ns),
    sort(Ns, Produced).

class_domain_(IOs, Produced, GGoal, Goal, Kitchen, Class, Class-Domain) :-
    findall(D, ( member(S, Class), leaf_domain_(S, IOs, Produced, Kitchen, D) ), LeafDs),
    (   memberchk(GGoal, Class)
    ->  Goal = node(GL, _, _),
        GoalD = [GL-goal]
    ;   GoalD = none
    ),
    (   LeafDs == [], GoalD == none
    ->  knowledge_domain_(Class, IOs, Domain)
    ;   LeafDs == []
    ->  Domain = GoalD
    ;   intersect_all_(LeafDs, Ls),
        (   GoalD == none
        ->  findall(L-kitchen, member(L, Ls), Domain)
        ;   GoalD = [GL2-goal],
            (   memberchk(GL2, Ls) -> Domain = GoalD ; Domain = [] )
        )
    ).

% a slot taken from the kitchen: an input that no unit of the tree makes
leaf_domain_(S, IOs, Produced, Kitchen, Labels) :-
    \+ memberchk(S, Produced),
    once(( member(io(_, _, Ins, _), IOs), memberchk(S, Ins) )),
    findall(L, ( member(K, Kitchen),
                 K = node(L, _, _),
                 generalize_node(K, S) ), Ls),
    sort(Ls, Labels).

intersect_all_([D|Ds], Ls) :-
    foldl([X, A0, A]>>include([E]>>memberchk(E, X), A0, A), Ds, D, Ls).

knowledge_domain_(Class, IOs, Domain) :-
    findall(L, ( member(S, Class),
                 origin_node_(S, IOs, node(L, _, _)) ), Ls0),
    list_to_set(Ls0, Ls1),
    (   Ls1 \== []
    ->  Ls = Ls1
    ;   Class = [node(C, _, _)|_],
        findall(L, object_category(L, C), Ls)
    ),
    findall(L-knowledge, member(L, Ls), Domain).

% origin_node_(+Slot, +IOs, -Node): a concrete node of a regular unit
% that the generalized unit holding Slot came from, generalizing to Slot
origin_node_(S, IOs, Node) :-
    member(io(U, _, Ins, Outs), IOs),
    (   memberchk(S, Ins), Role = input
    ;   memberchk(S, Outs), Role = output
    ),
    current_store(G),
    gen_source_store(G, R),
    gen_unit_origin(U, RU),
    with_store(R, ( unit_node(RU, Role, _, Node),
                    generalize_node(Node, S) )).

% --- concrete steps ----------------------------------------------------

concrete_steps_(IOs, Produced, Fills, Kitchen, _Goal, _GGoal, Steps) :-
    foldl(concrete_step_(IOs, Produced, Fills, Kitchen), IOs, Steps, []-_, _).

% threaded state: Made, pairs GenNode-ConcreteNode of outputs so far
concrete_step_(IOs, Produced, Fills, Kitchen, io(U, M, Ins, Outs),
               step(U, M, CIns, COuts), Made0-_, Made-_) :-
    maplist(concrete_input_(Produced, Fills, Kitchen, Made0, IOs), Ins, CIns),
    maplist(concrete_output_(U, Fills, CIns, IOs), Outs, COuts),
    pairs_keys_values(New, Outs, COuts),
    append(New, Made0, Made).

concrete_input_(Produced, Fills, Kitchen, Made, IOs, N, C) :-
    (   memberchk(N-C0, Made)
    ->  C = C0
    ;   \+ memberchk(N, Produced),
        fill_label_(N, Fills, L),
        member(K, Kitchen),
        K = node(L, _, _),
        generalize_node(K, N)
    ->  C = K
    ;   concrete_output_(none, Fills, [], IOs, N, C)
    ).

fill_label_(N, Fills, L) :-
    (   memberchk(fill(N, L0, _), Fills) -> L = L0 ; N = node(L, _, _) ).

concrete_output_(_U, Fills, CIns, IOs, N, node(L, Ss, Is)) :-
    fill_label_(N, Fills, L),
    N = node(_, GSs, GIs),
    maplist(concrete_state_(N, CIns, IOs), GSs, Ss0),
    sort(Ss0, Ss),
    foldl(concrete_ingredient_(N, CIns, IOs), GIs, [], Is0),
    sort(Is0, Is).

concrete_state_(N, CIns, IOs, St0, St) :-
    (   compound(St0),
        compound_name_arguments(St0, Name, [R0]),
        category(R0)
    ->  (   member(node(L, _, _), CIns), object_category(L, R0)
        ->  R = L
        ;   member(node(_, Ss, _), CIns),
            member(St1, Ss), compound(St1),
            compound_name_arguments(St1, Name, [R1]),
            generalize_label(R1, R0)
        ->  R = R1
        ;   origin_node_(N, IOs, node(_, OSs, _)),
            member(St2, OSs), compound(St2),
            compound_name_arguments(St2, Name, [R2]),
            generalize_label(R2, R0)
        ->  R = R2
        ;   R = R0
        ),
        compound_name_arguments(St, Name, [R])
    ;   St = St0
    ).

concrete_ingredient_(N, CIns, IOs, I0, Is0, Is) :-
    (   category(I0)
    ->  findall(L, ( member(node(L1, _, Is1), CIns),
                     ( L = L1 ; member(L, Is1) ),
                     object_category(L, I0) ), Ls0),
        (   Ls0 \== []
        ->  Ls = Ls0
        ;   findall(L, ( origin_node_(N, IOs, node(_, _, OIs)),
                         member(L, OIs),
                         generalize_label(L, I0) ), Ls1),
            (   Ls1 = [First|_] -> Ls = [First] ; Ls = [I0] )
        ),
        append(Ls, Is0, Is)
    ;   Is = [I0|Is0]
    ).
