:- module(foon_retrieval_limits,
          [ time_limited_/2,            % +Options, :Goal
            limits_/3,                  % +Timeout, +MaxDepth, -Lim
            tick_/1,                    % !Lim
            reset_deadline_/1,          % !Lim
            depth_ok_/2                 % +Lim, +Units
          ]).
:- use_module(library(option), [option/3]).
:- use_module(library(time), [call_with_time_limit/2]).

/** <module> Retrieval: the time and depth limits of a query

Every retrieval query is bounded: option `timeout(Seconds)` (default 10;
`inf` for none) and `max_depth(N)` (the most units a tree may have;
default `inf`).  Going past either raises
`error(query_limit(time, Seconds), _)` or `error(query_limit(depth, N), _)`,
never a wrong answer.  The deterministic queries run under
call_with_time_limit/2 (time_limited_/2), which stops them in any phase;
the backtracking search of method `all` watches the clock itself
(tick_/1), and its limit applies to finding each next tree.

A query's limits are one term, lim(Deadline, TimeLimit, MaxDepth, Count),
made by limits_/3.  Count, the number of search steps so far, is a
destructive counter (nb_setarg/3): it must count the steps of every
branch of a backtracking search, which backtracking would otherwise undo,
and the missing-items search reads it as its step budget.  Loaded through
kb/retrieval/api.pl.
*/

:- meta_predicate time_limited_(+, 0).

:- multifile prolog:error_message//1.

prolog:error_message(query_limit(time, S)) -->
    [ 'task tree search exceeded its time limit of ~w s (option timeout)'-[S] ].
prolog:error_message(query_limit(depth, N)) -->
    [ 'task tree search exceeded its depth limit of ~w units (option max_depth)'-[N] ].

% time_limited_(+Options, :Goal): Goal (det) within the timeout of
% Options, whatever it does (the search also watches the clock, but
% building the index or a large graph does not)
time_limited_(Options, Goal) :-
    option(timeout(T), Options, 10),
    (   number(T), T > 0
    ->  catch(call_with_time_limit(T, Goal), time_limit_exceeded,
              throw(error(query_limit(time, T), context(task_tree/4, _))))
    ;   once(Goal)
    ).

limits_(T, D, lim(Deadline, T, D, 0)) :-
    (   T == inf -> Deadline = inf ; get_time(Now), Deadline is Now + T ).

% tick_(+Lim): count a search step; check the clock every 256 steps

tick_(Lim) :-
    arg(4, Lim, C0),
    C is C0 + 1,
    nb_setarg(4, Lim, C),
    (   C /\ 255 =:= 0
    ->  check_time_(Lim)
    ;   true
    ).

check_time_(Lim) :-
    arg(1, Lim, Deadline),
    (   Deadline == inf
    ->  true
    ;   get_time(Now),
        (   Now > Deadline
        ->  arg(2, Lim, T),
            throw(error(query_limit(time, T), context(task_tree/4, _)))
        ;   true
        )
    ).

reset_deadline_(Lim) :-
    arg(2, Lim, T),
    (   T == inf -> true ; get_time(Now), D is Now + T, nb_setarg(1, Lim, D) ).

depth_ok_(Lim, N) :-
    arg(3, Lim, D),
    (   D == inf -> true
    ;   N =< D -> true
    ;   throw(error(query_limit(depth, D), context(task_tree/4, _)))
    ).

