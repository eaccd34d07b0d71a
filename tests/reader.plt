/*  Tests of kb/core/reader.pl: both dialects, what is tolerated, every kind of
    malformed line, and the streaming fold.
    Run: swipl -g run_tests -t halt tests/reader.plt
*/
:- use_module('../kb/foon').
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(plunit_support).

% the Nth unit of a parsed file
nth_unit_(File, N, U) :-
    fixture(File, P),
    read_foon(P, foon(Us, _)),
    nth1(N, Us, U).

% the error a text raises: Reason-Line-Text
text_error_(Text, Reason-Line-Shown) :-
    catch(( parse_text(Text, _), Reason = none, Line = 0, Shown = "" ),
          error(syntax_error(foon(Reason)), foon_source(_, Line, Shown)),
          true).

% the error a text raises when read with strict(true)
strict_error_(Text, Reason-Line-Shown) :-
    text_file(Text, F),
    catch(( read_foon(F, _, [strict(true)]), Reason = none, Line = 0, Shown = "" ),
          error(syntax_error(foon(Reason)), foon_source(_, Line, Shown)),
          true).

% the units and warnings of a text
text_warnings_(Text, Units, Ws) :-
    text_file(Text, F),
    read_foon(F, foon(Units, _), [warnings(Ws)]).

bytes_error_(Bytes, Reason-Line) :-
    bytes_file(Bytes, F),
    catch(( read_foon(F, _), Reason = none, Line = 0 ),
          error(syntax_error(foon(Reason)), foon_source(_, Line, _)),
          true).

:- begin_tests(read_foon_id_dialect).

test(units_and_urls, [N, Urls] == [3, ['https://example.org/videos/orange_juice.mp4']]) :-
    fixture('orange_juice.txt', P),
    read_foon(P, foon(Us, Urls)),
    length(Us, N).

test(first_unit, U == unit(wash,
                           [ obj(orange, [whole], [], [state_ids([whole-1]), id(1), flag(0)]),
                             obj(faucet, [on], [], [state_ids([on-2]), id(2), flag(1)]) ],
                           [ obj(orange, [whole, washed], [],
                                 [state_ids([whole-1, washed-3]), id(1), flag(0)]) ],
                           [line(4), id(1), time('0:01', '0:10')])) :-
    nth_unit_('orange_juice.txt', 1, U).

test(related_object_and_ingredients, [Out] == [[ obj('orange juice', [in(juicer)], [],
                                                    [state_ids([in-8]), id(6), flag(0), recipe(12)]),
                                                obj(juicer, [contains], ['orange juice'],
                                                    [state_ids([contains-9]), id(5), flag(0)]) ]]) :-
    nth_unit_('orange_juice.txt', 3, unit(squeeze, _, Out, _)).

test(states_in_annotated_order, Ss == [sliced, on('cutting board')]) :-
    nth_unit_('orange_juice.txt', 2, unit(_, _, [obj(orange, Ss, _, _)], _)).

:- end_tests(read_foon_id_dialect).

:- begin_tests(read_foon_label_dialect).

test(no_ids_no_flags, U == unit(pour,
                                [ obj(cup, [empty], [], []),
                                  obj('wheat flour', [in(bag)], [], []) ],
                                [ obj(cup, [contains], ['wheat flour'], []),
                                  obj('wheat flour', [in(cup)], [], []) ],
                                [line(2)])) :-
    nth_unit_('label_dialect.txt', 1, U).

test(ingredient_list, Is == ['wheat flour', 'baking powder']) :-
    nth_unit_('label_dialect.txt', 2, unit(_, _, [obj(cup, [contains], Is, _)|_], _)).

test(mixed_dialects_in_one_file, Ms == [chop, dice]) :-
    parse_text("O\tonion\nS\twhole\nM\tchop\nO\tonion\nS\tchopped\n//\n\c
                O1\tonion\t0\nS2\tchopped\nM3\tdice\t0:01\t0:02\nO1\tonion\t0\nS4\tdiced\n//\n",
               foon(Us, [])),
    findall(M, member(unit(M, _, _, _), Us), Ms).

:- end_tests(read_foon_label_dialect).

:- begin_tests(read_foon_extras).

test(starred_motion_and_angle_time, [M, X] == [stir, [line(6), id(30), starred, time('0:05', '0:20')]]) :-
    nth_unit_('extras.txt', 1, unit(M, _, _, X)).

test(goal_and_recipe_category, X == [state_ids([contains-20, sweetened-23]), id(10), flag(0), recipe(3), goal]) :-
    nth_unit_('extras.txt', 1, unit(_, _, [obj('tea cup', _, _, X)|_], _)).

