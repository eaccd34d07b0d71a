:- module(foon_team,
          [ team_tree/5,                % +Goal, +Kitchen, +Team, -TeamTree, +Options
            team_assignment/4,          % +Team, +Units, -Assignment, -Probability
            team_rates/3,               % +Team, +Unit, -Rates
            team_best_profile/2,        % +Team, -Profile
            check_team/1                % +Team
          ]).
:- use_module(library(apply), [maplist/2, maplist/3, maplist/4, foldl/4, include/3,
                               exclude/3, partition/4]).
:- use_module(library(lists), [member/2, nth1/3, max_member/2, sum_list/2, last/2]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(library(option), [option/2, option/3, select_option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, type_error/2, existence_error/2]).
:- use_module(library(assoc), [empty_assoc/1, put_assoc/4, get_assoc/3, assoc_to_list/2,
                               assoc_to_values/2]).
:- use_module(library(time), [call_with_time_limit/2]).
:- use_module('../core/weights', [unit_rate/3, unit_human_rate/3, robot_profile/1,
                        robot_profile_best_of/2, robot_profile_entry/2]).
:- use_module('../retrieval/api', [retrieve_tree/4, task_tree/4, success_table/4]).

/** <module> Teams of performers: the most probable tree and assignment (section 7.5.3)

A team is a list of performers

    performer(Name, Kind, Profile, Limit)

Kind `robot` or `human`; Profile a profile of weights.pl or `none` (a
robot without one has the FOON's own weights, a human 1.0); Limit the
most steps the performer takes, a number or `inf`.  A robot's rate for a
unit is unit_rate/3 of its profile, a human's unit_human_rate/3.

## The problem

Given a goal and a kitchen, find a task tree T (kb/retrieval/api.pl) and an
assignment a of its units to performers that maximise

    P(T, a) = prod_{u in T} r_{a(u)}(u)

subject to the limits: performer p takes at most Limit_p units, and a
human with a limit takes at most N - 1 of the N units of T when the
team has a robot — the rule of section 7.3, where a human assistant
with a budget of M steps helps the robot (M =< N - 1).  Performers
without a limit have no such rule.

## Exact methods

  - *No limits.*  Units are independent: each goes to its best
    performer, so P(T) = prod_u max_p r_p(u), and the best tree is the
    optimal retrieval (exact, kb/retrieval/optimal.pl) under the best-of
    profile of the team (robot_profile_best_of/2).
  - *One human with a budget M and a rate that is the same for every
    unit* (no profile: 1.0, or a profile of a default only), every other
    performer without a limit, at least one of them a robot: with b(u) the best rate of the others and
    c the human's, for a fixed tree and m human units the best choice is
    the m units of lowest b(u) (exchange argument: trading a unit of
    higher b for one of lower b changes the product by b_hi/b_lo >= 1),
    which is retrieval's human-step rule; so the optimum is the best row
    of success_table/4 for robot(best-of the others), human(H), rows
    m = 0..M (rows need trees of more than m units: the N - 1 rule).
    This is "the existing M-human rule over several robots".
  - *Anything else* (several limits, a limited robot, a human whose rate
    varies): first the tree T* of the unlimited optimum (retrieval under
    the best-of profile of the whole team) with its best assignment
    within the limits (team_assignment/4).  When that reaches the
    unlimited bound prod_u max_p r_p(u) of T* — the limits do not bind —
    it is optimal, since every tree's value is at most its own bound and
    T*'s bound is the largest (method `bound`).  Otherwise every task
    tree (task_tree/4, method(all)) with its best assignment by dynamic
    programming over the units and the numbers of units each limited
    performer has taken; trees whose unlimited bound cannot beat the best
    so far (T*'s assignment to start with) are skipped (method
    `enumeration`).  Exact, and exponential in the FOON in the worst case
    as enumeration is; bounded by the timeout.  Avoiding the enumeration
    when the limits bind needs a search over trees that carries the
    counts of the limited performers (or trees in order of their bound),
    which is retrieval's search, not this module's.

Ties keep the first tree found and, per unit, the first performer of
the team among the best.  tests/test_team.py checks every method
against an independent enumeration of trees and assignments.
*/

:- multifile error:has_type/2.
error:has_type(team_performer, performer(N, K, P, L)) :-
    atom(N), memberchk(K, [robot, human]), atom(P),
    ( L == inf -> true ; integer(L), L >= 0 ).

%!  check_team(+Team:list) is det.
%
%   Team is a list of performers with distinct names whose profiles
%   exist.
%
%   @error type_error(team_performer, P) for a malformed performer.
%   @error domain_error(team, Team) for an empty team or a repeated name.
%   @error existence_error(robot_profile, P) for an unknown profile.

check_team(Team) :-
    must_be(list(team_performer), Team),
    (   Team == [] -> domain_error(team, Team) ; true ),
    maplist(performer_name_, Team, Names),
    sort(Names, Set),
    length(Names, L1), length(Set, L2),
    (   L1 =:= L2 -> true ; domain_error(team, Team) ),
    forall(( member(performer(_, _, P, _), Team), P \== none ),
           (   robot_profile(P) -> true ; existence_error(robot_profile, P) )).

performer_name_(performer(N, _, _, _), N).

%!  team_rates(+Team, +Unit:integer, -Rates:list) is det.
%
%   Rates lists Name-Rate for each performer of Team, in team order.

team_rates(Team, U, Rates) :-
    maplist(performer_rate_(U), Team, Rates).

performer_rate_(U, performer(N, robot, P, _), N-R) :- !, unit_rate(P, U, R).
performer_rate_(U, performer(N, human, P, _), N-R) :- unit_human_rate(P, U, R).

%!  team_best_profile(+Team, -Profile:atom) is det.
%
%   Profile is a best-of profile (weights.pl) of Team's performers: its
%   rate for a unit is the best performer's.  Registered in the current
%   store under a name made of the members, once.

team_best_profile(Team, Profile) :-
    maplist(member_term_, Team, Members0),
    sort(Members0, Members),
    format(atom(Profile), "team best of ~w", [Members]),
    robot_profile_best_of(Profile, Members).

member_term_(performer(_, Kind, P, _), Member) :-
    Member =.. [Kind, P].

%!  team_assignment(+Team, +Units:list, -Assignment:list, -Probability:float) is semidet.
%
%   Assignment lists the performer's name for each unit of Units (a task
%   tree), so that the product of their rates, Probability, is the
%   highest the limits of Team allow (module documentation).  Fails if
%   no assignment meets the limits.

