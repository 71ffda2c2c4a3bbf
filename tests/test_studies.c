/* test_studies.c - the workflows the front ends call (issue 28 item 2):
 * design/ratio_study.c, design/sweep_study.c, design/design_job.c,
 * match/simulate.c and entry/check_run.c, against what the lab and the SPEC
 * fix without the code under test: the lab's ratios and motions, l0 =
 * (lsT + l0) / (1 + lsT/l0), the path 0.3 m - x and the supports at
 * |x| = 0.3 m (SPEC 1), the 1e-6 m tie band and mirror symmetry (SPEC 5). */
#include "testutil.h"
#include "rules_fixture.h"
#include "tow_design.h"
#include "tow_study.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define HOUSE TOW_SOURCE_ROOT "/constraints/house.msl"
#define ENTRIES TOW_SOURCE_ROOT "/entries"

/* ---- Ratio studies ---------------------------------------------------------- */

static void ratio_defaults_are_the_labs(void **state)
{
    (void)state;
    tow_ratio_study_options iso, kin;
    tow_ratio_study_defaults(&iso, "isometric", 1);
    tow_ratio_study_defaults(&kin, "isokinetic", 0);
    static const double lab_iso[] = {0.5, 1, 2, 4, 8}, lab_kin[] = {0.5, 1, 2};
    assert_int_equal(iso.ratio_count, 5);
    assert_int_equal(kin.ratio_count, 3);
    for (int i = 0; i < 5; i++)
        assert_true(iso.ratios[i] == lab_iso[i]);
    for (int i = 0; i < 3; i++)
        assert_true(kin.ratios[i] == lab_kin[i]);
    assert_int_equal(iso.opt.motion, TOW_MOTION_FIXED);
    assert_true(iso.opt.start_m == 0.0);
    assert_int_equal(kin.opt.motion, TOW_MOTION_SPEED);
    assert_true(kin.opt.speed_m_s == 0.1 && kin.opt.start_m == -0.05);
    assert_null(iso.muscle_file);
}

static void ratio_check_keeps_the_block_on_the_path(void **state)
{
    (void)state;
    tow_ratio_study_options o;
    char msg[256];
    tow_ratio_study_defaults(&o, "isokinetic", 0);
    assert_int_equal(tow_ratio_study_check(&o, msg, sizeof msg), 0);
    /* From -0.05 m at 0.1 m/s the block is at 0.25 m after 3 s, 0.3 m after 3.5 s:
     * the muscle's path 0.3 m - x would be gone. */
    o.opt.duration_s = 3.0;
    assert_int_equal(tow_ratio_study_check(&o, msg, sizeof msg), 0);
    o.opt.duration_s = 3.5;
    assert_int_equal(tow_ratio_study_check(&o, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "keep |x| < 0.3 m"));
    tow_ratio_study_defaults(&o, "isometric", 1);
    o.opt.start_m = -0.3;
    assert_int_equal(tow_ratio_study_check(&o, msg, sizeof msg), -1);
    o.opt.start_m = 0.0;
    o.opt.rtol = 0.0;
    assert_int_equal(tow_ratio_study_check(&o, msg, sizeof msg), -1);
    assert_string_equal(msg, "--rtol and --atol must be > 0");
    tow_ratio_study_defaults(&o, "isometric", 1);
    o.opt.sample_interval_s = 2 * o.opt.duration_s;
    assert_int_equal(tow_ratio_study_check(&o, msg, sizeof msg), -1);
}

static void ratio_list_names_files_once(void **state)
{
    (void)state;
    tow_ratio_study_options o;
    char msg[256];
    tow_ratio_study_defaults(&o, "isometric", 1);
    assert_int_equal(tow_ratio_study_parse_ratios(&o, "3,0.25", msg, sizeof msg), 0);
    assert_int_equal(o.ratio_count, 2);
    assert_true(o.ratios[0] == 3 && o.ratios[1] == 0.25);
    assert_int_equal(tow_ratio_study_parse_ratios(&o, "1,2,1", msg, sizeof msg), -1);
    assert_string_equal(msg, "--ratios lists 1 twice");
    assert_int_equal(tow_ratio_study_parse_ratios(&o, "1,0", msg, sizeof msg), -1);
    assert_int_equal(tow_ratio_study_parse_ratios(&o, "1,x", msg, sizeof msg), -1);
    assert_int_equal(tow_ratio_study_parse_ratios(&o, ",", msg, sizeof msg), -1);
    assert_int_equal(o.ratio_count, 2);     /* a refused list leaves the count */
}

