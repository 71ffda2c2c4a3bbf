/* osim_export.c - the OpenSim model of a simulation's muscles
 * (tow_match.h): `tow export-osim`, the same muscles on the same sides as
 * `tow simulate` puts them, so the model's names are the .mot columns. */
#include "tow_match.h"

char *tow_simulation_osim(const tow_simulation *s)
{
    return tow_osim_text(s->side[0], s->side[1]);
}
