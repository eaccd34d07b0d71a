/*  Tests of kb/core/merge.pl: loading files and folders, Algorithm 1's
    duplicate removal, provenance, stable label ids and atomic loading.
    Run: swipl -g run_tests -t halt tests/merge.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(process)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(predicate_options)).
:- use_module(plunit_support).

unit_count_(N) :- aggregate_all(count, unit(_, _), N).

% a temporary folder holding Files (Name-Text pairs) and a subfolder
folder_(Files, Dir) :-
    tmp_file(foondir, Dir),
    make_directory(Dir),
    directory_file_path(Dir, sub, Sub),
    make_directory(Sub),
    forall(member(Name-Text, Files),
           ( directory_file_path(Dir, Name, P),
             setup_call_cleanup(open(P, write, Out, [encoding(utf8)]),
                                write(Out, Text), close(Out)) )).

one_unit_(M, Text) :-
    format(string(Text), "O\tx\nM\t~w\nO\ty\n//\n", [M]).

:- begin_tests(load_foon).

test(new_units, [New, N] == [3, 3]) :-
    in_store([], ( fixture('orange_juice.txt', P),
                   load_foon_file(P, New),
                   unit_count_(N) )).

test(reload_adds_nothing, [New, N, Sources] == [0, 3, [F]]) :-
    fixture('orange_juice.txt', F),
    in_store(['orange_juice.txt'],
             ( load_foon_file(F, New),
               unit_count_(N),
               unit(U, wash),
               unit_sources(U, Sources) )).

test(folder_loads_sorted_txt_files, Ms == [a, b, c]) :-
    one_unit_(a, A), one_unit_(b, B), one_unit_(c, C),
    folder_(['b.txt'-B, 'c.txt'-C, 'a.txt'-A, 'notes.md'-"not FOON"], Dir),
    in_store([], ( load_foon(Dir),
                   findall(M, unit(_, M), Ms) )).

test(foon_files_of_folder, Bases == ['a.txt', 'b.txt']) :-
    one_unit_(a, A),
    folder_(['b.txt'-A, 'a.txt'-A, 'c.text'-A], Dir),
    foon_files(Dir, Files),
    maplist(file_base_name, Files, Bases).

test(foon_files_of_file, Files == [P]) :-
    fixture('orange_juice.txt', P),
    foon_files(P, Files).

test(missing_path, error(existence_error(source_sink, '/nonexistent/foonlogic'))) :-
    in_store([], load_foon('/nonexistent/foonlogic')).

test(path_not_atom, error(type_error(atom, 42))) :-
    in_store([], load_foon(42)).

test(extras_kept, [Starred, Time, Weight, Flag, Goal, Recipe] ==
                  [stir, '0:05'-'0:20', rinse-(robot-0.85), 1, 'tea cup', 3]) :-
    in_store(['extras.txt'],
             ( unit_starred(U1), unit(U1, Starred),
               unit_time(U1, T1, T2), Time = T1-T2,
               unit_weight(U2, P, R), unit(U2, M2), Weight = M2-(P-R),
               unit_object(U1, input, Pos, spoon, _, _), object_flag(U1, input, Pos, Flag),
               object_goal(U1, output, GP), unit_object(U1, output, GP, Goal, _, _),
               object_recipe(U1, output, GP, Recipe) )).

test(states_and_ingredients_sorted, [Ss, Is] == [[contains, unsweetened], [sugar, tea]]) :-
    in_store(['extras.txt'],
             ( unit(U, stir), unit_object(U, input, 1, 'tea cup', Ss, Is) )).

test(urls_kept, Urls == ['https://example.org/videos/tea.mp4',
                         'https://example.org/videos/tea-2.mp4']) :-
    fixture('extras.txt', F),
    in_store(['extras.txt'], findall(U, source_url(F, U), Urls)).

:- end_tests(load_foon).

:- begin_tests(load_foon_options).

test(strict_is_declared, Os == [strict(boolean)]) :-
    current_predicate_options(foon_merge:load_foon_file/4, 4, Os).

test(passed_on_to_load_foon_file, nondet) :-
    current_predicate_option(foon_merge:load_foon/2, 2, strict(true)).

test(unknown_option, [E, N] == [error(domain_error(load_foon_option, stict(true))), 0]) :-
    fixture('orange_juice.txt', F),
    in_store([], ( catch(load_foon(F, [stict(true)]), error(E0, _), true),
                   unit_count_(N) )),
    E = error(E0).

test(unknown_option_message, Msg == "unknown option colour(red); load_foon/2 takes strict") :-
    fixture('orange_juice.txt', F),
    in_store([], catch(load_foon(F, [colour(red)]), error(_, context(_, Msg)), true)).

test(unknown_option_of_load_foon_file,
     error(domain_error(load_foon_file_option, progress(true)))) :-
    fixture('orange_juice.txt', F),
    in_store([], load_foon_file(F, _, _, [strict(false), progress(true)])).

test(bad_value, error(type_error(boolean, maybe))) :-
    fixture('orange_juice.txt', F),
    in_store([], load_foon(F, [strict(maybe)])).

test(not_a_list, error(type_error(list, strict(true)))) :-
    fixture('orange_juice.txt', F),
    in_store([], load_foon(F, strict(true))).

test(name_value_form, N == 3) :-
    fixture('orange_juice.txt', F),
    in_store([], ( load_foon(F, [strict = true]), unit_count_(N) )).

:- end_tests(load_foon_options).

:- begin_tests(merge_duplicates).

% levels_a.txt holds 5 units of which the 5th repeats the 3rd (inputs
% in another order, other flags and times); levels_b.txt repeats it once
% more and adds two new units.

test(duplicates_removed, [N, New] == [4, 2]) :-
    fixture('levels_b.txt', B),
    in_store(['levels_a.txt'], ( unit_count_(N), load_foon_file(B, New) )).

test(provenance_lists_every_file, Sources == [A, B]) :-
    fixture('levels_a.txt', A),
    fixture('levels_b.txt', B),
    in_store(['levels_a.txt', 'levels_b.txt'],
             ( unit(U, slice),
               unit_object(U, input, _, mango, [whole], []),
               \+ unit_object(U, output, 2, _, _, _),
               unit_sources(U, Sources) )).

test(sources_enumerate_units, [Pairs, N] == [Pairs0, 6]) :-
    % unbound Unit: one answer per unit with its own files, not one list of all
    fixture('levels_a.txt', A),
    fixture('levels_b.txt', B),
    in_store(['levels_a.txt', 'levels_b.txt'],
             ( findall(U-Fs, unit_sources(U, Fs), Pairs),
               findall(U-Fs, ( unit(U, _), unit_sources(U, Fs) ), Pairs0),
               unit_count_(N) )),
    memberchk(_-[A, B], Pairs).

test(first_annotation_kept, [Flag, Time] == [0, '0:10'-'0:20']) :-
    in_store(['levels_a.txt'],
             ( unit(U, slice),
               unit_object(U, input, P, mango, [whole], []),
               object_flag(U, input, P, Flag),
               unit_time(U, T1, T2), Time = T1-T2 )).

test(multiset_not_set, N == 2) :-
    % two outputs 'mango sliced' are not one: condition 1 of Algorithm 1
    in_store(['levels_b.txt'],
             aggregate_all(count, ( unit(U, slice), unit_object(U, input, _, mango, _, _) ), N)).

test(motion_takes_part, Ms == [dice, slice]) :-
    in_store(['levels_b.txt'], setof(M, U^unit(U, M), Ms)).

test(source_file_counts, Counts == [A-5, B-3]) :-
    fixture('levels_a.txt', A),
    fixture('levels_b.txt', B),
    in_store(['levels_a.txt', 'levels_b.txt'], findall(F-N, source_file(F, N), Counts)).

% commit_parsed/3 sees terms, not the file's bytes, so it records no hash
test(commit_parsed_is_load, Snap1 == Snap2) :-
    fixture('orange_juice.txt', F),
    in_store([F], ( store_snapshot(Snap0), selectchk(source_hash/2-_, Snap0, Snap1) )),
    in_store([], ( read_foon(F, Parsed), commit_parsed(F, Parsed, _), store_snapshot(Snap3),
                   selectchk(source_hash/2-[], Snap3, Snap2) )).

test(unit_level_key_follows_class, true((K1a == K1b, K3a \== K3b))) :-
    in_store(['levels_a.txt'],
             ( unit(U3, slice), unit_object(U3, input, _, mango, [whole], []),
               unit(U4, slice), unit_object(U4, input, _, mango, [peeled], []),
               unit_level_key(1, U3, K1a), unit_level_key(1, U4, K1b),
               unit_level_key(3, U3, K3a), unit_level_key(3, U4, K3b) )).

:- end_tests(merge_duplicates).

:- begin_tests(label_ids).

test(first_ids_kept, Ids == [orange-1, faucet-2, knife-3, 'cutting board'-4, juicer-5]) :-
    in_store(['orange_juice.txt'],
             findall(L-I, ( member(L, [orange, faucet, knife, 'cutting board', juicer]),
                            label_id(object, L, I) ), Ids)).

test(one_id_per_label_per_kind) :-
    in_store(['orange_juice.txt', 'levels_a.txt', 'extras.txt', 'label_dialect.txt'],
             forall(member(K, [object, state, motion]),
                    ( findall(L, label_id(K, L, _), Ls), msort(Ls, Ms), sort(Ls, Ms),
                      findall(I, label_id(K, _, I), Is), msort(Is, MIs), sort(Is, MIs) ))).

test(every_label_has_an_id) :-
    in_store(['orange_juice.txt', 'levels_b.txt', 'extras.txt'],
             forall(unit_object(_, _, _, L, Ss, Is),
                    ( label_id(object, L, _),
                      forall(member(S, Ss), ( state_label(S, SL), label_id(state, SL, _) )),
                      forall(member(I, Is), label_id(object, I, _)) ))).

test(clashing_id_gets_next_free, [Bowl, Orange] == [7, 1]) :-
    % levels_a.txt gives 'bowl' the id 1, which 'orange' holds already;
    % orange_juice.txt's highest object id is 6 ('orange juice')
    in_store(['orange_juice.txt', 'levels_a.txt'],
             ( label_id(object, bowl, Bowl), label_id(object, orange, Orange) )).

test(state_id_used_for_two_labels, [A, B] == [7, 8]) :-
    % the public data set sometimes gives one state id to two labels
    text_file("O1\tx\t0\nS7\tchopped\nM1\tcut\t1\t2\nO1\tx\t0\nS7\tdiced\n//\n", F),
    in_store([F], ( label_id(state, chopped, A), label_id(state, diced, B) )).

test(label_dialect_ids_from_zero, Ids == [cup-0, 'wheat flour'-1]) :-
    in_store(['label_dialect.txt'],
             findall(L-I, ( member(L, [cup, 'wheat flour']), label_id(object, L, I) ), Ids)).

:- end_tests(label_ids).

:- begin_tests(atomic_load).

test(bad_file_leaves_store_as_it_was, [Reason, Before] == [two_motions(m(a, [])), After]) :-
    text_file("# Source:\thttp://bad.example\nO\tp\nM\tnew\nO\tq\n//\n\c
               O\tx\nM\ta\nO\ty\nM\tb\n", Bad),
    in_store(['orange_juice.txt'],
             ( store_snapshot(Before),
               catch(load_foon(Bad), error(syntax_error(foon(Reason)), _), true),
               store_snapshot(After) )).

test(bad_file_adds_no_source, Files == [F]) :-
    fixture('orange_juice.txt', F),
    text_file("O\tx\nS\tin\t[y\nM\ta\nO\ty\n//\n", Bad),
    in_store(['orange_juice.txt'],
             ( catch(load_foon(Bad), error(syntax_error(_), _), true),
               findall(S, source_file(S, _), Files) )).

test(folder_stops_at_bad_file, [Ms, Reason] == [[a], unbalanced("[")]) :-
    one_unit_(a, A), one_unit_(c, C),
    folder_(['a.txt'-A, 'b.txt'-"O\tx\nS\tin\t[y\nM\tb\nO\ty\n//\n", 'c.txt'-C], Dir),
    in_store([], ( catch(load_foon(Dir), error(syntax_error(foon(Reason)), _), true),
                   findall(M, unit(_, M), Ms) )).

test(degenerate_unit_skipped, [Ms, Ws] == [[a, c], [w(1, skipped(no_outputs, 1, 3))]]) :-
    one_unit_(a, A), one_unit_(c, C),
    folder_(['a.txt'-A, 'b.txt'-"O\tx\nM\tb\n//\n", 'c.txt'-C], Dir),
    quietly(in_store([], ( load_foon(Dir),
                           findall(M, unit(_, M), Ms),
                           findall(w(L, R), load_warning(_, L, R), Ws) )), [_]).

test(strict_stops_at_degenerate_unit, [Ms, Reason] == [[a], no_outputs]) :-
    one_unit_(a, A), one_unit_(c, C),
    folder_(['a.txt'-A, 'b.txt'-"O\tx\nM\tb\n//\n", 'c.txt'-C], Dir),
    in_store([], ( catch(load_foon(Dir, [strict(true)]), error(syntax_error(foon(Reason)), _),
                         true),
                   findall(M, unit(_, M), Ms) )).

test(strict_reloads_a_file_with_warnings, Reason == no_outputs) :-
    text_file("O\tx\nM\ta\nO\ty\n//\nO\tx\nM\tb\n//\n", T),
    quietly(in_store([T], catch(load_foon(T, [strict(true)]),
                                error(syntax_error(foon(Reason)), _), true))).

test(reload_drops_old_warnings, Ws == []) :-
    text_file("O\tx\nM\ta\nO\ty\n//\nO\tx\nM\tb\n//\n", T),
    quietly(in_store([T], ( overwrite_(T, "O\tx\nM\ta\nO\ty\n//\n"),
                            load_foon(T),
                            findall(L-R, load_warning(T, L, R), Ws) ))).

test(json_file_in_folder, [Ms, Fs] == [[a, j], ['a.txt', 'u.json']]) :-
    one_unit_(a, A),
    folder_(['a.txt'-A,
             'u.json'-"[{\"input_nodes\": [{\"label\": \"x\"}], \"motion_node\": \"j\", \"output_nodes\": [{\"label\": \"y\"}]}]",
             'kitchen.json'-"[{\"label\": \"x\", \"states\": []}]"], Dir),
    foon_files(Dir, Files),
    maplist([F, B]>>file_base_name(F, B), Files, Fs),
    in_store([], ( load_foon(Dir), findall(M, unit(_, M), Ms) )).

test(fifo_in_folder_skipped, [Fs, Problems] == [['a.txt'], [not_regular]]) :-
    one_unit_(a, A),
    folder_(['a.txt'-A], Dir),
    directory_file_path(Dir, 'p.txt', Fifo),
    process_create(path(mkfifo), [Fifo], []),
    sleep(0.05),
    foon_files(Dir, Files, Skipped),
    maplist([F, B]>>file_base_name(F, B), Files, Fs),
    findall(P, member(_-P, Skipped), Problems).

test(path_problems, Ps == [not_regular, dangling_link(nowhere), link_loop, missing]) :-
    tmp_file(links, D), make_directory(D),
    directory_file_path(D, dangling, L1), directory_file_path(D, loop1, L2),
    directory_file_path(D, loop2, L3), directory_file_path(D, none, L4),
    link_file(nowhere, L1, symbolic), link_file(loop2, L2, symbolic),
    link_file(loop1, L3, symbolic),
    maplist(foon_path_problem, ['/dev/zero', L1, L2, L4], Ps).

test(special_file_error, Problem == not_regular) :-
    catch(load_foon('/dev/zero'), error(domain_error(regular_file, _), foon_path(Problem)), true).

test(store_usable_after_failure, N == 4) :-
    text_file("O\tx\nS\tin\t[y\nM\ta\nO\ty\n//\n", Bad),
    one_unit_(fine, Good), text_file(Good, GoodF),
    in_store(['orange_juice.txt'],
             ( catch(load_foon(Bad), error(syntax_error(_), _), true),
               load_foon(GoodF),
               unit_count_(N) )).

:- end_tests(atomic_load).

% units_text_(+Motions, -Text): one unit x -> y per motion
units_text_(Ms, Text) :-
    findall(T, ( member(M, Ms), one_unit_(M, T) ), Ts),
    atomic_list_concat(Ts, Text).

overwrite_(File, Text) :-
    setup_call_cleanup(open(File, write, Out, [encoding(utf8)]), write(Out, Text), close(Out)).

motions_(Ms) :- findall(M, unit(_, M), Ms).

:- begin_tests(reload).

test(unchanged_is_a_no_op, [Status, New, Counts, Before] == [unchanged, 0, [F-3], After]) :-
    fixture('orange_juice.txt', F),
    in_store(['orange_juice.txt'],
             ( store_snapshot(Before),
               load_foon_file(F, New, Status),
               store_snapshot(After),
               findall(P-N, source_file(P, N), Counts) )).

test(unchanged_folder_adds_nothing, [N, Counts] == [3, [F-3]]) :-
    fixture('orange_juice.txt', F),
    file_directory_name(F, Dir),
    in_store(['orange_juice.txt'],
             ( load_foon(Dir), load_foon(F),
               aggregate_all(count, unit(_, orange_juice_unused), 0),
               findall(P-C, ( source_file(P, C), P == F ), Counts),
               aggregate_all(count, ( unit(U, _), unit_source(U, F) ), N) )).

test(first_load_is_loaded, [Status, New] == [loaded, 3]) :-
    fixture('orange_juice.txt', F),
    in_store([], load_foon_file(F, New, Status)).

test(changed_file_replaces_its_units, [Status, New, Ms, Counts] ==
                                      [reloaded(1), 1, [b, c], [T-2]]) :-
    units_text_([a, b], T0), text_file(T0, T),
    units_text_([b, c], T1),
    in_store([T], ( overwrite_(T, T1),
                    load_foon_file(T, New, Status),
                    motions_(Ms),
                    findall(P-N, source_file(P, N), Counts) )).

test(kept_unit_keeps_its_id, Id1 == Id2) :-
    units_text_([a, b], T0), text_file(T0, T),
    units_text_([c, b], T1),
    in_store([T], ( unit(Id1, b), overwrite_(T, T1), load_foon_file(T), unit(Id2, b) )).

test(shared_unit_keeps_other_provenance, [Status, Ms, SA, SC] == [reloaded(1), [a, c], [G], [T]]) :-
    units_text_([a], G0), text_file(G0, G),
    units_text_([a, b], T0), text_file(T0, T),
    units_text_([c], T1),
    in_store([G, T], ( overwrite_(T, T1),
                       load_foon_file(T, _, Status),
                       motions_(Ms),
                       unit(UA, a), unit_sources(UA, SA),
                       unit(UC, c), unit_sources(UC, SC) )).

test(removed_representative_passes_on, [Reps, Class] == [[UG], UG]) :-
    % both units are one unit at level 1; T's came first and represented it
    text_file("O\tx\nS\twhole\nM\tcut\nO\ty\n//\n", T),
    text_file("O\tx\nS\tpeeled\nM\tcut\nO\ty\n//\n", G),
    in_store([T, G], ( overwrite_(T, "O\tz\nM\tcut\nO\ty\n//\n"),
                       load_foon_file(T),
                       unit(UG, cut), unit_object(UG, input, 1, x, _, _),
                       findall(R, ( level_unit(1, R), unit_object(R, input, 1, x, _, _) ), Reps),
                       unit_class(1, UG, Class) )).

test(reload_equals_fresh_load, [L1, L2, L3, S] == [F1, F2, F3, FS]) :-
    % T first held levels_a.txt and now holds levels_b.txt, as B does
    fixture('levels_a.txt', A), fixture('levels_b.txt', B),
    read_file_to_string(A, TextA, []), read_file_to_string(B, TextB, []),
    text_file(TextA, T),
    in_store([T, 'levels_b.txt'],
             ( overwrite_(T, TextB), load_foon_file(T),
               level_terms(1, L1), level_terms(2, L2), level_terms(3, L3),
               foon_stats(2, D), dict_pairs(D, _, S) )),
    in_store([B], ( level_terms(1, F1), level_terms(2, F2), level_terms(3, F3),
                    foon_stats(2, FD), dict_pairs(FD, _, FS) )).

test(urls_replaced, Urls == ['http://new.example']) :-
    text_file("# Source:\thttp://old.example\nO\tx\nM\ta\nO\ty\n//\n", T),
    in_store([T], ( overwrite_(T, "# Source:\thttp://new.example\nO\tx\nM\ta\nO\ty\n//\n"),
                    load_foon_file(T),
                    findall(U, source_url(T, U), Urls) )).

test(bad_new_content_leaves_store_as_it_was, [Reason, Before] == [unbalanced("["), After]) :-
    units_text_([a, b], T0), text_file(T0, T),
    in_store([T], ( store_snapshot(Before),
                    overwrite_(T, "O\tx\nS\tin\t[y\nM\ta\nO\ty\n//\n"),
                    catch(load_foon(T), error(syntax_error(foon(Reason)), _), true),
                    store_snapshot(After) )).

test(file_sha_is_content, [Same, Differs] == [true, true]) :-
    text_file("O\tx\nM\ta\nO\ty\n//\n", F1),
    text_file("O\tx\nM\ta\nO\ty\n//\n", F2),
    text_file("O\tx\nM\tb\nO\ty\n//\n", F3),
    foon_file_sha(F1, H1), foon_file_sha(F2, H2), foon_file_sha(F3, H3),
    ( H1 == H2 -> Same = true ; Same = false ),
    ( H1 \== H3 -> Differs = true ; Differs = false ).

:- end_tests(reload).

:- begin_tests(unit_source_line).

test(lines_of_first_object, Lines == [4, 13, 25]) :-
    fixture('orange_juice.txt', F),
    in_store(['orange_juice.txt'], findall(L, ( unit(U, _), unit_source_line(U, F, L) ), Lines)).

test(line_per_file, Pairs == [A-20, B-3]) :-
    fixture('levels_a.txt', A), fixture('levels_b.txt', B),
    in_store(['levels_a.txt', 'levels_b.txt'],
             ( unit(U, _), unit_sources(U, [_, _]),
               findall(F-L, unit_source_line(U, F, L), Pairs) )).

:- end_tests(unit_source_line).
