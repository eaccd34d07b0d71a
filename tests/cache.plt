/*  Tests of kb/core/cache.pl: the compiled cache gives the same store as
    reading the files, and is not used when it is stale.
    Run: swipl -g run_tests -t halt tests/cache.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(plunit_support).

% a fresh folder with copies of the fixture files Names, and a cache path
work_(Names, Dir, Cache) :-
    tmp_file(fooncache, Dir),
    make_directory(Dir),
    forall(member(N, Names),
           ( fixture(N, From), directory_file_path(Dir, N, To), copy_file(From, To) )),
    directory_file_path(Dir, 'foon.cache', Cache).

load_how_(Paths, Cache, How) :-
    in_store([], load_foon_cached(Paths, Cache, How)).

bump_mtime_(File) :-
    time_file(File, T0),
    T is T0 + 10,
    set_time_file(File, [], [modified(T)]).

:- begin_tests(load_foon_cached).

test(first_sources_then_cache, Hows == [sources, cache, cache]) :-
    work_(['orange_juice.txt', 'extras.txt'], Dir, Cache),
    findall(H, ( between(1, 3, _), load_how_([Dir], Cache, H) ), Hows).

test(same_store_as_reading, true(Snap1 == Snap2)) :-
    work_(['orange_juice.txt', 'levels_a.txt', 'quoted.txt'], Dir, Cache),
    in_store([], ( load_foon_cached([Dir], Cache, sources), store_snapshot(Snap1) )),
    in_store([], ( load_foon_cached([Dir], Cache, cache), store_snapshot(Snap2) )).

test(stats_from_cache, S2 =@= S1) :-
    work_(['levels_a.txt', 'levels_b.txt'], Dir, Cache),
    in_store([Dir], foon_stats(2, S1)),
    load_how_([Dir], Cache, sources),
    in_store([], ( load_foon_cached([Dir], Cache, cache), foon_stats(2, S2) )).

test(loads_on_after_cache, N == 6) :-
    % a store filled from the cache merges further files as usual
    work_(['levels_a.txt'], Dir, Cache),
    directory_file_path(Dir, 'levels_a.txt', A),
    fixture('levels_b.txt', B),
    load_how_([A], Cache, sources),
    in_store([], ( load_foon_cached([A], Cache, cache), load_foon(B),
                   aggregate_all(count, unit(_, _), N) )).

test(stale_when_a_file_changes, Hows == [sources, cache, sources, cache]) :-
    work_(['orange_juice.txt'], Dir, Cache),
    directory_file_path(Dir, 'orange_juice.txt', F),
    load_how_([F], Cache, H1),
    load_how_([F], Cache, H2),
    bump_mtime_(F),
    load_how_([F], Cache, H3),
    load_how_([F], Cache, H4),
    Hows = [H1, H2, H3, H4].

test(new_content_is_read, N == 1) :-
    work_(['orange_juice.txt'], Dir, Cache),
    directory_file_path(Dir, 'orange_juice.txt', F),
    load_how_([F], Cache, sources),
    setup_call_cleanup(open(F, write, Out), write(Out, "O\tx\nM\tm\nO\ty\n//\n"), close(Out)),
    bump_mtime_(F),
    in_store([], ( load_foon_cached([F], Cache, sources), aggregate_all(count, unit(_, _), N) )).

test(stale_when_a_folder_gains_a_file, [H1, H2, N] == [sources, sources, 7]) :-
    work_(['orange_juice.txt'], Dir, Cache),
    load_how_([Dir], Cache, H1),
    fixture('levels_a.txt', A), directory_file_path(Dir, 'levels_a.txt', A2), copy_file(A, A2),
    in_store([], ( load_foon_cached([Dir], Cache, H2), aggregate_all(count, unit(_, _), N) )).

test(stale_when_paths_differ, Hows == [sources, sources]) :-
    work_(['orange_juice.txt', 'extras.txt'], Dir, Cache),
    directory_file_path(Dir, 'orange_juice.txt', F),
    directory_file_path(Dir, 'extras.txt', G),
    load_how_([F], Cache, H1),
    load_how_([F, G], Cache, H2),
    Hows = [H1, H2].

test(unreadable_cache_is_stale, [How, Snap1, Valid] == [sources, Snap2, true]) :-
    work_(['orange_juice.txt'], Dir, Cache),
    % the cache holds the object counts too, so compute them here as well
    in_store([Dir], ( forall(member(L, [1, 2, 3]), foon_stats(L, _)), store_snapshot(Snap0) )),
    load_how_([Dir], Cache, sources),
    % cut the cache file in half
    size_file(Cache, Size), Half is Size // 2,
    setup_call_cleanup(open(Cache, read, In, [type(binary)]),
                       read_string(In, Half, Bytes), close(In)),
    setup_call_cleanup(open(Cache, write, Out, [type(binary)]),
                       write(Out, Bytes), close(Out)),
    in_store([], ( load_foon_cached([Dir], Cache, How), store_snapshot(Snap1) )),
    Snap2 = Snap0,
    ( foon_cache_valid([Dir], Cache) -> Valid = true ; Valid = false ).

test(garbage_cache_is_stale, How == sources) :-
    work_(['orange_juice.txt'], Dir, Cache),
    setup_call_cleanup(open(Cache, write, Out), write(Out, "not a cache"), close(Out)),
    load_how_([Dir], Cache, How).

test(store_not_empty, [How, Exists] == [sources, false]) :-
    work_(['orange_juice.txt'], Dir, Cache),
    fixture('extras.txt', E),
    in_store([E], load_foon_cached([Dir], Cache, How)),
    ( exists_file(Cache) -> Exists = true ; Exists = false ).

test(no_cache_for_a_bad_file, [Caught, Exists] == [true, false]) :-
    work_([], Dir, Cache),
    directory_file_path(Dir, 'bad.txt', Bad),
    setup_call_cleanup(open(Bad, write, Out), write(Out, "O\tx\nS\tin\t[y\n"), close(Out)),
    catch(( load_how_([Dir], Cache, _), Caught = false ),
          error(syntax_error(foon(unbalanced("["))), _), Caught = true),
    ( exists_file(Cache) -> Exists = true ; Exists = false ).

test(missing_path, error(existence_error(source_sink, '/nonexistent/foonlogic.txt'))) :-
    load_how_(['/nonexistent/foonlogic.txt'], '/tmp/never.cache', _).

test(single_path_not_in_list, How == cache) :-
    work_(['orange_juice.txt'], Dir, Cache),
    load_how_([Dir], Cache, sources),
    load_how_(Dir, Cache, How).

test(unknown_option, error(domain_error(load_foon_cached_option, strikt(true)))) :-
    work_(['orange_juice.txt'], Dir, Cache),
    in_store([], load_foon_cached([Dir], Cache, _, [strikt(true)])).

test(strict_option, How == sources) :-
    work_(['orange_juice.txt'], Dir, Cache),
    in_store([], load_foon_cached([Dir], Cache, How, [strict(true)])).

:- end_tests(load_foon_cached).

:- begin_tests(foon_cache_key).

test(valid_after_save, true) :-
    work_(['orange_juice.txt'], Dir, Cache),
    in_store([Dir], save_foon_cache([Dir], Cache)),
    foon_cache_valid([Dir], Cache).

test(invalid_without_file, fail) :-
    work_(['orange_juice.txt'], Dir, Cache),
    foon_cache_valid([Dir], Cache).

test(key_names_files_and_code, [Files, true] == [[F], CodeHasReader]) :-
    work_(['orange_juice.txt'], Dir, _),
    directory_file_path(Dir, 'orange_juice.txt', F),
    foon_cache_key([Dir], key(_, _, Code, Stamps)),
    findall(P, member(file(P, _, _), Stamps), Files),
    (   member(file(R, _, _), Code), sub_atom(R, _, _, 0, 'reader.pl')
    ->  CodeHasReader = true
    ;   CodeHasReader = false
    ).

:- end_tests(foon_cache_key).

:- begin_tests(foon_cache_content).

% same size, same modification time, other content: only the hash tells
test(stale_when_content_changes_behind_the_clock, [H1, H2, Ms] == [sources, sources, [wash, slice, zqueeze]]) :-
    work_(['orange_juice.txt'], Dir, Cache),
    directory_file_path(Dir, 'orange_juice.txt', F),
    % set_time_file/3 keeps whole seconds only: start from a whole second
    time_file(F, T0), T is float(truncate(T0)) - 60,
    set_time_file(F, [], [modified(T)]),
    load_how_([F], Cache, H1),
    size_file(F, Size),
    read_file_to_string(F, Text, [encoding(octet)]),
    once(sub_string(Text, B, _, A, "M3\tsqueeze")),
    sub_string(Text, 0, B, _, Before),
    sub_string(Text, _, A, 0, After),
    atomic_list_concat([Before, "M3\tzqueeze", After], New),
    setup_call_cleanup(open(F, write, Out, [encoding(octet)]), write(Out, New), close(Out)),
    set_time_file(F, [], [modified(T)]),
    time_file(F, T), size_file(F, Size),
    in_store([], ( load_foon_cached([F], Cache, H2), findall(M, unit(_, M), Ms) )).

test(key_holds_content_hash, Sha == Expected) :-
    work_(['orange_juice.txt'], Dir, _),
    directory_file_path(Dir, 'orange_juice.txt', F),
    foon_cache_key([F], key(_, _, _, [file(F, _, stamp(_, Sha))])),
    foon_file_sha(F, Expected).

:- end_tests(foon_cache_content).
