/* tow.h - the one public header of the tug-of-war engine.
 *
 * The data path, one stage per header:
 *   tow_msl.h       .msl text -> parsed muscle description (reader)
 *   tow_model.h     parsed description -> immutable muscle model; the physics
 *   tow_sim.h       models -> simulation (CVODE) -> result, trajectory, .mot files
 * with tow_function.h (curves and excitations) and tow_diag.h (file:line
 * diagnostics) under all of them. The rules check (constraints/) and the
 * tournament (bracket/) sit on top and include only this header. */
#ifndef TOW_H
#define TOW_H

#include "tow_diag.h"
#include "tow_function.h"
#include "tow_msl.h"
#include "tow_model.h"
#include "tow_sim.h"
#include "tow_experiment.h"

#define TOW_VERSION "0.1.0"

#endif
