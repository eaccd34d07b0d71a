:- module(foon_retrieval_matching,
          [ kitchen_item_matches/3,     % +Level, +Item, +Node
            goal_nodes/3,               % +Goal, +Level, -Nodes
            nearest_objects/4,          % +Goal, +Level, +Max, -Texts
            node_text/2,                % +Node, -Text
            item_/2,                    % +Term, -Item (canonical)
            item_key_match_/3,          % +Level, +Item, +Node
            item_keys_/5,               % +Level, +Table, +Item, -Keys, ?Tail
            goal_keys_/4,               % +Level, +Goal, -Keys, -Nodes
            kitchen_term_keys_/3,       % +Level, +Items, -Avail
            object_table_/1,            % -Table
            take_/3                     % +N, +List, -Taken
          ]).
:- use_module(library(apply), [maplist/3, foldl/4, include/3, exclude/3]).
:- use_module(library(lists), [member/2, append/3, last/2, subtract/3, intersection/3]).
:- use_module(library(assoc), [get_assoc/3, gen_assoc/3, list_to_assoc/2]).
:- use_module(library(pairs), [pairs_values/2, group_pairs_by_key/2]).
:- use_module(library(error), [must_be/2, type_error/2]).
:- use_module('../core/store').
:- use_module('../core/schema', [unit_object/6, node_key/3, state_label/2, state_relative/2]).

/** <module> Retrieval: goals and kitchen items matched against the FOON

Goals and kitchen items are node(Label, States, Ingredients) terms or
course(Label, PlainStates, Ingredients, Container) items in the course
form of FOON course tools (kitchen_item_matches/3 says which FOON objects
an item stands for, at each hierarchy level).  Matching goes through two
tables kept per store until the next load: the FOON's labels (and labels
in lower case) to their objects, and, per level, every signature a
course item can have to the keys of the objects it stands for, so that an
item is matched by one look-up (a 1,177-item course kitchen against a
2,400-unit FOON scanned every object once per item before:
benchmarks/RESULTS.md).  Unknown goals are errors that name the nearest
known objects (nearest_objects/4).  Its public predicates are re-exported
by kb/retrieval/api.pl, through which it is loaded.
*/

% -------------------------------------------------------------------
% Goals and kitchen items

%!  goal_nodes(+Goal, +Level, -Nodes:list) is det.
%
%   Nodes are the distinct FOON objects (of any unit, input or output)
%   that Goal matches at Level; [] if none.

goal_nodes(Goal, Level, Nodes) :-
    item_(Goal, Item),
    findall(N, candidate_node_(Item, N), Ns0),
    sort(Ns0, Ns1),
    include(item_key_match_(Level, Item), Ns1, Nodes).

candidate_node_(Item, Node) :-
    object_table_(T),
    candidate_node_(T, Item, Node).

% candidate_node_(+Table, +Item, -Node): the FOON objects with Item's
% label (in lower case for a course item), from the object table
candidate_node_(ot(ByLabel, ByLower), Item, Node) :-
    item_label_(Item, Label),
    (   Item = course(_, _, _, _)
    ->  get_assoc(Label, ByLower, Ls),
        member(L, Ls)
    ;   L = Label
    ),
    get_assoc(L, ByLabel, Nodes),
    member(Node, Nodes).

foon_label_(L) :-
    object_table_(ot(ByLabel, _)),
    gen_assoc(L, ByLabel, _).

% object_table_(-Table): per store, ot(ByLabel, ByLower): every FOON
% label to its distinct objects (sorted), and every label in lower case to
% the labels that are it in lower case.  Built once by one pass over the
% objects (not one per kitchen item: matching a 1,200-item course kitchen
% against a 2,400-unit FOON scanned the objects once per item) and kept
% like the level index.
object_table_(Table) :-
    store_cached_(retrieval_objects, build_object_table_, Table).

