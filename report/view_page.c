/* view_page.c - `tow view FILE.mot [FILE.mot ...]`: the match viewer of the
 * pages (report/page/viewer.js) for any motion file, as one offline page.
 *
 * Each file is read as a motion to watch (engine/motion.c:
 * tow_mot_read_motion) and becomes one "match" of the page data: its
 * samples (every row up to VIEW_MAX_ROWS, then evenly thinned, the last
 * row always kept, so the block ends where the file says), its two sides
 * as entries (a side the file has no muscle for is marked absent), the
 * excitation from the file's NAME_excitation column. Fiber length is shown
 * over l0 when the file's header gives each muscle's l0
 * (NAME_optimal_fiber_length=, as tow writes it), else in mm. The page
 * loads nothing (html.c's Content Security Policy) and is written the
 * project's one way (util's
 * atomic writer, an existing file kept as NAME.~N~ unless --force). */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define VIEW_MAX_ROWS 4000      /* samples per file in the page before thinning */

/* The rows the page keeps: every stride-th and the last. */
static int kept(int r, int count, int stride)
{
    return r % stride == 0 || r == count - 1;
}

/* The viewer's samples of one motion (keys t, x, a, l, f of o), thinned. */
static void samples_json(tow_json *j, json_t *o, const tow_trajectory *tr)
{
    int stride = tr->count > VIEW_MAX_ROWS ? (tr->count + VIEW_MAX_ROWS - 1) / VIEW_MAX_ROWS : 1;
    tow_trajectory thin = {0, 0, NULL};
    thin.rows = malloc(((size_t)tr->count + 1) * sizeof *thin.rows);
    if (!thin.rows) {
        j->failed = 1;
        return;
    }
    for (int r = 0; r < tr->count; r++)
        if (kept(r, tr->count, stride))
            thin.rows[thin.count++] = tr->rows[r];
    thin.capacity = thin.count;
    report_trajectory_json(j, o, &thin);
    free(thin.rows);
}

/* One side of a motion as an entry of the page data. */
static json_t *side_json(tow_json *j, const tow_motion *m, int side, const char *path)
{
    json_t *o = tow_json_object(j);
    const char *none = side ? "(no right muscle in the file)" : "(no left muscle in the file)";
    tow_json_set(j, o, "id", tow_json_str(m->present[side] ? m->name[side] : none));
    tow_json_set(j, o, "path", tow_json_str(path));
    tow_json_set(j, o, "seed", json_integer(0));
    tow_json_set(j, o, "absent", json_boolean(!m->present[side]));
    tow_json_set(j, o, "fal", json_null());
    /* l0 from the file's header (tow writes it), so the viewer shows l/l0. */
    if (m->present[side] && isfinite(m->optimal_fiber_length_m[side]))
        tow_json_set(j, o, "l0", tow_json_num(m->optimal_fiber_length_m[side]));
    const tow_trajectory *tr = &m->trajectory;
    int stride = tr->count > VIEW_MAX_ROWS ? (tr->count + VIEW_MAX_ROWS - 1) / VIEW_MAX_ROWS : 1;
    json_t *exc = tow_json_set(j, o, "exc", tow_json_object(j));
    json_t *t = tow_json_set(j, exc, "t", tow_json_array(j));
    json_t *u = tow_json_set(j, exc, "u", tow_json_array(j));
    for (int r = 0; r < tr->count; r++)
        if (kept(r, tr->count, stride)) {
            tow_json_append(j, t, tow_json_num(tr->rows[r].time_s));
            tow_json_append(j, u, tow_json_num(tr->rows[r].excitation[side]));
        }
    tow_json_set(j, exc, "step", json_false());
    return o;
}

/* What the viewer says about file i: its name, muscles, span and end. */
static char *info_text(const tow_motion *m, const char *path)
{
    const tow_trajectory *tr = &m->trajectory;
    const tow_sample *a = &tr->rows[0], *z = &tr->rows[tr->count - 1];
    tow_strbuf b = {0};
    tow_strbuf_printf(&b, "%s", tow_path_file_name(path, NULL));
    if (m->title[0])
        tow_strbuf_printf(&b, " (%s)", m->title);
    if (m->present[0] && m->present[1])
        tow_strbuf_printf(&b, ": %s (left) vs %s (right)", m->name[0], m->name[1]);
    else
        tow_strbuf_printf(&b, ": %s alone, on the right", m->name[m->present[0] ? 0 : 1]);
    tow_strbuf_printf(&b, ", t = %g to %g s, x from %+.3f to %+.3f mm", a->time_s, z->time_s,
                      1000.0 * a->x_m, 1000.0 * z->x_m);
    if (m->present[0] && m->present[1] && z->x_m != 0.0)
        tow_strbuf_printf(&b, " (ends on the %s side)", z->x_m < 0 ? "left" : "right");
    return tow_strbuf_finish(&b);
}