static void ratio_study_lays_out_its_files(void **state)
{
    (void)state;
    tow_ratio_study_options o;
    tow_ratio_study_defaults(&o, "isometric", 1);
    o.ratios[0] = 2.0;
    o.ratio_count = 1;
    o.opt.duration_s = 0.05;
    tow_ratio_study s;
    tow_diag_list d = {0};
    assert_int_equal(tow_ratio_study_init(&s, &o, &d), 0);
    assert_int_equal(tow_ratio_study_run_next(&s, &d), 0);
    assert_int_equal(s.done, 1);
    /* lsT + l0 = 0.3 m at lsT/l0 = 2: l0 = 0.1 m, lsT = 0.2 m. */
    assert_close(s.res[0].optimal_fiber_length_m, 0.1, 1e-15);
    assert_close(s.res[0].tendon_slack_length_m, 0.2, 1e-15);
    char name[64];
    tow_ratio_study_mot_name(&s, 0, name, sizeof name);
    assert_string_equal(name, "isometric_ratio_2.mot");
    char *csv = tow_ratio_study_csv(&s);
    assert_non_null(csv);
    assert_true(!strncmp(csv, "ratio,l0_m,lsT_m,", 17));
    const char *row = strchr(csv, '\n') + 1;
    assert_true(!strncmp(row, "2,0.1,0.2,", 10));
    assert_non_null(strstr(row, ",isometric_ratio_2.mot\n"));
    assert_null(strchr(strchr(row, '\n') + 1, '\n'));   /* one row per ratio run */
    char *mot = tow_ratio_study_mot_text(&s, 0);
    assert_non_null(mot);
    assert_true(!strncmp(mot, "muscle_2_isometric_ratio_2\n", 27));
    assert_non_null(strstr(mot, "endheader\n"));
    free(mot);
    free(csv);
    tow_ratio_study_free(&s);
    tow_diag_free(&d);
}

/* ---- Sweeps ------------------------------------------------------------------- */

static void sweep_param_parses_name_lo_hi_n(void **state)
{
    (void)state;
    tow_sweep_study_options o;
    memset(&o, 0, sizeof o);
    char msg[512];
    assert_int_equal(tow_sweep_study_parse_param("optimal_fiber_length=0.05:0.2:16", &o, msg,
                                                 sizeof msg), 0);
    assert_int_equal(o.param, TOW_SWEEP_OPTIMAL_FIBER_LENGTH);
    assert_true(o.lo == 0.05 && o.hi == 0.2 && o.n == 16);
    assert_int_equal(tow_sweep_study_parse_param("max_force=1:2:1000", &o, msg, sizeof msg), 0);
    assert_int_equal(o.n, TOW_SWEEP_STUDY_MAX_POINTS);
    assert_int_equal(tow_sweep_study_parse_param("max_force=1:2:1001", &o, msg, sizeof msg), -1);
    assert_int_equal(tow_sweep_study_parse_param("max_force=1:2:0", &o, msg, sizeof msg), -1);
    assert_int_equal(tow_sweep_study_parse_param("max_force=1:2", &o, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "expected LO:HI:N"));
    assert_int_equal(tow_sweep_study_parse_param("colour=1:2:3", &o, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "'colour' is not a sweepable parameter; use one of max_force"));
    assert_int_equal(tow_sweep_study_parse_param("=1:2:3", &o, msg, sizeof msg), -1);
}

static void sweep_verdict_has_the_tie_band(void **state)
{
    (void)state;
    assert_string_equal(tow_sweep_verdict(1e-6), "tie");
    assert_string_equal(tow_sweep_verdict(-1e-6), "tie");
    assert_string_equal(tow_sweep_verdict(0.0), "tie");
    assert_string_equal(tow_sweep_verdict(1.5e-6), "entry");
    assert_string_equal(tow_sweep_verdict(-1.5e-6), "opponent");
}

/* The house against itself: a tie by mirror symmetry, as submitted and at
 * its own value of the parameter; and a value outside what the entry can
 * take fails before any match. */