build_object_table_(ot(ByLabel, ByLower)) :-
    findall(L-node(L, Ss, Is), unit_object(_, _, _, L, Ss, Is), Ps0),
    sort(Ps0, Ps),
    group_pairs_by_key(Ps, Groups),
    list_to_assoc(Groups, ByLabel),
    findall(Lo-L, ( member(L-_, Groups), downcase_atom(L, Lo) ), LPs0),
    msort(LPs0, LPs),
    group_pairs_by_key(LPs, LGroups),
    list_to_assoc(LGroups, ByLower).

% store_cached_(+Key, :Build, -Value): Value, made by call(Build, Value)
% once per store and kept in a global variable until the store changes: a
% marker in the store's level_cache/2 relation, which merge.pl empties
% whenever a file is loaded (and store_clear/1 too), says it is valid
:- meta_predicate store_cached_(+, 1, -).

store_cached_(Key, Build, Value) :-
    current_store(S),
    (   S:level_cache(Key, Var),
        nb_current(Var, Value0)
    ->  Value = Value0
    ;   call(Build, Value),
        forall(retract(cache_var_(S, Key, Old)),
               ( nb_current(Old, _) -> nb_delete(Old) ; true )),
        gensym(foon_retrieval_cache_, Var),
        assertz(cache_var_(S, Key, Var)),
        assertz(S:level_cache(Key, Var)),
        nb_setval(Var, Value)
    ).

:- dynamic cache_var_/3.                % Store, Key, GlobalVariable

item_label_(node(L, _, _), L).
item_label_(course(L, _, _, _), L).

%!  kitchen_item_matches(+Level, +Item, +Node) is semidet.
%
%   The kitchen (or goal) item Item stands for the FOON object Node at
%   Level.  A node item matches when the keys at Level are equal.  A
%   course item course(Label, PlainStates, Ingredients, Container)
%   follows FOON course tools, which read an object's `{...}` state as its
%   ingredients, its `[...]` state as its container and the other state
%   lines as its states: it matches when the labels agree in lower case
%   and, from level 2, the plain states agree and Container is the
%   related object of one of Node's states (`none`: Node has none), and
%   at level 3 the ingredients agree too.  The store does not keep which
%   state line held the `{...}`, so one plain state of Node may be the
%   one that did.  When an object has several `[...]` states, the course
%   tools keep the last one; any of them matches here.

kitchen_item_matches(Level, Item0, Node) :-
    item_(Item0, Item),
    item_key_match_(Level, Item, Node).

item_key_match_(Level, node(L, Ss, Is), Node) :- !,
    node_key(Level, node(L, Ss, Is), K),
    node_key(Level, Node, K).
item_key_match_(Level, course(CL, CSs, CIs, CC), node(L, Ss, Is)) :-
    downcase_atom(L, CL),
    (   Level =:= 1
    ->  true
    ;   include(atom, Ss, Plain),
        findall(R, ( member(S, Ss), state_relative(S, R) ), Rels),
        (   CC == none -> Rels == [] ; memberchk(CC, Rels) ),
        (   Plain == CSs
        ->  true
        ;   Is \== [],
            select_one_(Plain, CSs)
        ),
        (   Level =:= 3 -> Is == CIs ; true )
    ).

% Plain is CSs with one more state (the one that held the ingredients)
select_one_(Plain, CSs) :-
    member(X, Plain),
    subtract(Plain, [X], Rest),
    Rest == CSs,
    !.

% item_(+Term, -Item): a goal or kitchen item in canonical form

item_(Item, _) :-
    var(Item), !,
    type_error(kitchen_item, Item).
item_(node(L, Ss0, Is0), node(L, Ss, Is)) :- !,
    must_be(atom, L), must_be(list, Ss0), must_be(list, Is0),
    sort(Ss0, Ss), sort(Is0, Is).
item_(node(L, Ss), Item) :- !,
    item_(node(L, Ss, []), Item).
