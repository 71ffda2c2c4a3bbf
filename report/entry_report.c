/* entry_report.c - `tow report`: one student's entry on its own.
 *
 * The matches (the entry on the left against the house muscle and the
 * sample entries, tournament conditions: passive force off),
 * the student's page (report.html: verdict, parameters against every limit,
 * the matches with the viewer, the entry's body in the lab's experiments,
 * the sensitivity of its margin) and a lab-report draft (lab_report.html,
 * with the lab's sections and the figures in place, printed to PDF by the
 * command). The pages share html.c and report/page/ with the tournament
 * page. Everything shown comes from the entry's study (study/): the
 * matches were played through the match seam before this renders. */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The page data: entry 0 is the student's (with its study's body against
 * the house muscle), entries 1.. the opponents; match k is against entry
 * k + 1. */
static json_t *report_data(const tow_entry_report_input *in)
{
    const tow_study *st = in->study;
    tow_json j = {0};
    json_t *root = tow_json_object(&j);
    tow_json_set(&j, root, "kind", json_string("entry"));
    tow_json_set(&j, root, "rounds", json_integer(0));
    json_t *ents = tow_json_set(&j, root, "entries", tow_json_array(&j));
    json_t *ms = tow_json_set(&j, root, "matches", tow_json_array(&j));
    tow_json_append(&j, ents, report_entry_json(&j, "entry", &in->entry->model, 0, "",
                                                &st->shape, st->has_body ? &st->body : NULL,
                                                "the house muscle"));
    for (int k = 0; k < st->match_count; k++) {
        const tow_study_match *sm = &st->matches[k];
        tow_json_append(&j, ents, report_entry_json(&j, sm->opponent->id, sm->opponent->muscle,
                                                    0, "", &sm->opponent_shape, NULL, NULL));
        const tow_match_result *r = &sm->result;
        char label[192], mm[32];
        snprintf(label, sizeof label, "against %s", sm->opponent->id);
        json_t *o = tow_json_append(&j, ms, tow_json_object(&j));
        tow_json_set(&j, o, "label", tow_json_str(label));
        tow_json_set(&j, o, "left", json_integer(0));
        tow_json_set(&j, o, "right", json_integer(k + 1));
        tow_json_set(&j, o, "winner", json_integer(r->winner_side == 0 ? 0 : k + 1));
        tow_json_set(&j, o, "x1_mm", json_string(tow_report_mm(r->x1_m, mm, sizeof mm)));
        tow_json_set(&j, o, "tiebreak", json_string(tow_match_tiebreak_name(r->tiebreak)));
        tow_json_set(&j, o, "ok", json_boolean(r->ok));
        if (o)
            report_trajectory_json(&j, o, &r->trajectory);
    }
    return tow_json_finish(&j, root);
}

static int wins(const tow_study *st)
{
    int w = 0;
    for (int k = 0; k < st->match_count; k++)
        w += st->matches[k].result.winner_side == 0;
    return w;
}

static void verdict_html(tow_strbuf *b, const tow_entry_report_input *in)
{
    const tow_check_report *c = &in->entry->report;
    if (c->valid) {
        tow_strbuf_puts(b, "<p class=\"place gold\" id=\"verdict\"><b>Legal</b>: the entry keeps "
                           "every rule");
    } else {
        tow_strbuf_printf(b, "<p class=\"place\" id=\"verdict\"><b>ILLEGAL</b>: %d rule%s broken; "
                             "it would be disqualified (the matches below show how it would play)", c->violation_count,
                          c->violation_count == 1 ? "" : "s");
    }
    tow_strbuf_puts(b, in->rules && in->rules->path ? " (rules " : "");
    if (in->rules && in->rules->path)
        html_esc(b, in->rules->path);
    tow_strbuf_puts(b, in->rules && in->rules->path ? ")" : "");
    tow_strbuf_puts(b, ".</p>\n");
    if (!c->valid) {
        tow_strbuf_puts(b, "<ul id=\"violations\">\n");
        for (int i = 0; i < c->result_count; i++) {
            const tow_check_result *r = &c->results[i];
            if (r->status != TOW_CHECK_FAIL)
                continue;
            tow_strbuf_printf(b, "<li><b>%s</b>: ", tow_rule_name(r->rule));
            html_esc(b, r->message ? r->message : "");
            if (r->file && r->line > 0) {
                tow_strbuf_puts(b, " (");
                html_esc(b, r->file);
                tow_strbuf_printf(b, ":%d)", r->line);
            }
            tow_strbuf_puts(b, "</li>\n");
        }
        tow_strbuf_puts(b, "</ul>\n");
    }
}

