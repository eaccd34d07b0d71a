:- module(foon_retrieval_explain,
          [ explain_/5                  % +Goal, +Kitchen, +Options, +P1, -Result
          ]).
:- use_module(library(lists), [member/2, max_list/2]).
:- use_module(library(assoc), [assoc_to_keys/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2]).
:- use_module(library(time), [call_with_time_limit/3]).
:- use_module(query, [p_graph/2, g_info/2, g_whole/2, p_m/2, p_lim/2, p_items/2, p_matcher/2,
                      p_index/2, p_profiles/2, p_lv/2, set_m_of_p/3, set_graph_of_p/3]).
:- use_module(graph, [prepare_/5]).
:- use_module(optimal, [optimal_/2, table_/4]).
:- use_module(missing, [missing_/3, explain_graph_/6, cut_off_result_/3, default_top/1]).

/** <module> Retrieval: why a query has no tree

When retrieve_tree/4 finds no tree it says why: human_steps(MaxUnits)
when trees exist but none has more than the M units that M human steps
need, else missing(Alternatives), the sets of objects the kitchen lacks
(missing.pl).  An explanation never dominates the answer: it runs in its
own budget, option explain_timeout(S) (default a quarter of the
timeout, at most 1 s; `inf`: none), and when it is cut off it returns
`missing(Alternatives, cut_off(S))` with the sets found by then (at
least those of the missing-objects Knuth pass, when that pass finished),
never a time-limit error.  For a kitchen asked again (or a prepared one)
the graph of the search is the kitchen's: every unit of the FOON with
the rounds of leaves and cycle objects made missable, made once
(explain_graph_/6), so that each goal pays for its own search only.
Loaded through kb/retrieval/api.pl.
*/

% explain_(+Goal, +Kitchen, +Options, +P1, -Result): why there is no tree,
% within the explanation's own budget (explain_budget_/2); cut off, it
% gives what it found so far, missing(Alternatives, cut_off(Seconds)),
% never an error
explain_(Goal, Kitchen, Options, P1, Result) :-
    explain_budget_(Options, Budget),
    default_top(Top),
    Run = explain_run_(Goal, Kitchen, Options, P1, Top, Result),
    (   Budget == inf
    ->  call(Run)
    ;   catch(call_with_time_limit(Budget, Run, explain),
              time_limit_exceeded(explain),
              cut_off_result_(Top, Budget, Result))
    ).

explain_run_(Goal, Kitchen, Options, P1, Top, Result) :-
    (   p_matcher(P1, exact),
        p_items(P1, Items),
        ground(Items)
    ->  p_lv(P1, LV),
        p_index(P1, Index),
        p_profiles(P1, Robot-Human),
        p_lim(P1, Lim),
        explain_graph_(LV, Index, Robot, Human, Lim, EG),
        set_graph_of_p(EG, P1, P)
    ;   p_graph(P1, G1), ( G1 == none ; g_whole(G1, true) )
    ->  prepare_(Goal, Kitchen, Options, relevant, P)
    ;   P = P1
    ),
    why_no_tree_(P, Top, Result).

% explain_budget_(+Options, -Seconds): option explain_timeout(S) (`inf`:
% none); by default a quarter of the query's timeout, at most 1 s
explain_budget_(Options, Budget) :-
    (   option(explain_timeout(B0), Options)
    ->  (   B0 == inf -> Budget = inf
        ;   must_be(number, B0), B0 > 0 -> Budget = B0
        ;   domain_error(positive_timeout, B0)
        )
    ;   option(timeout(T), Options, 10),
        (   number(T) -> Budget is min(1.0, T / 4) ; Budget = 1.0 )
    ).

why_no_tree_(P, Top, Result) :-
    p_m(P, M),
    (   M > 0,
        set_m_of_p(0, P, P0),
        optimal_(P0, _)
    ->  p_graph(P, G),
        g_info(G, Info),
        assoc_to_keys(Info, Us),
        length(Us, MaxM),
        table_(P0, 0, MaxM, Table),
        findall(N, ( member(_-tree(Ts, _, _), Table), length(Ts, N) ), Ns),
        max_list(Ns, Max),
        Result = human_steps(Max)
    ;   missing_(P, Top, Alts),
        Result = missing(Alts)
    ).
