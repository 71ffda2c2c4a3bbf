/* design_metagame.c - iterated best responses over a population
 * (tow_design.h): the question a class asks after the tournament, "what
 * beats the best designs?".
 *
 * Each round runs the design search against the population as it stands
 * (every initial member and every earlier round's design), adds the answer
 * to the population, and ranks everyone in a league. Two ways to design:
 *   population  worst case over the whole population: a design must beat
 *               everything before it (the round fails, and says so, when it
 *               cannot);
 *   fictitious  fictitious play: the mean pull over the history, the initial
 *               population counting as one strategy (each member weighted
 *               1 / its size) and every earlier design as one.
 * What a round claims is measured on the file it wrote, as written: its
 * smallest pull against the members it was designed against, and whether
 * that is a win against all of them. A round's seed is the user's seed plus
 * the round number minus one, so a run is reproducible round by round. */
#include "tow_design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *tow_metagame_mode_name(tow_metagame_mode m)
{
    switch (m) {
    case TOW_META_POPULATION: return "population";
    case TOW_META_FICTITIOUS: return "fictitious";
    }
    return "?";
}

int tow_metagame_mode_parse(const char *word, tow_metagame_mode *out)
{
    for (int m = TOW_META_POPULATION; m <= TOW_META_FICTITIOUS; m++)
        if (!strcmp(word, tow_metagame_mode_name((tow_metagame_mode)m))) {
            *out = (tow_metagame_mode)m;
            return 0;
        }
    return -1;
}

/* The league of the whole population after a round: standings with each
 * member's worst and mean pull from the league's margin matrix. */
static int rank_population(const tow_design_field *pop, int threads, tow_metagame_round *rd)
{
    tow_league lg;
    memset(&lg, 0, sizeof lg);
    tow_bracket_run_options run;
    memset(&run, 0, sizeof run);
    run.threads = threads > 0 ? threads : 1;
    run.play = tow_match_play_fn;
    if (tow_league_run(&lg, pop->entries, pop->count, &run, 0) != 0) {
        tow_league_free(&lg);
        return -1;
    }
    int n = pop->count;
    rd->standings = calloc((size_t)n, sizeof *rd->standings);
    if (!rd->standings) {
        tow_league_free(&lg);
        return -1;
    }
    rd->standing_count = n;
    for (int k = 0; k < n; k++) {
        const tow_league_standing *ls = &lg.standings[k];
        tow_metagame_standing *st = &rd->standings[k];
        st->member = ls->entry;
        st->points = ls->points;
        st->wins = ls->wins;
        st->rank = ls->rank;
        double worst = INFINITY, sum = 0.0;
        for (int j = 0; j < n; j++) {
            if (j == ls->entry)
                continue;
            double pull = lg.pull_m[(size_t)ls->entry * n + j];
            worst = fmin(worst, pull);
            sum += pull;
        }
        st->worst_pull_m = n > 1 ? worst : 0.0;
        st->mean_pull_m = n > 1 ? sum / (n - 1) : 0.0;
    }
    tow_league_free(&lg);
    return 0;
}

