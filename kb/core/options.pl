:- module(foon_options,
          [ check_options/3,            % :PI, +Arg, +Options
            check_option_names/3        % :PI, +Arg, +Options
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(error), [must_be/2, instantiation_error/1]).
:- use_module(library(predicate_options), [current_predicate_option/3,
                                           check_predicate_option/3]).

/** <module> Checking option lists against their declarations

The predicates of the knowledge base that take an option list declare
the options they know with predicate_options/3 of
library(predicate_options), next to their `%!` header:

    :- predicate_options(load_foon/2, 2, [pass_to(load_foon_file/4, 4)]).
    :- predicate_options(load_foon_file/4, 4, [strict(boolean)]).

and check the list they are given with check_options/3 before they read
it with option/2,3 of library(option).  An option that is not declared
is an error, so that a misspelt option (`stict(true)`) is not silently
ignored; check_predicate_option/3 of the library would raise an
existence_error(option, Opt), while ISO and SWI-Prolog's own predicates
(open/4, write_term/3) raise domain_error(open_option, Opt): this module
raises the latter form, the domain named after the predicate.
*/

:- meta_predicate check_options(:, +, +), check_option_names(:, +, +).

:- dynamic name_known_/4.               % Module, PI, Arg, Name/Arity

%!  check_options(:PI, +Arg:integer, @Options:list) is det.
%
%   Every element of Options is an option that the predicate PI
%   (`Name/Arity`) declares for its argument Arg (predicate_options/3,
%   following `pass_to`), in the form `Name(Value)` or `Name = Value`,
%   with a value of the declared type.  Nothing of Options is bound.
%
%   @error type_error(list, Options) if Options is not a list.
%   @error instantiation_error if an element is unbound.
%   @error domain_error(Domain, Option) for an option PI does not
%          declare, Domain being the predicate's name followed by
%          `_option` (`load_foon_option`); the context names PI and the
%          options it takes.
%   @error type_error(Type, Value) for a value not of the declared type.

check_options(M:PI, Arg, Options) :-
    must_be(list, Options),
    maplist(check_option_(M:PI, Arg), Options).

check_option_(QPI, Arg, Option0) :-
    (   var(Option0)
    ->  instantiation_error(Option0)
    ;   true
    ),
    option_term_(Option0, Option),
    (   compound(Option),
        compound_name_arity(Option, Name, Arity),
        compound_name_arity(Generic, Name, Arity),
        current_predicate_option(QPI, Arg, Generic)
    ->  copy_term(Option, Copy),        % the type check may put attributes
        once(check_predicate_option(QPI, Arg, Copy))    % on unbound values
    ;   unknown_option_(QPI, Arg, Option0)
    ).

%!  check_option_names(:PI, +Arg:integer, +Options:list) is det.
%
%   As check_options/3, but checks the option *names* only, for the
%   predicates that check their values themselves with errors of their
%   own (the retrieval queries: domain_error(foon_level, 4),
%   domain_error(retrieval_method, best), ...), which a check against the
%   declared types would replace.  A query checks its ten options on every
%   call, so every name found declared is remembered (name_known_/4) and a
%   check is a few look-ups.

check_option_names(M:PI, Arg, Options) :-
    must_be(list, Options),
    check_names_(Options, M:PI, Arg).

check_names_([], _, _).
check_names_([O|Os], QPI, Arg) :-
    check_name_(QPI, Arg, O),
    check_names_(Os, QPI, Arg).

check_name_(M:PI, Arg, Option0) :-
    (   var(Option0)
    ->  instantiation_error(Option0)
    ;   true
    ),
    option_term_(Option0, Option),
    (   compound(Option),
        compound_name_arity(Option, Name, Arity),
        (   name_known_(M, PI, Arg, Name/Arity)
        ->  true
        ;   compound_name_arity(Generic, Name, Arity),
            current_predicate_option(M:PI, Arg, Generic)
        ->  assertz(name_known_(M, PI, Arg, Name/Arity))
        )
    ->  true
    ;   unknown_option_(M:PI, Arg, Option0)
    ).

option_term_(Name = Value, Option) :-
    atom(Name),
    !,
    Option =.. [Name, Value].
option_term_(Option, Option).

unknown_option_(M:PI, Arg, Option) :-
    PI = Name/_,
    atom_concat(Name, '_option', Domain),
    findall(N, ( current_predicate_option(M:PI, Arg, O),
                 functor(O, N, _) ), Known0),
    sort(Known0, Known),
    (   Known == []
    ->  format(string(Msg), "unknown option ~q; ~w takes no options", [Option, PI])
    ;   atomic_list_concat(Known, ', ', Names),
        format(string(Msg), "unknown option ~q; ~w takes ~w", [Option, PI, Names])
    ),
    throw(error(domain_error(Domain, Option), context(PI, Msg))).
