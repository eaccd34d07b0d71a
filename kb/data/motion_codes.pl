/*  Motion codes of the motion taxonomy (chapter 4 of the dissertation).
    Facts only; the rules are in kb/analysis/taxonomy.pl and the layout and every
    correction are explained in docs/taxonomy.md.

    taxon_code(Version, Code, Label): Label is a motion of Table 4.1
    (Version v1, 8 bits) or Table 4.2 (Version v2, 18 bits) and Code its
    motion code, an atom of '0'/'1' characters, most significant bit
    first.  Rows keep the tables' order; a row that names several
    motions gives one fact per motion.  A qualifier in parentheses
    belongs to the motion it follows ('press (button)'); a qualifier
    that closes a row of variants applies to each of them ('open (jar)',
    'close (jar)' from "open/close (jar)"; 'fasten (screw)', 'loosen
    (screw)' from "fasten, loosen (screw)").  Every label is unique
    within a version.

    code_correction(Version, Labels, Printed, Corrected, Reason): the
    seed text of the dissertation was extracted from a PDF; these are the
    places where what it prints is not a valid code of its own table, and
    what is used instead.

    foon_motion_taxon(FoonMotion, Taxon): a FOON motion label that is not
    itself a taxonomy label but stands for one (section 3.3.1 and Table
    3.2 name most of these); used by taxonomy:motion_taxon/3.
*/

%   Table 4.1, version 1: interaction (1 bit), engagement (3), trajectory
%   (prismatic, revolute: 2), contact duration (1), manual operation (1).

taxon_code(v1, '00000100', rotate).
taxon_code(v1, '00000100', pour).
taxon_code(v1, '00001000', shake).
taxon_code(v1, '00001000', sprinkle).
taxon_code(v1, '10111000', poke).
taxon_code(v1, '10111010', 'pick-and-place').
taxon_code(v1, '10111010', 'push (rigid)').
taxon_code(v1, '10111100', flip).
taxon_code(v1, '11001000', dip).
taxon_code(v1, '11001010', insert).
taxon_code(v1, '11001010', pierce).
taxon_code(v1, '11001010', mix).
taxon_code(v1, '11001010', stir).
taxon_code(v1, '11001100', scoop).
taxon_code(v1, '11101010', brush).
taxon_code(v1, '11101010', wipe).
taxon_code(v1, '11101010', 'push (deforming)').
taxon_code(v1, '11110100', tap).
taxon_code(v1, '11110100', 'crack (egg)').
taxon_code(v1, '11110111', twist).
taxon_code(v1, '11111010', cut).
taxon_code(v1, '11111010', slice).
taxon_code(v1, '11111010', chop).
taxon_code(v1, '11111010', mash).
taxon_code(v1, '11111010', 'roll (unimanual)').
taxon_code(v1, '11111010', peel).
taxon_code(v1, '11111010', scrape).
taxon_code(v1, '11111010', shave).
taxon_code(v1, '11111010', spread).
taxon_code(v1, '11111010', squeeze).
taxon_code(v1, '11111010', press).
taxon_code(v1, '11111010', flatten).
taxon_code(v1, '11111011', 'roll (bimanual)').
taxon_code(v1, '11111011', 'pull apart').
taxon_code(v1, '11111011', grate).
taxon_code(v1, '11111110', fold).
taxon_code(v1, '11111110', wrap).
taxon_code(v1, '11111110', unwrap).

%   Table 4.2, version 2: interaction, engagement, contact duration (3
%   bits), active and passive structural change (2 + 2), active and
%   passive trajectory (recurrence, prismatic DOF, revolute DOF: 5 + 5),
%   active object descriptor (1).

