:- module(foon_reader,
          [ read_foon/2,                % +File, -Parsed
            read_foon/3,                % +File, -Parsed, +Options
            read_foon_stream/3,         % +Stream, +Name, -Parsed
            read_foon_stream/4,         % +Stream, +Name, -Parsed, +Options
            foon_fold/4,                % +File, :Goal, +Acc0, -Acc
            foon_fold/5,                % +File, :Goal, +Acc0, -Acc, +Options
            foon_fold_stream/5,         % +Stream, +Name, :Goal, +Acc0, -Acc
            foon_fold_stream/6,         % +Stream, +Name, :Goal, +Acc0, -Acc, +Options
            foon_file_format/2,         % +File, -Format
            foon_reason_message/2,      % +Reason, -Message
            foon_limit/2,               % ?Name, ?Value
            foon_field_text/2,          % +Value, -Text
            plain_decimal/2             % +Number, -Text
          ]).
:- use_module(library(lists), [member/2, last/2]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(json_reader, [json_fold_stream/6]).
:- use_module(reader/limits, [foon_limit/2]).
:- use_module(reader/text, [check_line_length/3, line_text/4]).
:- use_module(reader/dialect, [classify_line/4]).
:- use_module(reader/units, [unit_step/8, unit_finish/7]).
:- use_module(reader/fields, [foon_field_text/2, plain_decimal/2]).
:- use_module(reader/messages, [foon_reason_message/2]).
:- use_module(options, [check_options/3]).

/** <module> Reading FOON text files

Parses a FOON file into terms and asserts nothing: committing the units to
a store is the job of `merge.pl`, so a file that fails to parse leaves the
knowledge base as it was.  A file in the JSON unit-list format of FOON
course tools is read by `json_reader.pl` into the same terms
(foon_file_format/2 says which a file is: a `.json` name, or text whose
first character is `[` or `{`).

Two text dialects are read, line by line:

  - the id dialect of the public data set:
    `O<id>\t<label>\t<flag>[\t<recipe category>][\t!]`,
    `S<id>\t<label>[\t{a,b,...}|\t[related]]`,
    `M<id>\t<label>\t<start>\t<end>[\t<performer>\t<success rate>]`
    (the time also as one field `<start,end>`, `<Assumed>` or the
    intervals `<s1-e1,s2-e2,...>` of foon_api's writer);
  - the label-only dialect of FOON course material: `O\tonion`,
    `S\tin\t[cup]`, `S\tcontains\t{wheat flour,baking powder}`, `M\tchop`,
    also with the related object inside the state field
    (`S\tunder [cooking pan]`).

`//` ends a unit; `#` starts a comment and `# Source:\t<url>` names the
video the units came from.  The comments that write_foon/1 of `writer.pl`
adds to keep provenance are read too (other FOON tools skip them as
comments):

    # foonlogic-file:\t<units>\t<path>     a file the written FOON came from
    # foonlogic-url:\t<url>\t<path>        a `# Source:` URL of that file
    # foonlogic-from:\t<line>\t<path>      before a unit: it was read from
                                         line <line> of <path>

A path or URL that holds characters a line cannot hold (a line end, a
tab, a control character, blanks at its ends) or that starts with `"`
is written as a JSON string (foon_field_text/2).  A malformed comment is
an ordinary comment.  Blank lines, CRLF and bare-CR line ends and
trailing spaces or tabs are tolerated.  A trailing `*` on a motion label
(`pour*`) is an annotator's marker: the unit gets the `starred` extra and
the label loses the star.

*Degenerate units* -- a unit that ends without output objects, or whose
objects are followed by `//` without a motion line -- are skipped with a
warning, as are noted a file that does not end with a line end and a
last unit without `//` (it is kept).  Warnings are handed to the fold's
goal as `warning(Line, Reason)` items; with the option `strict(true)`
each is raised as a syntax error instead.

The result is `foon(Units, Urls)`: Urls lists the source URLs in file
order; each unit is

    unit(Motion, Inputs, Outputs, Extras)

with Extras a list of `line(N)`, `id(Id)`, `time(Start, End)`,
`intervals(Pairs)` (for more than one `Start-End` interval),
`weight(Performer, Rate)`, `starred` and `origins(Pairs)` (the
`Path-Line` pairs of the `# foonlogic-from:` comments just before the
unit, in file order).  Each object is

    obj(Label, States, Ingredients, Extras)

where States keeps the annotated order (atoms, or `Label(Related)` for a
state with a related object), Ingredients is the list read from `{...}`
and Extras holds `id(Id)`, `flag(0|1)`, `recipe(Category)`, `goal` and
`state_ids(Pairs)` (state label - id hints).

Malformed input raises

    error(syntax_error(foon(Reason)), foon_source(File, Line, Text))

naming the file, the line number and the offending line (at most 200
characters of it); foon_reason_message/2 says in words what was expected.
Reading takes time linear in the size of the file; foon_limit/2 names
the limits on line length, label length, states and ingredients per
object and digits of a number.

The work is shared by the modules of `kb/core/reader/`, one job each:

  - `limits.pl`: the limits and the characters FOON text may not hold;
  - `text.pl`: a line's bytes to text (UTF-8, control characters,
    trailing blanks, the line length);
  - `dialect.pl`: what one line says (both dialects: O, S, M, //,
    comments and the provenance comments);
  - `fields.pl`: field values both ways (JSON-quoted paths, plain
    decimals);
  - `units.pl`: lines into units, degenerate units and the warnings
    (strict(true) makes them errors);
  - `messages.pl`: the syntax errors, their limits on quoted text, and
    foon_reason_message/2 (other modules add reasons through the
    multifile foon_reason/3).

This module reads a file line by line and hands each line through them.

foon_fold/4 reads a file as a stream of items, handing each unit to a
goal as soon as it is read, so that a big file is never held as one term
(load_foon_file/2 of `merge.pl` commits the units one by one inside a
transaction; this keeps loading linear in the size of the file).
*/

:- meta_predicate
    foon_fold(+, 3, +, -),
    foon_fold(+, 3, +, -, +),
    foon_fold_stream(+, +, 3, +, -),
    foon_fold_stream(+, +, 3, +, -, +),
    fold_stream_(+, +, 3, +, -, +).

%!  read_foon(+File, -Parsed) is det.
%!  read_foon(+File, -Parsed, +Options) is det.
%
%   Parsed is `foon(Units, Urls)` for the FOON file File (text or JSON).
%   Options:
%
%     - strict(+Bool)
%       With `true`, every warning is raised as a syntax error.
%       Default `false`.
%     - warnings(-List)
%       List is the warnings, `warning(Line, Reason)` terms.  Without
%       this option they are printed (print_message/2).
%
%   @error syntax_error(foon(Reason)) with context
%          foon_source(File, Line, Text) for malformed input.
%   @error existence_error(source_sink, File) if File does not exist.
%   @error domain_error(read_foon_option, Option) for an option not
%          listed (check_options/3 of options.pl).

:- predicate_options(read_foon/3, 3, [strict(boolean), warnings(list)]).

read_foon(File, Parsed) :-
    read_foon(File, Parsed, []).

read_foon(File, Parsed, Options) :-
    must_be(atom, File),
    check_options(read_foon/3, 3, Options),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        read_foon_stream_(In, File, Parsed, Options),
        close(In)).