static void matches_table(tow_strbuf *b, const tow_entry_report_input *in, int links)
{
    const tow_study *st = in->study;
    tow_strbuf_puts(b, "<table id=\"matches\"><tr><th class=\"l\">opponent</th><th>x(1) (mm)</th>"
                       "<th>pull toward the entry (mm)</th><th class=\"l\">result</th>"
                       "<th>peak force, entry (N)</th><th>peak force, opponent (N)</th>");
    tow_strbuf_puts(b, links ? "<th class=\"l\">files</th></tr>\n" : "</tr>\n");
    for (int k = 0; k < st->match_count; k++) {
        const tow_study_match *m = &st->matches[k];
        const tow_match_result *r = &m->result;
        char mm[32], pull[32], result[96];
        tow_strbuf_puts(b, "<tr><td class=\"l\">");
        if (links)
            tow_strbuf_printf(b, "<a href=\"#viewer\" data-match=\"%d\">", k);
        html_esc(b, m->opponent->id);
        tow_strbuf_puts(b, links ? "</a>" : "");
        tow_strbuf_printf(b, "</td><td>%s</td><td>%s</td><td class=\"l\">%s%s</td>"
                             "<td>%.1f</td><td>%.1f</td>",
                          tow_report_mm(r->x1_m, mm, sizeof mm),
                          tow_report_mm(tow_match_pull_m(r, 0), pull, sizeof pull),
                          tow_report_result_text(r, 0, result, sizeof result),
                          r->ok ? "" : " (simulation failed)", r->peak_force_N[0],
                          r->peak_force_N[1]);
        if (links) {
            tow_strbuf_puts(b, "<td class=\"l\">");
            if (in->mot_dir)
                tow_strbuf_printf(b, "<a href=\"%s/%s\">.mot</a>", in->mot_dir, m->mot_name);
            tow_strbuf_puts(b, "</td>");
        }
        tow_strbuf_puts(b, "</tr>\n");
    }
    tow_strbuf_puts(b, "</table>\n");
}

static void provenance_table(tow_strbuf *b, const tow_entry_report_input *in)
{
    tow_strbuf_puts(b, "<table class=\"provenance\"><tr><th class=\"l\">entry file</th><td class=\"l\">");
    html_esc(b, in->entry->path);
    tow_strbuf_printf(b, " <span class=\"mono\">SHA-256 %s</span></td></tr>\n"
                         "<tr><th class=\"l\">tool</th><td class=\"l\">tow " TOW_VERSION "</td></tr>\n"
                         "<tr><th class=\"l\">rules</th><td class=\"l\">",
                      in->entry->sha256[0] ? in->entry->sha256 : "-");
    html_esc(b, in->rules && in->rules->path ? in->rules->path : "none");
    tow_strbuf_printf(b, " <span class=\"mono\">SHA-256 %s</span></td></tr>\n"
                         "<tr><th class=\"l\">command</th><td class=\"l mono\">",
                      in->rules_sha256 ? in->rules_sha256 : "-");
    html_esc(b, in->command_line ? in->command_line : "-");
    tow_strbuf_printf(b, "</td></tr>\n<tr><th class=\"l\">date (UTC)</th><td class=\"l\">\n%s\n"
                         "</td></tr>\n</table>\n", in->date_utc ? in->date_utc : "-");
}

/* ---- report.html ---- */

