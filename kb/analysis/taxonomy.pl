:- module(foon_taxonomy,
          [ taxon_code/3,               % ?Version, ?Code, ?Label
            taxon_label/2,              % ?Version, ?Label
            code_labels/3,              % ?Version, ?Code, -Labels
            code_correction/5,          % ?Version, ?Labels, ?Printed, ?Corrected, ?Reason
            code_field/4,               % ?Version, ?Field, ?Start, ?Width
            field_value/4,              % ?Version, ?Field, ?Bits, ?Value
            contact_only_field/2,       % ?Version, ?Field
            code_version/2,             % +Code, -Version
            partial_code_version/2,     % +Code, -Version
            decode_motion_code/2,       % +Code, -Attributes
            encode_motion_code/3,       % +Version, +Attributes, -Code
            encode_motion_code/4,       % +Version, +Attributes, +Options, -Code
            motion_taxon/3,             % ?Motion, ?Version, ?Taxon
            motion_code/3,              % ?Motion, ?Version, ?Code
            unit_motion_code/3          % +Unit, +Version, -Code
          ]).
:- use_module(library(apply), [maplist/3]).
:- use_module(library(lists), [member/2, subtract/3, list_to_set/2]).
:- use_module(library(option), [option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, type_error/2,
                               existence_error/2]).
:- use_module(library(solution_sequences), [distinct/2]).
:- use_module('../core/schema', [unit/2]).

/** <module> The motion taxonomy: motion codes and their attributes

Chapter 4 of the dissertation describes a manipulation by its mechanics
and writes the description as a binary *motion code*.  This module holds
the codes of Table 4.1 (version 1, 8 bits) and Table 4.2 (version 2, 18
bits) as facts (kb/data/motion_codes.pl), decodes a code into its named
attributes and encodes attributes back; motion_distance.pl measures the
distances between codes (Hamming, and the weighted distance of section
4.4.3.1).  A code is an atom of `0`/`1` characters, most significant bit
first.  Version 2 lays its 18 bits out as (positions from 1):

    1       interaction        0 non-contact, 1 contact
    2       engagement         0 rigid, 1 soft (0 when non-contact)
    3       contact duration   0 discontinuous, 1 continuous (0 when non-contact)
    4-5     active structure   00 non-deforming, 10 temporary, 11 permanent
    6-7     passive structure  as bits 4-5
    8       active recurrence  0 acyclical, 1 cyclical
    9-10    active prismatic   DOF 0-3 in binary
    11-12   active revolute    DOF 0-3 in binary
    13-17   passive trajectory as bits 8-12
    18      active descriptor  0 hand only, 1 hand and tool

This is what the worked example of section 4.3.4 spells out (its
substrings '111', '00', '11', '00100', '00000', '1'); the example itself
prints 17 bits, one 0 short: code_correction/5 records it and the other
places where the seed's tables are not valid codes (docs/taxonomy.md).

Version 1 (section 4.2.2): interaction (1 bit), engagement (3 bits: 000
none, 011 rigid, 100 soft admitting, 110 soft deforming the manipulator,
111 soft deforming the manipulatee), prismatic (1), revolute (1),
contact duration (1), manual operation (1: 0 unimanual, 1 bimanual).

Distances between codes (Hamming and the weighted distance of section
4.4.3.1) are measured by motion_distance.pl.

FOON motion labels meet the taxonomy in motion_taxon/3: a label that is
a taxonomy label, else one of the foon_motion_taxon/2 facts, else the
qualified taxonomy labels of the same verb ('flip' gives 'flip (hand)',
'flip (turner)', 'flip (spatula)').  So units can be compared by their
mechanics (unit_motion_distance/4 of motion_distance.pl).
*/

:- include('../data/motion_codes.pl').

:- discontiguous code_field/4, field_value/4.

%!  taxon_code(?Version, ?Code, ?Label) is nondet.
%
%   Label is a motion of the taxonomy's Version (`v1` or `v2`) with
%   motion code Code.  Each label has one code per version.

