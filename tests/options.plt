/*  Tests of kb/core/options.pl: option lists checked against their
    predicate_options/3 declarations.
    Run: swipl -g run_tests -t halt tests/options.plt
*/
:- use_module('../kb/core/options').
:- use_module(library(plunit)).

:- predicate_options(opt_demo/2, 2, [size(integer), mode(oneof([a, b]))]).
:- predicate_options(opt_outer/1, 1, [pass_to(opt_demo/2, 2), verbose(boolean)]).
:- predicate_options(opt_none/1, 1, []).

opt_demo(_, Options) :- check_options(opt_demo/2, 2, Options).
opt_outer(Options) :- check_options(opt_outer/1, 1, Options).
opt_none(Options) :- check_options(opt_none/1, 1, Options).

:- begin_tests(check_options).

test(known) :-
    opt_demo(x, [size(3), mode(b)]).

test(empty) :-
    opt_demo(x, []).

test(name_value_form) :-
    opt_demo(x, [size = 3]).

test(unknown, error(domain_error(opt_demo_option, colour(red)))) :-
    opt_demo(x, [size(3), colour(red)]).

test(unknown_name_value_form, error(domain_error(opt_demo_option, colour = red))) :-
    opt_demo(x, [colour = red]).

test(unknown_arity, error(domain_error(opt_demo_option, size(1, 2)))) :-
    opt_demo(x, [size(1, 2)]).

test(atom_is_no_option, error(domain_error(opt_demo_option, size))) :-
    opt_demo(x, [size]).

test(message_names_the_options, Msg == "unknown option colour(red); opt_demo/2 takes mode, size") :-
    catch(opt_demo(x, [colour(red)]), error(_, context(opt_demo/2, Msg)), true).

test(no_options_declared, Msg == "unknown option size(1); opt_none/1 takes no options") :-
    catch(opt_none([size(1)]), error(domain_error(opt_none_option, size(1)), context(_, Msg)),
          true).

test(bad_type, error(type_error(integer, big))) :-
    opt_demo(x, [size(big)]).

test(bad_value, error(type_error(oneof([a, b]), c))) :-
    opt_demo(x, [mode(c)]).

test(not_a_list, error(type_error(list, size(3)))) :-
    opt_demo(x, size(3)).

test(unbound_element, error(instantiation_error)) :-
    opt_demo(x, [_]).

test(unbound_value_left_alone, [true(var(S)), true(\+ attvar(S))]) :-
    opt_demo(x, [size(S)]).

test(pass_to_followed) :-
    opt_outer([size(1), verbose(true)]).

test(pass_to_type_checked, error(type_error(integer, one))) :-
    opt_outer([size(one)]).

test(pass_to_unknown_names_the_outer, error(domain_error(opt_outer_option, depth(2)))) :-
    opt_outer([depth(2)]).

:- end_tests(check_options).
