/* msl_write.c - one muscle of a parsed file as a file of its own (tow_entry.h).
 *
 * `tow submit FILE.msl:NAME` stores one muscle of a whole model. What is
 * stored must be what was checked, and alone it must build the same muscle:
 * so the muscle is written out with everything it inherits from
 * defaultmuscle made explicit, its curves with their points and kinds, its
 * named functions beside it, and numbers in the shortest form that reads
 * back to the same double. Display keywords, attachment points and wrap
 * objects are left out: the engine uses none of them. The caller judges
 * the text it gets (tow_entry_load_alone), and compares the muscle it
 * builds with the original's. */
#include "tow_entry.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* The number fields of a muscle and their keywords, in the order written. */
static const struct {
    size_t offset;              /* the tow_msl_number in tow_msl_muscle */
    const char *keyword;        /* as in a file */
} scalars[] = {
    {offsetof(tow_msl_muscle, muscle_model), "muscle_model"},
    {offsetof(tow_msl_muscle, max_force), "max_force"},
    {offsetof(tow_msl_muscle, optimal_fiber_length), "optimal_fiber_length"},
    {offsetof(tow_msl_muscle, tendon_slack_length), "tendon_slack_length"},
    {offsetof(tow_msl_muscle, pennation_angle), "pennation_angle"},
    {offsetof(tow_msl_muscle, max_contraction_velocity), "max_contraction_velocity"},
    {offsetof(tow_msl_muscle, timescale), "timescale"},
    {offsetof(tow_msl_muscle, activation_timeconstant), "activation_timeconstant"},
    {offsetof(tow_msl_muscle, deactivation_timeconstant), "deactivation_timeconstant"},
    {offsetof(tow_msl_muscle, damping), "damping"},
    {offsetof(tow_msl_muscle, activation1), "activation1"},
    {offsetof(tow_msl_muscle, activation2), "activation2"},
};
#define SCALARS ((int)(sizeof scalars / sizeof scalars[0]))

/* What the curve fields of a muscle are called in a file. */
typedef struct {
    size_t offset;              /* the tow_msl_curve in tow_msl_muscle */
    const char *begin, *end;    /* inline block keywords */
    const char *by_name;        /* the keyword that names a function */
} curve_keywords;

static const curve_keywords curves[] = {
    {offsetof(tow_msl_muscle, tendon_force_length), "begintendonforcelengthcurve",
     "endtendonforcelengthcurve", "tendon_force_length_curve"},
    {offsetof(tow_msl_muscle, active_force_length), "beginactiveforcelengthcurve",
     "endactiveforcelengthcurve", "active_force_length_curve"},
    {offsetof(tow_msl_muscle, passive_force_length), "beginpassiveforcelengthcurve",
     "endpassiveforcelengthcurve", "passive_force_length_curve"},
    {offsetof(tow_msl_muscle, force_velocity), "beginforcevelocitycurve",
     "endforcevelocitycurve", "force_velocity_curve"},
};
#define CURVES ((int)(sizeof curves / sizeof curves[0]))

/* A number exactly, or -1 when it has no text a file can hold (inf, nan). */
static int add_number(tow_strbuf *b, double v)
{
    char buf[40];
    if (!isfinite(v))
        return -1;
    tow_strbuf_puts(b, tow_format_exact(buf, sizeof buf, v));
    return 0;
}

static int add_points(tow_strbuf *b, const tow_msl_curve *c)
{
    int rc = 0;
    for (int i = 0; i < c->n; i++) {
        tow_strbuf_puts(b, "(");
        rc |= add_number(b, c->x[i]);
        tow_strbuf_puts(b, ", ");
        rc |= add_number(b, c->y[i]);
        tow_strbuf_puts(b, ")\n");
    }
    return rc;
}

static int add_scalar(tow_strbuf *b, const char *keyword, const tow_msl_number *v)
{
    if (!v->given)
        return 0;
    tow_strbuf_printf(b, "%s ", keyword);
    int rc = add_number(b, v->value);
    tow_strbuf_puts(b, "\n");
    return rc;
}

