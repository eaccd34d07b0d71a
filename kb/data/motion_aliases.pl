/*  Motion aliases: Table 3.2 of the dissertation ("super" classes of
    motion verbs taken from FOON, MPII Cooking Activities and
    EPIC-KITCHENS).  Facts only; the queries are in kb/analysis/aliases.pl.

    motion_alias(Alias, Motion): Motion is one of the equivalent motion
    types of alias class Alias, in the table's order.

    Transcription notes (the seed was extracted from a PDF):
      - the table has two rows for `insert` (poke; insert, pierce,
        pick-and-place); they are one class here, in row order;
      - "throw (in, away)" is the two phrasal verbs `throw in` and
        `throw away` (FOON writes the latter as a motion label);
      - the trailing comma of the pick-and-place row is dropped;
      - other qualifiers stay part of the label ('uncover (lid)',
        'turn on (knob)'); aliases.pl matches a bare label to them.
*/

motion_alias(pick, scoop).
motion_alias(pick, 'uncover (lid)').
motion_alias(pick, take).
motion_alias(pick, 'take out').
motion_alias(place, sprinkle).
motion_alias(place, pour).
motion_alias(place, 'cover (lid)').
motion_alias(place, put).
motion_alias(place, insert).
motion_alias(place, 'throw in').
motion_alias(place, 'throw away').
motion_alias('pick-and-place', 'pick-and-place').
motion_alias('pick-and-place', move).
motion_alias('pick-and-place', 'take out').
motion_alias('pick-and-place', remove).
motion_alias('pick-and-place', empty).
motion_alias(shake, shake).
motion_alias(shake, sprinkle).
motion_alias(shake, spice).
motion_alias(insert, poke).
motion_alias(insert, insert).
motion_alias(insert, pierce).
motion_alias(insert, 'pick-and-place').
motion_alias(mix, beat).
motion_alias(mix, mix).
motion_alias(mix, stir).
motion_alias(mix, whisk).
motion_alias(cook, cook).
motion_alias(cook, bake).
motion_alias(cook, heat).
motion_alias(cook, blend).
motion_alias(cook, fry).
motion_alias(cut, chop).
motion_alias(cut, cut).
motion_alias(cut, dice).
motion_alias(cut, slice).
motion_alias(cut, 'cut off ends').
motion_alias(rotate, twist).
motion_alias(rotate, 'turn on (knob)').
motion_alias(rotate, 'adjust (knob)').
motion_alias(rotate, screw).
motion_alias(press, 'turn on (button)').
motion_alias(press, 'adjust (button)').
motion_alias(deform, knead).
motion_alias(deform, squeeze).
motion_alias(deform, roll).
motion_alias(deform, shape).
motion_alias(deform, 'tuck ends').
motion_alias(deform, fold).
motion_alias(deform, wrap).
motion_alias(deform, 'take apart').
motion_alias(deform, 'pull apart').
motion_alias(deform, 'rip open').
