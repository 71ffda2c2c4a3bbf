/* lab_markdown.c - the lab-report draft as Markdown (`tow report --format
 * md,docx`): lab_report.md, which pandoc turns into lab_report.docx (it
 * opens in Word like the course template). The same sections and numbers
 * as lab_report.html; the student's notes as written; tables as pipe
 * tables; the figures as PNG files of DIR/figures/ (Figures 1 and 3, the
 * HTML draft's interactive charts, as the static pictures fig1_match and
 * fig3_entry of lab_figures.c). Names
 * from files go through util's cleaner (one line each). */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Text a user did not write, as one clean line; '|' would end a table cell. */
static void md_text(tow_strbuf *b, const char *s)
{
    tow_strbuf clean = {0};
    tow_strbuf_clean(&clean, s ? s : "", 0);
    char *t = tow_strbuf_finish(&clean);
    for (const char *p = t ? t : ""; *p; p++)
        tow_strbuf_puts(b, *p == '|' ? "/" : (char[2]){*p, 0});
    free(t);
}

static void yours_md(tow_strbuf *b, const tow_entry_report_input *in, int s, const char *prompt)
{
    if (in->notes && in->notes->section[s]) {
        tow_strbuf_puts(b, in->notes->section[s]);
        tow_strbuf_puts(b, "\n");
    } else {
        tow_strbuf_printf(b, "**To write:** %s\n\n", prompt);
    }
}

static void figure_md(tow_strbuf *b, const tow_entry_report_input *in, int k,
                      const char *caption)
{
    if (!in->figure_svg || !in->figure_svg[k] || !in->figure_dir)
        return;
    tow_strbuf_printf(b, "![%s](%s/%s.png){width=100%%}\n\n", caption, in->figure_dir,
                      report_lab_figure_names[k]);
}

static void params_md(tow_strbuf *b, const tow_muscle *m, const tow_check_report *c)
{
    tow_strbuf_puts(b, "| parameter | value | unit |\n|:--|--:|:--|\n");
    tow_strbuf_printf(b, "| max_force F0 | %.6g | N |\n| optimal_fiber_length l0 | %.6g | m |\n"
                         "| tendon_slack_length lsT | %.6g | m |\n| lsT / l0 | %.4g | |\n"
                         "| pennation_angle alpha0 | %.6g | deg |\n| vmax = 1 / timescale | %.6g "
                         "| l0/s |\n| activation_timeconstant | %.6g | s |\n"
                         "| deactivation_timeconstant | %.6g | s |\n| damping | %.6g | |\n\n",
                      m->max_force_N, m->optimal_fiber_length_m, m->tendon_slack_length_m,
                      m->tendon_slack_length_m / m->optimal_fiber_length_m,
                      m->pennation_angle_rad * 180.0 / M_PI, 1.0 / m->timescale_s, m->tau_act_s,
                      m->tau_deact_s, m->damping_norm);
    tow_strbuf_puts(b, "Table 1: the parameters of the entry, and every rule with its value and "
                       "limits.\n\n| rule | value | min | max | unit | verdict |\n"
                       "|:--|--:|--:|--:|:--|:--|\n");
    for (int i = 0; i < c->result_count; i++) {
        const tow_check_result *r = &c->results[i];
        if (!isfinite(r->value) && r->status == TOW_CHECK_PASS)
            continue;
        tow_strbuf_printf(b, "| %s | ", tow_rule_name(r->rule));
        const double v[3] = {r->value, r->min, r->max};
        for (int k = 0; k < 3; k++) {
            if (isfinite(v[k]))
                tow_strbuf_printf(b, "%.6g", v[k]);
            else
                tow_strbuf_puts(b, "-");
            tow_strbuf_puts(b, " | ");
        }
        tow_strbuf_printf(b, "%s | %s |\n", r->unit ? r->unit : "",
                          tow_check_status_name(r->status));
    }
    tow_strbuf_puts(b, "\n");
}

static void matches_md(tow_strbuf *b, const tow_study *st)
{
    tow_strbuf_puts(b, "| opponent | x(1) (mm) | result | peak force, entry (N) | peak force, "
                       "opponent (N) |\n|:--|--:|:--|--:|--:|\n");
    for (int k = 0; k < st->match_count; k++) {
        const tow_match_result *r = &st->matches[k].result;
        char mm[32], result[96];
        tow_strbuf_puts(b, "| ");
        md_text(b, st->matches[k].opponent->id);
        tow_strbuf_printf(b, " | %s | %s | %.1f | %.1f |\n", tow_report_mm(r->x1_m, mm, sizeof mm),
                          tow_report_result_text(r, 0, result, sizeof result), r->peak_force_N[0],
                          r->peak_force_N[1]);
    }
    tow_strbuf_puts(b, "\n");
}