char *tow_entry_report_html(const tow_entry_report_input *in)
{
    tow_strbuf b = {0};
    const tow_muscle *m = &in->entry->model;
    char title[256];
    snprintf(title, sizeof title, "Entry report: %s", m->name);
    html_head(&b, title);
    tow_strbuf_puts(&b, "<h1>Entry report: ");
    html_esc(&b, m->name);
    tow_strbuf_puts(&b, "</h1>\n<p class=\"summary\">");
    if (in->entry_file_link) {
        tow_strbuf_puts(&b, "<a href=\"");
        html_esc(&b, in->entry_file_link);
        tow_strbuf_puts(&b, "\">the entry file</a> (a copy of ");
    }
    html_esc(&b, in->entry->path);
    tow_strbuf_puts(&b, in->entry_file_link ? ")" : "");
    tow_strbuf_printf(&b, ". Tournament conditions (1 s, block free from rest at x = 0, passive "
                          "force off): it won %d of %d matches against the house muscle and the "
                          "sample entries.</p>\n", wins(in->study), in->study->match_count);
    tow_strbuf_puts(&b, "<nav class=\"toc\"><a href=\"#verdict\">Verdict</a><a href=\"#design\">"
                        "Design</a><a href=\"#matches-section\">Matches</a><a href=\"#viewer\">"
                        "Match viewer</a><a href=\"#experiments\">Experiments and sensitivity</a>"
                        "<a href=\"#provenance\">Provenance</a><a href=\"lab_report.html\">"
                        "Lab-report draft</a></nav>\n");
    verdict_html(&b, in);
    tow_strbuf_puts(&b, "<section id=\"design\"><h2>Design against the limits</h2>\n"
                        "<p class=\"note\">\"Use of the nearer limit\" is value / max or min / value, whichever is larger: "
                        "100 % is at the limit, the most the rules allow.</p>\n");
    report_entry_tables(&b, m, &in->entry->report);
    tow_strbuf_puts(&b, "</section>\n<section id=\"matches-section\"><h2>Matches</h2>\n"
                        "<p class=\"note\">The entry is muscle 1 (left) in every match: x(1) &lt; 0 "
                        "means it won. Click an opponent to watch the match.</p>\n");
    matches_table(&b, in, 1);
    tow_strbuf_puts(&b, "</section>\n");
    const tow_study *st = in->study;
    char **labels = calloc((size_t)st->match_count + 1, sizeof *labels);
    for (int k = 0; labels && k < st->match_count; k++) {
        tow_strbuf o = {0};
        char mm[32];
        tow_strbuf_printf(&o, "against %s (x(1) = %s mm)", st->matches[k].opponent->id,
                          tow_report_mm(st->matches[k].result.x1_m, mm, sizeof mm));
        labels[k] = tow_strbuf_finish(&o);
    }
    if (labels)
        html_viewer(&b, (const char *const *)labels, st->match_count);
    for (int k = 0; labels && k < st->match_count; k++)
        free(labels[k]);
    free(labels);
    tow_strbuf_puts(&b, "<section id=\"experiments\"><h2>Experiments and sensitivity</h2>\n"
                        "<details class=\"entry\" open data-index=\"0\"><summary>The entry's "
                        "own muscle, full excitation, passive force off</summary>\n"
                        "<p class=\"note\">Isometric: the block held at x = 0 (the muscle on the "
                        "right, its path 0.3 m). Isokinetic: the block moving right at 0.1 m/s from "
                        "x = -0.05 m (the path shortens from 0.35 to 0.25 m), as in lab VII-C. "
                        "Sensitivity: the margin against the house muscle as one parameter moves "
                        "over the rules' range (fiber length with the volume kept).</p>\n"
                        "<div class=\"charts\"></div></details></section>\n");
    tow_strbuf_puts(&b, "<section id=\"provenance\"><h2>Provenance</h2>\n");
    provenance_table(&b, in);
    tow_strbuf_puts(&b, "</section>\n");
    html_tail(&b, report_data(in));
    return tow_strbuf_finish(&b);
}

/* ---- lab_report.html ---- */

static void todo(tow_strbuf *b, const char *prompt)
{
    tow_strbuf_puts(b, "<div class=\"todo\"><b>To write:</b> ");
    tow_strbuf_puts(b, prompt);
    tow_strbuf_puts(b, "</div>\n");
}

/* Section s of the draft: the student's notes when given, else a "To write" box. */
static void yours(tow_strbuf *b, const tow_entry_report_input *in, int s, const char *prompt)
{
    if (in->notes && in->notes->section[s])
        report_notes_html(b, in->notes->section[s]);
    else
        todo(b, prompt);
}

/* A VII-C study's table (as tow isometric and tow isokinetic print it),
 * in the draft's two formats. The columns and their rounding are laid out
 * once here, so the HTML/PDF and the Markdown/DOCX say the same numbers. */
enum { RATIO_COLUMNS = 9 };