%!  read_foon_stream(+In, +Name, -Parsed) is det.
%!  read_foon_stream(+In, +Name, -Parsed, +Options) is det.
%
%   As read_foon/3, reading the bytes of stream In (opened with encoding
%   `octet`) and naming the source Name in errors; the options are those
%   of read_foon/3.

:- predicate_options(read_foon_stream/4, 4, [pass_to(read_foon/3, 3)]).

read_foon_stream(In, Name, Parsed) :-
    read_foon_stream(In, Name, Parsed, []).

read_foon_stream(In, Name, Parsed, Options) :-
    check_options(read_foon_stream/4, 4, Options),
    read_foon_stream_(In, Name, Parsed, Options).

read_foon_stream_(In, Name, foon(Units, Urls), Options) :-
    option(strict(Strict), Options, false),
    fold_stream_(In, Name, collect_, c(Units, Urls, Ws), c([], [], []), Strict),
    (   option(warnings(Ws0), Options)
    ->  Ws0 = Ws
    ;   forall(member(warning(L, R), Ws),
               print_message(warning, foon_warning(Name, L, R)))
    ).

collect_(unit(M, I, O, X), c([unit(M, I, O, X)|Us], Rs, Ws), c(Us, Rs, Ws)).
collect_(source(Url), c(Us, [Url|Rs], Ws), c(Us, Rs, Ws)).
collect_(warning(L, R), c(Us, Rs, [warning(L, R)|Ws]), c(Us, Rs, Ws)).
collect_(origin_file(_, _), C, C).
collect_(origin_url(_, _), C, C).

