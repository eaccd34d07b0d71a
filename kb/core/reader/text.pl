:- module(foon_reader_text,
          [ check_line_length/3,        % +Raw, +Name, +N
            line_text/4,                % +Raw, +Name, +N, -Text
            utf8_decode/2               % +Bytes, -Codes
          ]).
:- use_module(library(lists), [member/2, append/3, numlist/3]).
:- use_module(library(apply), [exclude/3]).
:- use_module(limits, [foon_limit/2, control_code/1]).
:- use_module(messages, [foon_syntax_error/4]).

/** <module> A line's bytes as text

The reader reads a file as bytes (encoding `octet`) and turns each line
into text here: decoded from strict UTF-8, without trailing blanks, with
no control characters but tabs, and not longer than the limit.  The
common case, a line of printable ASCII, costs one split_string/4 call.
*/

%!  check_line_length(+Raw:string, +Name, +N:integer) is det.
%
%   Raw, line N of the source Name, is no longer than the limit
%   `line_length` (foon_limit/2).
%
%   @error syntax_error(foon(line_too_long(Length, Max))).

check_line_length(Raw, Name, N) :-
    string_length(Raw, Len),
    foon_limit(line_length, Max),
    (   Len =< Max
    ->  true
    ;   sub_string(Raw, 0, 200, _, Shown),
        foon_syntax_error(line_too_long(Len, Max), Name, N, Shown)
    ).

%!  line_text(+Raw:string, +Name, +N:integer, -Text:string) is det.
%
%   Text is the line as a string, decoded from UTF-8, without trailing
%   blanks; Raw holds the line's bytes as read from an octet stream.
%   Raises non_text for bytes that are no UTF-8 and control_character
%   for control characters other than tab (bidirectional controls
%   included).  Printable ASCII, the common case, is recognised by one
%   split_string/4 call (whose separators cannot hold NUL, hence the
%   check for it).
%
%   @error syntax_error(foon(non_text)) or
%          syntax_error(foon(control_character(Code))) with context
%          foon_source(Name, N, Text).

line_text(Raw, Name, N, Text) :-
    (   sub_string(Raw, _, _, _, "\u0000")   % split_string/4 cannot see NUL
    ->  string_codes(Raw, Cs0),
        exclude(==(0), Cs0, Cs1),
        lenient_decode_(Cs1, Cs2),
        exclude_controls_(Cs2, Shown0),
        string_codes(Shown1, Shown0),
        strip_trailing_(Shown1, Shown),
        foon_syntax_error(control_character(0), Name, N, Shown)
    ;   true
    ),
    strip_trailing_(Raw, Bytes),
    non_ascii_bytes_(Bad),
    (   split_string(Bytes, Bad, "", [_])
    ->  Text = Bytes
    ;   string_codes(Bytes, Cs),
        (   utf8_decode(Cs, Codes)
        ->  (   member(C, Codes), control_code(C)
            ->  exclude_controls_(Codes, Shown),
                string_codes(Text, Shown),
                foon_syntax_error(control_character(C), Name, N, Text)
            ;   string_codes(Text, Codes)
            )
        ;   lenient_decode_(Cs, Cs1),
            exclude_controls_(Cs1, Shown),
            string_codes(Text, Shown),
            foon_syntax_error(non_text, Name, N, Text)
        )
    ).

% the printable part of bytes that are no UTF-8: what decodes, without
% the bytes that do not

lenient_decode_([], []).
lenient_decode_([B|Bs], Cs) :-
    (   utf8_char_(B, Bs, C, Rest)
    ->  Cs = [C|Cs1]
    ;   Cs = Cs1, Rest = Bs
    ),
    lenient_decode_(Rest, Cs1).

exclude_controls_([], []).
exclude_controls_([C|Cs], Shown) :-
    (   control_code(C)
    ->  Shown = Shown1
    ;   Shown = [C|Shown1]
    ),
    exclude_controls_(Cs, Shown1).

% non_ascii_bytes_(-Bytes): every byte but NUL, tab and printable ASCII

:- dynamic non_ascii_bytes_/1.

non_ascii_bytes_init_ :-
    numlist(1, 8, A),
    numlist(10, 31, B),
    numlist(127, 255, C),
    append(A, B, AB),
    append(AB, C, Codes),
    string_codes(S, Codes),
    retractall(non_ascii_bytes_(_)),
    assertz(non_ascii_bytes_(S)).

:- initialization(non_ascii_bytes_init_).

% strip_trailing_(+S0, -S): S0 without its trailing spaces and tabs, in
% linear time (string_code/3 is not constant-time, so no index walk)

strip_trailing_(S0, S) :-
    split_string(S0, "", " \t", [Both]),
    (   Both == ""
    ->  S = ""
    ;   sub_string(S0, 0, 1, _, First),
        \+ memberchk(First, [" ", "\t"])
    ->  S = Both
    ;   string_codes(S0, Cs),
        leading_blanks_(Cs, Lead),
        string_codes(LeadS, Lead),
        string_concat(LeadS, Both, S)
    ).

leading_blanks_([C|Cs], [C|Lead]) :-
    ( C =:= 0'\s ; C =:= 0'\t ), !,
    leading_blanks_(Cs, Lead).
leading_blanks_(_, []).

%!  utf8_decode(+Bytes:list(integer), -Codes:list(integer)) is semidet.
%
%   Codes are the characters that the bytes Bytes encode in strict
%   UTF-8: shortest forms only, no surrogates, at most U+10FFFF.  Fails
%   for bytes that are no such UTF-8.

utf8_decode([], []).
utf8_decode([B|Bs], [C|Cs]) :-
    utf8_char_(B, Bs, C, Rest),
    utf8_decode(Rest, Cs).

utf8_char_(B, Bs, C, Rest) :-
    (   B < 0x80
    ->  C = B, Rest = Bs
    ;   B >= 0xC2, B =< 0xDF
    ->  Bs = [B1|Rest], cont_(B1),
        C is ((B /\ 0x1F) << 6) \/ (B1 /\ 0x3F)
    ;   B >= 0xE0, B =< 0xEF
    ->  Bs = [B1, B2|Rest], cont_(B1), cont_(B2),
        C is ((B /\ 0x0F) << 12) \/ ((B1 /\ 0x3F) << 6) \/ (B2 /\ 0x3F),
        C >= 0x800, \+ (C >= 0xD800, C =< 0xDFFF)
    ;   B >= 0xF0, B =< 0xF4
    ->  Bs = [B1, B2, B3|Rest], cont_(B1), cont_(B2), cont_(B3),
        C is ((B /\ 0x07) << 18) \/ ((B1 /\ 0x3F) << 12)
             \/ ((B2 /\ 0x3F) << 6) \/ (B3 /\ 0x3F),
        C >= 0x10000, C =< 0x10FFFF
    ).

cont_(B) :- B >= 0x80, B =< 0xBF.