static void ratio_header(const tow_ratio_study *st, char cell[RATIO_COLUMNS][32])
{
    const char *names[RATIO_COLUMNS] = {"lsT/l0", "l0 (m)", "lsT (m)", NULL, "peak (N)",
                                        "active peak (N)", "passive at t = 0 (N)", "t50 (s)",
                                        "t90 (s)"};
    for (int k = 0; k < RATIO_COLUMNS; k++)
        snprintf(cell[k], 32, "%s", names[k] ? names[k]
                                   : st->opt.opt.motion == TOW_MOTION_FIXED ? "steady (N)"
                                                                             : "final (N)");
}

static void ratio_row(const tow_ratio_study *st, int i, char cell[RATIO_COLUMNS][32])
{
    const tow_ratio_result *r = &st->res[i];
    int iso = st->opt.opt.motion == TOW_MOTION_FIXED;
    snprintf(cell[0], 32, "%g", r->ratio);
    snprintf(cell[1], 32, "%.4f", r->optimal_fiber_length_m);
    snprintf(cell[2], 32, "%.4f", r->tendon_slack_length_m);
    snprintf(cell[3], 32, "%.1f", iso ? r->steady_force_N : r->final_force_N);
    snprintf(cell[4], 32, "%.1f", r->peak_force_N);
    snprintf(cell[5], 32, "%.1f", r->active_peak_force_N);
    snprintf(cell[6], 32, "%.1f", r->passive_start_N);
    snprintf(cell[7], 32, isfinite(r->t50_s) ? "%.4f" : "-", r->t50_s);
    snprintf(cell[8], 32, isfinite(r->t90_s) ? "%.4f" : "-", r->t90_s);
}

/* The table as HTML (markdown 0) or as a Markdown pipe table (markdown 1). */
void report_ratio_table(tow_strbuf *b, const tow_ratio_study *st, const char *caption,
                            int markdown)
{
    char cell[RATIO_COLUMNS][32];
    ratio_header(st, cell);
    if (markdown)
        tow_strbuf_printf(b, "%s\n\n|", caption);
    else
        tow_strbuf_printf(b, "<div class=\"fig nontext\"><p>%s</p>\n<table class=\"ratios\"><tr>",
                          caption);
    for (int k = 0; k < RATIO_COLUMNS; k++)
        tow_strbuf_printf(b, markdown ? " %s |" : "<th>%s</th>", cell[k]);
    tow_strbuf_puts(b, markdown ? "\n|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n" : "</tr>\n");
    for (int i = 0; i < st->done; i++) {
        ratio_row(st, i, cell);
        tow_strbuf_puts(b, markdown ? "|" : "<tr>");
        for (int k = 0; k < RATIO_COLUMNS; k++)
            tow_strbuf_printf(b, markdown ? " %s |" : "<td>%s</td>", cell[k]);
        tow_strbuf_puts(b, markdown ? "\n" : "</tr>\n");
    }
    tow_strbuf_puts(b, markdown ? "\n" : "</table></div>\n");
}

static const char *figure_svg(const tow_entry_report_input *in, int k)
{
    return in->figure_svg ? in->figure_svg[k] : NULL;
}

/* The limits the design sits at (use of 99.9 % or more): the binding
 * constraints, which the Discussion should justify. */
static void binding_limits(tow_strbuf *b, const tow_check_report *c)
{
    int n = 0;
    for (int i = 0; i < c->result_count; i++) {
        const tow_check_result *r = &c->results[i];
        if (!isfinite(r->value) || (isfinite(r->min) && isfinite(r->max) && r->min == r->max))
            continue;
        int at_max = isfinite(r->max) && r->max > 0 && r->value / r->max > 0.999;
        int at_min = isfinite(r->min) && r->value > 0 && r->min / r->value > 0.999;
        if (at_max || at_min)
            tow_strbuf_printf(b, "%s%s (%.6g %s, at its %s)", n++ ? ", " : "", tow_rule_name(r->rule),
                              r->value, r->unit ? r->unit : "", at_max ? "maximum" : "minimum");
    }
    if (!n)
        tow_strbuf_puts(b, "none");
}