%!  foon_fold(+File, :Goal, +Acc0, -Acc) is det.
%!  foon_fold(+File, :Goal, +Acc0, -Acc, +Options) is det.
%!  foon_fold_stream(+In, +Name, :Goal, +Acc0, -Acc) is det.
%!  foon_fold_stream(+In, +Name, :Goal, +Acc0, -Acc, +Options) is det.
%
%   Reads the FOON file File (or stream In, opened with encoding
%   `octet`, naming the source Name in errors) and calls
%   call(Goal, Item, A0, A1) for every item in file order, threading the
%   accumulator from Acc0 to Acc.  Item is a unit term as in read_foon/2,
%   `unit(Motion, Inputs, Outputs, Extras)`, `source(Url)` for a
%   `# Source:` line, `origin_file(Path, Units)` for a
%   `# foonlogic-file:` line, `origin_url(Path, Url)` for a
%   `# foonlogic-url:` line or `warning(Line, Reason)` for a skipped
%   unit or a file that looks cut off (foon_reason_message/2 words it).
%   Goal sees each unit as soon as its `//` is read; a syntax error is
%   raised at the bad line, after Goal has seen the items before it, so a
%   caller that must be atomic runs the fold inside transaction/1.
%   Options:
%
%     - strict(+Bool)
%       With `true`, every warning is raised as a syntax error.
%       Default `false`.
%
%   @error syntax_error(foon(Reason)) with context
%          foon_source(File, Line, Text) for malformed input.
%   @error existence_error(source_sink, File) if File does not exist.
%   @error domain_error(foon_fold_option, Option) (or
%          `foon_fold_stream_option`) for an option not listed.

:- predicate_options(foon_fold/5, 5, [strict(boolean)]).
:- predicate_options(foon_fold_stream/6, 6, [pass_to(foon_fold/5, 5)]).

foon_fold(File, Goal, Acc0, Acc) :-
    foon_fold(File, Goal, Acc0, Acc, []).

foon_fold(File, Goal, Acc0, Acc, Options) :-
    must_be(atom, File),
    check_options(foon_fold/5, 5, Options),
    option(strict(Strict), Options, false),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        fold_stream_(In, File, Goal, Acc0, Acc, Strict),
        close(In)).

foon_fold_stream(In, Name, Goal, Acc0, Acc) :-
    foon_fold_stream(In, Name, Goal, Acc0, Acc, []).

foon_fold_stream(In, Name, Goal, Acc0, Acc, Options) :-
    check_options(foon_fold_stream/6, 6, Options),
    option(strict(Strict), Options, false),
    fold_stream_(In, Name, Goal, Acc0, Acc, Strict).

fold_stream_(In, Name, Goal, Acc0, Acc, Strict) :-
    must_be(boolean, Strict),
    (   stream_format_(In, Name, json)
    ->  json_fold_stream(In, Name, Goal, Acc0, Acc, Strict)
    ;   lines_(In, ctx(Name, Strict, Goal), 1, st(none), "", Acc0, Acc)
    ).

%!  foon_file_format(+File, -Format) is det.
%
%   Format is `json` for a file named `*.json` or whose first character
%   (after a byte order mark and blanks) is `[` or `{`, else `text`.

foon_file_format(File, Format) :-
    must_be(atom, File),
    setup_call_cleanup(
        open(File, read, In, [encoding(octet)]),
        (   stream_format_(In, File, json) -> Format = json ; Format = text ),
        close(In)).

