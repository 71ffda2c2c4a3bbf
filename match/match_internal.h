/* match_internal.h - the parts of a match (private to match/).
 *   match.c       the decision chain, the mirror, the pull, the public entry point
 *   match_runs.c  the simulations: the failure chain and the certification ladder */
#ifndef TOW_MATCH_INTERNAL_H
#define TOW_MATCH_INTERNAL_H

#include "tow_match.h"

/* Simulate left (muscle 1) against right until the numbers of out can
 * decide the match: ok, replayed, failure, failure_rule, runs, the decided
 * run's tolerance, solver and bounds, certain, x1, x_dot1, x integral,
 * excitation integrals, peaks, support hits, steps and the trajectory.
 * At least min_replays certification replays are played (0 for a match:
 * only those its verdict needs). Never fails: when every attempt fails,
 * failure_rule says who is blamed. */
void match_run(const tow_bracket_entry *left, const tow_bracket_entry *right,
               int with_trajectory, int min_replays, tow_match_result *out);

#endif