static void sweep_study_of_a_mirror_match(void **state)
{
    (void)state;
    tow_sweep_study_options o = {.entry_file = HOUSE, .opponent_file = HOUSE,
                                 .rules_file = TOW_SOURCE_ROOT "/constraints/rules.txt",
                                 .coupled = 1};
    char msg[256];
    tow_sweep_study s;
    tow_diag_list d = {0};
    assert_int_equal(tow_sweep_study_parse_param("tendon_slack_length=0.1:0.1:1", &o, msg,
                                                 sizeof msg), 0);
    assert_int_equal(tow_sweep_study_init(&s, &o, &d), 0);
    double own = s.own_value;
    tow_sweep_study_free(&s);
    o.lo = o.hi = own;
    assert_int_equal(tow_sweep_study_init(&s, &o, &d), 0);
    assert_int_equal(tow_sweep_study_run(&s, &d), 0);
    assert_true(fabs(s.own_x_final_m) <= 1e-9);
    assert_true(fabs(s.rows[0].match.margin_m) <= 1e-9);
    assert_true(s.rows[0].match.value == own);
    assert_int_equal(s.rows[0].legal, 1);
    char *csv = tow_sweep_study_csv(&s);
    assert_non_null(strstr(csv, ",1,"));         /* within_rules */
    assert_non_null(strstr(csv, ",tie\n"));
    free(csv);
    tow_sweep_study_free(&s);
    tow_diag_free(&d);
    assert_int_equal(tow_sweep_study_parse_param("pennation_angle=0:200:3", &o, msg, sizeof msg), 0);
    assert_int_equal(tow_sweep_study_init(&s, &o, &d), TOW_SWEEP_STUDY_FAILED);
    assert_true(d.count > 0);
    tow_sweep_study_free(&s);
    tow_diag_free(&d);
}

/* ---- One simulation ------------------------------------------------------------- */

static void simulation_check_knows_the_supports(void **state)
{
    (void)state;
    tow_simulation_options o;
    char msg[256];
    tow_simulation_defaults(&o);
    o.sim.motion = TOW_MOTION_FREE;
    o.sim.start_m = 0.3;            /* a face against the support: allowed */
    assert_int_equal(tow_simulation_check(&o, msg, sizeof msg), 0);
    o.sim.start_m = -0.31;
    assert_int_equal(tow_simulation_check(&o, msg, sizeof msg), -1);
    assert_string_equal(msg, "--start must be within the supports, |x0| <= 0.3 m");
    o.sim.motion = TOW_MOTION_FIXED;  /* a prescribed motion is not held by the supports */
    assert_int_equal(tow_simulation_check(&o, msg, sizeof msg), 0);
    o.sim.duration_s = 0;
    assert_int_equal(tow_simulation_check(&o, msg, sizeof msg), -1);
}

static void simulation_of_a_mirror_match_is_a_tie(void **state)
{
    (void)state;
    tow_simulation_options o;
    tow_simulation_defaults(&o);
    o.files[0] = HOUSE;
    o.files[1] = HOUSE;
    o.file_count = 2;
    o.sim.passive_on = 0;
    o.sim.sample_interval_s = 0.01;
    tow_simulation s;
    tow_diag_list d = {0};
    assert_int_equal(tow_simulation_load(&s, &o, &d), 0);
    assert_non_null(s.side[0]);
    assert_non_null(s.side[1]);
    assert_int_equal(tow_simulation_run(&s, &d), 0);
    assert_true(fabs(s.result.x_final_m) <= TOW_MATCH_TIE_X_M);
    char *text = tow_simulation_json(&s);
    assert_non_null(text);
    json_t *j = json_loads(text, 0, NULL);
    assert_non_null(j);
    assert_string_equal(json_string_value(json_object_get(j, "winner_side")), "tie");
    assert_true(json_real_value(json_object_get(j, "x1")) == s.result.x_final_m);
    assert_string_equal(json_string_value(json_object_get(json_object_get(j, "left"), "name")),
                        s.side[0]->name);
    assert_false(json_object_get(j, "passive") == json_true());
    json_decref(j);
    free(text);
    char *mot = tow_simulation_mot(&s);
    assert_non_null(mot);
    char title[2 * TOW_NAME_MAX + 8];
    snprintf(title, sizeof title, "%s_vs_%s\n", s.side[0]->name, s.side[1]->name);
    assert_true(!strncmp(mot, title, strlen(title)));
    free(mot);
    tow_simulation_free(&s);
    /* one file with one muscle goes right unless asked */
    o.file_count = 1;
    assert_int_equal(tow_simulation_load(&s, &o, &d), 0);
    assert_null(s.side[0]);
    assert_non_null(s.side[1]);
    tow_simulation_free(&s);
    tow_diag_free(&d);
}

