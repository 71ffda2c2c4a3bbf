/* motion.c - OpenSim Storage (.mot) files: write a trajectory, read one back
 * (SPEC section 6). Text, tab-separated, with the header OpenSim and SIMM read. */
#include "tow_sim.h"
#include "tow_util.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const per_muscle[] = {"excitation", "activation", "activation_dot",
                                         "fiber_length", "force"};
#define PER_MUSCLE 5

/* Column prefixes: the muscle names, with _left/_right when they are equal. */
void tow_mot_column_prefixes(const char *n1, const char *n2, char p1[TOW_NAME_MAX + 8],
                             char p2[TOW_NAME_MAX + 8])
{
    int same = n1 && n2 && strcmp(n1, n2) == 0;
    if (n1) snprintf(p1, TOW_NAME_MAX + 8, same ? "%s_left" : "%s", n1);
    if (n2) snprintf(p2, TOW_NAME_MAX + 8, same ? "%s_right" : "%s", n2);
}

char *tow_mot_text(const char *title, const tow_trajectory *tr, const char *name1,
                   const char *name2)
{
    return tow_mot_text_l0(title, tr, name1, name2, NAN, NAN, NULL);
}

char *tow_mot_text_l0(const char *title, const tow_trajectory *tr, const char *name1,
                      const char *name2, double l0_1_m, double l0_2_m,
                      const char *extra_header)
{
    tow_strbuf b = {0};
    char p1[TOW_NAME_MAX + 8] = "", p2[TOW_NAME_MAX + 8] = "";
    tow_mot_column_prefixes(name1, name2, p1, p2);
    int ncol = 3 + (name1 ? PER_MUSCLE : 0) + (name2 ? PER_MUSCLE : 0);
    tow_strbuf_printf(&b, "%s\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=no\n",
                      title && *title ? title : "tug_of_war", tr->count, ncol);
    if (name1 && isfinite(l0_1_m) && l0_1_m > 0)
        tow_strbuf_printf(&b, "%s_optimal_fiber_length=%.10g\n", p1, l0_1_m);
    if (name2 && isfinite(l0_2_m) && l0_2_m > 0)
        tow_strbuf_printf(&b, "%s_optimal_fiber_length=%.10g\n", p2, l0_2_m);
    if (extra_header)
        tow_strbuf_puts(&b, extra_header);
    tow_strbuf_puts(&b, "endheader\n");
    tow_strbuf_puts(&b, "time\tx\tx_dot");
    for (int side = 0; side < 2; side++) {
        const char *p = side ? p2 : p1;
        if (!(side ? name2 : name1))
            continue;
        for (int c = 0; c < PER_MUSCLE; c++)
            tow_strbuf_printf(&b, "\t%s_%s", p, per_muscle[c]);
    }
    tow_strbuf_puts(&b, "\n");
    for (int r = 0; r < tr->count; r++) {
        const tow_sample *s = &tr->rows[r];
        tow_strbuf_printf(&b, "%.10g\t%.12g\t%.12g", s->time_s, s->x_m, s->x_dot_m_s);
        for (int i = 0; i < 2; i++) {
            if (!(i ? name2 : name1))
                continue;
            tow_strbuf_printf(&b, "\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g", s->excitation[i],
                              s->activation[i], s->activation_dot[i], s->fiber_length_m[i],
                              s->tendon_force_N[i]);
        }
        tow_strbuf_puts(&b, "\n");
    }
    return tow_strbuf_finish(&b);
}

int tow_mot_write(const char *path, const char *title, const tow_trajectory *tr,
                  const char *name1, const char *name2, tow_diag_list *diag)
{
    char *text = tow_mot_text(title, tr, name1, name2);
    if (!text) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "out of memory writing the motion file");
        return -1;
    }
    int rc = tow_write_file(path, text, strlen(text), TOW_REPLACE_FORCE, NULL, 0, NULL, diag);
    free(text);
    return rc;
}

/* ---- Reading -------------------------------------------------------------- */

void tow_mot_free(tow_mot_table *t)
{
    if (!t)
        return;
    free(t->title);
    for (int i = 0; i < t->header_count; i++)
        free(t->header[i]);
    free(t->header);
    for (int i = 0; i < t->column_count; i++)
        free(t->columns[i]);
    free(t->columns);
    free(t->values);
    memset(t, 0, sizeof *t);
}

int tow_mot_column(const tow_mot_table *t, const char *name)
{
    for (int i = 0; i < t->column_count; i++)
        if (strcmp(t->columns[i], name) == 0)
            return i;
    return -1;
}

