:- module(foon_output,
          [ with_output_file/3,         % +File, +Options, :Writer
            output_target/2,            % +File, -Target
            clean_stale_temps/1         % +File
          ]).
:- use_module(library(error), [must_be/2, permission_error/3, existence_error/2]).
:- use_module(library(lists), [member/2, memberchk/2]).
:- use_module(library(process), [process_create/3, process_wait/2]).

/** <module> Writing output files safely

Every file foonlogic writes from Prolog (write_foon/1, write_foon_json/1,
the compiled cache) goes through with_output_file/3, which follows the
same rules as the Python writers (`foonlogic/output.py`; both are
described in `docs/outputs.md`):

  - `-` is standard output (the current output stream);
  - a regular file, or a new one in an existing folder, is written to a
    temporary file `.NAME.PID.tmp` beside it and renamed over it when
    complete, so it appears whole or not at all; an existing file keeps
    its permission bits and, where allowed, its owner;
  - a symbolic link is followed: the file it points to is replaced, the
    link stays;
  - a device, a FIFO or `/dev/stdout` (any `/dev/fd/N`,
    `/proc/self/fd/N`, whatever it is open on) is opened and written
    directly (renaming over it would replace the device node, the pipe
    or the file the shell opened);
  - a folder, a dangling symbolic link or a socket is refused;
  - stale temporary files of the same name (left by a process that was
    killed: same folder, a PID that no longer runs) are removed first,
    and the temporary file is removed when writing fails or is
    interrupted.

    ?- with_output_file('out.txt', [encoding(utf8)],
                        [Out]>>format(Out, "hello~n", [])).
*/

:- meta_predicate with_output_file(+, +, 1).

%!  with_output_file(+File, +Options, :Writer) is det.
%
%   Calls call(Writer, Out) with Out a stream to File (opened with the
%   open/4 Options, e.g. encoding(utf8) or type(binary)) and closes it,
%   following the rules of this module.  When Writer fails or raises,
%   an existing File is left as it was and no temporary file remains.
%
%   @error permission_error(write, directory, File) for a folder.
%   @error permission_error(write, dangling_link, File) for a symbolic
%          link to nothing.
%   @error permission_error(write, socket, File) for a socket.
%   @error existence_error(directory, Dir) if File's folder does not
%          exist.

with_output_file(File, Options, Writer) :-
    output_target(File, Target),
    write_target_(Target, Options, Writer).

write_target_(stdout, _Options, Writer) :-
    current_output(Out),
    call(Writer, Out),
    flush_output(Out).
write_target_(direct(Path), Options, Writer) :-
    setup_call_cleanup(open(Path, write, Out, Options),
                       call(Writer, Out),
                       close(Out)).
write_target_(replace(Path, Exists), Options, Writer) :-
    clean_stale_temps(Path),
    temp_file_(Path, Tmp),
    catch(( setup_call_cleanup(open(Tmp, write, Out, Options),
                               call(Writer, Out),
                               close(Out)),
            (   Exists == true
            ->  keep_mode_and_owner_(Path, Tmp)
            ;   true
            ),
            rename_file(Tmp, Path)
          ),
          E,
          ( catch(delete_file(Tmp), _, true),
            throw(E)
          )).

%!  output_target(+File, -Target) is det.
%
%   Target says how File is written: `stdout` (File is `-`),
%   direct(Path) (a device or FIFO, written in place) or
%   replace(Path, Exists) (a regular file, written through a temporary
%   file and renamed; Exists is `true` if Path exists).  Path is File
%   with symbolic links followed.
%
%   @error as with_output_file/3.

output_target(File0, Target) :-
    text_atom_(File0, File),
    (   File == '-'
    ->  Target = stdout
    ;   descriptor_(File)
    ->  Target = direct(File)
    ;   link_target_(File, Path),
        kind_(Path, Kind),
        target_(Kind, File, Path, Target)
    ).

text_atom_(Text, Atom) :-
    (   string(Text)
    ->  atom_string(Atom, Text)
    ;   must_be(atom, Text),
        Atom = Text
    ).

% descriptor_(+File): File is /dev/stdout, /dev/fd/N, /proc/self/fd/N or
% a link to one: whatever the descriptor is open on (even a file the
% shell opened with >) is written in place
descriptor_(File) :-
    absolute_file_name(File, Abs),
    (   descriptor_name_(Abs)
    ->  true
    ;   read_link(Abs, Link, _),
        file_directory_name(Abs, Dir),
        absolute_file_name(Link, LinkAbs, [relative_to(Dir)]),
        descriptor_name_(LinkAbs)
    ).

