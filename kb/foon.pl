:- module(foon, []).

/** <module> foonlogic: a FOON knowledge base in SWI-Prolog

Load this file to get the whole public API:

    ?- [kb/foon].
    ?- load_foon('kb/examples').
    ?- foon_stats(3, Stats).
    ?- unit(U, Motion), unit_outputs(U, Outs).

It re-exports the modules that each hold one part of the knowledge base,
in a folder per layer (docs/design.md draws them):

  - core/: store.pl (named stores, one FOON each; with_store/2),
    schema.pl (the FOON model as facts: unit/2, unit_object/6, ...),
    reader.pl (FOON text in both dialects; its parts in core/reader/;
    json_reader.pl the JSON unit lists), merge.pl (load_foon/1, merging
    files into a universal FOON), levels.pl (the three levels of
    hierarchy, foon_stats/2), writer.pl (the id dialect and JSON),
    cache.pl (a compiled cache, load_foon_cached/2), output.pl (writing a
    file safely, with_output_file/3), weights.pl (robot profiles, the
    success rates of motions, section 7.1);
  - retrieval/: api.pl, task trees, greedy, optimal and all (chapters 5
    and 7), over the other modules of retrieval/;
  - execution/: semantics.pl (what a unit needs, keeps and changes; the
    post-pass of retrieval), team.pl (teams of performers);
  - generalize/: categories, similarity, FOON-EXP and FOON-GEN,
    substitution;
  - analysis/: networks, the motion taxonomy and its distances, motion
    aliases;
  - api/: the endpoints Python calls (py_api.pl and the *_api.pl files),
    loaded here but exporting nothing.
*/

:- reexport(core/store).
:- reexport(core/schema).
:- reexport(core/reader).
:- reexport(core/merge).
:- reexport(core/levels).
:- reexport(core/writer).
:- reexport(core/cache).
:- reexport(core/output).
:- reexport(generalize/category).
:- reexport(generalize/similarity).
:- reexport(generalize/expansion).
:- reexport(generalize/substitution).
:- reexport(generalize/degeneralize).
:- reexport(generalize/gen_retrieval).
:- use_module(api/generalize_api, []).
:- reexport(analysis/network).
:- reexport(analysis/taxonomy).
:- reexport(analysis/motion_distance).
:- reexport(analysis/aliases).
:- use_module(api/analysis_api, []).
:- reexport(core/weights).
:- reexport(retrieval/api).
:- reexport(execution/semantics).
:- use_module(api/semantics_api, []).
:- use_module(api/retrieval_api, []).
:- reexport(execution/team).
:- use_module(api/team_api, []).
:- use_module(api/py_api, []).