/* The comment at the top of a round's design. */
static char *round_comment(const tow_metagame_round *rd, const tow_metagame_options *opt,
                           const char *id)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return NULL;
    fprintf(f, "   %s - round %d of `tow metagame` (mode %s, see docs/design.md).\n"
               "   Designed against the %d members before it: as written it pulls at least\n"
               "   %+.6f m against each (%d of %d won, mean %+.6f m); %s.\n"
               "   Seed %lu, budget %ld evaluations, %ld used.\n",
            id, rd->round, tow_metagame_mode_name(opt->mode), rd->before_count, rd->worst_pull_m,
            rd->wins, rd->before_count, rd->mean_pull_m,
            rd->ok ? "it beats every one of them" : "it does NOT beat every one of them",
            opt->search.seed + (unsigned long)rd->round - 1, opt->search.evals, rd->evals);
    if (fclose(f) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

/* One round: design against the population, add the answer, rank. */
static int play_round(tow_design_field *pop, const tow_design_problem *template,
                      const tow_metagame_options *opt, int round, tow_design_point *previous,
                      int have_previous, tow_metagame_round *rd, tow_diag_list *diag)
{
    int before = pop->count, rc = -1;
    double *weights = NULL;
    char *comment = NULL, *text = NULL;
    tow_design_result *res = calloc(1, sizeof *res);
    if (!res)
        return -1;
    memset(rd, 0, sizeof *rd);
    rd->round = round;
    rd->before_count = before;
    rd->previous_vs_new_m = NAN;
    tow_design_field_finish(pop);

    tow_design_problem pb = *template;
    pb.opponents = pop->entries;
    pb.opponent_count = before;
    if (opt->mode == TOW_META_FICTITIOUS) {
        /* The initial population is one strategy of the history, each
         * earlier design another: weights 1 / initial for its members. */
        int initial = before - (round - 1);
        weights = malloc((size_t)before * sizeof *weights);
        if (!weights)
            goto done;
        for (int i = 0; i < before; i++)
            weights[i] = i < initial ? 1.0 / initial : 1.0;
        pb.weights = weights;
        pb.objective = TOW_DESIGN_OBJ_MEAN;
    }
    char id[TOW_ENTRY_ID_MAX], file[TOW_ENTRY_ID_MAX + 8];
    snprintf(id, sizeof id, "%.40s_r%02d", template->name ? template->name : "designed", round);
    pb.name = id;

    tow_design_options so = opt->search;
    so.seed = opt->search.seed + (unsigned long)(round - 1);
    pb.variant_seed = (uint64_t)so.seed;
    char start_name[1][TOW_DESIGN_START_NAME_MAX] = {"previous round's design"};
    if (opt->warm_start && have_previous) {
        so.starts = previous;
        so.start_names = start_name;
        so.start_count = 1;
    }
    if (tow_design_run(&pb, &so, res, diag) != 0)
        goto done;

    /* The claim, on the file as written against the members before it. */
    const tow_design_eval *e = &res->best_eval;
    rd->objective = e->objective;
    rd->worst_pull_m = e->nominal_worst_pull_m;
    rd->wins = e->wins;
    rd->evals = res->evals;
    double sum = 0.0;
    rd->worst_opponent = 0;
    for (int i = 0; i < before; i++) {
        sum += e->nominal_pull_m[i];
        if (e->nominal_pull_m[i] < e->nominal_pull_m[rd->worst_opponent])
            rd->worst_opponent = i;
    }
    rd->mean_pull_m = before > 0 ? sum / before : 0.0;
    rd->ok = rd->worst_pull_m > TOW_MATCH_TIE_X_M && rd->wins == before;
    if (round > 1)          /* the engine mirrors exactly: the old design's pull is -ours */
        rd->previous_vs_new_m = -e->nominal_pull_m[before - 1];

    comment = round_comment(rd, opt, id);
    text = comment ? tow_design_msl_text(&res->best, id, comment) : NULL;
    if (!text)
        goto done;
    snprintf(file, sizeof file, "%s.msl", id);
    char source[32];
    snprintf(source, sizeof source, "round %d", round);
    int added = tow_design_field_add_text(pop, template->space->rules, id, file, text, source, diag);
    if (added != 0) {
        if (added > 0)
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                         "metagame: internal error: round %d's design does not pass the check",
                         round);
        goto done;
    }
    rd->member = pop->count - 1;
    tow_design_field_finish(pop);
    *previous = res->best;
    if (rank_population(pop, template->threads, rd) != 0)
        goto done;
    rc = 0;
done:
    if (rc != 0 && !diag->error_count)
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "metagame: out of memory in round %d", round);
    tow_design_result_free(res);
    free(res);
    free(weights);
    free(comment);
    free(text);
    return rc;
}

int tow_metagame_run(tow_design_field *pop, const tow_design_problem *template,
                     const tow_metagame_options *opt, tow_metagame_round_fn on_round,
                     void *ctx, tow_metagame_result *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    out->initial_count = pop->count;
    if (opt->rounds < 1 || pop->count < 1) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                     "metagame: needs at least one round and one member of the population");
        return -1;
    }
    out->rounds = calloc((size_t)opt->rounds, sizeof *out->rounds);
    tow_design_point *previous = malloc(sizeof *previous);
    if (!out->rounds || !previous) {
        free(previous);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "metagame: out of memory");
        return -1;
    }
    int rc = 0;
    for (int r = 1; r <= opt->rounds; r++) {
        tow_metagame_round *rd = &out->rounds[r - 1];
        if (play_round(pop, template, opt, r, previous, r > 1, rd, diag) != 0) {
            free(rd->standings);
            rd->standings = NULL;
            rc = -1;
            break;
        }
        out->round_count = r;
        if (on_round)
            on_round(rd, pop, ctx);
    }
    free(previous);
    return rc;
}

void tow_metagame_result_free(tow_metagame_result *r)
{
    if (!r)
        return;
    for (int i = 0; i < r->round_count; i++)
        free(r->rounds[i].standings);
    free(r->rounds);
    memset(r, 0, sizeof *r);
}