stream_format_(In, Name, Format) :-
    (   atom(Name),
        file_name_extension(_, Ext, Name),
        downcase_atom(Ext, json)
    ->  Format = json
    ;   catch(peek_string(In, 4096, Head0), _, Head0 = ""),
        (   sub_string(Head0, 0, 3, _, "\xEF\\xBB\\xBF\")
        ->  sub_string(Head0, 3, _, 0, Head)
        ;   Head = Head0
        ),
        split_string(Head, "", " \t\r\n", [Trimmed]),
        (   sub_string(Trimmed, 0, 1, _, C),
            memberchk(C, ["[", "{"])
        ->  Format = json
        ;   Format = text
        )
    ).

% lines_(+In, +Ctx, +LineNo, +State, +LastText, +Acc0, -Acc)
%
% Ctx is ctx(Name, Strict, Goal) and State the state of units.pl (its
% module documentation says what they hold).  LastText is the text of
% the line before.
%
% One read_string/5 call reads a line (linear, and the line end is
% known: Sep is -1 for a last line without one); a line holding carriage
% returns is several lines (bare-CR line ends), a CRLF line end one.

lines_(In, Ctx, N, State, Last, Acc0, Acc) :-
    read_line_(In, Sep, Raw0),
    (   Sep == -1, Raw0 == ""
    ->  unit_finish(State, Ctx, N, Last, ended, Acc0, Acc)
    ;   (   N =:= 1
        ->  drop_bom_(Raw0, Raw)
        ;   Raw = Raw0
        ),
        segments_(Raw, Sep, Segs, Terminated),
        segs_(Segs, Ctx, N, N1, State, State1, Last, Last1, Acc0, Acc1),
        (   Sep == -1
        ->  (   Terminated == true -> How = ended ; How = unterminated ),
            unit_finish(State1, Ctx, N1, Last1, How, Acc1, Acc)
        ;   lines_(In, Ctx, N1, State1, Last1, Acc1, Acc)
        )
    ).

% read_line_(+In, -Sep, -Raw): read_string/5 takes a NUL byte for a
% separator too (Sep = 0); such a line is read on and the NUL kept, so
% that the line is one line and its NUL an error

read_line_(In, Sep, Raw) :-
    read_string(In, "\n", "", Sep0, Raw0),
    (   Sep0 == 0
    ->  read_line_(In, Sep, Raw1),
        atomics_to_string([Raw0, "\u0000", Raw1], Raw)
    ;   Sep = Sep0,
        Raw = Raw0
    ).

% a UTF-8 byte order mark at the start of the file is not part of the text

drop_bom_(Raw0, Raw) :-
    (   sub_string(Raw0, 0, 3, _, "\xEF\\xBB\\xBF\")
    ->  sub_string(Raw0, 3, _, 0, Raw)
    ;   Raw = Raw0
    ).

% segments_(+Raw, +Sep, -Lines, -Terminated): the lines in Raw, split at
% carriage returns (one at the very end is a CRLF line end); Terminated
% says whether the last one ended with a line end

segments_(Raw, Sep, Segs, Terminated) :-
    (   sub_string(Raw, _, _, _, "\r")
    ->  split_string(Raw, "\r", "", Parts),
        (   last(Parts, "")
        ->  drop_last_(Parts, Segs),
            Terminated = true
        ;   Segs = Parts,
            (   Sep == -1 -> Terminated = false ; Terminated = true )
        )
    ;   Segs = [Raw],
        (   Sep == -1 -> Terminated = false ; Terminated = true )
    ).

drop_last_([_], []) :- !.
drop_last_([X|Xs], [X|Ys]) :- drop_last_(Xs, Ys).

segs_([], _, N, N, S, S, L, L, A, A).
segs_([Raw|Raws], Ctx, N0, N, S0, S, _, L, A0, A) :-
    line_(Raw, Ctx, N0, S0, S1, Text, A0, A1),
    N1 is N0 + 1,
    segs_(Raws, Ctx, N1, N, S1, S, Text, L, A1, A).

line_(Raw, Ctx, N, S0, S, Text, A0, A) :-
    Ctx = ctx(Name, _, _),
    check_line_length(Raw, Name, N),
    line_text(Raw, Name, N, Text),
    classify_line(Text, Name, N, Line),
    unit_step(Line, Ctx, N, Text, S0, S, A0, A).
