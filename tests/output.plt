/*  Tests of kb/core/output.pl: the safe output rules (docs/outputs.md), the
    same table as tests/test_output.py checks for the Python writers.
    Run: swipl -g run_tests -t halt tests/output.plt
*/
:- use_module('../kb/core/output').
:- use_module(library(plunit)).
:- use_module(library(filesex), [make_directory_path/1, delete_directory_and_contents/1,
                                 directory_file_path/3, link_file/3]).
:- use_module(library(process)).
:- use_module(library(readutil), [read_file_to_string/3]).

% a fresh, empty folder for one test
fresh_dir_(Dir) :-
    tmp_file(outputs, Dir),
    make_directory_path(Dir).

hello_(Out) :- format(Out, "hello~n", []).

shell_(Cmd, Args) :-
    process_create(path(Cmd), Args, [process(P)]),
    process_wait(P, exit(0)).

file_mode_(File, Mode) :-
    process_create(path(stat), ['-c', '%a', File], [stdout(pipe(S)), process(P)]),
    read_line_to_string(S, Mode),
    close(S),
    process_wait(P, _).

:- begin_tests(with_output_file).

test(new_file, [Text == "hello\n", setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, 'out.txt', F),
    with_output_file(F, [], hello_),
    read_file_to_string(F, Text, []),
    directory_files(D, Es), msort(Es, ['.', '..', 'out.txt']).

test(keeps_mode, [Mode == "600", setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, 'secret.txt', F),
    with_output_file(F, [], hello_),
    shell_(chmod, ['600', F]),
    with_output_file(F, [], hello_),
    file_mode_(F, Mode).

test(symlink_target_replaced, [Text-Link == "hello\n"-'real.txt',
                               setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, 'real.txt', Real),
    directory_file_path(D, 'link.txt', L),
    with_output_file(Real, [], [Out]>>format(Out, "old~n", [])),
    link_file('real.txt', L, symbolic),
    with_output_file(L, [], hello_),
    read_link(L, Link, _),
    read_file_to_string(Real, Text, []).

test(dangling_link, [error(permission_error(write, dangling_link, L)),
                     setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, 'link.txt', L),
    link_file('nowhere.txt', L, symbolic),
    with_output_file(L, [], hello_).

test(directory, [error(permission_error(write, directory, D)),
                 setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    with_output_file(D, [], hello_).

test(no_folder, [error(existence_error(directory, _)),
                 setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, 'no/out.txt', F),
    with_output_file(F, [], hello_).

test(fifo_written_directly, [Text == "hello\n", setup(fresh_dir_(D)),
                             cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, 'pipe', F),
    shell_(mkfifo, [F]),
    process_create(path(cat), [F], [stdout(pipe(S)), process(P)]),
    with_output_file(F, [], hello_),
    read_string(S, _, Text),
    close(S),
    process_wait(P, _),
    \+ exists_file(F).              % still the FIFO, not a regular file

test(dev_null_stays_a_device, [true]) :-
    with_output_file('/dev/null', [], hello_),
    \+ exists_file('/dev/null').

test(failed_writer_leaves_nothing, [Es == ['.', '..', 'out.txt'], Text == "old\n",
                                    setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, 'out.txt', F),
    with_output_file(F, [], [Out]>>format(Out, "old~n", [])),
    catch(with_output_file(F, [], [Out]>>(format(Out, "new", []), throw(stop))), stop, true),
    read_file_to_string(F, Text, []),
    directory_files(D, Es0), msort(Es0, Es).

test(stale_temp_of_a_dead_process_removed, [Es == ['.', '..', '.out.txt.1000000000.tmp.x', 'out.txt'],
                                            setup(fresh_dir_(D)),
                                            cleanup(delete_directory_and_contents(D))]) :-
    directory_file_path(D, '.out.txt.999999999.tmp', Stale),      % no such PID
    directory_file_path(D, '.out.txt.1000000000.tmp.x', Other),   % not a temp file of ours
    with_output_file(Stale, [], hello_),
    with_output_file(Other, [], hello_),
    directory_file_path(D, 'out.txt', F),
    with_output_file(F, [], hello_),
    directory_files(D, Es0), msort(Es0, Es).

test(temp_of_a_live_process_kept, [setup(fresh_dir_(D)), cleanup(delete_directory_and_contents(D))]) :-
    format(atom(Name), '.out.txt.~d.tmp', [1]),                   % init runs
    directory_file_path(D, Name, Live),
    with_output_file(Live, [], hello_),
    directory_file_path(D, 'out.txt', F),
    with_output_file(F, [], hello_),
    exists_file(Live).

test(stdout, [Text == "hello\n"]) :-
    with_output_to(string(Text), with_output_file('-', [], hello_)).

:- end_tests(with_output_file).