%!  code_correction(?Version, ?Labels, ?Printed, ?Corrected, ?Reason) is nondet.
%
%   The seed prints Printed where the taxonomy uses Corrected, for the
%   motions Labels; Reason (a string) says why.

%!  taxon_label(?Version, ?Label) is nondet.
%
%   Label is a motion of Version's table, each once, in table order.

taxon_label(V, L) :- taxon_code(V, _, L).

%!  code_labels(?Version, ?Code, -Labels:list(atom)) is nondet.
%
%   Labels are the motions that share Code in Version's table, in table
%   order; one solution per distinct code.

code_labels(V, C, Labels) :-
    distinct(V-C, taxon_code(V, C, _)),
    findall(L, taxon_code(V, C, L), Labels).

%!  code_field(?Version, ?Field, ?Start, ?Width) is nondet.
%
%   Field of a Version code occupies Width bits from position Start
%   (counting from 1 at the most significant bit).  Fields are listed in
%   code order.

code_field(v1, interaction, 1, 1).
code_field(v1, engagement, 2, 3).
code_field(v1, prismatic, 5, 1).
code_field(v1, revolute, 6, 1).
code_field(v1, duration, 7, 1).
code_field(v1, manual, 8, 1).
code_field(v2, interaction, 1, 1).
code_field(v2, engagement, 2, 1).
code_field(v2, duration, 3, 1).
code_field(v2, active_structure, 4, 2).
code_field(v2, passive_structure, 6, 2).
code_field(v2, active_recurrence, 8, 1).
code_field(v2, active_prismatic, 9, 2).
code_field(v2, active_revolute, 11, 2).
code_field(v2, passive_recurrence, 13, 1).
code_field(v2, passive_prismatic, 14, 2).
code_field(v2, passive_revolute, 16, 2).
code_field(v2, descriptor, 18, 1).

%!  field_value(?Version, ?Field, ?Bits, ?Value) is nondet.
%
%   Bits (an atom) of Field mean Value.  Fields that only mean something
%   for contact motions have the value `none` with their zero bits; a
%   non-contact code must have those (decode_motion_code/2 checks).

field_value(V, interaction, '0', non_contact) :- version_(V).
field_value(V, interaction, '1', contact) :- version_(V).
field_value(v1, engagement, '000', none).
field_value(v1, engagement, '011', rigid).
field_value(v1, engagement, '100', admitting).
field_value(v1, engagement, '110', deforming_manipulator).
field_value(v1, engagement, '111', deforming_manipulatee).
field_value(v1, prismatic, '0', false).
field_value(v1, prismatic, '1', true).
field_value(v1, revolute, '0', false).
field_value(v1, revolute, '1', true).
field_value(V, duration, '0', none) :- version_(V).
field_value(V, duration, '0', discontinuous) :- version_(V).
field_value(V, duration, '1', continuous) :- version_(V).
field_value(v1, manual, '0', unimanual).
field_value(v1, manual, '1', bimanual).
field_value(v2, engagement, '0', none).
field_value(v2, engagement, '0', rigid).
field_value(v2, engagement, '1', soft).
field_value(v2, F, Bits, Value) :-
    structure_field_(F),
    structure_value_(Bits, Value).
field_value(v2, F, Bits, Value) :-
    recurrence_field_(F),
    recurrence_value_(Bits, Value).
field_value(v2, F, Bits, DOF) :-
    dof_field_(F),
    dof_value_(Bits, DOF).
field_value(v2, descriptor, '0', hand).
field_value(v2, descriptor, '1', hand_and_tool).

version_(v1).
version_(v2).

structure_field_(active_structure).
structure_field_(passive_structure).
structure_value_('00', non_deforming).
structure_value_('10', temporary).
structure_value_('11', permanent).

recurrence_field_(active_recurrence).
recurrence_field_(passive_recurrence).
recurrence_value_('0', acyclical).
recurrence_value_('1', cyclical).