item_(course(L0, Ss0, Is0, C0), course(L, Ss, Is, C)) :- !,
    must_be(atom, L0), must_be(list, Ss0), must_be(list, Is0),
    downcase_atom(L0, L),
    sort(Ss0, Ss), sort(Is0, Is),
    (   ( C0 == none ; C0 == null ) -> C = none ; must_be(atom, C0), C = C0 ).
item_(Item, _) :-
    type_error(kitchen_item, Item).

% goal_keys_(+Level, +Goal, -Keys, -Nodes)

goal_keys_(Level, Goal, Keys, Nodes) :-
    goal_nodes(Goal, Level, Nodes),
    (   Nodes == []
    ->  item_(Goal, Item),
        item_text_(Item, Text),
        nearest_objects(Goal, Level, 5, Near),
        atomic_list_concat(Near, '; ', NearText),
        format(string(Hint), "no FOON object matches it at level ~w; nearest: ~w",
               [Level, NearText]),
        throw(error(existence_error(foon_goal, Text), context(task_tree/4, Hint)))
    ;   maplist(node_key(Level), Nodes, Keys0),
        sort(Keys0, Keys)
    ).

%!  nearest_objects(+Goal, +Level, +Max, -Texts:list) is det.
%
%   Texts describe up to Max FOON objects that are near Goal: if its
%   label is known, the objects with that label (at Level); otherwise the
%   labels sharing the most words with it (`juice` finds `orange juice`),
%   nearest in edit distance among those.

nearest_objects(Goal, Level, Max, Texts) :-
    item_(Goal, Item),
    item_label_(Item, Label),
    downcase_atom(Label, Lower),
    findall(N, ( foon_label_(L), downcase_atom(L, Lower),
                 unit_object(_, _, _, L, Ss, Is),
                 node_cut_(Level, node(L, Ss, Is), N) ), Ns0),
    (   Ns0 \== []
    ->  sort(Ns0, Ns),
        maplist(node_text, Ns, Texts0)
    ;   label_words_(Lower, Ws),
        findall(k(NegShared, D)-L,
                ( foon_label_(L), downcase_atom(L, LL),
                  label_words_(LL, LWs),
                  intersection(Ws, LWs, Shared), length(Shared, NShared),
                  NegShared is -NShared,
                  edit_distance_(Lower, LL, D) ), Pairs),
        keysort(Pairs, Sorted),
        pairs_values(Sorted, Texts0)
    ),
    take_(Max, Texts0, Texts).

label_words_(Label, Words) :-
    split_string(Label, " _-", " _-", Parts),
    exclude(==(""), Parts, Words0),
    sort(Words0, Words).

node_cut_(1, node(L, _, _), node(L, [], [])).
node_cut_(2, node(L, Ss, _), node(L, Ss, [])).
node_cut_(3, N, N).

take_(N, List, Taken) :-
    length(List, Len),
    (   Len =< N -> Taken = List ; length(Taken, N), append(Taken, _, List) ).

edit_distance_(A, B, D) :-
    atom_codes(A, As),
    atom_codes(B, Bs),
    length(Bs, LB),
    numlist_(0, LB, Row0),
    foldl(ed_row_(Bs), As, Row0-1, Row-_),
    last(Row, D).

ed_row_(Bs, A, Prev-I, Row-I1) :-
    I1 is I + 1,
    Prev = [P0|Ps],
    ed_cells_(Bs, A, P0, Ps, I, Cells),
    Row = [I|Cells].

ed_cells_([], _, _, [], _, []).
ed_cells_([B|Bs], A, Diag, [Up|Ups], Left, [C|Cs]) :-
    (   A =:= B -> Cost = 0 ; Cost = 1 ),
    C is min(min(Up + 1, Left + 1), Diag + Cost),
    ed_cells_(Bs, A, Up, Ups, C, Cs).

numlist_(L, H, []) :- L > H, !.
numlist_(L, H, [L|T]) :- L1 is L + 1, numlist_(L1, H, T).

%!  node_text(+Node, -Text:atom) is det.
%
%   Text shows Node as people read it: `orange [halved, on [cutting board]]`,
%   with ingredients in braces.

