/* tow.h - the one public header of the tug-of-war engine.
 *
 * The data path, one stage per header:
 *   tow_msl.h       .msl text -> parsed muscle description (reader, msl/)
 *   tow_model.h     parsed description -> immutable muscle model; the physics
 *   tow_sim.h       models -> simulation (CVODE) -> result, trajectory, .mot files
 *   tow_experiment.h the lab's experiments on one muscle (isometric, isokinetic, ...)
 * with tow_function.h (curves and excitations, function/) and tow_diag.h
 * (file:line diagnostics, util/) under all of them. The layers above
 * (constraints/, entry/, match/, bracket/, ... in the order of the Makefile's
 * LAYERS) include this header for the engine, and besides it the headers of
 * their own and lower layers only: each folder is compiled with the -I paths
 * of itself and the layers below it, so reaching up does not build. */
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