dof_field_(active_prismatic).
dof_field_(active_revolute).
dof_field_(passive_prismatic).
dof_field_(passive_revolute).
dof_value_('00', 0).
dof_value_('01', 1).
dof_value_('10', 2).
dof_value_('11', 3).

%!  contact_only_field(?Version, ?Field) is nondet.
%
%   Field describes the contact itself (engagement, duration): its value
%   is `none`, and its bits zero, exactly when the motion is non-contact.

contact_only_field(V, F) :- contact_only_(V, F).

contact_only_(v1, engagement).
contact_only_(V, duration) :- version_(V).
contact_only_(v2, engagement).

%!  code_version(+Code, -Version) is det.
%
%   Version is `v1` for an 8-character code and `v2` for 18 characters.
%   The characters are not checked (a partial code may hold `?`).
%
%   @error type_error(atom, Code) if Code is not an atom.
%   @error domain_error(motion_code, Code) for any other length.

code_version(Code, Version) :-
    must_be(atom, Code),
    atom_length(Code, N),
    (   N =:= 8 -> Version = v1
    ;   N =:= 18 -> Version = v2
    ;   bad_code_(Code, "a motion code has 8 (version 1) or 18 (version 2) bits, not ~d", [N])
    ).

% bad_code_(+Code, +Format, +Args): the domain error of a malformed code,
% its context saying what is wrong (Python shows that text).
bad_code_(Code, Format, Args) :-
    format(string(Msg), Format, Args),
    throw(error(domain_error(motion_code, Code), context(_, Msg))).

bad_attribute_(Field, Value, Format, Args) :-
    format(string(Msg), Format, Args),
    throw(error(domain_error(motion_attribute(Field), Value), context(_, Msg))).

%!  decode_motion_code(+Code, -Attributes:dict) is det.
%
%   Attributes is a dict `_{version, interaction, engagement, ...}` with
%   one key per field of Code's version (code_field/4) and its value
%   (field_value/4).  Engagement and duration are `none` for a
%   non-contact motion.  Code may be *partial*: a field with a `?` among
%   its bits (an attribute not known, as in a code estimated from a
%   trajectory) has the value `unknown`.
%
%   @error type_error(atom, Code) if Code is not an atom.
%   @error domain_error(motion_code, Code) if Code is not 8 or 18 `0`/`1`/`?`
%          characters, or a field's bits are no branch of the taxonomy
%          tree (a structure field `01`, a non-contact code with contact
%          bits set, a contact code without engagement in version 1).

decode_motion_code(Code, Attrs) :-
    partial_code_(Code, V),
    code_fields_(Code, V, Fields),
    memberchk(interaction-IBits, Fields),
    (   unknown_bits_(IBits)
    ->  Interaction = unknown
    ;   once(field_value(V, interaction, IBits, Interaction))
    ),
    maplist(field_pair_(Code, V, Interaction), Fields, Pairs),
    dict_pairs(Attrs, _, [version-V|Pairs]).

% code_fields_(+Code, +V, -Fields): Field-Bits pairs in code order
code_fields_(Code, V, Fields) :-
    findall(F-Bits, ( code_field(V, F, S, W), S0 is S - 1,
                      sub_atom(Code, S0, W, _, Bits) ), Fields).

unknown_bits_(Bits) :- sub_atom(Bits, _, _, _, ?), !.

field_pair_(Code, V, Interaction, F-Bits, F-Value) :-
    (   unknown_bits_(Bits)
    ->  Value = unknown
    ;   contact_only_(V, F), Interaction == non_contact
    ->  once(field_value(V, F, Zero, none)),
        (   Bits == Zero
        ->  Value = none
        ;   bad_code_(Code, "not a valid ~w motion code ~q: ~w: a non-contact code must have ~w",
                      [V, Code, F, Zero])
        )
    ;   field_value(V, F, Bits, Value),
        Value \== none
    ->  true
    ;   bad_code_(Code, "not a valid ~w motion code ~q: ~w: bits '~w' mean nothing",
                  [V, Code, F, Bits])
    ).