static char *dup_trim(const char *s)
{
    size_t n = strcspn(s, "\r\n");
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = 0;
    }
    return d;
}

int tow_mot_read(const char *path, tow_mot_table *t, tow_diag_list *diag)
{
    memset(t, 0, sizeof *t);
    /* Bounded and never blocking, like every file read; then read as a stream. */
    char *text, err[256];
    long len;
    if (tow_read_file(path, TOW_MOT_MAX_FILE_BYTES, &text, &len, err, sizeof err) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot read the motion file: %s", err);
        return -1;
    }
    FILE *f = len > 0 ? fmemopen(text, (size_t)len, "r") : NULL;
    if (!f) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, len > 0 ? "cannot read: %s"
                     : "the motion file is empty%s", len > 0 ? strerror(errno) : "");
        free(text);
        return -1;
    }
    char *line = NULL;
    size_t cap = 0;
    int lineno = 0, rows_declared = -1, header_done = 0;
    while (getline(&line, &cap, f) > 0) {
        lineno++;
        if (lineno == 1) {
            t->title = dup_trim(line);
            continue;
        }
        if (!strncmp(line, "nRows=", 6)) rows_declared = atoi(line + 6);
        if (!strncmp(line, "inDegrees=yes", 13)) t->in_degrees = 1;
        if (!strncmp(line, "endheader", 9)) {
            header_done = 1;
            break;
        }
        char **more = realloc(t->header, ((size_t)t->header_count + 1) * sizeof *more);
        char *kept = more ? dup_trim(line) : NULL;
        if (more)
            t->header = more;
        if (!kept) {
            tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "out of memory reading the header");
            goto bad;
        }
        t->header[t->header_count++] = kept;
    }
    if (!header_done) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "expected 'endheader' in the motion file header");
        goto bad;
    }
    /* Column names. */
    if (getline(&line, &cap, f) <= 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno + 1, "expected the column names after endheader");
        goto bad;
    }
    lineno++;
    for (char *save = NULL, *tok = strtok_r(line, "\t \r\n", &save); tok;
         tok = strtok_r(NULL, "\t \r\n", &save)) {
        char **cols = realloc(t->columns, (size_t)(t->column_count + 1) * sizeof *cols);
        if (!cols) goto oom;
        t->columns = cols;
        if (!(t->columns[t->column_count] = dup_trim(tok))) goto oom;
        t->column_count++;
    }
    if (t->column_count == 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "expected column names");
        goto bad;
    }
    int cap_rows = rows_declared > 0 && rows_declared < 10000000 ? rows_declared : 1024;
    t->values = malloc((size_t)cap_rows * (size_t)t->column_count * sizeof(double));
    if (!t->values) goto oom;
    while (getline(&line, &cap, f) > 0) {
        lineno++;
        if (strspn(line, " \t\r\n") == strlen(line))
            continue;
        if (t->row_count == cap_rows) {
            cap_rows *= 2;
            double *v = realloc(t->values, (size_t)cap_rows * (size_t)t->column_count * sizeof *v);
            if (!v) goto oom;
            t->values = v;
        }
        char *p = line;
        for (int c = 0; c < t->column_count; c++) {
            char *end;
            double v = strtod(p, &end);
            if (end == p) {
                tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno,
                             "expected %d numbers on the row, found %d", t->column_count, c);
                goto bad;
            }
            t->values[(size_t)t->row_count * (size_t)t->column_count + (size_t)c] = v;
            p = end;
        }
        t->row_count++;
    }
    if (rows_declared >= 0 && rows_declared != t->row_count)
        tow_diag_add(diag, TOW_DIAG_WARNING, path, 0, "header says nRows=%d but the file has %d rows",
                     rows_declared, t->row_count);
    free(line);
    fclose(f);
    free(text);
    return 0;
oom:
    tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "out of memory reading the motion file");
bad:
    free(line);
    fclose(f);
    free(text);
    tow_mot_free(t);
    return -1;
}

/* ---- A motion to watch (tow view) ------------------------------------------ */

void tow_motion_free(tow_motion *m)
{
    if (!m)
        return;
    free(m->trajectory.rows);
    memset(m, 0, sizeof *m);
}

/* The column NAME_SUFFIX of t, or -1. */
static int muscle_column(const tow_mot_table *t, const char *name, const char *suffix)
{
    char col[TOW_NAME_MAX + 40];
    snprintf(col, sizeof col, "%s_%s", name, suffix);
    return tow_mot_column(t, col);
}

