:- module(foon_retrieval_limits,
          [ time_limited_/2,            % +Options, :Goal
            limits_/3,                  % +Timeout, +MaxDepth, -Lim
            tick_/1,                    % !Lim
            reset_deadline_/1,          % !Lim
            depth_ok_/2,                % +Lim, +Units
            lim_count/2,                % +Lim, -Count
            lim_max_depth/2             % +Lim, -MaxDepth
          ]).
:- use_module(library(option), [option/3]).
:- use_module(library(time), [call_with_time_limit/2]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).

/** <module> Retrieval: the time and depth limits of a query

Every retrieval query is bounded: option `timeout(Seconds)` (default 10;
`inf` for none) and `max_depth(N)` (the most units a tree may have;
default `inf`).  Going past either raises
`error(query_limit(time, Seconds), _)` or `error(query_limit(depth, N), _)`,
never a wrong answer.  The deterministic queries run under
call_with_time_limit/2 (time_limited_/2), which stops them in any phase;
the backtracking search of method `all` watches the clock itself
(tick_/1), and its limit applies to finding each next tree.

A query's limits are one record (library(record)), made by limits_/3:

    lim(Deadline, TimeLimit, MaxDepth, Count)

  - deadline: the time (get_time/1) past which the query stops, or inf;
  - time_limit: the timeout option, to name in the error;
  - max_depth: the most units a tree may have, or inf;
  - count: the number of search steps so far.

Count is a destructive counter (nb_set_count_of_lim/2, nb_setarg/3
underneath), and so is the deadline that method `all` moves on for each
next tree: the count must include the steps of every branch of a
backtracking search, which backtracking would undo in a threaded
argument, and the missing-items search reads it as its step budget.
Loaded through kb/retrieval/api.pl.
*/

:- record lim(deadline, time_limit, max_depth, count = 0).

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

% limits_(+Timeout, +MaxDepth, -Lim): the limits of a query that starts now
limits_(T, D, Lim) :-
    (   T == inf -> Deadline = inf ; get_time(Now), Deadline is Now + T ),
    make_lim([deadline(Deadline), time_limit(T), max_depth(D)], Lim).

% tick_(+Lim): count a search step; check the clock every 256 steps

tick_(Lim) :-
    lim_count(Lim, C0),
    C is C0 + 1,
    nb_set_count_of_lim(C, Lim),
    (   C /\ 255 =:= 0
    ->  check_time_(Lim)
    ;   true
    ).

check_time_(Lim) :-
    lim_deadline(Lim, Deadline),
    (   Deadline == inf
    ->  true
    ;   get_time(Now),
        (   Now > Deadline
        ->  lim_time_limit(Lim, T),
            throw(error(query_limit(time, T), context(task_tree/4, _)))
        ;   true
        )
    ).

% reset_deadline_(!Lim): the time limit applies anew from now (method
% `all`: to finding each next tree)
reset_deadline_(Lim) :-
    lim_time_limit(Lim, T),
    (   T == inf -> true ; get_time(Now), D is Now + T, nb_set_deadline_of_lim(D, Lim) ).

% depth_ok_(+Lim, +N): a tree of N units is within the depth limit
depth_ok_(Lim, N) :-
    lim_max_depth(Lim, D),
    (   D == inf -> true
    ;   N =< D -> true
    ;   throw(error(query_limit(depth, D), context(task_tree/4, _)))
    ).