%!  encode_motion_code(+Version, +Attributes:dict, -Code) is det.
%!  encode_motion_code(+Version, +Attributes:dict, +Options, -Code) is det.
%
%   Code is the Version code of Attributes, a dict with a key per field
%   of Version (a `version` key is allowed and must agree).  For a
%   non-contact motion the contact-only fields (engagement, duration)
%   may be left out or be `none`.  The inverse of decode_motion_code/2.
%   Values may be strings (as JSON gives them); `null` is as left out.
%   Options:
%
%     - partial(+Bool)
%       With `true`, a field left out (or `unknown`) is written as `?`
%       bits: a partial code.  Default `false`.
%
%   @error domain_error(motion_version, Version) for a version other
%          than v1 and v2.
%   @error existence_error(motion_attribute, Field) if a field is missing.
%   @error domain_error(motion_attribute, Key) for a key that is no field.
%   @error domain_error(motion_attribute(Field), Value) for a value the
%          field cannot take (or `none` for a contact motion).

encode_motion_code(V, Attrs, Code) :-
    encode_motion_code(V, Attrs, [], Code).

encode_motion_code(V, Attrs, Options, Code) :-
    must_be(atom, V),
    (   version_(V) -> true ; domain_error(motion_version, V) ),
    must_be(dict, Attrs),
    option(partial(Partial), Options, false),
    must_be(boolean, Partial),
    (   get_dict(version, Attrs, V0),
        V0 \== null,
        version_value_(V0, V1),
        V1 \== V
    ->  format(string(Msg), "attributes are for version ~w, not ~w", [V1, V]),
        throw(error(domain_error(motion_version, V0), context(_, Msg)))
    ;   true
    ),
    findall(F, code_field(V, F, _, _), Fields),
    dict_keys_(Attrs, Keys),
    (   subtract(Keys, [version|Fields], [Unknown|_])
    ->  atomic_list_concat(Fields, ', ', Names),
        format(string(UMsg), "unknown attribute '~w'; a ~w code has: ~w", [Unknown, V, Names]),
        throw(error(domain_error(motion_attribute, Unknown), context(_, UMsg)))
    ;   true
    ),
    (   attr_value_(Attrs, interaction, Interaction)
    ->  true
    ;   Partial == true
    ->  Interaction = unknown
    ;   existence_error(motion_attribute, interaction)
    ),
    maplist(field_bits_(V, Attrs, Interaction, Partial), Fields, Parts),
    atomic_list_concat(Parts, Code).

dict_keys_(Dict, Keys) :-
    dict_pairs(Dict, _, Pairs),
    findall(K, member(K-_, Pairs), Keys).

% attr_value_(+Attrs, +Field, -Value): the field's value as an atom (or
% number); fails when it is missing, null or unknown.
attr_value_(Attrs, F, Value) :-
    get_dict(F, Attrs, Value0),
    value_atom_(Value0, Value),
    Value \== null,
    Value \== unknown.

field_bits_(V, Attrs, Interaction, Partial, F, Bits) :-
    (   attr_value_(Attrs, F, Value)
    ->  true
    ;   contact_only_(V, F), Interaction == non_contact
    ->  Value = none
    ;   Partial == true
    ->  code_field(V, F, _, Width),
        length(Qs, Width), maplist(=(?), Qs),
        atomic_list_concat(Qs, Value)
    ;   format(string(Msg), "attribute '~w' is missing", [F]),
        throw(error(existence_error(motion_attribute, F), context(_, Msg)))
    ),
    (   atom(Value), unknown_bits_(Value)
    ->  Bits = Value
    ;   contact_only_(V, F), Interaction == non_contact
    ->  (   Value == none
        ->  once(field_value(V, F, Bits, none))
        ;   bad_attribute_(F, Value, "~w must be 'none' for a non-contact motion, not ~q",
                           [F, Value])
        )
    ;   contact_only_(V, F), Value == none
    ->  (   Interaction == contact
        ->  bad_attribute_(F, Value, "~w cannot be 'none' for a contact motion", [F])
        ;   once(field_value(V, F, Bits, none))
        )
    ;   field_value(V, F, Bits, Value), Value \== none
    ->  true
    ;   findall(X, ( field_value(V, F, _, X), X \== none ), Xs0),
        list_to_set(Xs0, Xs),
        atomic_list_concat(Xs, ', ', Allowed),
        bad_attribute_(F, Value, "~w cannot be ~q (one of ~w)", [F, Value, Allowed])
    ).