static json_t *view_data(const tow_motion *m, const char *const *paths, int n)
{
    tow_json j = {0};
    json_t *root = tow_json_object(&j);
    tow_json_set(&j, root, "kind", json_string("view"));
    tow_json_set(&j, root, "rounds", json_integer(0));
    json_t *ents = tow_json_set(&j, root, "entries", tow_json_array(&j));
    json_t *ms = tow_json_set(&j, root, "matches", tow_json_array(&j));
    for (int i = 0; i < n; i++) {
        for (int side = 0; side < 2; side++)
            tow_json_append(&j, ents, side_json(&j, &m[i], side, paths[i]));
        const tow_trajectory *tr = &m[i].trajectory;
        char mm[32], *info = info_text(&m[i], paths[i]);
        json_t *o = tow_json_append(&j, ms, tow_json_object(&j));
        tow_json_set(&j, o, "label", tow_json_str(tow_path_file_name(paths[i], NULL)));
        tow_json_set(&j, o, "info", tow_json_str(info ? info : tow_path_file_name(paths[i], NULL)));
        free(info);
        tow_json_set(&j, o, "left", json_integer(2 * i));
        tow_json_set(&j, o, "right", json_integer(2 * i + 1));
        double x_end = tr->rows[tr->count - 1].x_m;
        tow_json_set(&j, o, "winner", json_integer(x_end < 0 ? 2 * i : 2 * i + 1));
        tow_json_set(&j, o, "x1_mm", json_string(tow_report_mm(x_end, mm, sizeof mm)));
        tow_json_set(&j, o, "tiebreak", json_string("none"));
        tow_json_set(&j, o, "ok", json_true());
        if (o)
            samples_json(&j, o, tr);
    }
    return tow_json_finish(&j, root);
}

char *tow_view_html(const tow_motion *m, const char *const *paths, int n)
{
    tow_strbuf b = {0};
    html_head(&b, "tow view");
    tow_strbuf_puts(&b, "<h1>Motion viewer</h1>\n<p class=\"summary\">");
    for (int i = 0; i < n; i++) {
        tow_strbuf_puts(&b, i ? ", " : "");
        html_esc(&b, paths[i]);
    }
    tow_strbuf_puts(&b, ": the block between its supports and both muscles, coloured by "
                        "activation as SIMM shows them (blue at 0, red at 1), with the file's "
                        "columns against time; the green line on every chart is the time of "
                        "the animation. Press play, or drag the time slider.</p>\n");
    char **labels = calloc((size_t)n + 1, sizeof *labels);
    for (int i = 0; labels && i < n; i++) {
        char *info = info_text(&m[i], paths[i]);
        labels[i] = info;
    }
    if (labels)
        html_viewer(&b, (const char *const *)labels, n);
    else
        b.failed = 1;
    for (int i = 0; labels && i < n; i++)
        free(labels[i]);
    free(labels);
    tow_strbuf_puts(&b, "<p id=\"gear-line\"><label>speed (gear) <select id=\"gear\">"
                        "<option value=\"0.05\">1/20 of real time</option>"
                        "<option value=\"0.1\">1/10</option>"
                        "<option value=\"0.25\" selected>1/4</option>"
                        "<option value=\"0.5\">1/2</option>"
                        "<option value=\"1\">real time</option>"
                        "<option value=\"2\">2x</option></select></label> "
                        "<span class=\"note\">");
    int all_l0 = 1;
    for (int i = 0; i < n; i++)
        for (int side = 0; side < 2; side++)
            all_l0 &= !m[i].present[side] || isfinite(m[i].optimal_fiber_length_m[side]);
    tow_strbuf_puts(&b, all_l0 ? "Fiber lengths are over l0, from the file's "
                                 "NAME_optimal_fiber_length header lines"
                               : "A .mot file without NAME_optimal_fiber_length header lines "
                                 "(tow writes them) holds no l0, so fiber lengths are in mm");
    tow_strbuf_puts(&b, "; the excitation is the file's NAME_excitation column.</span></p>\n");
    html_tail(&b, view_data(m, paths, n));
    return tow_strbuf_finish(&b);
}

int tow_view_write(const char *const *paths, int n, const char *out_path, int force, FILE *err)
{
    if (n < 1 || n > TOW_VIEW_MAX_FILES) {
        fprintf(err, "tow view: give 1 to %d motion files, found %d\n", TOW_VIEW_MAX_FILES, n);
        return 2;
    }
    tow_motion *m = calloc((size_t)n, sizeof *m);
    if (!m) {
        fprintf(err, "tow view: out of memory\n");
        return 1;
    }
    int status = 0, read = 0;
    tow_diag_list diag = {0};
    while (read < n && tow_mot_read_motion(paths[read], &m[read], &diag) == 0)
        read++;
    if (read < n)
        status = 2;
    char *html = status ? NULL : tow_view_html(m, paths, n);
    if (!status && !html) {
        fprintf(err, "tow view: out of memory\n");
        status = 1;
    }
    char backup[4400] = "";
    if (!status && tow_write_file(out_path, html, strlen(html),
                                  force ? TOW_REPLACE_FORCE : TOW_REPLACE_BACKUP, backup,
                                  sizeof backup, NULL, &diag) != 0)
        status = 1;
    tow_diag_print(&diag, err);
    tow_diag_free(&diag);
    if (!status && backup[0])
        fprintf(err, "tow view: %s existed: kept as %s\n", out_path, backup);
    free(html);
    for (int i = 0; i < read; i++)
        tow_motion_free(&m[i]);
    free(m);
    return status;
}