team_assignment(Team, Units, Assignment, P) :-
    length(Units, N),
    limits_(Team, N, Free, Limited),
    maplist(unit_options_(Free, Limited), Units, Options),
    length(Limited, K),
    length(Zero, K), maplist(=(0), Zero),
    pairs_values(Limited, Caps),
    empty_assoc(A0),
    put_assoc(Zero, A0, 1.0-[], Start),
    foldl(dp_step_(Caps), Options, Start, Final),
    assoc_to_values(Final, Values),
    Values \== [],
    best_value_(Values, P-Rev),
    reverse_(Rev, Assignment).

% Free: the best performer without a limit per unit; Limited: Name-Cap pairs
limits_(Team, N, Free, Limited) :-
    partition(unlimited_, Team, Free, Lim0),
    (   memberchk(performer(_, robot, _, _), Team) -> HasRobot = true ; HasRobot = false ),
    N1 is max(N - 1, 0),
    maplist(cap_(HasRobot, N1), Lim0, Limited).

unlimited_(performer(_, _, _, L)) :- L == inf.

cap_(true, N1, performer(Name, human, P, L), performer(Name, human, P, L)-Cap) :- !,
    Cap is min(L, N1).
cap_(_, _, performer(Name, K, P, L), performer(Name, K, P, L)-L).

% options for one unit: free(Name, Rate) for the best free performer (if
% any), then limited(I, Name, Rate) for each limited performer, in order
unit_options_(Free, Limited, U, Opts) :-
    (   Free == []
    ->  Opts = Lim
    ;   team_rates(Free, U, Rates),
        best_rate_(Rates, Name-R),
        Opts = [free(Name, R)|Lim]
    ),
    findall(limited(I, LName, LR),
            ( nth1(I, Limited, Perf-_),
              Perf = performer(LName, _, _, _),
              performer_rate_(U, Perf, LName-LR) ),
            Lim).

