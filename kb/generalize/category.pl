:- module(foon_category,
          [ load_categories/1,          % +File
            reset_categories/0,
            object_category/2,          % ?Label, ?Category
            category_parent/2,          % ?Child, ?Parent
            category/1,                 % ?Category
            category_ancestor/2,        % ?Category, ?Ancestor
            in_category/2,              % ?Label, ?Category
            same_category/3,            % +Label1, +Label2, -Category
            generalize_label/2,         % +Label, -General
            generalize_node/2,          % +Node, -General
            generalized_unit/2,         % +Unit, -Term
            generalize_store/1,         % +Target
            gen_unit_origin/2,          % ?GenUnit, ?RegUnit
            gen_source_store/2,         % ?GenStore, ?RegStore
            uncategorised_label/1,      % -Label
            compression_stats/3         % +Regular, +General, -Stats
          ]).
:- use_module(library(apply), [maplist/3, maplist/2]).
:- use_module(library(lists), [member/2, append/3]).
:- use_module(library(error), [must_be/2, permission_error/3, existence_error/2, type_error/2]).
:- use_module('../core/store').
:- use_module('../core/schema').
:- use_module('../core/levels', [foon_stats/2]).
:- use_module(derived, [unit_term/2, map_unit_term/3, commit_terms/2, store_labels/1,
                        unit_term_key/2]).

/** <module> Object categories and the generalized FOON (FOON-GEN)

Section 6.3 of the dissertation compresses a universal FOON by replacing
every object by its category: the units that chop lettuce and chop kale
become one unit that chops a leafy vegetable.  Categories come from
kb/data/categories.pl (facts object_category/2 and category_parent/2),
loaded when this module loads; load_categories/1 adds more.  Each label
has at most one category, categories form a hierarchy (vegetables ->
leafy vegetables, root vegetables) whose transitive closure is tabled.

The generalized FOON is available both ways:

  - as a view: generalized_unit/2 gives the generalized term of a unit
    of the current store, generalize_node/2 of a node;
  - materialised: generalize_store/1 commits the generalized units into
    another store with merge.pl, so that duplicates collapse exactly as
    Algorithm 1 merges files.  Each unit of the generalized store knows
    the regular units it came from (gen_unit_origin/2), which is what
    degeneralization needs to name concrete objects.

Object labels, ingredients and the related objects of states are all
generalized; state labels stay.  A label without a category stays as it
is (uncategorised_label/1 lists them).
*/

:- dynamic([category_fact_/2, parent_fact_/2], [incremental(true)]).
:- dynamic categories_loaded_/1.
:- dynamic gen_origin_/3, gen_source_/2.

%!  load_categories(+File) is det.
%
%   Adds the object_category/2 and category_parent/2 facts of File.
%   Loading a file twice adds nothing.
%
%   @error permission_error(categorise, foon_label, Label) if File gives
%          Label a second, different category.
%   @error existence_error(source_sink, File) if File does not exist.

load_categories(File0) :-
    must_be(atom, File0),
    (   absolute_file_name(File0, File, [access(read), file_errors(fail)])
    ->  true
    ;   existence_error(source_sink, File0)
    ),
    setup_call_cleanup(open(File, read, In),
                       read_facts_(In, Facts),
                       close(In)),
    transaction(maplist(add_fact_, Facts)),
    (   categories_loaded_(File) -> true ; assertz(categories_loaded_(File)) ).

read_facts_(In, Facts) :-
    read_term(In, T, []),
    (   T == end_of_file
    ->  Facts = []
    ;   Facts = [T|Rest],
        read_facts_(In, Rest)
    ).

add_fact_(object_category(L, C)) :- !,
    must_be(atom, L),
    must_be(atom, C),
    (   category_fact_(L, C0)
    ->  (   C0 == C -> true ; permission_error(categorise, foon_label, L) )
    ;   assertz(category_fact_(L, C))
    ).
add_fact_(category_parent(C, P)) :- !,
    must_be(atom, C),
    must_be(atom, P),
    (   parent_fact_(C, P) -> true ; assertz(parent_fact_(C, P)) ).
add_fact_((:- _)) :- !.
add_fact_(T) :-
    type_error(category_fact, T).

%!  reset_categories is det.
%
%   Forgets every category and loads the shipped file again.

reset_categories :-
    retractall(category_fact_(_, _)),
    retractall(parent_fact_(_, _)),
    retractall(categories_loaded_(_)),
    load_shipped_.

load_shipped_ :-
    module_property(foon_category, file(Here)),
    file_directory_name(Here, Dir),
    directory_file_path(Dir, '../data/categories.pl', File),
    load_categories(File).

:- initialization(load_shipped_).

%!  object_category(?Label, ?Category) is nondet.
%
%   Category is the (most specific) category of object Label.

object_category(L, C) :- category_fact_(L, C).

%!  category_parent(?Child, ?Parent) is nondet.
%
%   Child is a narrower category of Parent.

category_parent(C, P) :- parent_fact_(C, P).

%!  category(?Category) is nondet.
%
%   Category is a known category: one a label belongs to or one in the
%   hierarchy.  Each is given once.

category(C) :-
    (   nonvar(C)
    ->  once(category_mentioned_(C))
    ;   setof(C0, category_mentioned_(C0), Cs),
        member(C, Cs)
    ).

category_mentioned_(C) :- category_fact_(_, C).
category_mentioned_(C) :- parent_fact_(C, _).
category_mentioned_(C) :- parent_fact_(_, C).

