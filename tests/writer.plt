/*  Tests of kb/core/writer.pl: the id-dialect writer reads back to the same
    units at all three levels, extras survive, the JSON export and its
    node and state conversions.
    Run: swipl -g run_tests -t halt tests/writer.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(http/json)).
:- use_module(plunit_support).

all_fixtures_(['orange_juice.txt', 'label_dialect.txt', 'extras.txt',
               'levels_a.txt', 'levels_b.txt', 'quoted.txt']).

tmp_out_(Ext, File) :-
    tmp_file(foonout, Base),
    file_name_extension(Base, Ext, File).

% level terms of every level, in a store loaded from Fixtures, and the
% same after writing that store and reading the file back
round_trip_(Fixtures, Before, After) :-
    tmp_out_(txt, Out),
    in_store(Fixtures, ( findall(L-Ts, ( member(L, [1, 2, 3]), level_terms(L, Ts) ), Before),
                         write_foon(Out) )),
    in_store([Out], findall(L-Ts, ( member(L, [1, 2, 3]), level_terms(L, Ts) ), After)).

% a unit's dict without what a new load gives anew (its id); the sources
% and their lines survive in the written file's provenance comments
unit_essence_(U, D) :-
    unit_dict(U, D0),
    del_dict(id, D0, _, D).

:- begin_tests(write_foon).

test(round_trip_each_fixture, [forall(( all_fixtures_(Fs), member(F, Fs) )),
                                true(Before == After)]) :-
    round_trip_([F], Before, After).

test(round_trip_merged, true(Before == After)) :-
    all_fixtures_(Fs),
    round_trip_(Fs, Before, After).

test(extras_survive, true(E1 =@= E2)) :-
    tmp_out_(txt, Out),
    in_store(['extras.txt', 'orange_juice.txt'],
             ( findall(D, ( unit(U, _), unit_essence_(U, D) ), E1), write_foon(Out) )),
    in_store([Out], findall(D, ( unit(U, _), unit_essence_(U, D) ), E2)).

test(quoted_labels_survive, Ls == ['Onion', 'bowl\'s "best" ).', 'crème fraîche']) :-
    tmp_out_(txt, Out),
    in_store(['quoted.txt'], write_foon(Out)),
    in_store([Out], setof(L, U^R^P^Ss^Is^unit_object(U, R, P, L, Ss, Is), Ls)).

test(ids_stable_in_file) :-
    % in the written file every label has one id and no id two labels
    tmp_out_(txt, Out),
    all_fixtures_(Fs),
    in_store(Fs, write_foon(Out)),
    read_file_to_string(Out, Text, []),
    split_string(Text, "\n", "", Lines),
    forall(member(K, ["O", "S", "M"]),
           ( findall(Id-Label, ( member(Line, Lines),
                                 split_string(Line, "\t", "", [Head, Label|_]),
                                 sub_string(Head, 0, 1, _, K),
                                 sub_string(Head, 1, _, 0, Id) ), Pairs0),
             sort(Pairs0, Pairs),
             pairs_keys_values(Pairs, Ids, Labels),
             sort(Ids, IdSet), length(IdSet, N), length(Pairs, N),
             sort(Labels, LabelSet), length(LabelSet, N) )).

test(urls_written_once, Urls == ['https://example.org/videos/orange_juice.mp4']) :-
    tmp_out_(txt, Out),
    fixture('orange_juice.txt', F),
    in_store([F, F], write_foon(Out)),
    read_foon(Out, foon(_, Urls)).

test(unannotated_time_stays_unannotated, X == none) :-
    tmp_out_(txt, Out),
    in_store(['label_dialect.txt'], write_foon(Out)),
    read_foon(Out, foon([unit(_, _, _, Xs)|_], _)),
    ( memberchk(time(A, B), Xs) -> X = time(A, B) ; X = none ).

test(replaces_whole_file, N == 1) :-
    tmp_out_(txt, Out),
    in_store(['levels_a.txt'], write_foon(Out)),
    text_file("O\tx\nM\tm\nO\ty\n//\n", Small),
    in_store([Small], write_foon(Out)),
    in_store([Out], aggregate_all(count, unit(_, _), N)).

test(no_file_in_missing_folder, error(existence_error(directory, '/nonexistent/foonlogic'))) :-
    in_store(['orange_juice.txt'], write_foon('/nonexistent/foonlogic/out.txt')).

test(failed_write_leaves_no_temp_file, [Caught, Temps] == [true, []]) :-
    tmp_file(foondir, Dir), make_directory(Dir),
    % a non-empty folder where the file should go: the final rename fails
    directory_file_path(Dir, 'blocked.txt', Blocked), make_directory(Blocked),
    directory_file_path(Blocked, 'x', X), text_file("", T0), copy_file(T0, X),
    catch(( in_store(['levels_a.txt'], write_foon(Blocked)), Caught = false ),
          error(_, _), Caught = true),
    directory_files(Dir, Entries),
    include([E]>>sub_atom(E, _, _, 0, '.tmp'), Entries, Temps).

:- end_tests(write_foon).

% provenance_(-Facts): every unit's level-3 identity with its sources and
% lines, and the URLs of every file but Except, sorted
provenance_(Except, Units-Urls) :-
    findall(T-Ps, ( unit(U, _), unit_level_term(3, U, T),
                    findall(F-L, unit_source_line(U, F, L), Ps) ), Units0),
    msort(Units0, Units),
    findall(F-Url, ( source_url(F, Url), F \== Except ), Urls0),
    msort(Urls0, Urls).

:- begin_tests(provenance_round_trip).

test(sources_lines_and_urls_survive, P1 == P2) :-
    tmp_out_(txt, Out),
    all_fixtures_(Fs),
    in_store(Fs, ( provenance_(Out, P1), write_foon(Out) )),
    in_store([Out], provenance_(Out, P2)).

test(written_file_is_no_units_source, Sources == []) :-
    tmp_out_(txt, Out),
    in_store(['orange_juice.txt', 'levels_a.txt'], write_foon(Out)),
    in_store([Out], findall(U, unit_source(U, Out), Sources)).

test(rewriting_gives_the_same_text, T1 == T2) :-
    tmp_out_(txt, Out1), tmp_out_(txt, Out2),
    all_fixtures_(Fs),
    in_store(Fs, write_foon(Out1)),
    in_store([Out1], write_foon(Out2)),
    read_file_to_string(Out1, T1, []),
    read_file_to_string(Out2, T2, []).

test(comments_in_the_file, [From, File] == [true, true]) :-
    tmp_out_(txt, Out),
    fixture('orange_juice.txt', F),
    in_store([F], write_foon(Out)),
    read_file_to_string(Out, Text, []),
    format(string(L1), "# foonlogic-from:\t13\t~w\n", [F]),
    format(string(L2), "# foonlogic-file:\t3\t~w\n", [F]),
    ( sub_string(Text, _, _, _, L1) -> From = true ; From = false ),
    ( sub_string(Text, _, _, _, L2) -> File = true ; File = false ).

test(plain_reader_sees_comments_only, N == 3) :-
    % the comments change nothing for a reader that skips '#' lines
    tmp_out_(txt, Out),
    in_store(['orange_juice.txt'], write_foon(Out)),
    read_file_to_string(Out, Text, []),
    split_string(Text, "\n", "", Lines),
    exclude([L]>>sub_string(L, 0, 1, _, "#"), Lines, Kept),
    atomic_list_concat(Kept, '\n', Stripped),
    text_file(Stripped, Plain),
    in_store([Plain], aggregate_all(count, unit(_, _), N)).

test(origins_after_a_direct_load, Sources == [A, B]) :-
    % a unit of levels_a.txt and levels_b.txt, read back, then levels_b.txt loaded itself
    tmp_out_(txt, Out),
    fixture('levels_a.txt', A), fixture('levels_b.txt', B),
    in_store([A, B], write_foon(Out)),
    in_store([Out, B], ( unit(U, _), unit_sources(U, [_, _|_]), unit_sources(U, Sources) )).

test(changed_universal_file_replaces_origins, [Status, Files, Urls] == [reloaded(3), [A], [A-U1]]) :-
    tmp_out_(txt, Out),
    fixture('levels_a.txt', A), fixture('orange_juice.txt', O),
    in_store([A, O], write_foon(Out)),
    in_store([A], source_url(A, U1)),
    tmp_out_(txt, Smaller),
    in_store([A], write_foon(Smaller)),
    read_file_to_string(Smaller, Text, []),
    in_store([Out], ( setup_call_cleanup(open(Out, write, S), write(S, Text), close(S)),
                      load_foon_file(Out, _, Status),
                      findall(F, ( unit(U, _), unit_source(U, F) ), Fs0), sort(Fs0, Files),
                      findall(F-Url, ( source_url(F, Url), F \== Out ), Urls) )).

:- end_tests(provenance_round_trip).

:- begin_tests(foon_json).

test(shape, [Format, Version, NFiles, NUnits] == ["foonlogic-units", 1, 2, 6]) :-
    in_store(['orange_juice.txt', 'extras.txt'], foon_json(D)),
    Format = D.format, Version = D.version,
    length(D.files, NFiles), length(D.units, NUnits).

test(unit_dict, D =@= _{id: U, motion: stir, starred: true,
                        time: _{start: '0:05', end: '0:20'},
                        performer: null, success_rate: null, sources: [F],
                        source_lines: [6],
                        inputs: [ _{label: 'tea cup', states: [contains, unsweetened],
                                    ingredients: [sugar, tea], active: 0, goal: false,
                                    recipe_category: null},
                                  _{label: spoon, states: [clean, _{label: in, relative: drawer}],
                                    ingredients: [], active: 1, goal: false,
                                    recipe_category: null} ],
                        outputs: [ _{label: 'tea cup', states: [contains, sweetened],
                                     ingredients: [sugar, tea], active: 0, goal: true,
                                     recipe_category: 3},
                                   _{label: spoon, states: [dirty], ingredients: [],
                                     active: 1, goal: false, recipe_category: null} ]}) :-
    fixture('extras.txt', F),
    in_store(['extras.txt'], ( unit(U, stir), unit_dict(U, D) )).

test(weighted_unit_dict, [P, R] == [robot, 0.85]) :-
    in_store(['extras.txt'], ( unit(U, rinse), unit_dict(U, D) )),
    P = D.performer, R = D.success_rate.

test(json_file_parses, [N, Labels] == [3, ["orange", "faucet"]]) :-
    tmp_out_(json, Out),
    in_store(['orange_juice.txt'], write_foon_json(Out)),
    setup_call_cleanup(open(Out, read, In, [encoding(utf8)]),
                       json_read_dict(In, D, [value_string_as(string)]),
                       close(In)),
    length(D.units, N),
    D.units = [U1|_],
    findall(L, member(_{label: L, states: _, ingredients: _, active: _, goal: _,
                        recipe_category: _}, U1.inputs), Labels).

:- end_tests(foon_json).

:- begin_tests(node_dict).

test(to_dict, D =@= _{label: bowl, states: [mixed, _{label: on, relative: table}],
                       ingredients: [egg]}) :-
    node_dict(node(bowl, [mixed, on(table)], [egg]), D).

test(from_dict_sorts, N == node(bowl, [mixed, on(table)], [egg, salt])) :-
    node_dict(N, _{label: "bowl", states: [_{label: "on", relative: "table"}, "mixed"],
                   ingredients: ["salt", "egg"]}).

test(from_dict_defaults, N == node(knife, [], [])) :-
    node_dict(N, _{label: "knife"}).

test(round_trip) :-
    forall(member(N, [node(a, [], []), node('b\'c', [x, in('d "e"')], [f, g])]),
           ( node_dict(N, D), node_dict(N2, D), N2 == N )).

test(state_json, [J1, J2, S1, S2, S3] =@= [whole, _{label: in, relative: bowl}, whole, in(bowl), empty]) :-
    state_json(whole, J1),
    state_json(in(bowl), J2),
    state_json(S1, "whole"),
    state_json(S2, _{label: "in", relative: "bowl"}),
    state_json(S3, _{label: "empty", relative: null}).

:- end_tests(node_dict).