descriptor_name_(Path) :-
    (   memberchk(Path, ['/dev/stdout', '/dev/stderr'])
    ->  true
    ;   atomic_list_concat(['', Top, Sub, fd, N], /, Path),
        atom_number(N, I), integer(I),
        (   Top-Sub == dev-fd
        ->  fail
        ;   Top == proc, ( Sub == self ; atom_number(Sub, _) )
        )
    ;   atomic_list_concat(['', dev, fd, N], /, Path),
        atom_number(N, I), integer(I)
    ).

% link_target_(+File, -Path): File with symbolic links followed when it
% is a link to a regular file (that file is replaced); a link to a device
% or a pipe (/dev/stdout) is written through as it is; a link to nothing
% is refused
link_target_(File, Path) :-
    (   read_link(File, _, Target)
    ->  (   exists_file(File)
        ->  Path = Target
        ;   access_file(File, exist)
        ->  Path = File
        ;   permission_error(write, dangling_link, File)
        )
    ;   Path = File
    ).

kind_(Path, Kind) :-
    (   exists_directory(Path)
    ->  Kind = directory
    ;   exists_file(Path)
    ->  Kind = regular
    ;   access_file(Path, exist)
    ->  special_kind_(Path, Kind)
    ;   Kind = new
    ).

% devices and FIFOs are written directly; a socket cannot be opened
special_kind_(Path, Kind) :-
    (   catch(process_create(path(test), ['-S', Path], [process(P)]), _, fail),
        process_wait(P, exit(0))
    ->  Kind = socket
    ;   Kind = special
    ).

target_(directory, File, _, _) :-
    permission_error(write, directory, File).
target_(socket, File, _, _) :-
    permission_error(write, socket, File).
target_(special, _, Path, direct(Path)).
target_(regular, _, Path, replace(Path, true)).
target_(new, _, Path, replace(Path, false)) :-
    file_directory_name(Path, Dir),
    (   exists_directory(Dir)
    ->  true
    ;   existence_error(directory, Dir)
    ).

temp_file_(Path, Tmp) :-
    file_directory_name(Path, Dir),
    file_base_name(Path, Base),
    current_prolog_flag(pid, Pid),
    format(atom(TmpBase), '.~w.~w.tmp', [Base, Pid]),
    directory_file_path(Dir, TmpBase, Tmp).

% keep_mode_and_owner_(+Path, +Tmp): Tmp gets the permission bits and,
% where this process may give them, the owner and group of Path.
% SWI-Prolog has no stat/2, so coreutils do it; failures are ignored
% (a user who is not root cannot give a file away).
keep_mode_and_owner_(Path, Tmp) :-
    forall(member(Cmd, [chmod, chown]),
           catch(( atom_concat('--reference=', Path, Ref),
                   process_create(path(Cmd), [Ref, Tmp],
                                  [stdout(null), stderr(null), process(P)]),
                   process_wait(P, _)
                 ), _, true)).

%!  clean_stale_temps(+File) is det.
%
%   Removes the temporary files `.NAME.PID.tmp` of File (NAME its base
%   name) left beside it by processes that no longer run.  The files of
%   running processes, this one included, are kept.  A process is known
%   to run when `/proc/PID` exists; where there is no `/proc`, nothing
%   is removed.

clean_stale_temps(File) :-
    (   exists_directory('/proc/self')
    ->  file_directory_name(File, Dir),
        file_base_name(File, Base),
        format(atom(Prefix), '.~w.', [Base]),
        catch(directory_files(Dir, Entries), _, Entries = []),
        forall(( member(E, Entries),
                 stale_pid_(E, Prefix, Pid),
                 format(atom(ProcDir), '/proc/~d', [Pid]),
                 \+ exists_directory(ProcDir) ),
               ( directory_file_path(Dir, E, Stale),
                 catch(delete_file(Stale), _, true) ))
    ;   true
    ).

stale_pid_(Entry, Prefix, Pid) :-
    atom_concat(Prefix, Rest, Entry),
    atom_concat(PidAtom, '.tmp', Rest),
    atom_number(PidAtom, Pid),
    integer(Pid), Pid > 0,
    current_prolog_flag(pid, Me),
    Pid =\= Me.