char *tow_entry_report_lab_html(const tow_entry_report_input *in)
{
    tow_strbuf b = {0};
    const tow_muscle *m = &in->entry->model;
    char title[256], mm[32];
    snprintf(title, sizeof title, "Lab 4 report: %s", m->name);
    html_head(&b, title);
    tow_strbuf_puts(&b, "<div class=\"lab\">\n<h1>Dynamic modeling of a muscle-tendon actuator: "
                        "the design of ");
    html_esc(&b, m->name);
    tow_strbuf_puts(&b, "</h1>\n<p class=\"note\">A draft written by <b>tow report</b> from the "
                        "entry file: the numbers, tables and figures are filled in; the boxes "
                        "marked <b>To write</b> are yours (the lab asks for at most two pages of "
                        "text besides figures and tables). Name, date: ______________</p>\n");

    tow_strbuf_puts(&b, "<h2>1. Introduction</h2>\n<p>The objective is a muscle-tendon actuator "
                        "that wins a one-second, single-elimination tug of war: two Hill-type "
                        "muscles (SIMM model 7) pull a 20 kg block that starts at rest between "
                        "supports 0.7 m apart, and the muscle that has the block on its side at "
                        "t = 1 s wins. Passive fiber force is off. The design variables are F0, "
                        "tau_c = 1/vmax, l0, lsT, alpha0 and the excitation history, within the "
                        "class rules (volume, power, fiber length, time constants, excitation "
                        "integral).</p>\n");
    yours(&b, in, 0, "the objectives of your design in your own words: what must the muscle do "
                     "in the first and the last part of the second, and against what kind of "
                     "opponent?");

    tow_strbuf_puts(&b, "<h2>2. Methods</h2>\n<p>Every candidate was checked against the rules "
                        "with <code>tow check</code> and simulated under tournament conditions "
                        "(<code>tow simulate A.msl B.msl --passive off</code>, "
                        "<code>tow report</code>), against the house muscle (the rules' legal "
                        "reference, the seeding opponent) and the sample entries. The effect of "
                        "the tendon-to-fiber length ratio was studied with "
                        "<code>tow isometric</code> and <code>tow isokinetic</code> (lab VII-C), "
                        "and the sensitivity of the margin with <code>tow sweep</code>.</p>\n");
    yours(&b, in, 1, "the steps of your design process: where you started, what you varied and "
                     "why, how you chose the excitation, how you decided between candidates.");

    tow_strbuf_puts(&b, "<h2>3. Results</h2>\n<h3>3.1 The final design</h3>\n<p>Table 1: the "
                        "parameters of the entry and every rule with its value, its limits and "
                        "how much of the allowance is used.</p>\n");
    tow_strbuf_puts(&b, "<div class=\"nontext\">\n");
    report_entry_tables(&b, m, &in->entry->report);
    tow_strbuf_puts(&b, "</div>\n<p>Limits the design sits at: ");
    binding_limits(&b, &in->entry->report);
    tow_strbuf_printf(&b, ". Verdict: %s.</p>\n", in->entry->report.valid ? "legal" : "ILLEGAL");
    tow_strbuf_printf(&b, "<h3>3.2 Prototype simulations</h3>\n<p>Table 2: the entry (left, "
                          "muscle 1) against the house muscle and the sample entries; it won %d "
                          "of %d.</p>\n", wins(in->study), in->study->match_count);
    tow_strbuf_puts(&b, "<div class=\"nontext\">\n");
    matches_table(&b, in, 0);
    tow_strbuf_puts(&b, "</div>\n");
    tow_strbuf_printf(&b, "<div class=\"fig nontext\"><div class=\"charts\" data-match-index=\"0\" data-min-width=\"300\"></div>\n<p>Figure 1: the "
                          "match against the house muscle (x(1) = %s mm): excitation, activation, "
                          "fiber length over l0 (green: where the fiber can make active force), "
                          "tendon force and block position.</p></div>\n",
                      in->study->match_count
                          ? tow_report_mm(in->study->matches[0].result.x1_m, mm, sizeof mm)
                          : "n/a");
    if (in->figure_svg)
        report_figure_html(&b, figure_svg(in, 0), "Figure 2: the entry against the house muscle",
                           "Figure 2: the entry (left) against the house muscle (right) as the "
                           "lab's Figure 3: (a) activations, (b) block translation x, (c) muscle "
                           "(tendon) forces.");
    tow_strbuf_puts(&b, "<h3>3.3 Isometric and isokinetic responses, sensitivity</h3>\n"
                        "<div class=\"fig nontext\"><div class=\"charts\" data-entry-index=\"0\" data-min-width=\"300\"></div>\n<p>Figure 3: the "
                        "entry's own muscle fully excited from t = 0, passive force off: "
                        "isometric (block held at x = 0), isokinetic (0.1 m/s from x = -0.05 m), "
                        "the fiber length in both, and the margin against the house muscle as the "
                        "fiber length (volume kept) and the tendon slack length vary over the "
                        "rules' range; the circle is the design as submitted.</p></div>\n");
    if (in->figure_svg)
        report_figure_html(&b, figure_svg(in, 3), "Figure 4: sensitivity",
                           "Figure 4: the sensitivity of the margin against the house muscle "
                           "to each swept parameter, the design as submitted circled (the data "
                           "of Figure 3's last charts, as a file for the DOCX draft).");
    if (in->lab_iso && in->lab_isok) {
        tow_strbuf_puts(&b, "<h3>3.4 The tendon-to-fiber length ratio (lab VII-C)</h3>\n<p>The "
                            "lab's muscle_2 (F0 350 N, vmax 5 l0/s, tau_act 15 ms, tau_deact "
                            "50 ms, passive force on) fully excited from t = 0 with lsT + l0 = "
                            "0.3 m split by the ratio, as <code>tow isometric</code> and "
                            "<code>tow isokinetic</code> run it.</p>\n");
        report_figure_html(&b, figure_svg(in, 1), "Figure 5: isometric responses",
                           "Figure 5: isometric responses (block held at x = 0) for lsT/l0 = "
                           "0.5 to 8: active force solid, passive dashed, steady force "
                           "dash-dotted, t50 (circle), t90 (triangle) and the peak (square).");
        report_ratio_table(&b, in->lab_iso, "Table 3: isometric responses (t50, t90: the "
                               "force reaching 50 % and 90 % of its steady value).", 0);
        report_figure_html(&b, figure_svg(in, 2), "Figure 6: isokinetic responses",
                           "Figure 6: isokinetic responses (the block moving right at 0.1 m/s "
                           "from x = -0.05 m, the muscle shortening) for lsT/l0 = 0.5, 1, 2: "
                           "active force solid, passive dashed, t50, t90 and the active peak "
                           "marked.");
        report_ratio_table(&b, in->lab_isok, "Table 4: isokinetic responses (t50, t90: the "
                               "active part reaching 50 % and 90 % of its peak).", 0);
    }
    yours(&b, in, 2, "what the simulations and the sensitivity study show: which parameters "
                     "matter most, where the optimum lies, and how the final design was chosen "
                     "from them.");

    tow_strbuf_puts(&b, "<h2>4. Discussion</h2>\n");
    yours(&b, in, 3, "justify the final design (refer to the limits it sits at and to Figures 1 "
                     "and 2); its strengths and its weaknesses: against which opponents, "
                     "excitation timings or tendon-to-fiber ratios would it lose?");

    tow_strbuf_puts(&b, "<div class=\"nontext\"><h2>References</h2>\n<ol><li>Zajac FE (1989). Muscle and tendon: "
                        "properties, models, scaling, and application to biomechanics and motor "
                        "control. Crit Rev Biomed Eng 17:359-411.</li><li>Delp SL, Loan JP (1995). "
                        "A graphics-based software system to develop and analyze models of "
                        "musculoskeletal structures. Comput Biol Med 25:21-34.</li><li>Lab 4: "
                        "Dynamic Modeling and Simulation of Muscle-Tendon Actuators (course "
                        "handout).</li></ol>\n");
    tow_strbuf_puts(&b, "<h2>Appendix: the muscle file</h2>\n<p class=\"note\">");
    html_esc(&b, in->entry->path);
    tow_strbuf_printf(&b, ", SHA-256 <span class=\"mono\">%s</span>; tow " TOW_VERSION ", %s.</p>\n"
                          "<pre class=\"msl\">", in->entry->sha256,
                      in->date_utc ? in->date_utc : "");
    html_esc(&b, in->entry->text ? in->entry->text : "");
    tow_strbuf_puts(&b, "</pre>\n</div></div>\n");
    html_tail(&b, report_data(in));
    return tow_strbuf_finish(&b);
}