best_rate_([X|Xs], Best) :- foldl(better_rate_, Xs, X, Best).
better_rate_(N-R, N0-R0, B) :- ( R > R0 -> B = N-R ; B = N0-R0 ).

dp_step_(Caps, Opts, A0, A) :-
    assoc_to_list(A0, States),
    empty_assoc(E),
    foldl(expand_(Caps, Opts), States, E, A).

expand_(Caps, Opts, Counts-(P0-Rev), A0, A) :-
    foldl(option_1_(Caps, Counts, P0, Rev), Opts, A0, A).

option_1_(Caps, Counts, P0, Rev, Opt, A0, A) :-
    option_(Opt, Caps, Counts, P0, Rev, A0, A).

option_(free(Name, R), _, Counts, P0, Rev, A0, A) :-
    P is P0 * R,
    keep_better_(Counts, P-[Name|Rev], A0, A).
option_(limited(I, Name, R), Caps, Counts, P0, Rev, A0, A) :-
    nth1(I, Counts, C), nth1(I, Caps, Cap),
    (   C < Cap
    ->  inc_nth_(I, Counts, Counts1),
        P is P0 * R,
        keep_better_(Counts1, P-[Name|Rev], A0, A)
    ;   A = A0
    ).

keep_better_(Key, P-V, A0, A) :-
    (   get_assoc(Key, A0, P1-_), P1 >= P
    ->  A = A0
    ;   put_assoc(Key, A0, P-V, A)
    ).

inc_nth_(1, [C|Cs], [C1|Cs]) :- !, C1 is C + 1.
inc_nth_(I, [C|Cs], [C|Cs1]) :- I1 is I - 1, inc_nth_(I1, Cs, Cs1).

best_value_([V|Vs], Best) :- foldl(better_value_, Vs, V, Best).
better_value_(P-R, P0-R0, B) :- ( P > P0 -> B = P-R ; B = P0-R0 ).

reverse_(L, R) :- foldl(cons_, L, [], R).
cons_(X, L, [X|L]).

