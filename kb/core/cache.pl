:- module(foon_cache,
          [ load_foon_cached/2,         % +Paths, +CacheFile
            load_foon_cached/3,         % +Paths, +CacheFile, -How
            load_foon_cached/4,         % +Paths, +CacheFile, -How, +Options
            save_foon_cache/2,          % +Paths, +CacheFile
            foon_cache_valid/2,         % +Paths, +CacheFile
            foon_cache_key/2            % +Paths, -Key
          ]).
:- use_module(library(apply), [maplist/2]).

:- use_module(library(lists), [member/2]).
:- use_module(library(error), [must_be/2]).
:- use_module(store).
:- use_module(output, [with_output_file/3]).
:- use_module(merge, [load_foon_file/4, foon_files/2, foon_file_sha/2]).
:- use_module(options, [check_options/3]).
:- use_module(library(option), [option/3]).
:- use_module(levels, [foon_stats/2]).
:- use_module(schema, [foon_level/1]).

/** <module> A compiled cache of a loaded FOON

Reading and merging 100,000 units from text takes seconds; reloading them
from a cache takes about a tenth of that.  A cache file holds every fact
of a store as it is right after loading a list of FOON files and folders
into an empty store, written with fast_write/2 (SWI-Prolog's binary term
format), together with a *key* that says what it was made from:

  - for every FOON file the paths stand for (a folder stands for its
    `*.txt` files, so adding a file to a folder changes the key): its
    absolute path, its size in bytes, its modification time and the
    SHA-1 of its content (so a file rewritten within the clock's
    resolution, or with its old time restored, is not taken for the
    old one; hashing costs about 0.3 s per 100,000 units of text);
  - the same for the source files of the modules whose code decides
    which facts a file gives (reader, merge, store, schema), so a cache
    made by older code is never used;
  - the SWI-Prolog version (the binary format may change between
    versions) and the cache format version of this module.

load_foon_cached/2 uses the cache only when its key equals the key of
the sources now, and only when the current store is empty (the cache
holds the result of loading into an empty store); otherwise it loads the
sources as load_foon/1 does and, if the store was empty, writes a fresh
cache.  A cache that cannot be read (truncated, overwritten, from
another program) counts as stale.  The cache file is written atomically
(a temporary file beside it, then a rename), so a crash never leaves a
half-written cache that looks valid.

    ?- load_foon_cached(['benchmarks/data/synthetic_100k.txt'],
                        '/tmp/synthetic_100k.cache', How).
    How = sources.          % first run: read the text, wrote the cache
    ?- load_foon_cached(['benchmarks/data/synthetic_100k.txt'],
                        '/tmp/synthetic_100k.cache', How).
    How = cache.            % in a fresh process or an empty store
*/

cache_format(2).

%!  load_foon_cached(+Paths, +CacheFile) is det.
%!  load_foon_cached(+Paths, +CacheFile, -How) is det.
%!  load_foon_cached(+Paths, +CacheFile, -How, +Options) is det.
%
%   Loads Paths (a FOON file or folder, or a list of them) into the
%   current store, from CacheFile when it is a valid cache of Paths and
%   the store is empty.  How is `cache` when the cache was used and
%   `sources` when the files were read; in the latter case a store that
%   was empty is saved to CacheFile for next time.
%
%   Options are those of load_foon_file/4: `strict(true)` (a cache of
%   files that gave warnings is then not used: the files are read and
%   the first warning is raised).  The warnings of loading
%   (load_warning/3) are kept in the cache.
%
%   @error syntax_error(foon(Reason)) for a malformed file (nothing is
%          cached then); see load_foon/1.
%   @error existence_error(source_sink, Path) if a path does not exist.
%   @error type_error(atom, CacheFile) if CacheFile is not an atom.
%   @error domain_error(load_foon_cached_option, Option) for an option
%          not listed.

:- predicate_options(load_foon_cached/4, 4, [pass_to(foon_merge:load_foon_file/4, 4)]).

load_foon_cached(Paths, CacheFile) :-
    load_foon_cached(Paths, CacheFile, _).

load_foon_cached(Paths, CacheFile, How) :-
    load_foon_cached(Paths, CacheFile, How, []).

load_foon_cached(Paths0, CacheFile, How, Options) :-
    must_be(atom, CacheFile),
    check_options(load_foon_cached/4, 4, Options),
    option(strict(Strict), Options, false),
    paths_(Paths0, Paths),
    current_store(S),
    foon_cache_key(Paths, Key),
    (   store_empty_(S)
    ->  (   load_cache_(S, CacheFile, Key),
            \+ ( Strict == true, S:load_warning(_, _, _) )
        ->  How = cache
        ;   store_clear(S),
            load_paths_(Paths, Options),
            save_(S, Key, CacheFile),
            How = sources
        )
    ;   load_paths_(Paths, Options),
        How = sources
    ).

