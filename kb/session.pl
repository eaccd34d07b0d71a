/*  Start-up file of `foonlogic prolog`: loads the knowledge base and the
    FOON files named (as a JSON list of paths) in the environment variable
    FOONLOGIC_LOAD into the default store (strictly if FOONLOGIC_STRICT is
    `true`), then leaves the user at the
    toplevel (or runs the -g goals given on the command line).
*/

:- use_module(foon).
:- use_module(library(http/json), [atom_json_term/3]).

:- initialization(foon_session_load).

foon_session_load :-
    (   getenv('FOONLOGIC_LOAD', Json),
        Json \== ''
    ->  atom_json_term(Json, Paths, [value_string_as(atom)]),
        (   getenv('FOONLOGIC_STRICT', true) -> Options = [strict(true)] ; Options = [] ),
        catch(( forall(member(P, Paths), load_foon(P, Options)),
                foon_stats(3, S),
                format(user_error, "% foonlogic: ~w units loaded (level 3)~n", [S.units])
              ),
              E,
              ( print_message(error, E),
                halt(1)
              ))
    ;   true
    ).