int tow_mot_read_motion(const char *path, tow_motion *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    tow_mot_table t;
    if (tow_mot_read(path, &t, diag) != 0)
        return -1;
    snprintf(out->title, sizeof out->title, "%s", t.title ? t.title : "");
    int ct = tow_mot_column(&t, "time"), cx = tow_mot_column(&t, "x");
    int cxd = tow_mot_column(&t, "x_dot");
    int rc = -1;
    if (ct < 0 || cx < 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "not a tug-of-war motion: it has no '%s' "
                     "column (tow simulate, tow isometric and tow isokinetic write time, x, "
                     "x_dot and NAME_force ...)", ct < 0 ? "time" : "x");
        goto done;
    }
    /* The muscles: prefixes of NAME_force with NAME_activation and NAME_fiber_length. */
    char names[2][TOW_NAME_MAX + 8];
    int n = 0;
    for (int c = 0; c < t.column_count && n < 3; c++) {
        const char *col = t.columns[c];
        size_t len = strlen(col);
        if (len <= 6 || strcmp(col + len - 6, "_force") || len - 6 >= sizeof names[0])
            continue;
        char name[TOW_NAME_MAX + 8];
        snprintf(name, sizeof name, "%.*s", (int)(len - 6), col);
        if (muscle_column(&t, name, "activation") < 0 || muscle_column(&t, name, "fiber_length") < 0)
            continue;
        if (n == 2) {
            tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "more than two muscles (NAME_force "
                         "columns); a tug of war has one on each side");
            goto done;
        }
        snprintf(names[n++], sizeof names[0], "%s", name);
    }
    if (n == 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "no muscle: no NAME_force column with "
                     "NAME_activation and NAME_fiber_length beside it");
        goto done;
    }
    out->optimal_fiber_length_m[0] = out->optimal_fiber_length_m[1] = NAN;
    for (int k = 0; k < n; k++) {
        int side = n == 2 ? k : 1;
        out->present[side] = 1;
        memcpy(out->name[side], names[k], sizeof out->name[side]);
        /* NAME_optimal_fiber_length=VALUE (tow_mot_text_l0): l0, when positive. */
        size_t len = strlen(names[k]);
        for (int h = 0; h < t.header_count; h++) {
            const char *line = t.header[h];
            char *end;
            if (strncmp(line, names[k], len) || strncmp(line + len, "_optimal_fiber_length=", 22))
                continue;
            double v = strtod(line + len + 22, &end);
            if (end != line + len + 22 && *end == '\0' && isfinite(v) && v > 0)
                out->optimal_fiber_length_m[side] = v;
        }
    }
    tow_trajectory *tr = &out->trajectory;
    tr->rows = calloc((size_t)t.row_count + 1, sizeof *tr->rows);
    if (!tr->rows) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "out of memory reading the motion file");
        goto done;
    }
    tr->capacity = t.row_count + 1;
    int cols[2][5];
    static const char *const what[5] = {"excitation", "activation", "activation_dot",
                                        "fiber_length", "force"};
    for (int side = 0; side < 2; side++)
        for (int q = 0; q < 5; q++)
            cols[side][q] = out->present[side] ? muscle_column(&t, out->name[side], what[q]) : -1;
    for (int r = 0; r < t.row_count; r++) {
        const double *row = t.values + (size_t)r * (size_t)t.column_count;
        tow_sample *s = &tr->rows[r];
        s->time_s = row[ct];
        if (r > 0 && !(s->time_s > tr->rows[r - 1].time_s)) {
            tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "time does not increase at row %d "
                         "(%g after %g)", r + 1, s->time_s, tr->rows[r - 1].time_s);
            goto done;
        }
        s->x_m = row[cx];
        s->x_dot_m_s = cxd >= 0 ? row[cxd] : 0.0;
        for (int side = 0; side < 2; side++) {
            double *dst[5] = {&s->excitation[side], &s->activation[side],
                              &s->activation_dot[side], &s->fiber_length_m[side],
                              &s->tendon_force_N[side]};
            for (int q = 0; q < 5; q++)
                *dst[q] = cols[side][q] >= 0 ? row[cols[side][q]] : 0.0;
        }
        tr->count++;
    }
    if (tr->count == 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "the motion file has no rows");
        goto done;
    }
    rc = 0;
done:
    tow_mot_free(&t);
    if (rc)
        tow_motion_free(out);
    return rc;
}
