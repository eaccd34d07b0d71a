:- module(foon_retrieval_options,
          [ check_options_/3            % :PI, +Arg, +Options
          ]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(predicate_options), [current_predicate_option/3]).

/** <module> Retrieval: unknown options are errors

The retrieval predicates declare the options they take with
predicate_options/3 (kb/retrieval/api.pl), the declarations that
SWI-Prolog's library(predicate_options) reads: current_predicate_option/3
lists them, and check_predicate_options/0 checks calls against them when
the program is loaded.  At run time, check_options_/3 makes an option that
no declaration names an error:

    ?- task_tree(node(tea, [], []), [], T, [timout(5)]).
    ERROR: Domain error: `retrieval_option' expected, found `timout(5)'

library(predicate_options) has a run-time check too,
check_predicate_option/3, but it is not used here: it raises
existence_error(option, Name) where an unknown value of a known domain
is a domain_error everywhere else in the knowledge base (STYLE.md), it
checks each value against the declared type, which would replace the
errors the predicates give for a bad value (domain_error(foon_level, 4),
domain_error(retrieval_method, best), ...), and it resolves the
declarations anew for every option, where a query checks its ten options
on every call.  check_options_/3 checks the option *names* only, against
the same declarations, and keeps every name it has found declared
(option_known_/4), so that a check is a few look-ups; the values are
checked by the predicates themselves, as before.  An option may be
written Name(Value) or Name = Value, as library(option) reads both.
Loaded through kb/retrieval/api.pl.
*/

:- meta_predicate check_options_(:, +, +).

:- dynamic option_known_/4.             % Module, Name/Arity, Arg, OptionName

%!  check_options_(:PI, +Arg, +Options:list) is det.
%
%   Every element of Options is an option that a predicate_options/3
%   declaration gives for argument Arg of the predicate PI (Name/Arity).
%
%   @error instantiation_error if Options or an element is unbound.
%   @error type_error(list, Options) if Options is not a list.
%   @error domain_error(retrieval_option, Option) for an option no
%          declaration names, in the context of PI.

check_options_(M:PI, Arg, Options) :-
    must_be(list, Options),
    check_list_(Options, M, PI, Arg).

check_list_([], _, _, _).
check_list_([O|Os], M, PI, Arg) :-
    check_option_(O, M, PI, Arg),
    check_list_(Os, M, PI, Arg).

check_option_(O, M, PI, Arg) :-
    (   var(O)
    ->  must_be(nonvar, O)
    ;   option_name_(O, Name)
    ->  (   option_known_(M, PI, Arg, Name)
        ->  true
        ;   functor(Template, Name, 1),
            current_predicate_option(M:PI, Arg, Template)
        ->  assertz(option_known_(M, PI, Arg, Name))
        ;   unknown_option_(O, M, PI)
        )
    ;   unknown_option_(O, M, PI)
    ).

option_name_(Name = _, Name) :- !,
    atom(Name).
option_name_(O, Name) :-
    compound(O),
    compound_name_arity(O, Name, 1).

unknown_option_(O, M, PI) :-
    throw(error(domain_error(retrieval_option, O), context(M:PI, _))).
