/*  Tests of kb/analysis/taxonomy.pl: motion codes, decoding and encoding, distances.
    Run: swipl -g run_tests -t halt tests/taxonomy.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(plunit_support).

:- dynamic taxonomy_salad_file_/1.
:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, 'fixtures/analysis/salad.txt', F),
   retractall(taxonomy_salad_file_(_)),
   assertz(taxonomy_salad_file_(F)).

taxonomy_salad_(Goal) :- taxonomy_salad_file_(F), in_store([F], Goal).

version_length_(v1, 8).
version_length_(v2, 18).

distinct_code_(V, C) :- code_labels(V, C, _).

:- begin_tests(taxon_code).

test(every_code_has_its_length) :-
    forall(taxon_code(V, C, _),
           ( version_length_(V, N), atom_length(C, N) )).
test(every_code_is_binary) :-
    forall(taxon_code(_, C, _),
           ( atom_codes(C, Cs), forall(member(X, Cs), memberchk(X, `01`)) )).
test(labels_unique) :-
    forall(member(V, [v1, v2]),
           ( findall(L, taxon_code(V, _, L), Ls), sort(Ls, S), length(Ls, N), length(S, N) )).
test(table_sizes, [N1, N2] == [14, 32]) :-          % rows of Tables 4.1 and 4.2
    aggregate_all(count, distinct_code_(v1, _), N1),
    aggregate_all(count, distinct_code_(v2, _), N2).
test(cut, C == '111001100100000001') :-
    once(taxon_code(v2, C, cut)).
test(shared_code, Ls == [chop, cut, mash, peel, scrape, shave, slice]) :-
    once(code_labels(v2, '111001100100000001', Ls)).
test(v1_pour_is_revolute, C == '00000100') :-
    once(taxon_code(v1, C, pour)).

:- end_tests(taxon_code).

:- begin_tests(code_correction).

test(corrected_codes_are_in_the_table) :-
    forall(code_correction(V, Ls, _, C, _),
           forall(member(L, Ls), taxon_code(V, C, L))).
test(printed_codes_are_not_theirs) :-
    forall(code_correction(V, Ls, P, _, _),
           forall(member(L, Ls), \+ taxon_code(V, P, L))).
test(printed_worked_example_is_17_bits, N == 17) :-
    once(code_correction(v2, [chop|_], P, _, _)),
    atom_length(P, N).
test(worked_example_from_its_substrings, C == '111001100100000001') :-
    % section 4.3.4: contact features, structures, trajectories, descriptor
    atomic_list_concat(['111', '00', '11', '00100', '00000', '1'], C).
test(printed_worked_example_does_not_decode,
     error(domain_error(motion_code, '11100110010000001'))) :-
    decode_motion_code('11100110010000001', _).
test(reasons_are_strings) :-
    forall(code_correction(_, _, _, _, R), string(R)).

:- end_tests(code_correction).

:- begin_tests(decode_motion_code).

test(cutting, A =@= _{version: v2, interaction: contact, engagement: soft,
                     duration: continuous, active_structure: non_deforming,
                     passive_structure: permanent, active_recurrence: acyclical,
                     active_prismatic: 1, active_revolute: 0, passive_recurrence: acyclical,
                     passive_prismatic: 0, passive_revolute: 0, descriptor: hand_and_tool}) :-
    decode_motion_code('111001100100000001', A).
test(pour_non_contact_revolute, [I, E, D, R] == [non_contact, none, none, 1]) :-
    once(taxon_code(v2, C, pour)),
    decode_motion_code(C, A),
    _{interaction: I, engagement: E, duration: D, active_revolute: R} :< A.
test(stir_is_cyclical_2d, [Rec, P] == [cyclical, 2]) :-
    once(taxon_code(v2, C, stir)),
    decode_motion_code(C, A),
    _{active_recurrence: Rec, active_prismatic: P} :< A.
test(v1_mix, A =@= _{version: v1, interaction: contact, engagement: admitting,
                    prismatic: true, revolute: false, duration: continuous,
                    manual: unimanual}) :-
    decode_motion_code('11001010', A).
test(round_trip) :-
    forall(distinct_code_(V, C),
           ( decode_motion_code(C, A), encode_motion_code(V, A, C2), C2 == C )).
test(v2_bit_patterns_round_trip_or_are_refused) :-   % every 7th of the 2^18
    forall(( between(0, 37449, K), N is K * 7, format(atom(C), '~`0t~2r~18|', [N]) ),
           catch(( decode_motion_code(C, A), encode_motion_code(v2, A, C2), C2 == C ),
                 error(domain_error(motion_code, C), _), true)).
test(bad_structure, error(domain_error(motion_code, '111010000100000001'))) :-
    decode_motion_code('111010000100000001', _).
test(non_contact_with_contact_bits, error(domain_error(motion_code, '010000000000000000'))) :-
    decode_motion_code('010000000000000000', _).
test(v1_contact_without_engagement, error(domain_error(motion_code, '10001010'))) :-
    decode_motion_code('10001010', _).
test(bad_length, error(domain_error(motion_code, '0101'))) :-
    decode_motion_code('0101', _).
test(not_binary, error(domain_error(motion_code, '11100110010000000x'))) :-
    decode_motion_code('11100110010000000x', _).
test(not_atom, error(type_error(atom, 42))) :-
    decode_motion_code(42, _).

test(partial_code, [X == 2-unknown-unknown]) :-
    decode_motion_code('???????11000??????', A),
    get_dict(active_prismatic, A, P), get_dict(interaction, A, I), get_dict(engagement, A, E),
    X = P-I-E.
test(partial_non_contact, [X == none-none-unknown]) :-
    decode_motion_code('000??????????????1', A),
    get_dict(engagement, A, E), get_dict(duration, A, D), get_dict(active_structure, A, S),
    X = E-D-S.
test(says_what_is_wrong, [Msg == "a motion code has 8 (version 1) or 18 (version 2) bits, not 4"]) :-
    catch(decode_motion_code('0101', _), error(domain_error(motion_code, _), context(_, Msg)), true).
test(partial_code_version, V == v2) :-
    partial_code_version('???????11000??????', V).
test(partial_code_version_bad_character, error(domain_error(motion_code, '0000000x'))) :-
    partial_code_version('0000000x', _).

:- end_tests(decode_motion_code).

:- begin_tests(encode_motion_code).

worked_example_(_{interaction: contact, engagement: soft, duration: continuous,
                  active_structure: non_deforming, passive_structure: permanent,
                  active_recurrence: acyclical, active_prismatic: 1, active_revolute: 0,
                  passive_recurrence: acyclical, passive_prismatic: 0, passive_revolute: 0,
                  descriptor: hand_and_tool}).

test(worked_example, C == '111001100100000001') :-
    worked_example_(A),
    encode_motion_code(v2, A, C).
test(recurrent_cutting, C == '111001110100000001') :-   % "the recurrent bit '1' instead of '0'"
    worked_example_(A0),
    encode_motion_code(v2, A0.put(active_recurrence, cyclical), C).
test(non_contact_may_omit_contact_fields, C == '000000000001000001') :-
    encode_motion_code(v2, _{interaction: non_contact, active_structure: non_deforming,
                            passive_structure: non_deforming, active_recurrence: acyclical,
                            active_prismatic: 0, active_revolute: 1,
                            passive_recurrence: acyclical, passive_prismatic: 0,
                            passive_revolute: 0, descriptor: hand_and_tool}, C).
test(strings_accepted, C == '111001100100000001') :-
    worked_example_(A0),
    encode_motion_code(v2, A0.put(_{interaction: "contact", version: "v2"}), C).
test(missing, error(existence_error(motion_attribute, descriptor))) :-
    worked_example_(A0),
    del_dict(descriptor, A0, _, A),
    encode_motion_code(v2, A, _).
test(bad_value, error(domain_error(motion_attribute(active_prismatic), 4))) :-
    worked_example_(A0),
    encode_motion_code(v2, A0.put(active_prismatic, 4), _).
test(none_for_contact, error(domain_error(motion_attribute(engagement), none))) :-
    worked_example_(A0),
    encode_motion_code(v2, A0.put(engagement, none), _).
test(contact_field_for_non_contact, error(domain_error(motion_attribute(engagement), soft))) :-
    worked_example_(A0),
    encode_motion_code(v2, A0.put(interaction, non_contact), _).
test(bad_version, error(domain_error(motion_version, v3))) :-
    encode_motion_code(v3, _{}, _).
test(version_mismatch, error(domain_error(motion_version, v1))) :-
    worked_example_(A0),
    encode_motion_code(v2, A0.put(version, v1), _).

test(partial, C == '000???????????????') :-
    encode_motion_code(v2, _{interaction: non_contact}, [partial(true)], C).
test(partial_unknown_interaction, C == '???????11000??????') :-
    encode_motion_code(v2, _{active_recurrence: cyclical, active_prismatic: 2,
                             active_revolute: 0, descriptor: null},
                       [partial(true)], C).
test(partial_round_trip) :-
    forall(member(C, ['???????11000??????', '000??????????????1', '1?1001100100000001']),
           ( decode_motion_code(C, A), encode_motion_code(v2, A, [partial(true)], C2), C2 == C )).
test(unknown_attribute, error(domain_error(motion_attribute, foo))) :-   % not silently ignored
    encode_motion_code(v2, _{foo: bar}, [partial(true)], _).
test(bad_value_says_allowed, [Msg == "active_prismatic cannot be 4 (one of 0, 1, 2, 3)"]) :-
    decode_motion_code('111001100100000001', A0),
    catch(encode_motion_code(v2, A0.put(active_prismatic, 4), _),
          error(domain_error(_, _), context(_, Msg)), true).

:- end_tests(encode_motion_code).

:- begin_tests(motion_distance).

test(pour_sprinkle_hamming, D == 3) :-
    once(taxon_code(v2, P, pour)), once(taxon_code(v2, S, sprinkle)),
    motion_distance(hamming, P, S, D).
test(zero_on_identity) :-
    forall(( member(M, [hamming, contact, trajectory, combined]), distinct_code_(_, C) ),
           motion_distance(M, C, C, 0)).
test(symmetric) :-
    forall(( member(M, [hamming, contact, trajectory, combined]),
             distinct_code_(V, A), distinct_code_(V, B) ),
           ( motion_distance(M, A, B, D1), motion_distance(M, B, A, D2), D1 =:= D2 )).
test(positive_between_different_codes) :-
    forall(( member(M, [hamming, contact, trajectory, combined]),
             distinct_code_(V, A), distinct_code_(V, B), A \== B ),
           ( motion_distance(M, A, B, D), D > 0 )).
test(triangle_inequality) :-
    forall(member(M, [hamming, contact, trajectory, combined]),
           ( findall(C, distinct_code_(v2, C), Cs),
             findall(Row, ( member(A, Cs),
                            findall(D, ( member(B, Cs), motion_distance(M, A, B, D) ), Row) ),
                     Rows),
             forall(( nth0(I, Rows, RI), nth0(J, Rows, RJ), I < J, nth0(K, RI, IK),
                      nth0(K, RJ, JK), nth0(J, RI, IJ) ),
                    ( IJ =< IK + JK, IK =< IJ + JK, JK =< IJ + IK )) )).
test(unknown_bits_skipped, D == 0) :-
    motion_distance(combined, '???????00100??????', '111001100100000001', D).
test(combined_weights, Ws == [5, 2, 2, 2, 2, 2, 2, 2, 5, 5, 5, 5, 2, 5, 5, 5, 5, 2]) :-
    findall(W, ( between(1, 18, P), motion_weight(combined, v2, P, W) ), Ws).
test(contact_weights, Ws == [5, 2, 2, 2, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]) :-
    findall(W, ( between(1, 18, P), motion_weight(contact, v2, P, W) ), Ws).
test(trajectory_weights, Ws == [1, 1, 1, 1, 1, 1, 1, 2, 5, 5, 5, 5, 2, 5, 5, 5, 5, 1]) :-
    findall(W, ( between(1, 18, P), motion_weight(trajectory, v2, P, W) ), Ws).
test(versions_differ, error(domain_error(same_version_codes, '00000100'-'000000000001000001'))) :-
    motion_distance(hamming, '00000100', '000000000001000001', _).
test(bad_metric, error(domain_error(motion_metric, euclid))) :-
    motion_distance(euclid, '00000100', '00000100', _).

test(metrics, Ms == [hamming, contact, trajectory, combined]) :-
    findall(M, motion_metric(M), Ms).
test(matrix, Rows == [[0, 3], [3, 0]]) :-
    once(taxon_code(v2, P, pour)), once(taxon_code(v2, S, sprinkle)),
    motion_distance_matrix(hamming, [P, S], Rows).
test(matrix_of_two_versions, error(domain_error(same_version_codes, _))) :-
    motion_distance_matrix(hamming, ['00000100', '000000000001000001'], _).

:- end_tests(motion_distance).

:- begin_tests(nearest_motions).

test(pour_nearest_sprinkle_when_contact_weighted, L == sprinkle) :-   % section 4.4.3.2
    nearest_motions(v2, pour, contact, [_-L|_]).
test(pour_nearer_twist_than_sprinkle_when_trajectory_weighted) :-     % Fig. 4.7b
    nearest_motions(v2, pour, trajectory, R),
    memberchk(DT-twist, R), memberchk(DS-sprinkle, R),
    DT < DS.
test(contact_puts_sprinkle_before_twist) :-                           % Fig. 4.7a
    nearest_motions(v2, pour, contact, R),
    memberchk(DT-twist, R), memberchk(DS-sprinkle, R),
    DS < DT.
test(label_left_out) :-
    nearest_motions(v2, cut, hamming, R),
    \+ memberchk(_-cut, R),
    R = [0-_|_].
test(every_other_label_ranked, N == M) :-
    nearest_motions(v2, cut, hamming, R), length(R, N),
    aggregate_all(count, taxon_label(v2, _), M1), M is M1 - 1.
test(sorted) :-
    nearest_motions(v2, stir, combined, R),
    pairs_keys(R, Ds), msort(Ds, Ds).
test(partial_code, L == stir) :-
    nearest_motions(v2, '???????11000??????', hamming, R),
    member(0-L, R), L == stir, !.
test(unknown_label, error(existence_error(foon_motion, stirr))) :-
    nearest_motions(v2, stirr, hamming, _).

test(include_self, [D-L == 0-pour]) :-
    nearest_motions(v2, pour, hamming, [include_self(true)], Ranked),
    memberchk(D-pour, Ranked), L = pour,
    \+ nearest_motions(v2, pour, hamming, [], [_-pour|_]).

:- end_tests(nearest_motions).

:- begin_tests(motion_taxon).

test(exact, T == pour) :-
    motion_taxon(pour, v2, T).
test(synonym, T == cut) :-
    motion_taxon(dice, v2, T).
test(qualified_forms, Ts == ['flip (hand)', 'flip (turner)', 'flip (spatula)']) :-
    findall(T, motion_taxon(flip, v2, T), Ts).
test(v1_flip_is_exact, Ts == [flip]) :-
    findall(T, motion_taxon(flip, v1, T), Ts).
test(not_covered, fail) :-
    motion_taxon('cook and stir', v2, _).
test(enumerate, nondet) :-
    motion_taxon(M, v2, 'crack (egg)'),
    M == crack.
test(code, C == '111001100100000001') :-
    motion_code(slice, v2, C).

:- end_tests(motion_taxon).

:- begin_tests(unit_motion).

test(unit_code, C == '111001100100000001') :-
    taxonomy_salad_(unit_motion_code(1, v2, C)).
test(slice_vs_stir, D == 3) :-
    taxonomy_salad_(unit_motion_distance(hamming, 1, 3, D)).
test(same_motion, D == 0) :-
    taxonomy_salad_(unit_motion_distance(combined, 2, 4, D)).

:- end_tests(unit_motion).