test(goal_without_recipe, X == [state_ids([contains-20]), id(10), flag(0), goal]) :-
    nth_unit_('extras.txt', 3, unit(_, _, [obj('tea cup', _, _, X)|_], _)).

test(weighted_motion, [T, W] == [time('0:21', '0:25'), weight(robot, 0.85)]) :-
    nth_unit_('extras.txt', 2, unit(rinse, _, _, X)),
    T = time(_, _), memberchk(T, X),
    W = weight(_, _), memberchk(W, X).

test(weighted_angle_time, [T, W] == [time('Assumed', 'Assumed'), weight(human, 1.0)]) :-
    nth_unit_('extras.txt', 3, unit(pour, _, _, X)),
    T = time(_, _), memberchk(T, X),
    W = weight(_, _), memberchk(W, X).

test(multiple_states_and_related, Ss == [clean, in(drawer)]) :-
    nth_unit_('extras.txt', 1, unit(_, [_, obj(spoon, Ss, _, _)], _, _)).

test(source_lines_any_case, Urls == ['https://example.org/videos/tea.mp4',
                                     'https://example.org/videos/tea-2.mp4']) :-
    fixture('extras.txt', P),
    read_foon(P, foon(_, Urls)).

test(rates_as_floats, Rs == [1.0, 0.0, 0.5, 0.5, 0.1]) :-
    findall(R, ( member(T, ["1", "0", "0.50", ".5", "0.1"]),
                 format(string(Text), "O\tx\nM\tm\t1\t2\tp\t~w\nO\ty\n//\n", [T]),
                 parse_text(Text, foon([unit(_, _, _, X)], _)),
                 memberchk(weight(p, R), X) ), Rs).

:- end_tests(read_foon_extras).

:- begin_tests(read_foon_tolerated).

