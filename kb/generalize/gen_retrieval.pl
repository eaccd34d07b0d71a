:- module(foon_gen_retrieval,
          [ substitute_tree/5,          % +Goal, +Kitchen, +Options, -Tree, -Substitutions
            generalized_tree/6,         % +Goal, +Kitchen, +Options, -Tree, -Fills, -Steps
            cut_node/3                  % +Level, +Node, -Cut
          ]).
:- use_module(library(apply), [maplist/3, include/3]).
:- use_module(library(lists), [member/2]).
:- use_module(library(option), [option/2, option/3, select_option/4]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(solution_sequences), [limit/2]).
:- use_module('../core/store').
:- use_module('../retrieval/api', [task_tree/4, tree_substitutions/5]).
:- use_module(substitution, [substitution_options/2, kitchen_substitute/5]).
:- use_module(category, [generalize_node/2]).
:- use_module(degeneralize, [degeneralize/5]).

/** <module> Retrieval with substitution, and retrieval on FOON-GEN

Two ways of answering a goal the regular FOON cannot make from the
kitchen, both on top of task_tree/4 (kb/retrieval/api.pl):

  - *Substitution at query time* (the Prolog way of FOON-EXP): through
    retrieval's kitchen_has/6 hook, with `matcher(substitute(SubOptions))`
    a needed object the kitchen lacks is available when a kitchen object
    can stand for it (substitution.pl: similar above a threshold, or of
    the same category).  Nothing is added to the knowledge base.  The
    tree says which kitchen object stood for which needed object.
  - *Generalized retrieval* (FOON-GEN, category.pl): the goal and the
    kitchen are generalized, a tree is searched in the generalized store
    and degeneralized (degeneralize.pl); a tree whose category slots the
    kitchen cannot fill is rejected and the next one tried.
*/

:- multifile foon_retrieval:kitchen_has/6.

foon_retrieval:kitchen_has(substitute(SubOptions), Level, Needed, Items, Have, Subs) :-
    include(is_node_, Items, Nodes),
    member(Have, Nodes),
    cut_node(Level, Have, Cut),
    once(kitchen_substitute(Needed, [Cut], SubOptions, _, Subs)).

is_node_(node(_, _, _)).

%!  cut_node(+Level, +Node, -Cut) is det.
%
%   Cut is Node with what Level ignores removed: the ingredients at
%   level 2, the states too at level 1.

cut_node(3, N, N).
cut_node(2, node(L, Ss, _), node(L, Ss, [])).
cut_node(1, node(L, _, _), node(L, [], [])).

%!  substitute_tree(+Goal, +Kitchen, +Options, -Tree, -Substitutions) is nondet.
%
%   Tree is a task tree (as task_tree/4) for Goal when kitchen objects
%   may stand for the needed objects the kitchen lacks.  Options are
%   those of task_tree/4 plus substitution_options/2's threshold(T),
%   source(Src), category(Bool) and similarity(Bool).  Substitutions is
%   the sorted list of `sub(Needed, Used, Why)` label pairs the tree
%   relies on (Why a score or category(C)), [] if it needs none.

substitute_tree(Goal, Kitchen, Options, Tree, Subs) :-
    sub_options_(Options, SubOpts, RetrOpts),
    ROpts = [matcher(substitute(SubOpts))|RetrOpts],
    task_tree(Goal, Kitchen, Tree, ROpts),
    tree_substitutions(Goal, Kitchen, Tree, ROpts, Uses),
    findall(S, ( member(use(_, _, Ss), Uses), member(S, Ss) ), Subs0),
    sort(Subs0, Subs).

sub_options_(Options, SubOpts, RetrOpts) :-
    must_be(list, Options),
    partition_opts_(Options, Sub0, RetrOpts),
    substitution_options(Sub0, SubOpts).

partition_opts_([], [], []).
partition_opts_([O|Os], Sub, Retr) :-
    functor(O, N, 1),
    (   memberchk(N, [threshold, source, category, similarity])
    ->  Sub = [O|Sub1], partition_opts_(Os, Sub1, Retr)
    ;   Retr = [O|Retr1], partition_opts_(Os, Sub, Retr1)
    ).

%!  generalized_tree(+Goal, +Kitchen, +Options, -Tree, -Fills, -Steps) is nondet.
%
%   In the current store, a FOON-GEN made by generalize_store/1: Tree is
%   a task tree for the generalized Goal from the generalized Kitchen
%   whose category slots Kitchen can fill; Fills and Steps as
%   degeneralize/5.  Goal and Kitchen are concrete nodes.  Options are
%   those of task_tree/4.  The trees tried: with method(all), up to
%   max_trees(N) trees (default 50) in enumeration order; otherwise the
%   tree of the method given (default `optimal`) and then the greedy
%   tree, so that a tree that cannot be filled gives way to another.

generalized_tree(Goal, Kitchen, Options0, Tree, Fills, Steps) :-
    must_be(list, Kitchen),
    select_option(max_trees(Max), Options0, Options1, 50),
    select_option(method(Method), Options1, Options, optimal),
    generalize_node(Goal, GGoal),
    include(is_node_, Kitchen, Nodes),
    maplist(generalize_node, Nodes, GKitchen0),
    sort(GKitchen0, GKitchen),
    candidate_(Method, Max, GGoal, GKitchen, Options, Tree),
    Tree = tree(Units, _, _),
    degeneralize(Units, Goal, Nodes, Fills, Steps).

candidate_(all, Max, GGoal, GKitchen, Options, Tree) :- !,
    limit(Max, task_tree(GGoal, GKitchen, Tree, [method(all)|Options])).
candidate_(Method, _, GGoal, GKitchen, Options, Tree) :-
    (   task_tree(GGoal, GKitchen, Tree, [method(Method)|Options])
    ;   Method \== greedy,
        task_tree(GGoal, GKitchen, Tree, [method(greedy)|Options])
    ).