char *tow_entry_report_lab_md(const tow_entry_report_input *in)
{
    tow_strbuf b = {0};
    const tow_muscle *m = &in->entry->model;
    const tow_study *st = in->study;
    tow_strbuf_puts(&b, "---\ntitle: \"Dynamic modeling of a muscle-tendon actuator: the design "
                        "of ");
    md_text(&b, m->name);
    tow_strbuf_puts(&b, "\"\n---\n\n");
    tow_strbuf_puts(&b, "*A draft written by tow report from the entry file; the numbers, tables "
                        "and figures are filled in. The lab asks for at most two pages of text "
                        "besides figures and tables.* Name, date: ______________\n\n");
    tow_strbuf_puts(&b, "# 1. Introduction\n\nThe objective is a muscle-tendon actuator that "
                        "wins a one-second, single-elimination tug of war: two Hill-type muscles "
                        "(SIMM model 7) pull a 20 kg block that starts at rest between supports "
                        "0.7 m apart, and the muscle that has the block on its side at t = 1 s "
                        "wins. Passive fiber force is off. The design variables are F0, tau_c = "
                        "1/vmax, l0, lsT, alpha0 and the excitation history, within the class "
                        "rules.\n\n");
    yours_md(&b, in, 0, "the objectives of your design in your own words.");
    tow_strbuf_puts(&b, "# 2. Methods\n\nEvery candidate was checked against the rules with "
                        "`tow check` and simulated under tournament conditions (`tow simulate "
                        "A.msl B.msl --passive off`, `tow report`), against the house muscle "
                        "and the sample entries. The effect of the tendon-to-fiber length ratio "
                        "was studied with `tow isometric` and `tow isokinetic` (lab VII-C), and "
                        "the sensitivity of the margin with `tow sweep`.\n\n");
    yours_md(&b, in, 1, "the steps of your design process.");
    tow_strbuf_puts(&b, "# 3. Results\n\n## 3.1 The final design\n\n");
    params_md(&b, m, &in->entry->report);
    tow_strbuf_printf(&b, "Verdict: %s.\n\n## 3.2 Prototype simulations\n\nTable 2: the entry "
                          "(left, muscle 1) against the house muscle and the sample entries.\n\n",
                      in->entry->report.valid ? "legal" : "ILLEGAL");
    matches_md(&b, st);
    figure_md(&b, in, 4, "Figure 1: the match against the house muscle: (a) excitation, (b) "
                         "activation, (c) fiber length over l0 (shaded: where the entry's fiber "
                         "can make active force), (d) tendon force, (e) block position.");
    figure_md(&b, in, 0, "Figure 2: the entry (left) against the house muscle (right) as the "
                         "lab's Figure 3: (a) activations, (b) block translation x, (c) muscle "
                         "(tendon) forces.");
    tow_strbuf_puts(&b, "## 3.3 Isometric and isokinetic responses, sensitivity\n\n");
    figure_md(&b, in, 5, "Figure 3: the entry's own muscle fully excited from t = 0, passive "
                         "force off: (a) isometric (block held at x = 0), (b) isokinetic (0.1 "
                         "m/s from x = -0.05 m), (c) the fiber length over l0 in both (shaded: "
                         "where the fiber can make active force); the margin against the house "
                         "muscle as parameters vary is Figure 4.");
    figure_md(&b, in, 3, "Figure 4: the sensitivity of the margin against the house muscle to "
                         "each swept parameter, the design as submitted circled.");
    if (in->lab_iso && in->lab_isok) {
        tow_strbuf_puts(&b, "## 3.4 The tendon-to-fiber length ratio (lab VII-C)\n\n");
        figure_md(&b, in, 1, "Figure 5: isometric responses for lsT/l0 = 0.5 to 8: active force "
                             "solid, passive dashed, steady force dash-dotted, t50, t90 and the "
                             "peak marked.");
        report_ratio_table(&b, in->lab_iso, "Table 3: isometric responses.", 1);
        figure_md(&b, in, 2, "Figure 6: isokinetic responses for lsT/l0 = 0.5, 1, 2 (0.1 m/s "
                             "from x = -0.05 m).");
        report_ratio_table(&b, in->lab_isok, "Table 4: isokinetic responses.", 1);
    }
    yours_md(&b, in, 2, "what the simulations and the sensitivity study show.");
    tow_strbuf_puts(&b, "# 4. Discussion\n\n");
    yours_md(&b, in, 3, "justify the final design; its strengths and its weaknesses.");
    tow_strbuf_puts(&b, "# References\n\n1. Zajac FE (1989). Muscle and tendon: properties, "
                        "models, scaling, and application to biomechanics and motor control. "
                        "Crit Rev Biomed Eng 17:359-411.\n2. Delp SL, Loan JP (1995). A "
                        "graphics-based software system to develop and analyze models of "
                        "musculoskeletal structures. Comput Biol Med 25:21-34.\n3. Lab 4: "
                        "Dynamic Modeling and Simulation of Muscle-Tendon Actuators (course "
                        "handout).\n\n# Appendix: the muscle file\n\n");
    md_text(&b, in->entry->path);
    tow_strbuf_printf(&b, ", SHA-256 `%s`.\n\n~~~~~~~~~~~~~~~~~~~~ {.c}\n", in->entry->sha256);
    tow_strbuf_clean(&b, in->entry->text ? in->entry->text : "", 1);
    tow_strbuf_puts(&b, "\n~~~~~~~~~~~~~~~~~~~~\n");
    return tow_strbuf_finish(&b);
}
