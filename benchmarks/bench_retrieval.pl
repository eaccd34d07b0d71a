/*  Prolog side of benchmarks/bench_retrieval.py: retrieval latency measured
    inside SWI-Prolog, without the Python bridge.

    swipl -g main -t halt benchmarks/bench_retrieval.pl -- \
        OUT.json PROFILE|none M1,M2,... all|N PATH...

loads the FOON files, takes as kitchen every starting object (an object
no unit outputs) and times, for every object some unit outputs (or N of
them drawn at random, seed 1), greedy retrieval and optimal retrieval
with each number of human steps M.  OUT.json holds, per method, the
wall-clock and the CPU milliseconds of each goal (ms, cpu_ms) and how
many goals have a tree, and the time to load and to build the level
index (the first query).  The environment variable
FOONLOGIC_BENCH_TIMEOUT sets the time limit of each query in seconds
(default 10); FOONLOGIC_BENCH_REPEAT the number of runs
of each query, of which the fastest is kept (default 1: a loaded machine
only adds to a time, so the least of a few is the least noisy);
FOONLOGIC_BENCH_FIRST the method of the
first query (greedy or optimal; default greedy), which has the default
limit of 10 s and builds the level index.
*/

:- use_module('../kb/foon').
:- use_module(library(http/json), [json_write_dict/3]).
:- use_module(library(random), [random_permutation/2]).

starting_objects(Kitchen) :-
    findall(N, ( unit_node(_, input, _, N), \+ unit_node(_, output, _, N) ), Ns),
    sort(Ns, Kitchen).

output_objects(Goals) :-
    findall(N, unit_node(_, output, _, N), Ns),
    sort(Ns, Goals).

time_ms(Goal, Ms, Found) :-
    time_ms(Goal, Ms, _, Found).

% time_ms(:Goal, -Ms, -CpuMs, -Found): wall-clock and CPU milliseconds
time_ms(Goal, Ms, CpuMs, Found) :-
    statistics(cputime, C0),
    get_time(T0),
    (   catch(Goal, E, (print_message(warning, E), fail)) -> Found = 1 ; Found = 0 ),
    get_time(T1),
    statistics(cputime, C1),
    Ms is (T1 - T0) * 1000,
    CpuMs is (C1 - C0) * 1000.

bench_method(Goals, Kitchen, Options0, _{ms: Times, cpu_ms: Cpus, found: F, options: Text}) :-
    (   getenv('FOONLOGIC_BENCH_TIMEOUT', TT), atom_number(TT, Timeout)
    ->  Options = [timeout(Timeout)|Options0]
    ;   Options = Options0
    ),
    (   getenv('FOONLOGIC_BENCH_REPEAT', RT), atom_number(RT, Repeat) -> true ; Repeat = 1 ),
    findall(T-(C-Fd), ( member(G, Goals),
                        best_of_(Repeat, task_tree(G, Kitchen, _, Options), T, C, Fd) ), Pairs),
    pairs_keys_values(Pairs, Times, CFs),
    pairs_keys_values(CFs, Cpus, Fs),
    sum_list(Fs, F),
    format(string(Text), "~q", [Options]).

% best_of_(+N, :Goal, -Ms, -CpuMs, -Found): the least wall-clock and CPU
% milliseconds of N runs of Goal (the noise of a loaded machine only adds)
best_of_(N, Goal, Ms, CpuMs, Found) :-
    findall(M-C-F, ( between(1, N, _), time_ms(Goal, M, C, F) ), Runs),
    Runs = [_-_-Found|_],
    aggregate_all(min(M), member(M-_-_, Runs), Ms),
    aggregate_all(min(C), member(_-C-_, Runs), CpuMs).

sample_goals(all, Goals, Goals) :- !.
sample_goals(N, Goals, Sample) :-
    set_random(seed(1)),
    random_permutation(Goals, Shuffled),
    length(Goals, Len),
    K is min(N, Len),
    length(Sample, K),
    append(Sample, _, Shuffled).

bench_corpus(Paths, Profile, Ms, SampleN, Json) :-
    get_time(L0),
    forall(member(P, Paths), load_foon(P)),
    get_time(L1),
    (   Profile == none -> Robot = none ; load_robot_profile(Profile, prof), Robot = prof ),
    starting_objects(Kitchen),
    output_objects(Goals0),
    sample_goals(SampleN, Goals0, Goals),
    length(Kitchen, NK), length(Goals, NG),
    aggregate_all(count, unit(_, _), NU),
    Goals = [G1|_],
    (   getenv('FOONLOGIC_BENCH_FIRST', First0) -> atom_string(First, First0) ; First = greedy ),
    time_ms(task_tree(G1, Kitchen, _, [method(First)]), FirstMs, _),
    bench_method(Goals, Kitchen, [method(greedy), robot(Robot)], Greedy),
    findall(M-R, ( member(M, Ms),
                   bench_method(Goals, Kitchen, [method(optimal), robot(Robot), human_steps(M)], R) ),
            Opt),
    findall(K-V, ( member(M-V, Opt), format(atom(K), 'optimal_m~w', [M]) ), OptPairs),
    dict_pairs(OptDict, _, OptPairs),
    LoadS is L1 - L0,
    Json = _{units: NU, kitchen: NK, goals: NG, load_s: LoadS, first_query_ms: FirstMs,
             greedy: Greedy, optimal: OptDict}.

main :-
    current_prolog_flag(argv, [Out, Profile0, MsText, Sample0|Paths]),
    (   Profile0 == none -> Profile = none ; Profile = Profile0 ),
    split_string(MsText, ",", "", MsS), maplist(number_string, Ms, MsS),
    (   Sample0 == all -> Sample = all ; atom_number(Sample0, Sample) ),
    bench_corpus(Paths, Profile, Ms, Sample, Json),
    setup_call_cleanup(open(Out, write, S), json_write_dict(S, Json, [width(0)]), close(S)).