% values may come from JSON as strings, versions also as 1 or 2
value_atom_(S, A) :- string(S), !, atom_string(A, S).
value_atom_(V, V).

version_value_(N, V) :- integer(N), !, format(atom(V), "v~d", [N]).
version_value_(V0, V) :- value_atom_(V0, V).

%!  partial_code_version(+Code, -Version) is det.
%
%   Code is a motion code of Version, possibly partial: its characters
%   are `0`, `1` and `?` (an attribute not known).
%
%   @error domain_error(motion_code, Code) for another length or other
%          characters.

partial_code_version(Code, V) :-
    partial_code_(Code, V).

partial_code_(Code, V) :-
    code_version(Code, V),
    (   atom_codes(Code, Cs), forall(member(C, Cs), memberchk(C, `01?`))
    ->  true
    ;   bad_code_(Code, "a motion code holds only 0, 1 (and ? when partial): ~q", [Code])
    ).

%!  motion_taxon(?Motion, ?Version, ?Taxon) is nondet.
%
%   Taxon is the label in Version's table that FOON motion label Motion
%   stands for: Motion itself if the table has it; else the
%   foon_motion_taxon/2 fact for Motion; else every table label that is
%   Motion with a qualifier ('flip' -> 'flip (hand)', ...), in table
%   order.  The first solution is the preferred one.

motion_taxon(Motion, V, Taxon) :-
    version_(V),
    (   nonvar(Motion)
    ->  must_be(atom, Motion),
        motion_taxon_(Motion, V, Taxon)
    ;   distinct(Motion-V-Taxon, candidate_(Motion, V, Taxon)),
        once(motion_taxon_(Motion, V, Taxon))
    ).

candidate_(Motion, V, Taxon) :-
    (   taxon_label(V, Taxon), Motion = Taxon
    ;   foon_motion_taxon(Motion, Taxon), taxon_label(V, Taxon)
    ;   taxon_label(V, Taxon), label_base_(Taxon, Motion), Motion \== Taxon
    ).

motion_taxon_(Motion, V, Taxon) :-
    (   taxon_code(V, _, Motion)
    ->  Taxon = Motion
    ;   foon_motion_taxon(Motion, T0), taxon_code(V, _, T0)
    ->  Taxon = T0
    ;   taxon_label(V, Taxon),
        label_base_(Taxon, Motion),
        Taxon \== Motion
    ).

% label_base_(+Label, -Base): 'flip (hand)' -> flip; plain labels are their base
label_base_(Label, Base) :-
    (   sub_atom(Label, B, _, _, ' (')
    ->  sub_atom(Label, 0, B, _, Base)
    ;   Base = Label
    ).

%!  motion_code(?Motion, ?Version, ?Code) is nondet.
%
%   Code is the Version motion code of FOON motion label Motion, through
%   motion_taxon/3; the first solution is the preferred one.  Fails for
%   a motion the taxonomy does not cover ('cook', 'scoop and pour').

motion_code(Motion, V, Code) :-
    motion_taxon(Motion, V, Taxon),
    taxon_code(V, Code, Taxon).

%!  unit_motion_code(+Unit, +Version, -Code) is semidet.
%
%   Code is the preferred Version code of Unit's motion (in the current
%   store); fails if the taxonomy does not cover the motion.

unit_motion_code(U, V, Code) :-
    unit(U, Motion),
    once(motion_code(Motion, V, Code)).