/* ---- The design job ----------------------------------------------------------------- */

static void design_job_over_one_opponent(void **state)
{
    (void)state;
    tow_design_job_options o;
    tow_design_job_options_default(&o);
    assert_int_equal(o.evals, TOW_DESIGN_EVALS_DEFAULT);
    assert_true(o.seed == 1);
    o.against[0] = HOUSE;
    o.against_count = 1;
    o.evals = 7;
    o.seed = 42;
    o.variants = 2;
    tow_design_job job;
    tow_diag_list d = {0};
    assert_int_equal(tow_design_job_init(&job, &o, &rules, &d), 0);
    /* against given: no archetypes unless asked */
    assert_int_equal(job.train.count, 1);
    assert_int_equal(job.validate.count, 0);
    assert_int_equal(job.problem.opponent_count, 1);
    assert_ptr_equal(job.problem.space, &job.space);
    assert_int_equal(job.problem.variants, 2);
    assert_true(job.problem.variant_seed == 42);
    assert_int_equal(job.search.evals, 7);
    assert_true(job.search.seed == 42);
    tow_design_job_free(&job);
    /* a validation field without a legal entry */
    char dir[4096];
    assert_non_null(mkdtemp(tow_test_tmp_path(dir, sizeof dir, "tow_studies_XXXXXX")));
    o.validate[0] = dir;
    o.validate_count = 1;
    assert_int_equal(tow_design_job_init(&job, &o, &rules, &d), TOW_DESIGN_JOB_NO_VALIDATE);
    tow_design_job_free(&job);
    rmdir(dir);
    tow_diag_free(&d);
}

/* ---- tow check over a folder ------------------------------------------------------------ */

static void check_run_over_the_sample_entries(void **state)
{
    (void)state;
    char *args[] = {(char *)ENTRIES, (char *)"nothere.msl"};
    tow_check_run run;
    tow_diag_list d = {0};
    const char *bad;
    tow_scan scan;
    assert_int_equal(tow_entry_scan(ENTRIES, &scan, &d), 0);
    int n = scan.entrant_count;
    tow_scan_free(&scan);
    assert_int_equal(tow_check_run_args(&run, args, 2, &rules, &bad, &d), 0);
    assert_int_equal(run.count, n + 1);       /* the sample entries, then the missing file */
    assert_int_equal(run.skipped_count, 0);
    for (int i = 0; i < n; i++)
        assert_true(run.entries[i].report.valid);
    assert_true(run.entries[n].report.read_failed);
    assert_int_equal(run.any_unreadable, 1);
    char *json = tow_check_run_json(&run);
    json_t *j = json_loads(json, 0, NULL);
    assert_int_equal(json_array_size(j), (size_t)n + 1);
    json_decref(j);
    free(json);
    tow_check_run_free(&run);
    char dir[4096];
    assert_non_null(mkdtemp(tow_test_tmp_path(dir, sizeof dir, "tow_studies_XXXXXX")));
    args[0] = dir;
    assert_int_equal(tow_check_run_args(&run, args, 1, &rules, &bad, &d), TOW_CHECK_RUN_EMPTY);
    assert_ptr_equal(bad, dir);
    tow_check_run_free(&run);
    rmdir(dir);
    tow_diag_free(&d);
}

/* ---- Whom an entry meets outside a competition ---------------------------------- */

/* The house muscle first, then the folder's entrants in name order, less
 * the file being edited (by path) and the entry studied (by bytes), cut
 * at max_count; one file instead of a folder; an illegal one refused. */