taxon_code(v2, '000000000001000001', pour).
taxon_code(v2, '000000010100000001', sprinkle).
taxon_code(v2, '100000001000000000', poke).
taxon_code(v2, '100000001000000000', 'press (button)').
taxon_code(v2, '100000001000000000', tap).
taxon_code(v2, '101000000000000000', grasp).
taxon_code(v2, '101000000000000000', hold).
taxon_code(v2, '101000000001000010', 'open (jar)').
taxon_code(v2, '101000000001000010', 'close (jar)').
taxon_code(v2, '101000000001000010', rotate).
taxon_code(v2, '101000000001000010', 'turn (key)').
taxon_code(v2, '101000000001000010', 'turn (knob)').
taxon_code(v2, '101000000001000010', twist).
taxon_code(v2, '101000000100000001', spread).
taxon_code(v2, '101000000100000001', wipe).
taxon_code(v2, '101000000100001000', move).
taxon_code(v2, '101000000100001000', 'push (rigid)').
taxon_code(v2, '101000000101001010', 'flip (hand)').
taxon_code(v2, '101000000101001011', 'flip (turner)').
taxon_code(v2, '101000000101001011', 'flip (spatula)').
taxon_code(v2, '101000001000000001', 'spread (surface)').
taxon_code(v2, '101000001000000001', 'wipe (surface)').
taxon_code(v2, '101000001000000010', 'open (door)').
taxon_code(v2, '101000001000000010', 'close (door)').
taxon_code(v2, '101000001000010000', 'move (2D)').
taxon_code(v2, '101000001000010000', 'insert (placing)').
taxon_code(v2, '101000001000010000', 'pick-and-place').
taxon_code(v2, '101000010001100011', 'fasten (screw)').
taxon_code(v2, '101000010001100011', 'loosen (screw)').
taxon_code(v2, '101000010001100010', 'shake (revolute)').
taxon_code(v2, '101000010100101000', 'shake (prismatic)').
taxon_code(v2, '110001000100000001', dip).
taxon_code(v2, '110001000101001001', 'scoop (liquid)').
taxon_code(v2, '110001100101001001', scoop).
taxon_code(v2, '110110000100000001', 'crack (egg)').
taxon_code(v2, '111000000100000001', insert).
taxon_code(v2, '111000000100000001', pierce).
taxon_code(v2, '111001000000000000', 'squeeze (in hand, elastic)').
taxon_code(v2, '111001000101001010', fold).
taxon_code(v2, '111001000101001010', unwrap).
taxon_code(v2, '111001000101001010', wrap).
taxon_code(v2, '111001011000000001', 'beat (liquid)').
taxon_code(v2, '111001011000000001', 'mix (liquid)').
taxon_code(v2, '111001011000000001', 'stir (liquid)').
taxon_code(v2, '111001100000000000', 'squeeze (in hand)').
taxon_code(v2, '111001100100001000', flatten).
taxon_code(v2, '111001100100001000', press).
taxon_code(v2, '111001100100001000', squeeze).
taxon_code(v2, '111001100100001000', 'pull apart').
taxon_code(v2, '111001100100001000', 'peel (hand)').
taxon_code(v2, '111001100100000001', chop).
taxon_code(v2, '111001100100000001', cut).
taxon_code(v2, '111001100100000001', mash).
taxon_code(v2, '111001100100000001', peel).
taxon_code(v2, '111001100100000001', scrape).
taxon_code(v2, '111001100100000001', shave).
taxon_code(v2, '111001100100000001', slice).
taxon_code(v2, '111001100100100010', roll).
taxon_code(v2, '111001101000000001', saw).
taxon_code(v2, '111001101000000001', 'cut (2D)').
taxon_code(v2, '111001101000000001', 'slice (2D)').
taxon_code(v2, '111001111000000001', beat).
taxon_code(v2, '111001111000000001', mix).
taxon_code(v2, '111001111000000001', stir).
taxon_code(v2, '111100000100001001', brush).
taxon_code(v2, '111100000100001001', sweep).
taxon_code(v2, '111100000100001001', 'spread (brush)').
taxon_code(v2, '111100001000010001', 'brush (surface)').
taxon_code(v2, '111100001000010001', 'sweep (surface)').
taxon_code(v2, '111100000000001001', grate).

%   What the seed prints and what is used instead (docs/taxonomy.md).

code_correction(v2, [chop, cut, mash, peel, scrape, shave, slice],
                '11100110010000001', '111001100100000001',
                "The worked example of section 4.3.4 prints 17 bits, but it \c
                 builds the code from its substrings '111' (contact, soft, \c
                 continuous), '00' and '11' (active and passive structure), \c
                 '00100' and '00000' (active and passive trajectory) and '1' \c
                 (hand and tool): 3+2+2+5+5+1 = 18 bits. Concatenated they give \c
                 111001100100000001; the print lost one 0 of the run of seven \c
                 zeros. Table 4.2 gives this 18-bit code to chop, cut, slice.").
code_correction(v2, [pour],
                '000000000001 000001', '000000000001000001',
                "Table 4.2 prints the code split in two by a space (a line \c
                 break of the PDF); joined it has 18 bits and decodes to \c
                 non-contact with a 1-DOF revolute active trajectory, which is \c
                 how section 4.3.1 describes pouring. No bit is lost.").
code_correction(v2, [grate],
                '11110000000001001', '111100000000001001',
                "Table 4.2 prints 17 bits. The 17 printed bits do not fix the \c
                 missing one: many single-bit insertions give a valid code. The \c
                 worked example of section 4.3.4, which can be checked against \c
                 its substrings, lost a 0 from its longest run of zeros; \c
                 assuming the same loss here (a 0 dropped from the run of nine \c
                 zeros; every such insertion gives the same code) yields this \c
                 18-bit code, all of whose fields are valid. It remains a \c
                 reconstruction. The leading bits 1111000 (active object \c
                 temporarily deforming, passive not) are as printed, although \c
                 they read oddly for grating.").
code_correction(v1, [rotate, pour],
                '00001000', '00000100',
                "Table 4.1 pairs 'rotate, pour' with 00001000 and \c
                 'shake/sprinkle' with 00000100. Section 4.2.2 orders the bits \c
                 contact, engagement, trajectory, duration, manual, and its \c
                 example (mix and insert share 11001010 as admitting, \c
                 prismatic, continuous motions) puts prismatic at bit 5 and \c
                 revolute at bit 6; so 00001000 is prismatic-only and \c
                 00000100 revolute-only. Rotating is revolute by definition \c
                 and section 4.2.1.4 gives pouring as the example of a \c
                 revolute motion, while version 2 codes sprinkle and shake as \c
                 prismatic: the two rows' labels are swapped, so rotate and \c
                 pour get 00000100.").
code_correction(v1, [shake, sprinkle],
                '00000100', '00001000',
                "The other half of the swap above: shake and sprinkle are \c
                 prismatic (version 2 codes sprinkle as recurrent 1-DOF \c
                 prismatic), so they get 00001000.").

%   FOON motion labels that stand for a taxonomy label of another name.

foon_motion_taxon('remove', 'pick-and-place').          % Table 3.2
foon_motion_taxon('take out', 'pick-and-place').        % Table 3.2
foon_motion_taxon('put inside', 'insert (placing)').    % "put inside ... generalized to pick-and-place"
foon_motion_taxon('crack', 'crack (egg)').              % FOON cracks eggs
foon_motion_taxon('dice', 'cut').                       % Table 3.2, class cut
foon_motion_taxon('whisk', 'beat').                     % Table 3.2, class mix
foon_motion_taxon('screw', 'fasten (screw)').           % Table 3.2, class rotate
