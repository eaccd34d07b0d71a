/*  Example queries: task-tree retrieval (chapters 5 and 7).

    Run them in `foonlogic prolog kb/examples` (or, from the repository's
    root, `swipl kb/foon.pl` and `?- load_foon('kb/examples').`: the
    load_foon/1 lines below name paths from this folder, queries/, as the
    checker reads them).  The answers under each query are what
    swipl prints; tests/test_queries.py checks every one of them.

    A task tree is tree(Units, Probability, Human): the units that make the
    goal from the kitchen, in an executable order, the probability that
    all of them succeed, and the units a human assistant does.
*/

%   :- load_foon('../kb/examples').

%   Figs. 5.1 and 5.2: cut an orange into halves.  The kitchen holds a
%   whole orange, a colander, a faucet (off), a cutting board and a knife;
%   the orange must be washed before it goes on the board:
%
%   ?- task_tree(node(orange, [halved, on('cutting board')], []), [node(orange, [whole], []), node(colander, [empty], []), node(faucet, [off], []), node('cutting board', [empty, on(surface)], []), node(knife, [clean], [])], Tree).
%   Tree = tree([10, 9, 11, 5, 6], 1.0, []).
%
%   ?- findall(M, ( member(U, [10, 9, 11, 5, 6]), unit(U, M) ), Motions).
%   Motions = ['turn on', 'pick-and-place', wash, 'pick-and-place', cut].

%   That is the only task tree (backtracking finds no other), and the
%   greedy method of Algorithm 2 finds it too:
%
%   ?- aggregate_all(count, task_tree(node(orange, [halved, on('cutting board')], []), [node(orange, [whole], []), node(colander, [empty], []), node(faucet, [off], []), node('cutting board', [empty, on(surface)], []), node(knife, [clean], [])], _), N).
%   N = 1.
%
%   ?- task_tree(node(orange, [halved, on('cutting board')], []), [node(orange, [whole], []), node(colander, [empty], []), node(faucet, [off], []), node('cutting board', [empty, on(surface)], []), node(knife, [clean], [])], Tree, [method(greedy)]).
%   Tree = tree([10, 9, 11, 5, 6], 1.0, []).

%   A kitchen that already holds a washed orange on the board needs only
%   the cut (Fig. 5.2's blue nodes are the kitchen):
%
%   ?- task_tree(node(orange, [halved, on('cutting board')], []), [node('cutting board', [contains, on(surface)], [orange]), node(orange, [whole, on('cutting board')], []), node(knife, [clean], [])], Tree).
%   Tree = tree([6], 1.0, []).

%   Without a knife there is no tree; missing_items/4 says what the kitchen
%   lacks for the most promising candidates:
%
%   ?- task_tree(node(orange, [halved, on('cutting board')], []), [node('cutting board', [contains, on(surface)], [orange]), node(orange, [whole, on('cutting board')], [])], _).
%   false.
%
%   ?- missing_items(node(orange, [halved, on('cutting board')], []), [node('cutting board', [contains, on(surface)], [orange]), node(orange, [whole, on('cutting board')], [])], Alternatives, []).
%   Alternatives = [[node(knife, [clean], [])]].

%   The course form of FOON course tools: plain states, ingredients, and
%   the container (the object of an `in [...]` or `on [...]` state):
%
%   ?- task_tree(course(orange, [halved], [], 'cutting board'), [course('cutting board', [], [orange], surface), course(orange, [whole], [], 'cutting board'), course(knife, [clean], [], none)], Tree).
%   Tree = tree([6], 1.0, []).

%   At level 1 only labels count: the kitchen's orange is as good as a
%   halved one, so squeezing it is the whole tree for orange juice:
%
%   ?- task_tree(node('orange juice', [], []), [node(orange, [], []), node(knife, [], []), node(squeezer, [], [])], Tree, [level(1)]).
%   Tree = tree([7], 1.0, []).

%   Fig. 7.3, weights and human steps: two trees make mashed potatoes and
%   share the washing unit.  The weighted motion lines of the file give the
%   robot's success rates; with one human step the other tree is better.
%
%   :- load_foon('../kb/examples/weighted/mashed_potato_fig7_3.txt').
%
%   ?- task_tree(node(potato, [mashed], []), [node(potato, [whole], []), node(faucet, [on], []), node(peeler, [clean], []), node(masher, [clean], []), node(pot, [contains, on(stove)], [water]), node(fork, [clean], [])], Tree, [method(optimal)]).
%   Tree = tree([14, 15, 16], 0.28500000000000003, []).
%
%   ?- task_tree(node(potato, [mashed], []), [node(potato, [whole], []), node(faucet, [on], []), node(peeler, [clean], []), node(masher, [clean], []), node(pot, [contains, on(stove)], [water]), node(fork, [clean], [])], Tree, [method(optimal), human_steps(1)]).
%   Tree = tree([14, 17, 18], 0.8075, [18]).

%   The success table for every number of human steps (Fig. 7.5), and the
%   automatic choice (choose_human_steps/3 documents the rule).  With two
%   human steps both trees reach 95% (Fig. 7.3: "we can pick either"):
%
%   ?- success_table(node(potato, [mashed], []), [node(potato, [whole], []), node(faucet, [on], []), node(peeler, [clean], []), node(masher, [clean], []), node(pot, [contains, on(stove)], [water]), node(fork, [clean], [])], Table, []), choose_human_steps(Table, [], M).
%   Table = [0-tree([14, 15, 16], 0.28500000000000003, []), 1-tree([14, 17, 18], 0.8075, [18]), 2-tree([14, 17, 18], 0.95, [17, 18])],
%   M = 1.

%   A robot profile (weights.pl): NAO cannot cut (1%) or turn on a faucet,
%   pours well, and pours less well from the squeezer (an override).
%
%   :- load_robot_profile('../kb/examples/robots/nao.tsv', nao).
%
%   ?- unit(U, cut), unit_rate(nao, U, Cut), unit(P, pour), unit_rate_source(nao, P, Pour).
%   U = 6,
%   Cut = 0.01,
%   P = 8,
%   Pour = override(squeezer, 0.85).
%
%   ?- task_tree(node('orange juice', [in(cup)], []), [node(orange, [whole], []), node(colander, [empty], []), node(faucet, [off], []), node('cutting board', [empty, on(surface)], []), node(knife, [clean], []), node(squeezer, [clean, on(surface)], []), node('drinking glass', [empty], [])], Tree, [method(optimal), robot(nao), human_steps(3)]).
%   Tree = tree([10, 9, 11, 5, 6, 7, 8], 0.5508000000000001, [6, 7, 10]).
