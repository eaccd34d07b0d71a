/*  Example queries: loading FOON files, the levels of hierarchy, units.

    Run them in `foonlogic prolog kb/examples` (or, from the repository's
    root, `swipl kb/foon.pl` and `?- load_foon('kb/examples').`: the
    load_foon/1 lines below name paths from this folder, queries/, as the
    checker reads them).  The answers under each query are what
    swipl prints; tests/test_queries.py checks every one of them.
*/

%   :- load_foon('../kb/examples').

%   Thirteen units from five files; at level 1 the orange juice units
%   keep their identity, so no level merges any unit here:
%
%   ?- foon_stats(1, S).
%   S = _{level:1, motion_nodes:13, object_nodes:18, total_nodes:31, units:13}.
%
%   ?- foon_stats(3, S).
%   S = _{level:3, motion_nodes:13, object_nodes:37, total_nodes:50, units:13}.

%   The unit that cuts the orange (Fig. 5.1), its inputs in annotated order:
%
%   ?- unit(U, cut), unit_inputs(U, Ins).
%   U = 6,
%   Ins = [node('cutting board', [contains, on(surface)], [orange]), node(orange, [whole, on('cutting board')], []), node(knife, [clean], [])].

%   Which units make a halved orange?  Objects are node(Label, States,
%   Ingredients); states with a related object are one-argument terms:
%
%   ?- unit_node(U, output, _, node(orange, [halved, on('cutting board')], [])), unit(U, M).
%   U = 6,
%   M = cut.

%   Every state the knowledge base has seen an orange in (level 2 nodes):
%
%   ?- setof(Ss, level_object(2, obj(orange, Ss)), All).
%   All = [[halved, on('cutting board')], [squeezed], [washed, whole, in(colander)], [whole], [whole, in(colander)], [whole, on('cutting board')]].

%   Provenance: the files a unit came from, and the writer's stable ids:
%
%   ?- unit(U, stir), unit_sources(U, [F]), file_base_name(F, B).
%   U = 13,
%   B = 'tea.txt'.
%
%   ?- label_id(object, orange, Id).
%   Id = 302.

%   The tea unit was written without ids (label-only dialect): its labels
%   get the next free ids, stable for the same files in the same order.
%
%   ?- label_id(object, 'tea cup', Id), Id > 500.
%   true.
