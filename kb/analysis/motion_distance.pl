:- module(foon_motion_distance,
          [ motion_weight/4,            % ?Scheme, ?Version, ?Position, ?Weight
            motion_distance/4,          % +Metric, +Code1, +Code2, -Distance
            motion_distance_matrix/3,   % +Metric, +Codes, -Rows
            nearest_motions/4,          % +Version, +Query, +Metric, -Ranked
            nearest_motions/5,          % +Version, +Query, +Metric, +Options, -Ranked
            motion_metric/1,            % ?Metric
            unit_motion_distance/4      % +Metric, +Unit1, +Unit2, -Distance
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(option), [option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2]).
:- use_module(taxonomy, [taxon_code/3, taxon_label/2, code_field/4, partial_code_version/2,
                         unit_motion_code/3]).

/** <module> Distances between motion codes

How differently two manipulations work, measured on their motion codes
(taxonomy.pl, chapter 4): the Hamming distance and the weighted distance
of section 4.4.3.1, and the nearest motions of a table to a code or a
motion.

Distances compare codes of one version bit by bit; a `?` in either code
(an attribute not known, as in a code estimated from a trajectory)
takes no part.  The weighted distance adds, for every differing bit, the
weight its scheme gives the bit's attribute class:

    class            v2 bits            v1 bits  contact  trajectory  combined
    interaction      1                  1        5 (α)    1           5
    contact sub      2-7                2-4, 7   2 (β)    1           2
    recurrence       8, 13              -        1        2           2
    trajectory type  9-12, 14-17        5-6      1        5           5
    descriptor       18                 8        1        1           2

`combined` is section 4.4.3.1 read literally (α = 5 for interaction and
trajectory type, β = 2 for contact sub-attributes, recurrence and the
descriptor); `contact` and `trajectory` are the two emphases of Figs.
4.7a and 4.7b.  With positive weights each is a metric.
*/

%!  motion_weight(?Scheme, ?Version, ?Position, ?Weight) is nondet.
%
%   Under Scheme (`hamming`, `contact`, `trajectory` or `combined`) a
%   differing bit at Position (from 1) of a Version code adds Weight to
%   the distance; see the module documentation for the table.

motion_weight(Scheme, V, Pos, W) :-
    scheme_(Scheme),
    code_field(V, F, S, Width),
    field_class_(F, Class),
    E is S + Width - 1,
    between(S, E, Pos),
    class_weight_(Scheme, Class, W).

scheme_(hamming).
scheme_(contact).
scheme_(trajectory).
scheme_(combined).

field_class_(interaction, interaction).
field_class_(engagement, contact_sub).
field_class_(duration, contact_sub).
field_class_(active_structure, contact_sub).
field_class_(passive_structure, contact_sub).
field_class_(active_recurrence, recurrence).
field_class_(passive_recurrence, recurrence).
field_class_(active_prismatic, trajectory).
field_class_(active_revolute, trajectory).
field_class_(passive_prismatic, trajectory).
field_class_(passive_revolute, trajectory).
field_class_(prismatic, trajectory).
field_class_(revolute, trajectory).
field_class_(descriptor, descriptor).
field_class_(manual, descriptor).

% class_weight_(Scheme, Class, Weight): α = 5, β = 2 (section 4.4.3.1)
class_weight_(hamming, _, 1).
class_weight_(contact, interaction, 5) :- !.
class_weight_(contact, contact_sub, 2) :- !.
class_weight_(contact, _, 1).
class_weight_(trajectory, trajectory, 5) :- !.
class_weight_(trajectory, recurrence, 2) :- !.
class_weight_(trajectory, _, 1).
class_weight_(combined, interaction, 5) :- !.
class_weight_(combined, trajectory, 5) :- !.
class_weight_(combined, _, 2).

%!  motion_distance(+Metric, +Code1, +Code2, -Distance:integer) is det.
%
%   Distance is the sum of the Metric weights (motion_weight/4) of the
%   positions where Code1 and Code2 differ; `hamming` counts them.
%   Positions holding `?` in either code are skipped.
%
%   @error domain_error(motion_metric, Metric) for an unknown metric.
%   @error domain_error(motion_code, Code) for a code of bad length or
%          characters.
%   @error domain_error(same_version_codes, Code1-Code2) if the codes'
%          versions differ.

motion_distance(Metric, C1, C2, D) :-
    metric_(Metric),
    partial_code_version(C1, V1),
    partial_code_version(C2, V2),
    (   V1 == V2
    ->  true
    ;   format(string(Msg), "cannot compare a version ~w code with a version ~w code", [V1, V2]),
        throw(error(domain_error(same_version_codes, C1-C2), context(_, Msg)))
    ),
    atom_codes(C1, Cs1),
    atom_codes(C2, Cs2),
    distance_(Cs1, Cs2, 1, Metric, V1, 0, D).

distance_([], [], _, _, _, D, D).
distance_([A|As], [B|Bs], P, M, V, D0, D) :-
    (   A \== B, A \== 0'?, B \== 0'?
    ->  once(motion_weight(M, V, P, W)),
        D1 is D0 + W
    ;   D1 = D0
    ),
    P1 is P + 1,
    distance_(As, Bs, P1, M, V, D1, D).

%!  motion_metric(?Metric) is nondet.
%
%   Metric is a distance of motion_distance/4: `hamming`, `contact`,
%   `trajectory` or `combined`, in that order.

motion_metric(M) :- scheme_(M).

metric_(Metric) :-
    must_be(atom, Metric),
    (   scheme_(Metric)
    ->  true
    ;   findall(M, scheme_(M), Ms),
        atomic_list_concat(Ms, ', ', Names),
        format(string(Msg), "unknown metric '~w'; use one of ~w", [Metric, Names]),
        throw(error(domain_error(motion_metric, Metric), context(_, Msg)))
    ).

%!  motion_distance_matrix(+Metric, +Codes:list(atom), -Rows:list(list(integer))) is det.
%
%   Rows is the matrix of motion_distance/4 between every two of Codes
%   (one version, possibly partial): row I, column J is the distance of
%   the I-th and the J-th code.
%
%   @error As motion_distance/4; also when the codes are of two versions.

motion_distance_matrix(Metric, Codes, Rows) :-
    must_be(list, Codes),
    metric_(Metric),
    maplist(partial_code_version, Codes, _),
    maplist(distance_row_(Metric, Codes), Codes, Rows).

distance_row_(Metric, Codes, C1, Row) :-
    maplist(motion_distance(Metric, C1), Codes, Row).

%!  nearest_motions(+Version, +Query, +Metric, -Ranked:list) is det.
%!  nearest_motions(+Version, +Query, +Metric, +Options, -Ranked:list) is det.
%
%   Ranked lists `Distance-Label` for every motion of Version's table,
%   nearest first (ties in table order).  Query is a code (possibly
%   partial, with `?`) or a motion label of the table; for a label, the
%   label itself is left out unless Options hold `include_self(true)`.
%
%   @error existence_error(foon_motion, Query) if Query is neither a
%          code of Version's length nor a label of Version's table.

nearest_motions(V, Query, Metric, Ranked) :-
    nearest_motions(V, Query, Metric, [], Ranked).

nearest_motions(V, Query, Metric, Options, Ranked) :-
    option(include_self(InclSelf), Options, false),
    must_be(boolean, InclSelf),
    must_be(atom, V),
    (   code_field(V, interaction, _, _) -> true ; domain_error(motion_version, V) ),
    must_be(atom, Query),
    metric_(Metric),
    (   taxon_code(V, Code, Query)
    ->  ( InclSelf == true -> Self = [] ; Self = Query )
    ;   catch(partial_code_version(Query, V), error(domain_error(_, _), _), fail)
    ->  Code = Query,
        Self = []
    ;   existence_error(foon_motion, Query)
    ),
    findall(D-L, ( taxon_label(V, L),
                   L \== Self,
                   taxon_code(V, C, L),
                   motion_distance(Metric, Code, C, D) ),
            Pairs),
    keysort(Pairs, Ranked).             % stable: ties stay in table order

%!  unit_motion_distance(+Metric, +Unit1, +Unit2, -Distance) is semidet.
%
%   Distance is the Metric distance of the version 2 codes of the two
%   units' motions: how differently, mechanically, they manipulate.
%   Fails if either motion has no code.

unit_motion_distance(Metric, U1, U2, D) :-
    unit_motion_code(U1, v2, C1),
    unit_motion_code(U2, v2, C2),
    motion_distance(Metric, C1, C2, D).
