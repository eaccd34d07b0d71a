:- module(foon, []).

/** <module> foonlogic: a FOON knowledge base in SWI-Prolog

Load this file to get the whole public API:

    ?- [kb/foon].
    ?- load_foon('kb/examples').
    ?- foon_stats(3, Stats).
    ?- unit(U, Motion), unit_outputs(U, Outs).

It re-exports the modules that each hold one part of the knowledge base:

  - store.pl:   named stores, one FOON each (with_store/2);
  - schema.pl:  the FOON model as facts (unit/2, unit_object/6, ...);
  - reader.pl:  reading FOON text in both dialects (json_reader.pl: JSON unit lists);
  - merge.pl:   load_foon/1, merging files into a universal FOON;
  - levels.pl:  the three levels of hierarchy and foon_stats/2;
  - writer.pl:  writing the id dialect and JSON.
  - cache.pl:   a compiled cache for fast reloading (load_foon_cached/2).
  - output.pl:  writing a file safely (with_output_file/3; docs/outputs.md);
  - weights.pl: robot profiles, the success rates of motions (section 7.1);
  - retrieval/api.pl: task trees, greedy, optimal and all (chapters 5 and 7;
    the modules of kb/retrieval/);
  - team.pl:    teams of performers, the most probable tree and assignment;
  - team_api.pl: endpoints for performers (durations, teams).
*/

:- reexport(store).
:- reexport(schema).
:- reexport(reader).
:- reexport(merge).
:- reexport(levels).
:- reexport(writer).
:- reexport(cache).
:- reexport(output).
:- reexport(category).
:- reexport(similarity).
:- reexport(expansion).
:- reexport(substitution).
:- reexport(degeneralize).
:- reexport(gen_retrieval).
:- use_module(generalize_api, []).
:- reexport(network).
:- reexport(taxonomy).
:- reexport(motion_distance).
:- reexport(aliases).
:- use_module(analysis_api, []).
:- reexport(weights).
:- reexport(retrieval/api).
:- reexport(semantics).
:- use_module(semantics_api, []).
:- use_module(retrieval_api, []).
:- reexport(team).
:- use_module(team_api, []).
:- use_module(py_api, []).