%!  category_ancestor(?Category, ?Ancestor) is nondet.
%
%   Ancestor is Category or a broader category above it (reflexive,
%   transitive closure of category_parent/2; tabled, so a cycle in a
%   user's file does not loop).

:- table category_ancestor/2 as incremental.

category_ancestor(C, C) :- category(C).
category_ancestor(C, A) :-
    category_ancestor(C, P),
    parent_fact_(P, A).

%!  in_category(?Label, ?Category) is nondet.
%
%   Label belongs to Category: its own category is Category or a
%   narrower one (lettuce is in leafy vegetables, vegetables, produce).

in_category(L, C) :-
    category_fact_(L, C0),
    category_ancestor(C0, C).

%!  same_category(+Label1, +Label2, -Category) is semidet.
%
%   Label1 and Label2 are different labels of one Category.

same_category(L1, L2, C) :-
    L1 \== L2,
    category_fact_(L1, C),
    category_fact_(L2, C).

%!  generalize_label(+Label, -General:atom) is det.
%
%   General is the category of Label, or Label itself if it has none.

generalize_label(L, G) :-
    (   category_fact_(L, C) -> G = C ; G = L ).

%!  generalize_node(+Node, -General) is det.
%
%   General is node(Label, States, Ingredients) with the label, the
%   ingredients and the related objects generalized (ingredients made a
%   sorted set again: {salt, pepper} becomes {spices}).

generalize_node(node(L0, Ss0, Is0), node(L, Ss, Is)) :-
    generalize_label(L0, L),
    maplist(gen_state_, Ss0, Ss1),
    sort(Ss1, Ss),
    maplist(generalize_label, Is0, Is1),
    sort(Is1, Is).

gen_state_(St0, St) :-
    (   compound(St0)
    ->  compound_name_arguments(St0, N, [R0]),
        generalize_label(R0, R),
        compound_name_arguments(St, N, [R])
    ;   St = St0
    ).

%!  generalized_unit(+Unit, -Term) is det.
%
%   Term is the reader.pl unit term of Unit (current store) with its
%   objects generalized: the view of FOON-GEN before deduplication.

generalized_unit(U, Term) :-
    unit_term(U, Term0),
    map_unit_term(generalize_label, Term0, Term).

%!  generalize_store(+Target:atom) is det.
%
%   Makes Target the FOON-GEN of the current store: Target is emptied,
%   then every unit is generalized and committed (file by file, so
%   provenance stays), duplicates merged.  Records for each unit of
%   Target the regular units it came from.
%
%   @error permission_error(generalize, foon_store, Target) if Target is
%          the current store.

generalize_store(Target) :-
    must_be(atom, Target),
    current_store(Source),
    (   Source == Target
    ->  permission_error(generalize, foon_store, Target)
    ;   true
    ),
    store_create(Target),
    store_clear(Target),
    retractall(gen_origin_(Target, _, _)),
    retractall(gen_source_(Target, _)),
    findall(U-(File-Term),
            ( unit(U, _),
              once(unit_source(U, File)),
              generalized_unit(U, Term) ),
            Pairs),
    findall(FT, member(_-FT, Pairs), FileTerms),
    commit_terms(Target, FileTerms),
    assertz(gen_source_(Target, Source)),
    forall(member(U-(_-Term), Pairs),
           ( unit_term_key(Term, Key),
             assertz(gen_origin_(Target, Key, U)) )).

%!  gen_source_store(?GenStore, ?RegStore) is nondet.
%
%   GenStore was made by generalize_store/1 from RegStore.

gen_source_store(G, R) :- gen_source_(G, R).

%!  gen_unit_origin(?GenUnit, ?RegUnit) is nondet.
%
%   In the current store, made by generalize_store/1, unit GenUnit is
%   the generalization of RegUnit, a unit of the source store.

gen_unit_origin(GU, RU) :-
    current_store(G),
    (   integer(GU)
    ->  unit_term(GU, T),
        unit_term_key(T, Key),
        gen_origin_(G, Key, RU)
    ;   gen_origin_(G, Key, RU),
        unit(GU, _),
        unit_term(GU, T),
        unit_term_key(T, Key)
    ).

%!  uncategorised_label(-Label) is nondet.
%
%   Label is mentioned by the current store (as an object, ingredient or
%   related object) and has no category.

uncategorised_label(L) :-
    store_labels(Ls),
    member(L, Ls),
    \+ category_fact_(L, _).

%!  compression_stats(+Regular, +General, -Stats:dict) is det.
%
%   Stats compares store Regular with its generalization General (section
%   6.3.1): per level ('1', '2', '3') the foon_stats/2 of both, the labels and the
%   categories, and the uncategorised labels of Regular.

compression_stats(Regular, General, Stats) :-
    must_be(atom, Regular),
    must_be(atom, General),
    findall(K-_{regular: R, general: G},
            ( member(L, [1, 2, 3]),
              atom_number(K, L),
              with_store(Regular, foon_stats(L, R)),
              with_store(General, foon_stats(L, G)) ),
            LevelPairs),
    dict_pairs(Levels, levels, LevelPairs),
    with_store(Regular, store_labels(RLs)),
    with_store(General, store_labels(GLs)),
    length(RLs, NR),
    length(GLs, NG),
    findall(C, ( member(C, GLs), category(C) ), Cs),
    length(Cs, NC),
    findall(L, with_store(Regular, uncategorised_label(L)), Unc),
    Stats = _{levels: Levels, regular_labels: NR, general_labels: NG,
              categories_used: NC, uncategorised: Unc}.