node_text(node(L, Ss, Is), Text) :-
    maplist(state_text_, Ss, STs),
    (   STs == [] -> SPart = '' ; atomic_list_concat(STs, ', ', S0), format(atom(SPart), ' [~w]', [S0]) ),
    (   Is == [] -> IPart = '' ; atomic_list_concat(Is, ', ', I0), format(atom(IPart), ' {~w}', [I0]) ),
    atomic_list_concat([L, SPart, IPart], Text).

state_text_(S, T) :-
    (   state_relative(S, R)
    ->  state_label(S, SL), format(atom(T), '~w [~w]', [SL, R])
    ;   T = S
    ).

item_text_(node(L, Ss, Is), T) :- node_text(node(L, Ss, Is), T).
item_text_(course(L, Ss, Is, C), T) :-
    (   C == none -> Ss1 = Ss ; append(Ss, [in(C)], Ss1) ),
    node_text(node(L, Ss1, Is), T).


% kitchen_term_keys_(+Level, +Items, -Avail): the kitchen's keys, as
% terms (not numbers of the index)
kitchen_term_keys_(Level, Items, Avail) :-
    object_table_(T),
    foldl(item_keys_(Level, T), Items, Ks0, []),
    sort(Ks0, Ks),
    findall(K-kitchen, member(K, Ks), Pairs),
    list_to_assoc(Pairs, Avail).

% item_keys_(+Level, +Table, +Item, -Keys, ?Tail): the keys at Level of
% the FOON objects Item stands for (a node item: its own key, whether or
% not the FOON has it), as a difference list
item_keys_(Level, _, node(L, Ss, Is), [K|T], T) :- !,
    node_key(Level, node(L, Ss, Is), K).
item_keys_(Level, _, course(CL, CSs, CIs, CC), Ks, T) :-
    course_table_(Level, Sigs),
    (   Level =:= 3 -> Is = CIs ; Is = [] ),
    (   Level =:= 1 -> Sig = CL ; Sig = sig(CL, CSs, CC, Is) ),
    (   get_assoc(Sig, Sigs, Ks1) -> true ; Ks1 = [] ),
    append(Ks1, T, Ks).

% course_table_(+Level, -Sigs): per store and level, every signature a
% course item can have to stand for a FOON object (kitchen_item_matches/3)
% to the keys of the objects it stands for, so that a course item is
% matched by one look-up.  At level 1 the signature is the label in lower
% case; above, sig(Lower, Plain, Container, Ingredients), one per
% container the object allows (each related object, or `none` when it has
% none) and per plain-state set (its plain states, and, with ingredients,
% the plain states less any one), Ingredients [] at level 2.
course_table_(Level, Sigs) :-
    store_cached_(course_signatures(Level), build_course_table_(Level), Sigs).

build_course_table_(Level, Sigs) :-
    object_table_(ot(ByLabel, _)),
    findall(Sig-K, ( gen_assoc(_, ByLabel, Nodes),
                     member(N, Nodes),
                     course_signature_(Level, N, Sig),
                     node_key(Level, N, K) ), Ps0),
    sort(Ps0, Ps),
    group_pairs_by_key(Ps, Groups),
    list_to_assoc(Groups, Sigs).

course_signature_(1, node(L, _, _), Lower) :- !,
    downcase_atom(L, Lower).
course_signature_(Level, node(L, Ss, Is), sig(Lower, CSs, CC, SIs)) :-
    downcase_atom(L, Lower),
    include(atom, Ss, Plain),
    findall(R, ( member(S, Ss), state_relative(S, R) ), Rels0),
    sort(Rels0, Rels),
    (   Rels == [] -> CC = none ; member(CC, Rels) ),
    (   CSs = Plain
    ;   Is \== [],
        member(X, Plain),
        subtract(Plain, [X], CSs)
    ),
    (   Level =:= 3 -> SIs = Is ; SIs = [] ).

