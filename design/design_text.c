/* design_text.c - a design candidate as .msl text (tow_design.h).
 *
 * The search scores this very text (design_eval.c sends it through the
 * entry pipeline), so numbers are written in the shortest form that reads
 * back exactly: the file is the scored muscle bit for bit. */
#include "tow_design.h"
#include "tow_util.h"

#include <string.h>

/* The comment, with every "*" "/" pair broken so it cannot end the comment. */
static void add_comment(tow_strbuf *b, const char *text)
{
    tow_strbuf_puts(b, "/*\n");
    for (const char *c = text; *c; c++) {
        if (c[0] == '*' && c[1] == '/')
            tow_strbuf_puts(b, "* ");
        else
            tow_strbuf_add(b, c, 1);
    }
    if (text[0] && text[strlen(text) - 1] != '\n')
        tow_strbuf_puts(b, "\n");
    tow_strbuf_puts(b, "*/\n\n");
}

char *tow_design_msl_text(const tow_design_point *p, const char *name, const char *comment)
{
    tow_strbuf b = {0};
    char n1[32], n2[32];
    if (comment)
        add_comment(&b, comment);
    tow_strbuf_puts(&b, "begindynamicparameters\ntimescale\nactivation_timeconstant\n"
                        "deactivation_timeconstant\nenddynamicparameters\n\n");
    tow_strbuf_printf(&b, "beginmuscle %s\n", name);
    tow_strbuf_puts(&b, "/* Attachment points are ignored: the engine places an entry as muscle 1 or 2. */\n"
                        "beginpoints\n-0.3500 0.0000 0.0000 segment ground\n"
                        "-0.0500 0.0000 0.0000 segment block\nendpoints\n\n");
    tow_strbuf_puts(&b, "muscle_model 7   /* the rules' model: tau_act / tau_deact activation */\n");
    tow_strbuf_printf(&b, "max_force %s   /* F0, N */\n",
                      tow_format_exact(n1, sizeof n1, p->max_force_N));
    tow_strbuf_printf(&b, "optimal_fiber_length %s   /* l0, m */\n",
                      tow_format_exact(n1, sizeof n1, p->optimal_fiber_length_m));
    tow_strbuf_printf(&b, "tendon_slack_length %s   /* lsT, m */\n",
                      tow_format_exact(n1, sizeof n1, p->tendon_slack_length_m));
    tow_strbuf_printf(&b, "pennation_angle %s   /* alpha0, degrees */\n",
                      tow_format_exact(n1, sizeof n1, p->pennation_deg));
    tow_strbuf_printf(&b, "timescale %s   /* tau_c = 1 / vmax, s (vmax = %s l0/s) */\n",
                      tow_format_exact(n1, sizeof n1, p->timescale_s),
                      tow_format_exact(n2, sizeof n2, p->vmax_per_s));
    tow_strbuf_printf(&b, "activation_timeconstant %s   /* tau_act, s */\n",
                      tow_format_exact(n1, sizeof n1, p->tau_act_s));
    tow_strbuf_printf(&b, "deactivation_timeconstant %s   /* tau_deact, s */\n\n",
                      tow_format_exact(n1, sizeof n1, p->tau_deact_s));
    tow_strbuf_puts(&b, "/* A step function: each value holds from its time to the next point;\n"
                        "   the last one holds to the end of the match. */\n");
    tow_strbuf_puts(&b, "excitation_format step_function\nbeginexcitation time\n");
    for (int i = 0; i < p->point_count; i++)
        tow_strbuf_printf(&b, "(%s, %s)\n", tow_format_exact(n1, sizeof n1, p->point_t_s[i]),
                          tow_format_exact(n2, sizeof n2, p->point_u[i]));
    tow_strbuf_puts(&b, "endexcitation\nendmuscle\n");
    return tow_strbuf_finish(&b);
}
