:- module(foon_team_api, []).
:- use_module(library(apply), [maplist/3]).
:- use_module(weights, [unit_duration/3]).

/** <module> py_api endpoints for performers: step durations and teams

The endpoints of foonlogic.schedule and foonlogic.team, added to the
table of py_api.pl (py_api:endpoint/3 is multifile).

  - `unit_durations` {units: [U], profile: P|null} -> [Seconds|null]:
    how long the performer of profile P takes for each unit
    (weights.pl's unit_duration/3; null profile: the FOON's times only),
    null where nothing says.
*/

:- multifile py_api:endpoint/3.

py_api:endpoint(unit_durations, Args, Durations) :-
    (   get_dict(profile, Args, P0), P0 \== null -> atom_string(P, P0) ; P = none ),
    maplist(duration_or_null_(P), Args.units, Durations).

duration_or_null_(P, U, D) :-
    (   unit_duration(P, U, D0) -> D = D0 ; D = null ).