/* The block that defines a named function of c's kind. */
static void function_block(const tow_msl_curve *c, const char **begin, const char **end)
{
    if (c->gcv) {
        *begin = "begingcvspline";
        *end = "endgcvspline";
    } else if (c->kind == TOW_FN_STEP) {
        *begin = "beginstepfunction";
        *end = "endstepfunction";
    } else if (c->kind == TOW_FN_LINEAR) {
        *begin = "beginlinearfunction";
        *end = "endlinearfunction";
    } else {
        *begin = "beginnaturalcubicspline";
        *end = "endnaturalcubicspline";
    }
}

/* The named functions the muscle uses, each once, after the muscle (SIMM
 * resolves names over the whole file). */
static int add_functions(tow_strbuf *b, const tow_msl_muscle *m)
{
    const tow_msl_curve *used[CURVES + 1];
    int n = 0, rc = 0;
    for (int i = 0; i <= CURVES; i++) {
        const tow_msl_curve *c = i < CURVES
                                     ? (const tow_msl_curve *)((const char *)m + curves[i].offset)
                                     : &m->excitation;
        if (!c->given || !c->function_name)
            continue;
        int seen = 0;
        for (int k = 0; k < n && !seen; k++)
            seen = !strcmp(used[k]->function_name, c->function_name);
        if (seen)
            continue;
        used[n++] = c;
        const char *begin, *end;
        function_block(c, &begin, &end);
        tow_strbuf_printf(b, "\n%s %s\n", begin, c->function_name);
        rc |= add_points(b, c);
        tow_strbuf_printf(b, "%s\n", end);
    }
    return rc;
}

char *tow_entry_muscle_text(const tow_msl_file *f, int k, const char *comment)
{
    if (k < 0 || k >= f->muscle_count)
        return NULL;
    const tow_msl_muscle *m = &f->muscles[k];
    tow_strbuf b = {0};
    int rc = 0;
    if (comment) {
        /* every "*" "/" pair broken, so the comment cannot end early */
        tow_strbuf_puts(&b, "/*\n");
        for (const char *c = comment; *c; c++)
            tow_strbuf_puts(&b, c[0] == '*' && c[1] == '/' ? "* " : (char[]){*c, '\0'});
        tow_strbuf_puts(&b, "\n*/\n\n");
    }
    if (f->dynamic_param_count > 0) {
        tow_strbuf_puts(&b, "begindynamicparameters\n");
        for (int i = 0; i < f->dynamic_param_count; i++)
            tow_strbuf_printf(&b, "%s\n", f->dynamic_params[i]);
        tow_strbuf_puts(&b, "enddynamicparameters\n\n");
    }
    tow_strbuf_printf(&b, "beginmuscle %s\n", m->name ? m->name : "entry");
    for (int i = 0; i < SCALARS; i++)
        rc |= add_scalar(&b, scalars[i].keyword,
                         (const tow_msl_number *)((const char *)m + scalars[i].offset));
    for (int i = 0; i < m->extra_param_count; i++)
        rc |= add_scalar(&b, m->extra_params[i].name, &m->extra_params[i].number);
    for (int i = 0; i < CURVES; i++) {
        const tow_msl_curve *c = (const tow_msl_curve *)((const char *)m + curves[i].offset);
        if (!c->given)
            continue;
        if (c->function_name) {
            tow_strbuf_printf(&b, "%s %s\n", curves[i].by_name, c->function_name);
        } else {
            tow_strbuf_printf(&b, "%s\n", curves[i].begin);
            rc |= add_points(&b, c);
            tow_strbuf_printf(&b, "%s\n", curves[i].end);
        }
    }
    const char *format = tow_msl_format_keyword(m->excitation_format);
    if (format)
        tow_strbuf_printf(&b, "excitation_format %s\n", format);
    const tow_msl_curve *e = &m->excitation;
    const char *abscissa = m->excitation_abscissa ? m->excitation_abscissa : "time";
    if (e->given && e->function_name) {
        tow_strbuf_printf(&b, "excitation %s(%s)\n", e->function_name, abscissa);
    } else if (e->given) {
        tow_strbuf_printf(&b, "beginexcitation %s\n", abscissa);
        rc |= add_points(&b, e);
        tow_strbuf_puts(&b, "endexcitation\n");
    }
    tow_strbuf_puts(&b, "endmuscle\n");
    rc |= add_functions(&b, m);
    if (rc) {
        tow_strbuf_free(&b);
        return NULL;
    }
    return tow_strbuf_finish(&b);
}
