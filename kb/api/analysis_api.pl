:- module(foon_analysis_api, []).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(lists), [member/2, nth0/3]).
:- use_module(library(assoc), [list_to_assoc/2, get_assoc/3]).
:- use_module('../core/writer', [node_dict/2]).
:- use_module('../analysis/network').
:- use_module('../analysis/taxonomy').
:- use_module('../analysis/motion_distance').
:- use_module('../analysis/aliases').
:- use_module(api_args, [arg_atom/2, arg_atoms/2, arg_version/2, arg_option/3]).

/** <module> py_api endpoints for network analysis, the taxonomy and aliases

Chapters 3 and 4 of the dissertation, added to the table of py_api.pl
(py_api:endpoint/3 is multifile).  Each is thin: it converts the JSON
arguments (strings) to atoms and calls network.pl, taxonomy.pl or
aliases.pl.  Versions travel as 1 or 2 (numbers) and become v1/v2.
*/

:- multifile py_api:endpoint/3.

% --- network analysis (network.pl) -------------------------------------

py_api:endpoint(projection, Args, _{nodes: Ds, edges: Ix}) :-
    projection(Args.level, Nodes, Edges),
    maplist(node_dict, Nodes, Ds),
    findall(N-I, nth0(I, Nodes, N), Pairs),
    list_to_assoc(Pairs, Index),
    maplist(edge_index_(Index), Edges, Ix).
py_api:endpoint(motion_counts, Args, _{total: Total, motions: Ds}) :-
    motion_counts(Args.level, Counts, Total),
    findall(_{motion: M, count: N}, member(M-N, Counts), Ds).
py_api:endpoint(object_counts, Args, _{units: Units, objects: Ds}) :-
    object_counts(Args.level, Rows, Units),
    findall(D, ( member(counts(Node, T, I, O), Rows),
                 node_dict(Node, D0),
                 D = D0.put(_{units: T, inputs: I, outputs: O}) ), Ds).
py_api:endpoint(state_counts, Args, _{occurrences: Occ, states: Ds}) :-
    state_counts(Args.level, Counts, Occ),
    findall(_{state: S, count: N}, member(S-N, Counts), Ds).

edge_index_(Index, F-T, [I, J]) :-
    get_assoc(F, Index, I),
    get_assoc(T, Index, J).

% --- motion taxonomy (taxonomy.pl) ---------------------------------------

py_api:endpoint(motion_codes, Args, Rows) :-
    arg_version(Args.version, V),
    findall(_{code: C, labels: Ls}, code_labels(V, C, Ls), Rows).
py_api:endpoint(motion_layout, Args, _{version: V, length: Len, fields: Fs, weights: Ws}) :-
    arg_version(Args.version, V),
    findall(_{name: F, start: S, width: W, contact_only: CO, values: Vs},
            ( code_field(V, F, S, W),
              ( contact_only_field(V, F) -> CO = true ; CO = false ),
              findall(_{bits: B, value: X}, field_value(V, F, B, X), Vs) ),
            Fs),
    aggregate_all(max(E), ( code_field(V, _, S1, W1), E is S1 + W1 - 1 ), Len),
    findall(Scheme-Row,
            ( member(Scheme, [hamming, contact, trajectory, combined]),
              findall(Wt, ( between(1, Len, P), once(motion_weight(Scheme, V, P, Wt)) ), Row) ),
            Pairs),
    dict_pairs(Ws, _, Pairs).
py_api:endpoint(motion_code_corrections, _, Rows) :-
    findall(_{version: V, labels: Ls, printed: P, corrected: C, reason: R},
            code_correction(V, Ls, P, C, R), Rows).
py_api:endpoint(motion_code_version, Args, N) :-
    arg_atom(Args.code, Code),
    partial_code_version(Code, V),
    version_number_(V, N).
py_api:endpoint(motion_decode, Args, Fields) :-
    arg_atom(Args.code, Code),
    decode_motion_code(Code, Attrs),
    code_version(Code, V),
    findall([F, X], ( member(F, [version]), version_number_(V, X)
                    ; code_field(V, F, _, _), json_value_(Attrs.F, X) ),
            Fields).                    % in code order, version first
py_api:endpoint(motion_encode, Args, Code) :-
    arg_version(Args.version, V),
    (   arg_option(Args, partial, P) -> true ; P = false ),
    encode_motion_code(V, Args.attributes, [partial(P)], Code).
py_api:endpoint(motion_distance, Args, D) :-
    arg_atom(Args.metric, M),
    arg_atom(Args.code1, C1),
    arg_atom(Args.code2, C2),
    motion_distance(M, C1, C2, D).
py_api:endpoint(motion_distance_matrix, Args, Rows) :-
    arg_atom(Args.metric, M),
    arg_atoms(Args.codes, Codes),
    motion_distance_matrix(M, Codes, Rows).
py_api:endpoint(motion_metrics, _, Ms) :-
    findall(M, motion_metric(M), Ms).
py_api:endpoint(motion_nearest, Args, Ds) :-
    arg_version(Args.version, V),
    arg_atom(Args.query, Q),
    arg_atom(Args.metric, M),
    (   arg_option(Args, include_self, S) -> true ; S = false ),
    nearest_motions(V, Q, M, [include_self(S)], Ranked),
    findall(_{label: L, code: C, distance: D},
            ( member(D-L, Ranked), taxon_code(V, C, L) ), Ds).

version_number_(v1, 1).
version_number_(v2, 2).

json_value_(unknown, null) :- !.
json_value_(X, X).
py_api:endpoint(motion_taxa, Args, Ds) :-
    arg_version(Args.version, V),
    arg_atom(Args.motion, Motion),
    findall(_{taxon: T, code: C},
            ( motion_taxon(Motion, V, T), taxon_code(V, C, T) ), Ds).

% --- motion aliases (aliases.pl) -----------------------------------------

py_api:endpoint(alias_classes, _, Ds) :-
    findall(_{alias: A, motions: Ms}, ( alias_class(A), alias_motions(A, Ms) ), Ds).
py_api:endpoint(motion_alias_classes, Args, As) :-
    arg_atom(Args.label, L),
    motion_alias_classes(L, As).
py_api:endpoint(alias_motions, Args, Ms) :-
    arg_atom(Args.alias, A),
    alias_motions(A, Ms).