%!  team_tree(+Goal, +Kitchen:list, +Team:list, -Result, +Options:list) is det.
%
%   Result is team_tree(Units, Probability, Assignment, Method): a task
%   tree for Goal from Kitchen (Units in an executable order) and the
%   name of the performer of each unit, together the most probable under
%   the limits of Team (module documentation), found by Method `best`
%   (no limits), `budget` (one human budget), `bound` (limits that do not
%   bind on the unlimited optimum) or `enumeration`; or
%   missing(Alternatives) when no tree exists (retrieve_tree/4's), or
%   `no_assignment` when trees exist but none can be assigned within the
%   limits.  Options: level(L), timeout(S) as for task_tree/4.
%
%   @error as check_team/1 and task_tree/4.

team_tree(Goal, Kitchen, Team, Result, Options0) :-
    check_team(Team),
    exclude(performer_option_, Options0, Options),
    partition(unlimited_, Team, Free, Limited),
    (   Limited == []
    ->  team_best_profile(Free, Best),
        retrieve_tree(Goal, Kitchen, [method(optimal), robot(Best), human(none),
                                      human_steps(0)|Options], R0),
        (   R0 = tree(tree(Units, P, _))
        ->  team_assignment(Team, Units, Assignment, _),
            Result = team_tree(Units, P, Assignment, best)
        ;   failure_(R0, Result)
        )
    ;   memberchk(performer(_, robot, _, _), Free),
        Limited = [performer(_, human, HP, M)],
        constant_human_(HP)
    ->  team_best_profile(Free, Best),
        success_table(Goal, Kitchen, Table,
                      [robot(Best), human(HP), max_human_steps(M)|Options]),
        (   Table == []
        ->  retrieve_tree(Goal, Kitchen, [method(optimal), robot(Best)|Options], R0),
            failure_(R0, Result)
        ;   best_row_(Table, tree(Units, P, _)),
            team_assignment(Team, Units, Assignment, P1),
            Result = team_tree(Units, P1, Assignment, budget),
            must_agree_(P, P1)
        )
    ;   enumerate_(Goal, Kitchen, Team, Options, Result)
    ).

performer_option_(O) :-
    functor(O, F, _),
    memberchk(F, [robot, human, human_steps, method, max_human_steps]).

failure_(missing(Alts), missing(Alts)) :- !.
failure_(human_steps(_), no_assignment) :- !.
failure_(R, R).

% a human profile whose rate is the same for every unit
constant_human_(none) :- !.
constant_human_(P) :-
    \+ ( robot_profile_entry(P, E), E \= default(_),
         \+ E = duration(_, _), \+ E = duration(_, _, _), \+ E = default_duration(_) ).

best_row_(Table, Tree) :-
    pairs_values(Table, Trees),
    foldl(better_tree_, Trees, tree([], -1.0, []), Tree).

better_tree_(T, B0, B) :-
    T = tree(_, P, _),
    B0 = tree(_, P0, _),
    (   P > P0 -> B = T ; B = B0 ).

% the budget method's probability is the DP's (a consistency check)
must_agree_(P, P1) :-
    (   abs(P - P1) =< 1e-9 * max(1.0, abs(P))
    ->  true
    ;   throw(error(team_consistency(P, P1), _))
    ).

% With limits: first the tree of the unlimited optimum (every unit at its
% best performer, the best-of profile of the whole team).  If its best
% assignment within the limits reaches that unlimited bound, no tree can
% do better (each tree's value is at most its bound, and this bound is
% the largest): method `bound`, no enumeration.  Otherwise it is the
% incumbent the enumeration has to beat.
enumerate_(Goal, Kitchen, Team, Options, Result) :-
    team_best_profile(Team, Best),
    retrieve_tree(Goal, Kitchen, [method(optimal), robot(Best), human(none),
                                  human_steps(0)|Options], R0),
    (   R0 = tree(tree(Units, UB, _)),
        team_assignment(Team, Units, As, P)
    ->  (   P >= UB * (1 - 1e-12)
        ->  Result = team_tree(Units, P, As, bound)
        ;   enumerate_(Goal, Kitchen, Team, Options, best(team_tree(Units, P, As), P),
                       R0, Result)
        )
    ;   R0 = missing(_)
    ->  Result = R0
    ;   enumerate_(Goal, Kitchen, Team, Options, best(none, -1.0), R0, Result)
    ).

enumerate_(Goal, Kitchen, Team, Options, State, R0, Result) :-
    option(timeout(T), Options, 10),
    Search = forall(task_tree(Goal, Kitchen, tree(Units, _, _),
                              [method(all), robot(none)|Options]),
                    consider_(Team, Units, State)),
    (   T == inf
    ->  call(Search)
    ;   catch(call_with_time_limit(T, Search), time_limit_exceeded,
              throw(error(query_limit(time, T), _)))
    ),
    (   State = best(team_tree(Us, P, As), _)
    ->  Result = team_tree(Us, P, As, enumeration)
    ;   R0 = tree(_)
    ->  Result = no_assignment
    ;   failure_(R0, Result)
    ).

consider_(Team, Units, State) :-
    arg(2, State, Best),
    upper_bound_(Team, Units, UB),
    (   UB =< Best
    ->  true
    ;   team_assignment(Team, Units, As, P),
        P > Best
    ->  nb_setarg(1, State, team_tree(Units, P, As)),
        nb_setarg(2, State, P)
    ;   true
    ).

upper_bound_(Team, Units, UB) :-
    foldl(unit_bound_(Team), Units, 1.0, UB).

unit_bound_(Team, U, B0, B) :-
    team_rates(Team, U, Rates),
    pairs_values(Rates, Rs),
    max_member(R, Rs),
    B is B0 * R.

:- multifile prolog:error_message//1.
prolog:error_message(team_consistency(P, P1)) -->
    [ 'team retrieval: the budget method gave ~w but its assignment ~w'-[P, P1] ].