test(crlf_trailing_blanks_comments, Us == [unit(mix, [obj(bowl, [empty], [], [])],
                                                [obj(bowl, [mixed], [], [])], [line(2)])]) :-
    parse_text("# a comment\r\nO\tbowl \t\r\nS\tempty\t\r\n\r\n   \r\n# inside\r\n\c
                M\tmix  \r\nO\tbowl\r\nS\tmixed\r\n//\r\n", foon(Us, [])).

test(empty_related_object, Ss == [on]) :-
    parse_text("O\tbowl\nS\ton\t[]\nM\tmix\nO\tbowl\n//\n",
               foon([unit(_, [obj(bowl, Ss, _, _)], _, _)], _)).

test(last_unit_without_end, N == 2) :-
    text_warnings_("O\ta\nM\tm\nO\tb\n//\nO\tb\nM\tm\nO\tc\n", Us, [_]),
    length(Us, N).

test(byte_order_mark, M == mix) :-
    bytes_file([0xEF, 0xBB, 0xBF|`O\tbowl\nM\tmix\nO\tbowl\n//\n`], F),
    read_foon(F, foon([unit(M, _, _, _)], _)).

test(utf8_labels, L == 'crème fraîche') :-
    parse_text("O\tcrème fraîche\nM\twhip\nO\tx\n//\n",
               foon([unit(_, [obj(L, _, _, _)], _, _)], _)).

test(quoted_labels, [L, S, M] == ['bowl\'s "best" ).', in('it\'s "cup"'), 'mix\'n\'match']) :-
    nth_unit_('quoted.txt', 1, unit(M, [obj(L, [S], _, _)|_], _, _)).

test(stray_end_lines, N == 1) :-
    parse_text("//\n//\nO\ta\nM\tm\nO\tb\n//\n//\n", foon(Us, _)),
    length(Us, N).

:- end_tests(read_foon_tolerated).

:- begin_tests(read_foon_errors).

test(state_before_object, E == state_before_object-1-"S\twhole") :-
    text_error_("S\twhole\nO\tonion\nM\tchop\nO\tonion\n//\n", E).

test(state_after_end, E == state_before_object-5-"S\tcut") :-
    text_error_("O\ta\nM\tm\nO\tb\n//\nS\tcut\n", E).

test(unit_without_motion_strict, E == no_motion-3-"//") :-
    strict_error_("O\tonion\nS\twhole\n//\n", E).

test(unit_without_outputs_strict, E == no_outputs-3-"//") :-
    strict_error_("O\tonion\nM\tchop\n//\n", E).

test(unit_without_outputs_at_end_of_file_strict, E == no_outputs-2-"(end of file)") :-
    strict_error_("O\tonion\nM\tchop\n", E).

test(motion_before_inputs, E == motion_before_inputs-1-"M\tmix") :-
    text_error_("M\tmix\nO\tbowl\n//\n", E).

test(two_motions, E == two_motions(m(chop, []))-4-"M\tdice") :-
    text_error_("O\tonion\nM\tchop\nO\tonion\nM\tdice\nO\tx\n//\n", E).

test(unbalanced_open_brace, E == unbalanced("{")-2-"S\tcontains\t{egg,salt") :-
    text_error_("O\tbowl\nS\tcontains\t{egg,salt\nM\tmix\nO\tbowl\n//\n", E).

test(unbalanced_close_brace, R == unbalanced("}")) :-
    text_error_("O\tbowl\nS\tcontains\tegg,salt}\nM\tmix\nO\tbowl\n//\n", R-2-_).

test(unbalanced_open_bracket, R == unbalanced("[")) :-
    text_error_("O\tbowl\nS\tin\t[cup\nM\tmix\nO\tbowl\n//\n", R-2-_).

test(unbalanced_close_bracket, R == unbalanced("]")) :-
    text_error_("O\tbowl\nS\tin\t[cup]]\nM\tmix\nO\tbowl\n//\n", R-2-_).

test(nested_brackets, R == unbalanced("[")) :-
    text_error_("O\tbowl\nS\tin\t{a,[b}\nM\tmix\nO\tbowl\n//\n", R-2-_).

test(unbalanced_angle, R == unbalanced("<")) :-
    text_error_("O\tbowl\nM\tmix\t<0:01,0:02\nO\tbowl\n//\n", R-2-_).

test(bad_angle_time, R == bad_angle_time("<0:01>")) :-
    text_error_("O\tbowl\nM\tmix\t<0:01>\nO\tbowl\n//\n", R-2-_).

test(rate_not_a_number, all(R == [bad_rate("abc"), bad_rate("nan"), bad_rate("inf"),
                                   bad_rate("0,5"), missing_rate])) :-
    member(T, ["abc", "nan", "inf", "0,5", ""]),   % an empty last field is no field
    format(string(Text), "O1\tbowl\t0\nM1\tmix\t0:01\t0:02\trobot\t~w\nO1\tbowl\t0\n//\n", [T]),
    text_error_(Text, R-2-_).

test(rate_not_plain_decimal, all(R == [bad_rate("1e-1"), bad_rate("0b1"), bad_rate("1r2"),
                                        bad_rate("0'a"), bad_rate("1."), bad_rate("\u0661"),
                                        bad_rate("\uFF11"), bad_rate("0x1"), bad_rate("+1")])) :-
    member(T, ["1e-1", "0b1", "1r2", "0'a", "1.", "\u0661", "\uFF11", "0x1", "+1"]),
    format(string(Text), "O1\tbowl\t0\nM1\tmix\t0:01\t0:02\trobot\t~w\nO1\tbowl\t0\n//\n", [T]),
    text_error_(Text, R-2-_).

test(rate_out_of_range, all(R == [rate_out_of_range("1.5"), rate_out_of_range("-0.1"), rate_out_of_range("2")])) :-
    member(T, ["1.5", "-0.1", "2"]),
    format(string(Text), "O1\tbowl\t0\nM1\tmix\t0:01\t0:02\trobot\t~w\nO1\tbowl\t0\n//\n", [T]),
    text_error_(Text, R-2-_).

test(id_not_a_number, all(E == [bad_id("O", "1x")-1, bad_id("S", "q")-2, bad_id("M", "1.5")-3])) :-
    member(Text-Line, [ "O1x\tbowl\t0\nM1\tmix\t0:01\t0:02\nO1\tbowl\t0\n//\n"-1,
                        "O1\tbowl\t0\nSq\tempty\nM1\tmix\t0:01\t0:02\nO1\tbowl\t0\n//\n"-2,
                        "O1\tbowl\t0\nS1\tempty\nM1.5\tmix\t0:01\t0:02\nO1\tbowl\t0\n//\n"-3 ]),
    text_error_(Text, R-Line-_),
    E = R-Line.

test(non_text_bytes, all(E == [control_character(0)-1, non_text-1, non_text-1,
                               control_character(27)-2, control_character(127)-1])) :-
    member(Bytes, [ [0'O, 9, 0'b, 0, 0'w, 10],               % NUL
                    [0'O, 9, 0'c, 0xE8, 0'm, 0'e, 10],        % Latin-1, not UTF-8
                    [0'O, 9, 0'b, 0xC0, 0xAF, 10],            % overlong UTF-8
                    [0'O, 9, 0'a, 10, 0'S, 9, 0'b, 0x1B, 0'x, 10],  % ESC
                    [0'O, 9, 0'b, 0x7F, 10] ]),               % DEL
    bytes_error_(Bytes, E).

test(non_text_names_the_line, Text == "O\tbwl") :-
    bytes_file([0'O, 9, 0'b, 0, 0'w, 0'l, 10], F),
    catch(read_foon(F, _), error(syntax_error(foon(control_character(0))), foon_source(_, 1, Text)),
          true).

test(bidi_controls_rejected, all(R == [control_character(0x202E), control_character(0x2066),
                                       control_character(0x200F)])) :-
    member(C, [0x202E, 0x2066, 0x200F]),
    format(string(Text), "O\tab~cc\nM\tm\nO\tb\n//\n", [C]),
    text_error_(Text, R-1-_).

test(latin1_shown_without_bad_bytes, Text == "O\tcrme") :-
    bytes_file([0'O, 9, 0'c, 0'r, 0xE8, 0'm, 0'e, 10], F),
    catch(read_foon(F, _), error(syntax_error(foon(non_text)), foon_source(_, 1, Text)), true).

test(unknown_line, all(E == [unknown_line-2-"hello world", unknown_line-1-"\tO\tbowl",
                             unknown_line-2-"/", unknown_line-1-"o\tbowl"])) :-
    member(Text, [ "O1\tbowl\t0\nhello world\n", "\tO\tbowl\n", "O\tbowl\n/\n", "o\tbowl\n" ]),
    text_error_(Text, E).

test(leading_space, E == leading_space-2-"  S1\tempty") :-
    text_error_("O1\tbowl\t0\n  S1\tempty\n", E).

test(spaces_instead_of_tabs, R == not_tab_separated("O")) :-
    text_error_("O1 bowl 0\nM1\tmix\nO1\tbowl\n//\n", R-1-_).

test(missing_label, all(R == [missing_label("O"), missing_label("S"), missing_label("M")])) :-
    member(Text, ["O1\t\t0\n", "O\ta\nS\n", "O\ta\nM\t*\n"]),
    text_error_(Text, R-_-_).

test(bracket_in_label, R == bracket_in_label("O", "[")) :-
    text_error_("O1\tbo[wl\t0\nM1\tmix\nO1\tbowl\n//\n", R-1-_).

test(bad_object_fields, all(R == [bad_flag("x"), bad_object_field("x"), bad_object_field("7")])) :-
    member(Text, ["O1\tbowl\tx\n", "O1\tbowl\t0\tx\n", "O1\tbowl\t0\t3\t7\n"]),
    text_error_(Text, R-1-_).

test(bad_state_fields, all(R == [two_ingredient_lists, two_related_objects, bad_state_field("cup")])) :-
    member(Field, ["{a}\t{b}", "[a]\t[b]", "cup"]),
    format(string(Text), "O\tbowl\nS\tin\t~w\n", [Field]),
    text_error_(Text, R-2-_).

test(bad_motion_fields, all(R == [missing_end_time("0:01"), missing_performer, missing_rate,
                                  too_many_fields("M")])) :-
    member(Fields, ["0:01", "1\t2\t\t0.5", "1\t2\trobot", "1\t2\trobot\t0.5\tx"]),
    format(string(Text), "O\tbowl\nM\tmix\t~w\nO\tbowl\n//\n", [Fields]),
    text_error_(Text, R-2-_).

test(missing_file, error(existence_error(source_sink, _))) :-
    read_foon('/nonexistent/foonlogic/none.txt', _).

test(file_name_in_error, Name == File) :-
    text_file("O\ta\nbad line\n", File),
    catch(read_foon(File, _), error(syntax_error(foon(_)), foon_source(Name, _, _)), true).

:- end_tests(read_foon_errors).

:- begin_tests(foon_fold).

count_(unit(_, _, _, _), n(U0, S), n(U, S)) :- U is U0 + 1.
count_(source(_), n(U, S0), n(U, S)) :- S is S0 + 1.

test(items_in_order, Items == [source('https://example.org/videos/tea.mp4'),
                               source('https://example.org/videos/tea-2.mp4'),
                               stir, rinse, pour]) :-
    fixture('extras.txt', P),
    foon_fold(P, [I, L0, L]>>( I = unit(M, _, _, _) -> L0 = [M|L] ; L0 = [I|L] ), Items, []).

test(counts, N == n(3, 1)) :-
    fixture('orange_juice.txt', P),
    foon_fold(P, count_, n(0, 0), N).

test(same_units_as_read_foon, Us1 == Us2) :-
    fixture('levels_a.txt', P),
    read_foon(P, foon(Us1, _)),
    foon_fold(P, [I, L0, L]>>( I = unit(_, _, _, _) -> L0 = [I|L] ; L0 = L ), Us2, []).

test(units_before_the_error_are_seen,
     [Seen, Reason] == [[a], unbalanced("[")]) :-
    text_file("O\tx\nM\ta\nO\ty\n//\nO\tx\nS\tin\t[b\nM\tb\n//\n", F),
    nb_setval(fold_seen, []),
    catch(foon_fold(F, [I, A, A]>>( I = unit(M, _, _, _)
                                   -> nb_getval(fold_seen, S0), append(S0, [M], S1),
                                      nb_setval(fold_seen, S1)
                                   ;  true ), 0, _),
          error(syntax_error(foon(Reason)), _), true),
    nb_getval(fold_seen, Seen).

test(unknown_option, error(domain_error(foon_fold_option, warnings(_)))) :-
    fixture('orange_juice.txt', P),
    foon_fold(P, [_, A, A]>>true, 0, _, [warnings(_)]).

:- end_tests(foon_fold).

:- begin_tests(read_foon_options).

test(warnings_and_strict, Ws == []) :-
    fixture('orange_juice.txt', P),
    read_foon(P, _, [strict(true), warnings(Ws)]).

test(unknown_option, error(domain_error(read_foon_option, strict_mode(true)))) :-
    fixture('orange_juice.txt', P),
    read_foon(P, _, [strict_mode(true)]).

test(stream_unknown_option, error(domain_error(read_foon_stream_option, lines(1)))) :-
    fixture('orange_juice.txt', P),
    setup_call_cleanup(open(P, read, In, [encoding(octet)]),
                       read_foon_stream(In, P, _, [lines(1)]),
                       close(In)).

test(bad_value, error(type_error(boolean, yes))) :-
    fixture('orange_juice.txt', P),
    read_foon(P, _, [strict(yes)]).

:- end_tests(read_foon_options).

:- begin_tests(foon_reason_message).

test(every_reason_in_words) :-
    forall(member(R, [ state_before_object, motion_before_inputs, two_motions(m(chop, [])),
                       no_motion, no_outputs, no_inputs, non_text, leading_space, unknown_line,
                       not_tab_separated("O"), bad_id("O", "x"), missing_label("S"),
                       bracket_in_label("O", "["), bad_flag("x"), bad_object_field("x"),
                       two_ingredient_lists, two_related_objects, unbalanced("{"),
                       bad_state_field("x"), missing_end_time("1"), bad_angle_time("<1>"),
                       missing_performer, missing_rate, too_many_fields("M"), bad_rate("x"),
                       rate_out_of_range("2") ]),
           ( foon_reason_message(R, M),
             string(M),
             sub_string(M, _, _, _, " ") )).

test(names_what_was_given, true(sub_string(M, _, _, _, "1.5"))) :-
    foon_reason_message(rate_out_of_range("1.5"), M).

test(unknown_reason_printed, M == "something_else") :-
    foon_reason_message(something_else, M).

:- end_tests(foon_reason_message).

:- begin_tests(read_foon_provenance_comments).

test(origins_of_next_unit, [O1, X2] == [['/d/a.txt'-4, '/d/b	c.txt'-9], none]) :-
    parse_text("# foonlogic-from:\t4\t/d/a.txt\n# foonlogic-from:\t9\t/d/b\tc.txt\n\c
                O\tx\nM\tm\nO\ty\n//\nO\tx\nM\tn\nO\ty\n//\n",
               foon([unit(_, _, _, X1), unit(_, _, _, Xs2)], [])),
    memberchk(origins(O1), X1),
    ( memberchk(origins(_), Xs2) -> X2 = some ; X2 = none ).

test(file_and_url_items, Items == [origin_file('/d/a.txt', 12), origin_url('/d/a.txt', 'http://v.example'),
                                   source('http://v.example')]) :-
    text_file("# foonlogic-file:\t12\t/d/a.txt\n# foonlogic-url:\thttp://v.example\t/d/a.txt\n\c
               # Source:\thttp://v.example\n//\n", F),
    foon_fold(F, [I, [I|L], L]>>true, Items, []).

test(malformed_is_a_comment, [Items, Os] == [[unit], none]) :-
    text_file("# foonlogic-from:\tfour\t/d/a.txt\n# foonlogic-file:\t12\n\c
               O\tx\nM\tm\nO\ty\n//\n", F),
    foon_fold(F, [I, [K|L], L]>>functor(I, K, _), Items, []),
    read_foon(F, foon([unit(_, _, _, X)], _)),
    ( memberchk(origins(Os0), X) -> Os = Os0 ; Os = none ).

test(inside_a_unit_is_a_comment, Os == none) :-
    parse_text("O\tx\n# foonlogic-from:\t4\t/d/a.txt\nM\tm\nO\ty\n//\n", foon([unit(_, _, _, X)], _)),
    ( memberchk(origins(Os0), X) -> Os = Os0 ; Os = none ).

test(state_after_origins_is_an_error, error(syntax_error(foon(state_before_object)), _)) :-
    parse_text("# foonlogic-from:\t4\t/d/a.txt\nS\twhole\n", _).

:- end_tests(read_foon_provenance_comments).

:- begin_tests(read_foon_quirks).

% the variants of real FOON data (issue 10): every one is read

test(unit_without_outputs_skipped, [Ms, Ws] == [[a, c], [warning(5, skipped(no_outputs, 5, 7))]]) :-
    text_warnings_("O\tx\nM\ta\nO\ty\n//\nO\ttongs\nM\tpick-and-place\n//\nO\tx\nM\tc\nO\tz\n//\n",
                   Us, Ws),
    findall(M, member(unit(M, _, _, _), Us), Ms).

test(unit_without_motion_skipped, [Ms, Ws] == [[a, c], [warning(5, skipped(no_motion, 5, 8))]]) :-
    text_warnings_("O\tx\nM\ta\nO\ty\n//\nO\tegg\nO\tegg\nS\tcracked\n//\nO\tx\nM\tc\nO\tz\n//\n",
                   Us, Ws),
    findall(M, member(unit(M, _, _, _), Us), Ms).

test(related_object_in_state_field, Ss == [under('cooking pan'), on(plate)]) :-
    parse_text("O\tegg\nS\tunder [cooking pan]\nS\ton  [plate] \nM\tm\nO\tegg\n//\n",
               foon([unit(_, [obj(egg, Ss, _, _)], _, _)], _)).

test(ingredients_in_state_field, [Ss, Is] == [[contains], [egg, milk]]) :-
    parse_text("O\tbowl\nS\tcontains {egg,milk}\nM\tm\nO\tbowl\n//\n",
               foon([unit(_, [obj(bowl, Ss, Is, _)], _, _)], _)).

test(bad_inline_state, all(R == [bracket_in_label("S", "]"), bad_state_field("x"),
                                 missing_label("S")])) :-
    member(F, ["under] x", "under [a] x", "[a]"]),
    format(string(Text), "O\tegg\nS\t~w\nM\tm\nO\tegg\n//\n", [F]),
    text_error_(Text, R-2-_).

test(empty_third_state_field, Ss == [off]) :-
    parse_text("O\tstove\nS\toff\t\nM\tturn on\nO\tstove\nS\ton\n//\n",
               foon([unit(_, [obj(stove, Ss, _, _)], _, _)], _)).

test(angle_times, Xs == [[time('Assumed', 'Assumed')], [time('0:34', '0:36')],
                         [time('0:26', '0:39'),
                          intervals(['0:26'-'0:31', '0:33'-'0:35', '0:37'-'0:39'])],
                         [time('1:10', '1:11')]]) :-
    findall(X, ( member(T, ["<Assumed>", "<0:34-0:36>", "<0:26-0:31,0:33-0:35,0:37-0:39>",
                            "<1:10,1:11>"]),
                 format(string(Text), "O\tx\nM\tm\t~w\nO\ty\n//\n", [T]),
                 parse_text(Text, foon([unit(_, _, _, [line(_)|X])], _)) ), Xs).

test(bad_angle_times, all(R == [bad_angle_time("<<a,b>>"), bad_angle_time("<a-b-c>"),
                                bad_angle_time("<a,b,c>"), bad_angle_time("<0:01>"),
                                bad_angle_time("<a-,b-c>")])) :-
    member(T, ["<<a,b>>", "<a-b-c>", "<a,b,c>", "<0:01>", "<a-,b-c>"]),
    format(string(Text), "O\tx\nM\tm\t~w\nO\ty\n//\n", [T]),
    text_error_(Text, R-2-_).

test(bare_cr_line_ends, [N, Lines] == [2, [1, 5]]) :-
    bytes_file(`O\ta\rM\tm\rO\tb\r//\rO\tb\rM\tn\rO\tc\r//\r`, F),
    read_foon(F, foon(Us, _), [warnings([])]),
    length(Us, N),
    findall(L, member(unit(_, _, _, [line(L)|_]), Us), Lines).

test(mixed_crlf_and_cr, N == 2) :-
    bytes_file(`O\ta\r\nM\tm\rO\tb\n//\r\nO\tb\nM\tn\nO\tc\n//\n`, F),
    read_foon(F, foon(Us, _), [warnings([])]),
    length(Us, N).

test(no_final_newline_warned, Ws == [warning(4, no_final_newline)]) :-
    bytes_file(`O\ta\nM\tm\nO\tb\n//`, F),
    read_foon(F, _, [warnings(Ws)]).

test(no_final_end_warned, [N, Ws] == [1, [warning(3, no_final_end(1))]]) :-
    text_warnings_("O\ta\nM\tm\nO\tb\n", Us, Ws),
    length(Us, N).

test(cut_off_file_strict, E == no_final_newline-4-"O\tbre") :-
    bytes_file(`O\ta\nM\tm\nO\tb\nO\tbre`, F),
    catch(( read_foon(F, _, [strict(true)]), E = none ),
          error(syntax_error(foon(R)), foon_source(_, L, T)), E = R-L-T).

test(warnings_printed_without_option, Ws == [F-5-skipped(no_outputs, 5, 7)]) :-
    text_file("O\ta\nM\tm\nO\tb\n//\nO\tx\nM\tm\n//\n", F),
    quietly(read_foon(F, foon([_], _)), Ws).

test(nul_is_one_line, E == control_character(0)-1) :-
    bytes_error_([0'O, 9, 0'a, 0, 0'b, 10, 0'M, 9, 0'm, 10], E).

:- end_tests(read_foon_quirks).

:- begin_tests(read_foon_limits).

test(label_too_long, R == label_too_long(1001, 1000)) :-
    length(Cs, 1001), maplist(=(0'a), Cs), string_codes(L, Cs),
    format(string(Text), "O\t~s\nM\tm\nO\tb\n//\n", [L]),
    text_error_(Text, R-1-_).

test(too_many_states, R == too_many_states(x, 1000)) :-
    findall(S, ( between(1, 1001, I), format(string(S), "S\ts~w\n", [I]) ), Ss),
    atomics_to_string(["O\tx\n"|Ss], Head),
    string_concat(Head, "M\tm\nO\ty\n//\n", Text),
    text_error_(Text, R-1002-_).

test(number_too_long, all(R == [number_too_long("1234567890123456789"),
                                 number_too_long("1234567890123456789")])) :-
    member(Text, ["O1234567890123456789\tx\t0\n", "O1\tx\t0\t1234567890123456789\n"]),
    text_error_(Text, R-1-_).

test(long_provenance_number_is_a_comment, Os == none) :-
    parse_text("# foonlogic-from:\t1234567890123456789\t/d/a.txt\nO\tx\nM\tm\nO\ty\n//\n",
               foon([unit(_, _, _, X)], _)),
    ( memberchk(origins(Os0), X) -> Os = Os0 ; Os = none ).

test(error_quotes_at_most_200_characters, true(L =< 240)) :-
    length(Cs, 5000), maplist(=(0'a), Cs), string_codes(Junk, Cs),
    format(string(Text), "O\tx\t~s\n", [Junk]),
    text_error_(Text, R-1-Shown),
    R = bad_flag(F), string_length(F, FL), FL =< 120,
    string_length(Shown, L).

:- end_tests(read_foon_limits).

:- begin_tests(read_foon_fields).

test(plain_field_as_is, T == "/d/a b.txt") :-
    foon_field_text('/d/a b.txt', T).

test(quoted_fields_read_back, all(V-ok == ['/d/a\nb.txt'-ok, 'a\tb'-ok, ' lead'-ok, 'trail '-ok,
                                           '"q'-ok, 'x\u202Ey'-ok])) :-
    member(V, ['/d/a\nb.txt', 'a\tb', ' lead', 'trail ', '"q', 'x\u202Ey']),
    foon_field_text(V, T),
    sub_string(T, 0, 1, _, "\""),
    \+ sub_string(T, _, _, _, "\n"),
    \+ sub_string(T, _, _, _, "\t"),
    foon_reader_fields:comment_field_value(T, V2),
    ( V2 == V -> true ; throw(mismatch(V, V2)) ).

test(plain_decimal, Ts == ["0.85", "1.0", "0.00001", "0.000123", "0.0"]) :-
    maplist(plain_decimal, [0.85, 1.0, 1.0e-5, 1.23e-4, 0.0], Ts).

:- end_tests(read_foon_fields).

:- begin_tests(read_foon_json).

json_units_(Text, Units, Ws) :-
    tmp_file_stream(F, Out, [encoding(utf8), extension(json)]),
    write(Out, Text), close(Out),
    read_foon(F, foon(Units, _), [warnings(Ws)]).

json_error_(Text, R-L) :-
    tmp_file_stream(F, Out, [encoding(utf8), extension(json)]),
    write(Out, Text), close(Out),
    catch(( read_foon(F, _, []), R = none, L = 0 ),
          error(syntax_error(foon(json(R))), foon_source(_, L, _)), true).

test(course_form, U == unit(crack,
                            [ obj(bowl, [empty], [], []),
                              obj(egg, [whole, in(bowl)], [], []) ],
                            [ obj(bowl, [contains], [egg], []),
                              obj(egg, [cracked, on(plate), in(bowl)], [], []) ],
                            [line(1)])) :-
    json_units_("[{\"input_nodes\": [{\"label\": \"bowl\", \"states\": [\"empty\"], \"ingredients\": [], \"container\": null},
                  {\"label\": \"egg\", \"states\": [\"whole\", \"in\"], \"container\": \"bowl\"}],
  \"motion_node\": \"crack\",
  \"output_nodes\": [{\"label\": \"bowl\", \"ingredients\": [\"egg\"]},
                   {\"label\": \"egg\", \"states\": [\"cracked\", \"on [plate]\"], \"container\": \"bowl\"}]}]",
                [U], []).

test(lines_and_skips, [Lines, Ws] == [[2, 5], [warning(3, json(skipped(no_outputs, 2))),
                                              warning(4, json(skipped(no_motion, 3)))]]) :-
    json_units_("[\n{\"input_nodes\": [{\"label\": \"a\"}], \"motion_node\": \"m\", \"output_nodes\": [{\"label\": \"b\"}]},
{\"input_nodes\": [{\"label\": \"a\"}], \"motion_node\": \"m\", \"output_nodes\": []},
{\"input_nodes\": [{\"label\": \"a\"}], \"output_nodes\": [{\"label\": \"b\"}]},
{\"input_nodes\": [{\"label\": \"a\"}], \"motion_node\": \"n*\", \"output_nodes\": [{\"label\": \"c\"}]}\n]\n",
                Us, Ws),
    findall(L, member(unit(_, _, _, [line(L)|_]), Us), Lines).

test(errors, all(K-L == [schema(item(1, input_nodes, 1))-1,
                         schema(field(item(1, input_nodes, 1), states))-1,
                         control(field(item(1, input_nodes, 1), label), 0x202E)-1,
                         bad_char(field(item(1, input_nodes, 1), ingredients), "a,b", ",")-1,
                         not_unit_list-1, empty-1, after_list-1, no_inputs(1)-1,
                         syntax-2])) :-
    member(T, [ "[{\"input_nodes\": [5]}]",
                "[{\"input_nodes\": [{\"label\": \"a\", \"states\": \"x\"}]}]",
                "[{\"input_nodes\": [{\"label\": \"a\\u202eb\"}]}]",
                "[{\"input_nodes\": [{\"label\": \"a\", \"ingredients\": [\"a,b\"]}]}]",
                "{\"units\": []}", "", "[] x",
                "[{\"motion_node\": \"m\", \"output_nodes\": [{\"label\": \"b\"}]}]",
                "[{\"input_nodes\":\n [{\"label\": }]}]" ]),
    json_error_(T, R-L),
    (   R = schema(W, _, _) -> K = schema(W)
    ;   R = syntax(_) -> K = syntax
    ;   K = R
    ).

test(detected_by_content, Ms == [m]) :-
    text_file(" [{\"input_nodes\": [{\"label\": \"a\"}], \"motion_node\": \"m\", \"output_nodes\": [{\"label\": \"b\"}]}]",
              F),
    foon_file_format(F, json),
    read_foon(F, foon(Us, _)),
    findall(M, member(unit(M, _, _, _), Us), Ms).

test(long_label_in_json_error_clipped, true(L =< 200)) :-
    length(Cs, 900), maplist(=(0'a), Cs), string_codes(Long, Cs),
    format(string(T), "[{\"input_nodes\": [{\"label\": \"~s]\"}]}]", [Long]),
    json_error_(T, R-1),
    foon_reason_message(json(R), M),
    string_length(M, L).

:- end_tests(read_foon_json).