% as load_foon/2 on each path, without its messages (Python calls this);
% with strict(true) a cache holding warnings is not used: the files are
% read, and the first warning is the error

load_paths_(Paths, Options) :-
    forall(( member(P, Paths), foon_files(P, Fs), member(F, Fs) ),
           load_foon_file(F, _, _, Options)).

%!  save_foon_cache(+Paths, +CacheFile) is det.
%
%   Writes the current store to CacheFile as the cache of Paths.  The
%   store should hold exactly what loading Paths into an empty store
%   gives; load_foon_cached/3 calls this itself.

save_foon_cache(Paths0, CacheFile) :-
    must_be(atom, CacheFile),
    paths_(Paths0, Paths),
    current_store(S),
    foon_cache_key(Paths, Key),
    save_(S, Key, CacheFile).

%!  foon_cache_valid(+Paths, +CacheFile) is semidet.
%
%   CacheFile is a readable cache whose key equals the key of Paths now.
%   Reads only the key, not the facts.

foon_cache_valid(Paths0, CacheFile) :-
    must_be(atom, CacheFile),
    paths_(Paths0, Paths),
    foon_cache_key(Paths, Key),
    catch(setup_call_cleanup(
              open(CacheFile, read, In, [type(binary)]),
              header_ok_(In, Key),
              close(In)),
          _, fail).

%!  foon_cache_key(+Paths:list, -Key) is det.
%
%   Key identifies what loading Paths gives: the files they stand for,
%   each as file(Path, Size, stamp(ModTime, Sha1)), the code that reads
%   them (stamped alike), the SWI-Prolog version and the cache format.
%
%   @error existence_error(source_sink, Path) if a path does not exist.

foon_cache_key(Paths0, key(Format, Version, Code, Files)) :-
    paths_(Paths0, Paths),
    cache_format(Format),
    current_prolog_flag(version, Version),
    findall(F, ( member(P, Paths), foon_files(P, Fs), member(F, Fs) ), Files0),
    maplist(file_stamp_, Files0, Files),
    findall(Stamp, ( member(M, [foon_reader, foon_reader_limits, foon_reader_text,
                                foon_reader_dialect, foon_reader_fields, foon_reader_units,
                                foon_reader_messages, foon_json_reader, foon_merge,
                                foon_store, foon_schema]),
                     module_property(M, file(MF)),
                     file_stamp_(MF, Stamp) ), Code).

file_stamp_(File, file(File, Size, stamp(Time, Sha))) :-
    size_file(File, Size),
    time_file(File, Time),
    foon_file_sha(File, Sha).

paths_(Paths0, Paths) :-
    (   is_list(Paths0)
    ->  Paths = Paths0
    ;   Paths = [Paths0]
    ),
    must_be(list(atomic), Paths).

store_empty_(S) :-
    \+ S:unit(_, _),
    \+ S:source_file(_, _).

% The file holds the terms header(Key), then rel(Name/Arity, Clauses) for
% every relation of the store, then `end`; one relation at a time, so that
% neither writing nor reading holds a copy of the whole store.  The store
% is empty before load_cache_/3 (see load_foon_cached/3), so emptying it
% again undoes a cache that breaks off half-way.

load_cache_(S, CacheFile, Key) :-
    exists_file(CacheFile),
    store_clear(S),
    (   catch(setup_call_cleanup(
                  open(CacheFile, read, In, [type(binary)]),
                  ( header_ok_(In, Key),
                    read_relations_(In, S) ),
                  close(In)),
              _, fail)
    ->  true
    ;   store_clear(S),
        fail
    ).

header_ok_(In, Key) :-
    fast_read(In, Header),
    Header = header(Key0),
    Key0 == Key.

read_relations_(In, S) :-
    fast_read(In, Term),
    (   Term == end
    ->  true
    ;   Term = rel(Name/Arity, Clauses),
        store_predicate(Name/Arity),
        functor(Head, Name, Arity),
        retractall(S:Head),
        assert_all_(Clauses, S),
        read_relations_(In, S)
    ).

assert_all_([], _).
assert_all_([C|Cs], S) :-
    assertz(S:C),
    assert_all_(Cs, S).

save_(S, Key, CacheFile) :-
    forall(foon_level(L), foon_stats(L, _)),    % cache the object counts too
    with_output_file(CacheFile, [type(binary)], write_relations_(S, Key)).

write_relations_(S, Key, Out) :-
    fast_write(Out, header(Key)),
    forall(store_predicate(Name/Arity),
           ( functor(Head, Name, Arity),
             findall(Head, S:Head, Clauses),
             fast_write(Out, rel(Name/Arity, Clauses)) )),
    fast_write(Out, end).
