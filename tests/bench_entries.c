/* bench_entries.c - write N random legal entries as .msl files (the same
 * generator as bench_match and bench_sweep), for the league and
 * tournament benchmarks. Usage: bench_entries DIR N [SEED] */
#include "random_entry.h"

#include <stdio.h>
#include <stdlib.h>

static const char *format_name(tow_fn_kind k)
{
    return k == TOW_FN_STEP ? "step_function" : k == TOW_FN_LINEAR ? "linear" : "spline_fit";
}

static int write_entry(const char *path, const char *name, const tow_muscle *m)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "/* %s: a random legal entry (tests/bench_entries.c) */\n"
               "beginmuscle %s\n"
               "max_force %.17g\noptimal_fiber_length %.17g\ntendon_slack_length %.17g\n"
               "pennation_angle %.17g\ntimescale %.17g\nactivation_timeconstant %.17g\n"
               "deactivation_timeconstant %.17g\nmuscle_model 7\nexcitation_format %s\n"
               "beginexcitation time\n",
            name, name, m->max_force_N, m->optimal_fiber_length_m, m->tendon_slack_length_m,
            m->pennation_angle_rad * 180.0 / M_PI, m->timescale_s, m->tau_act_s, m->tau_deact_s,
            format_name(m->excitation.kind));
    for (int i = 0; i < m->excitation.n; i++)
        fprintf(f, "(%.17g, %.17g)\n", m->excitation.x[i], m->excitation.y[i]);
    fprintf(f, "endexcitation\nendmuscle\n");
    return fclose(f);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_entries DIR N [SEED]\n");
        return 2;
    }
    int n = atoi(argv[2]);
    rnd_state r = {argc > 3 ? strtoull(argv[3], NULL, 10) : 777ull};
    for (int i = 0; i < n; i++) {
        char name[32], path[4096];
        snprintf(name, sizeof name, "r%04d", i);
        snprintf(path, sizeof path, "%s/%s.msl", argv[1], name);
        tow_muscle m;
        random_legal_muscle(&m, name, &r);
        if (write_entry(path, name, &m)) {
            fprintf(stderr, "bench_entries: cannot write %s\n", path);
            return 1;
        }
        tow_muscle_free(&m);
    }
    return 0;
}