static void opponents_are_the_house_then_the_folder(void **state)
{
    (void)state;
    tow_diag_list d = {0};
    tow_opponents o;
    char sha[TOW_SHA256_HEX_SIZE];
    assert_int_equal(tow_sha256_file(ENTRIES "/sprinter.msl", 1L << 20, sha), 0);
    tow_opponents_options oo = {.house_path = HOUSE, .against = ENTRIES, .rules = &rules,
                                .skip_path = ENTRIES "/../entries/feather.msl",
                                .skip_sha256 = sha};
    assert_int_equal(tow_opponents_load(&oo, &o, &d), 0);
    assert_int_equal(o.count, 1 + 10 - 2);
    assert_string_equal(o.list[0].id, o.house.id);
    assert_ptr_equal(o.list[0].muscle, &o.house_model);
    static const char *const want[] = {"alternator", "early_bird", "longfiber", "pennate30",
                                       "quickfire", "slowtwitch", "spline_pulse", "steady"};
    for (int k = 1; k < o.count; k++)
        assert_string_equal(o.list[k].id, want[k - 1]);
    tow_opponents_free(&o);
    oo.max_count = 3;
    assert_int_equal(tow_opponents_load(&oo, &o, &d), 0);
    assert_int_equal(o.count, 4);
    assert_string_equal(o.list[3].id, "longfiber");
    tow_opponents_free(&o);
    tow_opponents_options one = {.house_path = HOUSE, .against = ENTRIES "/steady.msl",
                                 .rules = &rules};
    assert_int_equal(tow_opponents_load(&one, &o, &d), 0);
    assert_int_equal(o.count, 2);
    assert_string_equal(o.list[1].id, "steady");
    tow_opponents_free(&o);
    /* F0 2000 N x l0 10 cm over 35 N/cm^2 is past the volume cap. */
    char dir[4096], path[4200];
    assert_non_null(mkdtemp(tow_test_tmp_path(dir, sizeof dir, "tow_opponents_XXXXXX")));
    snprintf(path, sizeof path, "%s/strong.msl", dir);
    char *text;
    long len;
    char err[200];
    assert_int_equal(tow_read_file(ENTRIES "/steady.msl", 1L << 20, &text, &len, err,
                                   sizeof err), 0);
    char *at = strstr(text, "\nmax_force 350 ");
    assert_non_null(at);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "%.*s\nmax_force 2000 %s", (int)(at - text), text, at + strlen("\nmax_force 350 "));
    fclose(f);
    free(text);
    tow_diag_free(&d);
    one.against = path;
    assert_int_equal(tow_opponents_load(&one, &o, &d), -1);
    int told = 0;
    for (int i = 0; i < d.count; i++)
        told |= strstr(d.items[i].message, "this opponent cannot play") != NULL;
    assert_true(told);
    tow_opponents_free(&o);
    unlink(path);
    rmdir(dir);
    tow_diag_free(&d);
}

/* Only each entry's first match keeps its trajectory when asked, and
 * every match is the match the seam plays alone, bit for bit: two entries
 * (the house muscle and the first sample) against the next two. */
static void study_keeps_the_first_trajectory_only(void **state)
{
    (void)state;
    tow_diag_list d = {0};
    tow_opponents o;
    tow_opponents_options oo = {.house_path = HOUSE, .against = ENTRIES, .rules = &rules,
                                .max_count = 3};
    assert_int_equal(tow_opponents_load(&oo, &o, &d), 0);
    assert_int_equal(o.count, 4);
    tow_study st[2];
    tow_study_options so = {.field = o.list + 2, .field_count = 2, .threads = 2,
                            .with_trajectory = 1, .trajectory_first_only = 1};
    assert_int_equal(tow_study_entries(o.list, 2, &so, st, &d), 0);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(st[i].match_count, 2);
        for (int k = 0; k < 2; k++) {
            const tow_study_match *m = &st[i].matches[k];
            assert_ptr_equal(m->opponent, &o.list[2 + k]);
            assert_true((m->result.trajectory.count > 0) == (k == 0));
            tow_match_result alone;
            tow_match_play(&o.list[i], &o.list[2 + k], 0, &alone);
            assert_true(alone.x1_m == m->result.x1_m);
            tow_match_result_free(&alone);
        }
    }
    tow_study_free_all(st, 2);
    tow_opponents_free(&o);
    tow_diag_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ratio_defaults_are_the_labs),
        cmocka_unit_test(ratio_check_keeps_the_block_on_the_path),
        cmocka_unit_test(ratio_list_names_files_once),
        cmocka_unit_test(ratio_study_lays_out_its_files),
        cmocka_unit_test(sweep_param_parses_name_lo_hi_n),
        cmocka_unit_test(sweep_verdict_has_the_tie_band),
        cmocka_unit_test(sweep_study_of_a_mirror_match),
        cmocka_unit_test(simulation_check_knows_the_supports),
        cmocka_unit_test(simulation_of_a_mirror_match_is_a_tie),
        cmocka_unit_test(design_job_over_one_opponent),
        cmocka_unit_test(check_run_over_the_sample_entries),
        cmocka_unit_test(opponents_are_the_house_then_the_folder),
        cmocka_unit_test(study_keeps_the_first_trajectory_only),
    };
    return cmocka_run_group_tests(tests, rules_setup, rules_teardown);
}
