% The SWI-Prolog pack description of foonlogic: the knowledge base in kb/,
% loaded as library(foonlogic) through prolog/foonlogic.pl.
%
%   ?- pack_install('/path/to/foonlogic').        % from a checkout (links it)
%   ?- use_module(library(foonlogic)).
name(foonlogic).
version('0.1.0').
title('foonlogic: a FOON knowledge base for robot task planning').
keywords([foon, robotics, planning, knowledge, cooking]).
author('foonlogic developers', 'foonlogic@localhost').
